//! Bit-accurate golden models of the units of the paper "Power-Aware 3D Computer Graphics
//! Rendering" (Euh, Chittamuru, Burleson, 2004), their f64 references and their error bounds.
//!
//! Every core here follows the same shape (after FloPoCo's operators): a validated
//! configuration type, a bit-exact `emulate` that is the specification of the generated
//! hardware, a float reference, a deterministic worst-case error bound derived from the
//! configuration, and a set of named hard cases. Everything downstream (ROM contents, golden
//! vectors, Verilog, testbenches, reports) is derived from these types.
//!
//! This crate depends on no other crate of the workspace.

pub mod cordic;
pub mod error;
pub mod fixed;
pub mod interp;
pub mod mesh;

pub use error::{ConfigError, InputError};
