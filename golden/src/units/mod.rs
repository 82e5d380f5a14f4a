//! The bit-accurate hardware units: what agr generates Verilog for and proves it against.
//!
//! - [`cordic`]: the 3D redundant CORDIC with its first-iterations ROM (configuration, `emulate`,
//!   batch kernels, f64 reference, error bound, hard cases, operation counts);
//! - [`cascade`]: the conventional baseline, two 2D rotation CORDICs in series (the same
//!   widths and rounding), with its bound and hard cases;
//! - [`interp`]: the CORDIC vector interpolator (a DDA over the polar angles in front of the
//!   CORDIC) and its references;
//! - [`texture`]: the dual-bilinear texture filter with the paper's MAC reductions, its sampler
//!   (footprint, LOD, mip levels) and statistics;
//! - [`fixed`]: the fixed-point primitives and rounding modes they all share.
//!
//! A unit may use [`fixed`], the other units and [`crate::error`]; it never uses the renderer
//! ([`crate::render`]) or the perception models ([`crate::perception`]). Adding a core means a
//! folder here with the same shape: a validated config type, `emulate`, a float reference, an
//! error bound and named hard cases.

pub mod cascade;
pub mod cordic;
pub mod fixed;
pub mod interp;
pub mod texture;
