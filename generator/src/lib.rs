//! The `agr` generator, in three rooms that depend one way (cli -> measure -> rtl):
//! - [`rtl`]: the Verilog emitters of the golden cores (from `tera` templates), the AXI4-Stream
//!   wrappers, the presets and the package writer;
//! - [`measure`]: the flows that prove and measure a package (verification on the simulators,
//!   accuracy, gate-level energy, scene traces, unit energies);
//! - [`cli`]: the command line, which parses flags and calls the two. `main.rs` only calls
//!   [`cli::run`].

pub mod cli;
pub mod measure;
pub mod outdir;
pub mod rtl;
