//! The 3D redundant CORDIC of the paper (sections 2.5 and 5) with its first-iterations ROM:
//! a bit-accurate model of the hardware that turns two binary angles (azimuth theta,
//! elevation phi) into the unit vector (cos phi cos theta, cos phi sin theta, sin phi) with
//! shifts and adds only.
//!
//! # The algorithm, as this model (and the generated Verilog) computes it
//!
//! The state is (x, y, z, u, v, w); A = x + jy and B = u + jv. One iteration i with decisions
//! t, p in {-1, +1} (NOTES.md, the paper's Eq. 5 with its sign error corrected) is
//!
//! ```text
//! x' = x + p (u >> i) - t (y >> i) - tp (v >> 2i)
//! y' = y + p (v >> i) + t (x >> i) + tp (u >> 2i)
//! u' = u - p (x >> i) - t (v >> i) + tp (y >> 2i)
//! v' = v - p (y >> i) + t (u >> i) - tp (x >> 2i)
//! w' = w + p (z >> i)
//! z' = z - p (w >> i)
//! ```
//!
//! that is A' = (1 + jt2^-i)(A + p2^-i B), B' = (1 + jt2^-i)(B - p2^-i A),
//! (w + jz)' = (w + jz)(1 - jp2^-i). Each 4-term sum is one 4-input adder written in the order
//! shown (own value, the `>> i` term of p, the `>> i` term of t, the `>> 2i` term of tp); a
//! negated term is its one's complement plus a carry-in.
//!
//! * Decisions come from the angle residuals only: t = +1 when the azimuth residual is
//!   >= 0, p = -1 when the elevation residual is >= 0 (so that z = +sin phi); the residuals
//!   move toward zero by the quantized elementary angle atan(2^-i).
//! * Coarse rotation: for |theta| >= pi/2 (the two top bits of the binary angle differ) the
//!   azimuth residual starts at theta -/+ pi (the top bit flipped) and the (x, y, u, v) group is
//!   negated. The negation is applied to the state after the first R iterations (for R = 0
//!   that is "start from -x0"), so that the full ROM and its packed form give identical
//!   results.
//! * Start values are pre-scaled: x = c2 = prod K_i^2, w = c1 = prod K_i over the N
//!   iterations, everything else 0; no post-scaling. A vector that asks for fewer iterations
//!   keeps the prescale of N.
//! * The first R iterations come from a ROM of 2^(2R+1) entries x 6 words ([`Rom`]).
//! * `redundant` adders keep each state word as a carry-save pair (s, c) and shift both words
//!   separately. After every iteration each pair is normalized: the top three bits of both
//!   words are added (a 4-bit adder); if they show that s + c has wrapped by +-2^n, the top
//!   bit of both words is flipped. That keeps s + c equal to the value as integers, so the
//!   separate shifts of the next iteration stay correct. The state has one more integer bit
//!   than the resolved styles for this (values stay in (-2, 2)).
//! * The result is resolved, rounded from F to W - 1 fraction bits and saturated.
//!
//! The model is a total function over the raw input bits, like the hardware; [`Cordic::eval`]
//! additionally rejects inputs outside the documented ranges.

mod batch;
mod bound;
mod ops;
pub mod cases;
pub mod reduce;
mod config;
mod derive;
mod format;
mod limits;
mod model;
pub mod range;
pub mod reference;
mod rom;

pub use batch::LANES;
pub use bound::{output_rounding_ulps, ErrorBound, F64_MARGIN};
pub use ops::OpCounts;
pub use config::{AdderStyle, CordicConfig, CordicParams, Derived, Preset, Rounding, RotationParams, ShiftRounding};
pub(crate) use bound::totals as bound_totals;
pub(crate) use config::shared_parameters;
pub use derive::derive_faithful;
pub use format::{phi_to_raw, theta_to_raw, AnglePorts};
pub use limits::*;
pub use model::*;
pub use range::PhiRange;
pub use rom::{PackedRom, Rom};
