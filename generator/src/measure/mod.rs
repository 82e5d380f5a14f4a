//! The flows that prove and measure packages: [`verify`] (golden vectors on both simulators,
//! lint and synthesis, the matrix, its report), [`error`] (the measured error of a core from
//! its golden model), [`accuracy`] (error against cost),
//! [`asic_time`] (the critical path on a standard-cell library), [`energy`]
//! (gate-level switching energy on a standard-cell library), [`trace`] (scene workloads),
//! [`unit_energy`] (the renderer's energy model) and the [`progress`] lines long work prints.

pub mod accuracy;
pub mod asic_time;
pub mod energy;
pub mod error;
pub mod progress;
pub mod trace;
pub mod unit_energy;
pub mod verify;
