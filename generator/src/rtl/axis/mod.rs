//! The AXI4-Stream wrappers (`--interface axis`), one per kind of core: a wrapper module around
//! the core with valid/ready on both streams and a two-entry skid buffer, so that a pipelined
//! core keeps one vector per clock under backpressure, and the streams' field layout (each
//! field in whole bytes). Each is a [`crate::rtl::interface::Stream`] that the decorator
//! [`crate::rtl::interface::Streamed`] puts around any emitter.

mod options;
mod rotation;
mod shared;
mod texture;
mod vinterp;

pub use options::{AxisOptions, Flow, MAX_USER_BITS};
pub use rotation::AxisCore;
pub use texture::AxisTexture;
pub use vinterp::AxisVinterp;
