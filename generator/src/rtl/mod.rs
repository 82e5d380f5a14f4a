//! The RTL emitters: the [`interface::Emitter`] trait with the AXI4-Stream decorator
//! ([`interface`]), what every emitter shares ([`emit`]), one module per core, the
//! AXI4-Stream wrappers ([`axis`]), the presets ([`presets`]) and the package writer
//! ([`package`]).

pub mod axis;
pub mod cascade;
pub mod cordic;
pub mod emit;
pub mod interface;
pub mod package;
pub mod presets;
pub mod texture;
pub mod vinterp;
