//! The 3D CORDIC's RTL: the package emitter ([`emitter`]), its options ([`options`]), the
//! templates' context ([`context`]), the ROM over ECP5 block RAMs ([`bram`]) and the power
//! flow's groups ([`power_groups`]).

pub mod bram;
mod context;
mod emitter;
mod options;
mod power_groups;

pub use emitter::CordicRtl;
pub use options::{Gating, Pipelining, Resolve, Target};
