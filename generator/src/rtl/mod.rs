//! The RTL emitters: the [`interface::Emitter`] trait with the AXI4-Stream decorator
//! ([`interface`]), what every emitter shares ([`emit`]), one module per core, the
//! AXI4-Stream wrappers ([`axis`]), the presets ([`presets`]), the package writer
//! ([`package`]) and what it adds for a user's design from the top's ports (the instantiation
//! template and the VHDL component, [`deliverables`]; the datasheet, [`datasheet`]).

pub mod axis;
pub mod cascade;
pub mod cordic;
pub mod datasheet;
pub mod deliverables;
pub mod emit;
pub mod interface;
pub mod package;
pub mod presets;
pub mod range;
pub mod texture;
pub mod vinterp;
pub mod waveform;
