//! Two's-complement fixed-point primitives shared by the models, written exactly as the
//! hardware computes them: modular words of a given width, arithmetic right shifts,
//! conditional negation by XOR plus carry-in, carry-save (3:2 and 4:2) compressors, and the
//! rounding modes. This module uses no other module of the crate.

use serde::{Deserialize, Serialize};

/// Rounding of a value to fewer fraction bits (a result to its output width).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Rounding {
    Truncate,
    HalfUp,
    HalfEven,
}

/// Rounding of a datapath's internal right shifts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ShiftRounding {
    Truncate,
    HalfUp,
}

crate::str_enum!(Rounding { Truncate = "truncate", HalfUp = "half-up", HalfEven = "half-even" });
crate::str_enum!(ShiftRounding { Truncate = "truncate", HalfUp = "half-up" });

impl ShiftRounding {
    /// Arithmetic right shift of `v` by `k` in this rounding ([`sra`] or [`sra_round`]).
    #[inline(always)]
    pub fn shift(self, v: i64, k: u32) -> i64 {
        match self {
            ShiftRounding::Truncate => sra(v, k),
            ShiftRounding::HalfUp => sra_round(v, k),
        }
    }
}

/// Sign-extend the low `bits` bits of `v` (that is, reduce `v` modulo 2^bits into the signed
/// range), as a `bits`-wide register holds it.
#[inline(always)]
pub fn wrap(v: i64, bits: u32) -> i64 {
    debug_assert!((1..=64).contains(&bits));
    let sh = 64 - bits;
    (v << sh) >> sh
}

/// Is `v` representable as a `bits`-bit two's-complement number?
#[inline(always)]
pub fn fits(v: i64, bits: u32) -> bool {
    wrap(v, bits) == v
}

/// Arithmetic right shift by `k`; shifts of 64 or more give the sign, as `>>>` does in
/// Verilog for a shift amount beyond the width.
#[inline(always)]
pub fn sra(v: i64, k: u32) -> i64 {
    v >> k.min(63)
}

/// Arithmetic right shift by `k` rounded half-up: `(v >>> k) + v[k-1]`, the hardware's
/// rounded shift (one incrementer).
#[inline(always)]
pub fn sra_round(v: i64, k: u32) -> i64 {
    if k == 0 {
        v
    } else {
        sra(v, k) + (sra(v, k - 1) & 1)
    }
}

/// `neg ? -v : v`, computed as the hardware does, `(v ^ mask) + neg`.
#[inline(always)]
pub fn cond_neg(v: i64, neg: bool) -> i64 {
    let m = -(neg as i64);
    (v ^ m) - m
}

/// A full-adder row (3:2 compressor) over `bits`-bit words: returns `(sum, carry)` with the
/// carry word shifted left by one and `cin` in its free least significant bit, so that
/// `sum + carry == a + b + c + cin (mod 2^bits)`.
#[inline(always)]
pub fn csa(a: i64, b: i64, c: i64, cin: bool, bits: u32) -> (i64, i64) {
    let s = a ^ b ^ c;
    let maj = (a & b) | (a & c) | (b & c);
    (wrap(s, bits), wrap((maj << 1) | cin as i64, bits))
}

/// A 4:2 compressor built from two full-adder rows, `(s1, c1) = csa(a, b, c, cin0)` then
/// `(s, cy) = csa(s1, c1, d, cin1)`. The two carry-ins occupy the free least significant
/// bits of the two carry words.
#[inline(always)]
pub fn compress4(a: i64, b: i64, c: i64, d: i64, cin0: bool, cin1: bool, bits: u32) -> (i64, i64) {
    let (s1, c1) = csa(a, b, c, cin0, bits);
    csa(s1, c1, d, cin1, bits)
}

/// Round a value with `drop` fraction bits too many: truncate, half-up or half-even.
#[inline(always)]
pub fn round_drop(v: i64, drop: u32, mode: Rounding) -> i64 {
    if drop == 0 {
        return v;
    }
    let q = v >> drop;
    let rbit = (v >> (drop - 1)) & 1;
    match mode {
        Rounding::Truncate => q,
        Rounding::HalfUp => q + rbit,
        Rounding::HalfEven => {
            let sticky = (v & ((1i64 << (drop - 1)) - 1)) != 0;
            q + (rbit & ((sticky as i64) | (q & 1)))
        }
    }
}

/// Clamp to the `bits`-bit signed range (saturation, never wrap).
#[inline(always)]
pub fn saturate(v: i64, bits: u32) -> i64 {
    let hi = (1i64 << (bits - 1)) - 1;
    let lo = -(1i64 << (bits - 1));
    v.clamp(lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn csa_and_compress4_preserve_the_sum(a in any::<i32>(), b in any::<i32>(), c in any::<i32>(),
                                              d in any::<i32>(), c0: bool, c1: bool, bits in 2u32..40) {
            let (a, b, c, d) = (wrap(a as i64, bits), wrap(b as i64, bits), wrap(c as i64, bits), wrap(d as i64, bits));
            let (s, cy) = csa(a, b, c, c0, bits);
            prop_assert_eq!(wrap(s + cy, bits), wrap(a + b + c + c0 as i64, bits));
            let (s, cy) = compress4(a, b, c, d, c0, c1, bits);
            prop_assert_eq!(wrap(s + cy, bits), wrap(a + b + c + d + c0 as i64 + c1 as i64, bits));
        }

        #[test]
        fn cond_neg_is_negation(v in -(1i64 << 50)..(1i64 << 50), n: bool) {
            prop_assert_eq!(cond_neg(v, n), if n { -v } else { v });
        }

        #[test]
        fn rounding_matches_rational_definitions(v in -(1i64 << 40)..(1i64 << 40), drop in 1u32..20) {
            // Independent definitions through exact rationals (i128 arithmetic).
            let den = 1i128 << drop;
            let vv = v as i128;
            let floor = vv.div_euclid(den);
            let rem = vv.rem_euclid(den);
            prop_assert_eq!(round_drop(v, drop, Rounding::Truncate) as i128, floor);
            let half_up = if 2 * rem >= den { floor + 1 } else { floor };
            prop_assert_eq!(round_drop(v, drop, Rounding::HalfUp) as i128, half_up);
            let half_even = if 2 * rem > den || (2 * rem == den && floor % 2 != 0) { floor + 1 } else { floor };
            prop_assert_eq!(round_drop(v, drop, Rounding::HalfEven) as i128, half_even);
            prop_assert_eq!(sra_round(v, drop) as i128, half_up);
        }
    }

    #[test]
    fn sra_beyond_width_gives_the_sign() {
        assert_eq!(sra(-5, 200), -1);
        assert_eq!(sra(5, 64), 0);
        assert_eq!(wrap(1 << 9, 10), -(1 << 9));
        assert!(fits(511, 10) && !fits(512, 10));
        assert_eq!(saturate(600, 10), 511);
        assert_eq!(saturate(-600, 10), -512);
    }
}
