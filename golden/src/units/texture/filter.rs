//! The bit-accurate filter unit: bilinear (Eq. 2, 12) and the level blend (Eq. 3) in the
//! paper's arithmetic with its MAC reductions (section 7, Eq. 13), and the `lerp8` arithmetic.
//!
//! # Paper arithmetic
//!
//! With F-bit fractions xf, yf (raw integers in 0..2^F) the factors are ax = 2^F - xf and
//! ay = 2^F - yf (F + 1 bits, 2^F when the fraction is 0) and the weights, in units of 2^-2F,
//!
//! ```text
//! W0 = ax ay    W1 = xf ay    W2 = ax yf    W3 = xf yf        (W0 + W1 + W2 + W3 = 2^2F)
//! ```
//!
//! for the texels T0 = (i, j), T1 = (i + 1, j), T2 = (i, j + 1), T3 = (i + 1, j + 1). Each
//! channel is `(sum_i T_i W_i + 2^(2F-1)) >> 2F`: one round-half-up to the texel width. The
//! weights sum to exactly 2^2F, so the result is a convex combination and never overflows.
//! The level blend of two bilinear results a (level l) and b (level l + 1) with the F-bit LOD
//! fraction f is `(a (2^F - f) + b f + 2^(F-1)) >> F`.
//!
//! # MAC reductions (paper arithmetic only)
//!
//! Per channel, in this order:
//!
//! 1. Equal-texel merging on the N most significant bits (N = `merge_msbs`, 0 = off): two
//!    texels are equal when `T_i >> (B - N) == T_j >> (B - N)`. Prefix equality is an
//!    equivalence, so the four texels fall into classes; every texel is represented by the
//!    lowest-numbered texel of its class, and the representative's MAC uses the
//!    representative's full B-bit value times the sum of the class's weights (Eq. 13). So with
//!    three equal texels {i < j < l} one MAC `T_i (W_i + W_j + W_l)` replaces three, with four
//!    one MAC `T_0 (W0 + W1 + W2 + W3)` replaces four; two pairs {0, 1} and {2, 3} give
//!    `T_0 (W0 + W1) + T_2 (W2 + W3)`. A class of m texels turns m - 1 MACs into additions
//!    (of weights). With N = B merging is exact; with N < B it uses the representative's value
//!    for texels that differ in their low bits.
//! 2. Weight threshold k (raw, in units of 2^-2F; 0 = off): a representative whose (merged)
//!    weight is below k is skipped. Without merging this is the paper's test W_i < k.
//!
//! In hardware a skipped or merged-away MAC holds its multiplier's inputs, so it does not
//! toggle; the counters say how many of the 4 C MACs of a bilinear sample were performed,
//! skipped, and turned into additions.
//!
//! # lerp8
//!
//! `lerp(v0, v1, w) = v0 + floor((w (v1 - v0) + 2^(F-1)) / 2^F)`: first along s for both rows
//! (T0, T1 with xf and T2, T3 with xf), then along t with yf, and between levels with the LOD
//! fraction. With F = 8 the texel coordinate, the weights and the level weight are exactly
//! those of the usual 8-bit lerp.

use serde::Serialize;

use super::config::{Arith, FilterConfig};
use crate::error::ConfigError;

/// The texels and fractions one bilinear sample reads: `texels[i][c]` is channel c of texel
/// T_i (unused channels are 0); `xf`, `yf` are raw F-bit fractions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize)]
pub struct Quad {
    pub texels: [[u16; 4]; 4],
    pub xf: u32,
    pub yf: u32,
}

/// A filtered texel: channel c in `[c]`, unused channels 0.
pub type Texel = [u16; 4];

/// Operation counters of the filter.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
pub struct FilterCounters {
    /// Bilinear filter evaluations (a trilinear sample runs two).
    pub bilinear_units: u64,
    /// Samples filtered bilinearly (one level).
    pub bilinear_samples: u64,
    /// Samples filtered trilinearly (two levels and a blend).
    pub trilinear_samples: u64,
    /// MACs of the unreduced paper filter: 4 per channel per bilinear evaluation.
    pub macs_total: u64,
    /// MACs multiplied.
    pub macs_performed: u64,
    /// MACs dropped by the weight threshold.
    pub macs_skipped: u64,
    /// MACs turned into additions by equal-texel merging.
    pub macs_to_add: u64,
    /// Lerps of the `lerp8` arithmetic (3 per channel per bilinear, 1 per channel per blend).
    pub lerps: u64,
    /// Level blends (one per channel per trilinear sample).
    pub blends: u64,
}

