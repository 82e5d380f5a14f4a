//! The perception and energy models of the paper's adaptive system, as data and arithmetic:
//!
//! - [`hvp`]: the spatio-velocity contrast sensitivity function, the decision rules of the
//!   adaptive controller and the energy model that weighs the renderer's operation counters;
//! - [`power`]: the paper's analytic power models (Eq. 6-9, the Gouraud / Phong shading cost);
//! - [`unit_energy`]: the measured unit energies (gate-level) the energy model charges.
//!
//! These use the units' configurations ([`crate::units`]) and [`crate::error`] only; they never
//! use the renderer. The renderer ([`crate::render`], including the adaptive renderer) uses
//! them.

pub mod hvp;
pub mod shading_cost;
pub mod energy_table;
