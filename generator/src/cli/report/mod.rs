//! The `agr report` commands, one module each: each parses its flags and calls the library
//! (the flows of [`crate::measure`], the emitters of [`crate::rtl`]) and prints a table.

pub mod accuracy;
pub mod compare;
pub mod datasheet;
pub mod power;
pub mod rom;
pub mod savings;
pub mod shading;
pub mod synth;
pub mod timing;
pub mod unit_energy;
