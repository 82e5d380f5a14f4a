//! Golden-vector files, the self-checking Verilog testbenches, and the runners that build and
//! run a generated package on Verilator and Icarus Verilog, lint it with Verilator and
//! synthesize it with Yosys.
//!
//! This crate takes a package folder (as `agr generate` writes it, described by its
//! `params.json`) and a vector file; it never calls the generator.

pub mod files;
pub mod package;
pub mod sim;
pub mod vectors;

/// The testbench of the pipelined CORDIC.
pub const TB_CORDIC_PIPELINED: &str = include_str!("../tb/tb_cordic_pipelined.v");
/// The testbench of the iterative CORDIC.
pub const TB_CORDIC_ITERATIVE: &str = include_str!("../tb/tb_cordic_iterative.v");
