//! The texture filter's RTL: the package emitter ([`emitter`]) and the templates' context
//! ([`context`]).

mod context;
mod emitter;

pub use emitter::*;