impl FilterCounters {
    /// Add another set of counters.
    pub fn add(&mut self, o: &FilterCounters) {
        self.bilinear_units += o.bilinear_units;
        self.bilinear_samples += o.bilinear_samples;
        self.trilinear_samples += o.trilinear_samples;
        self.macs_total += o.macs_total;
        self.macs_performed += o.macs_performed;
        self.macs_skipped += o.macs_skipped;
        self.macs_to_add += o.macs_to_add;
        self.lerps += o.lerps;
        self.blends += o.blends;
    }
}

/// What the reductions do to one channel's four MACs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MacPlan {
    /// The representative (lowest-numbered equal texel) of each texel.
    pub rep: [usize; 4],
    /// The weight each lane multiplies (the class sum for a representative, 0 otherwise).
    pub weight: [u32; 4],
    /// Lanes that multiply: representatives at or above the threshold.
    pub active: [bool; 4],
}

/// A validated filter unit.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FilterUnit {
    cfg: FilterConfig,
}

impl FilterUnit {
    pub fn new(cfg: FilterConfig) -> Result<FilterUnit, ConfigError> {
        cfg.validate()?;
        Ok(FilterUnit { cfg })
    }

    pub fn config(&self) -> &FilterConfig {
        &self.cfg
    }

    /// 2^F.
    pub fn one(&self) -> u32 {
        1 << self.cfg.frac_bits
    }

    /// Largest texel value 2^B - 1.
    pub fn texel_max(&self) -> u16 {
        ((1u32 << self.cfg.texel_bits) - 1) as u16
    }

    /// W0..W3 in units of 2^-2F (Eq. 12).
    pub fn weights(&self, xf: u32, yf: u32) -> [u32; 4] {
        let one = self.one();
        let (ax, ay) = (one - xf, one - yf);
        [ax * ay, xf * ay, ax * yf, xf * yf]
    }

    /// The merging and threshold decisions for one channel.
    pub fn mac_plan(&self, t: [u16; 4], w: [u32; 4]) -> MacPlan {
        let n = self.cfg.merge_msbs;
        let shift = self.cfg.texel_bits - n;
        let eq = |i: usize, j: usize| n > 0 && (t[i] >> shift) == (t[j] >> shift);
        let mut rep = [0, 1, 2, 3];
        for i in 1..4 {
            rep[i] = (0..i).find(|&j| eq(j, i)).unwrap_or(i);
        }
        let mut weight = [0u32; 4];
        for i in 0..4 {
            weight[rep[i]] += w[i];
        }
        let mut active = [false; 4];
        for i in 0..4 {
            active[i] = rep[i] == i && weight[i] >= self.cfg.weight_threshold;
        }
        MacPlan { rep, weight, active }
    }

    /// Check a quad against the configuration: every used channel of every texel in
    /// 0..=2^B - 1, unused channels 0, xf and yf in 0..2^F. The error names the field.
    pub fn check_quad(&self, q: &Quad) -> Result<(), crate::InputError> {
        let max = self.texel_max();
        for (i, t) in q.texels.iter().enumerate() {
            for (ch, &v) in t.iter().enumerate() {
                if ch >= self.cfg.channels as usize && v != 0 {
                    return Err(crate::InputError::new("texels", format!("texel {i} channel {ch} is {v}, but the unit has {} channels", self.cfg.channels)));
                }
                if v > max {
                    return Err(crate::InputError::new("texels", format!("texel {i} channel {ch} is {v}, above {max} (B = {})", self.cfg.texel_bits)));
                }
            }
        }
        self.check_frac("xf", q.xf)?;
        self.check_frac("yf", q.yf)
    }

    /// Check a raw F-bit fraction (xf, yf, the LOD fraction): 0..2^F.
    pub fn check_frac(&self, name: &'static str, v: u32) -> Result<(), crate::InputError> {
        if v >= self.one() {
            return Err(crate::InputError::new(name, format!("{v} is outside 0..{} (F = {})", self.one(), self.cfg.frac_bits)));
        }
        Ok(())
    }

