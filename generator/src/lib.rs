//! The `agr` generator: Verilog emitters for the golden cores (from `tera` templates), package
//! writing, and the command line. `main.rs` only calls [`cli::run`].

pub mod accuracy;
pub mod axis_rtl;
pub mod cascade_rtl;
pub mod cli;
pub mod cordic_rtl;
pub mod emit;
pub mod outdir;
pub mod package;
pub mod power;
pub mod presets;
pub mod progress;
pub mod regression;
pub mod texture_rtl;
pub mod trace;
pub mod unit_energy;
pub mod verify;
pub mod vinterp_rtl;
