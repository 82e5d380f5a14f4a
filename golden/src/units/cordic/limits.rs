//! The limits of a core's parameters and the names of the six state words.

/// Narrowest output width.
pub const MIN_WIDTH: u32 = 4;
/// Widest output width.
pub const MAX_WIDTH: u32 = 32;
/// Fewest input angle bits.
pub const MIN_ANGLE_BITS: u32 = 4;
/// Most input angle bits.
pub const MAX_ANGLE_BITS: u32 = 32;
/// Most iterations.
pub const MAX_ITERATIONS: u32 = 48;
/// Widest internal state word.
pub const MAX_STATE_BITS: u32 = 62;
/// Widest angle residual word.
pub const MAX_RESIDUAL_BITS: u32 = 48;
/// log2 of the largest ROM (entries) built without `force_large_rom`.
pub const MAX_ROM_LOG2: u32 = 20;
/// log2 of the largest ROM built at all.
pub const MAX_FORCED_ROM_LOG2: u32 = 24;

/// Indices of the six state words, in ROM word order.
pub const X: usize = 0;
pub const Y: usize = 1;
pub const Z: usize = 2;
pub const U: usize = 3;
pub const V: usize = 4;
pub const W: usize = 5;
/// Names of the state words in that order.
pub const WORD_NAMES: [&str; 6] = ["x", "y", "z", "u", "v", "w"];
