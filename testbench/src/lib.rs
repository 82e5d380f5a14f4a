//! Golden-vector files, the self-checking Verilog testbenches, and the runners that build and
//! run a generated package on Verilator and Icarus Verilog, lint it with Verilator and
//! synthesize it with Yosys.
//!
//! This crate takes a package folder (as `agr generate` writes it, described by its
//! `params.json`) and a vector file; it never calls the generator.

pub mod files;
pub mod package;
pub mod power;
pub mod sim;
pub mod vectors;

/// The self-checking testbench of the CORDIC cores (both architectures).
pub const TB_CORDIC: &str = include_str!("../tb/tb_cordic.v");
/// The self-checking testbench of the vector interpolator.
pub const TB_VINTERP: &str = include_str!("../tb/tb_vinterp.v");
/// The self-checking testbench of the dual bilinear texture filter.
pub const TB_TEXTURE: &str = include_str!("../tb/tb_texture.v");
