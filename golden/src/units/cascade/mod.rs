//! The conventional 3D rotation the paper's CORDIC competes with: two 2D rotation CORDICs in
//! series, as a bit-accurate model of the hardware agr generates for it (the baseline of the
//! comparison in `agr report synth` and `agr report power`).
//!
//! # The algorithm, as this model (and the generated Verilog) computes it
//!
//! F = W - 1 + G fraction bits, state words of n = F + 2 bits (values in (-2, 2)), angle
//! residuals of A + angle-guard bits with the 3D CORDIC's quantized elementary angles
//! alpha_i = atan(2^-i). One 2D iteration i with the decision d = +1 when the residual r >= 0,
//! -1 otherwise, is
//!
//! ```text
//! x' = x - d (y >> i)        one adder with an XOR'd operand and a carry-in each
//! y' = y + d (x >> i)
//! r' = r - d alpha_i
//! ```
//!
//! * Elevation core: (x, y) starts at (c0, 0), c0 = round(2^F / K^2), K = prod_{i<N}
//!   sqrt(1 + 2^-2i), and rotates by phi in N iterations: (x1, y1) = (cos phi, sin phi) / K.
//!   phi lies in [-pi/2, pi/2], inside the convergence range, so it needs no coarse rotation.
//! * Azimuth core: for |theta| >= pi/2 (the two top bits of the binary angle differ) the
//!   residual starts at theta -/+ pi (top bit flipped) and the start vector is negated; (x, y)
//!   starts at (+-x1, 0) and rotates by theta in N iterations:
//!   (x, y) = (cos phi cos theta, cos phi sin theta).
//! * z = y1 K, by shift-add: M = round(K 2^F) in canonical signed digits (no two adjacent
//!   non-zero digits), z = sum_j d_j (y1 << (e_j - F + Gz)) with `>>` for negative shifts,
//!   in a word of Gz = ceil(log2(digits)) more fraction bits so that the truncated terms lose
//!   at most one internal ulp together. The hardware spreads these additions over the azimuth
//!   core's stages, in parallel with it.
//! * The result is rounded from F (z: F + Gz) to W - 1 fraction bits and saturated, as the 3D
//!   CORDIC's.
//!
//! Its latency is 2N + 1 clocks (N per core and the output stage). With runtime modes
//! (`modes` in its configuration) it has an `iters` input, as the 3D CORDIC: a vector runs
//! m = clamp(iters, 1, N) iterations in each core, and iterations m..N-1 of both cores pass
//! their operands through (the shifted operand and the elementary angle forced to 0), so the
//! latency stays 2N + 1 and z is scaled by the K of N still. Without modes every vector runs
//! N iterations in each core.

mod config;
mod derive;
mod model;

pub use config::{CascadeConfig, CascadeParams, Derived};
pub use derive::derive_faithful;
pub use model::*;

#[cfg(test)]
mod tests;
