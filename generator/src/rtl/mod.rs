//! The RTL emitters: the [`emit::Emitter`] trait and what every emitter shares ([`emit`]), one
//! module per core, the AXI4-Stream wrappers ([`axis`]), the presets ([`presets`]) and the
//! package writer ([`package`]).

pub mod axis;
pub mod cascade;
pub mod cordic;
pub mod emit;
pub mod package;
pub mod presets;
pub mod texture;
pub mod vinterp;