    /// One bilinear sample, bit-exact (paper arithmetic with its reductions, or lerp8).
    pub fn bilinear(&self, q: &Quad, ctr: &mut FilterCounters) -> Texel {
        let c = self.cfg.channels as usize;
        let f = self.cfg.frac_bits;
        let mut out = [0u16; 4];
        ctr.bilinear_units += 1;
        match self.cfg.arith {
            Arith::Paper => {
                let w = self.weights(q.xf, q.yf);
                for ch in 0..c {
                    let t = [q.texels[0][ch], q.texels[1][ch], q.texels[2][ch], q.texels[3][ch]];
                    let plan = self.mac_plan(t, w);
                    let mut acc: u64 = 0;
                    for i in 0..4 {
                        if plan.rep[i] != i {
                            ctr.macs_to_add += 1;
                        } else if plan.active[i] {
                            ctr.macs_performed += 1;
                            acc += t[i] as u64 * plan.weight[i] as u64;
                        } else {
                            ctr.macs_skipped += 1;
                        }
                    }
                    ctr.macs_total += 4;
                    out[ch] = ((acc + (1u64 << (2 * f - 1))) >> (2 * f)) as u16;
                }
            }
            Arith::Lerp8 => {
                for ch in 0..c {
                    let t = |i: usize| q.texels[i][ch] as i64;
                    let top = self.lerp(t(0), t(1), q.xf);
                    let bot = self.lerp(t(2), t(3), q.xf);
                    out[ch] = self.lerp(top, bot, q.yf) as u16;
                }
                ctr.lerps += 3 * c as u64;
            }
        }
        out
    }

    /// `v0 + floor((w (v1 - v0) + 2^(F-1)) / 2^F)`.
    pub fn lerp(&self, v0: i64, v1: i64, w: u32) -> i64 {
        let f = self.cfg.frac_bits;
        v0 + ((w as i64 * (v1 - v0) + (1i64 << (f - 1))) >> f)
    }

    /// The level blend of a (level l) and b (level l + 1) with the raw F-bit LOD fraction.
    pub fn blend(&self, a: &Texel, b: &Texel, frac: u32, ctr: &mut FilterCounters) -> Texel {
        let c = self.cfg.channels as usize;
        let f = self.cfg.frac_bits;
        let mut out = [0u16; 4];
        for ch in 0..c {
            out[ch] = match self.cfg.arith {
                Arith::Paper => {
                    let v = a[ch] as u64 * (self.one() - frac) as u64 + b[ch] as u64 * frac as u64 + (1u64 << (f - 1));
                    (v >> f) as u16
                }
                Arith::Lerp8 => {
                    ctr.lerps += 1;
                    self.lerp(a[ch] as i64, b[ch] as i64, frac) as u16
                }
            };
        }
        ctr.blends += c as u64;
        out
    }

    /// A trilinear sample: two bilinear samples blended.
    pub fn trilinear(&self, qa: &Quad, qb: &Quad, frac: u32, ctr: &mut FilterCounters) -> Texel {
        let a = self.bilinear(qa, ctr);
        let b = self.bilinear(qb, ctr);
        ctr.trilinear_samples += 1;
        self.blend(&a, &b, frac, ctr)
    }

    /// Worst-case |bit-exact - exact| in texel units of a bilinear sample without reductions,
    /// against [`bilinear_f64`] at the unquantized coordinate: the coordinate's rounding to
    /// 2^-(F+1) moves the sample by at most (2^B - 1) 2^-(F+1) per axis; the paper arithmetic
    /// rounds once (0.5), lerp8 three times (the last two errors add up to 1 through the
    /// convex t-lerp).
    pub fn bilinear_bound(&self) -> f64 {
        let d = self.texel_max() as f64 / self.one() as f64;
        match self.cfg.arith {
            Arith::Paper => 0.5 + d,
            Arith::Lerp8 => 1.0 + d,
        }
    }

    /// The same for a trilinear sample: the two bilinear errors blend convexly, the truncated
    /// LOD fraction is off by less than 2^-F, and the blend rounds once more.
    pub fn trilinear_bound(&self) -> f64 {
        self.bilinear_bound() + 0.5 + self.texel_max() as f64 / self.one() as f64
    }
}

/// The exact bilinear value of four texels at real fractions (Eq. 2, 12).
pub fn bilinear_f64(t: [f64; 4], xf: f64, yf: f64) -> f64 {
    t[0] * (1.0 - xf) * (1.0 - yf) + t[1] * xf * (1.0 - yf) + t[2] * (1.0 - xf) * yf + t[3] * xf * yf
}
