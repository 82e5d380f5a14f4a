//! Texture filtering (paper sections 2.2, 6 and 7): the bit-accurate filter unit in the
//! paper's arithmetic with its MAC reductions and in `lerp8`, textures with their mip chains,
//! the sampler (addressing, level of detail, bilinear / trilinear), an exact f64 reference
//! with stated error bounds, the dual unit's work items and hard cases, and the statistics of
//! the paper's Figs. 19-22.

pub mod answer;
pub mod cases;
pub mod config;
pub mod filter;
pub mod sampler;
pub mod stats;

pub use answer::{SampleAnswer, SamplerSetup, SetupError};
pub use cases::Beat;
pub use config::{Arith, FilterConfig, TextureParams, TexturePreset};
pub use filter::{FilterCounters, FilterUnit, MacPlan, Quad, Texel};
pub use sampler::{Filter, Footprint, Lod, Sampler, Texture, TextureError, Wrap};
