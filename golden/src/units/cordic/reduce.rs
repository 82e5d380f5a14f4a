//! Exact reduction of a radian angle to a binary angle: `round(theta 2^A / (2 pi))` modulo
//! `2^A`, for every finite f64 `theta` (an f64 is an exact binary value `m 2^e`; dividing it by
//! a rounded `2 pi` in f64 loses the answer once |theta| is large: at 1e16 every input gave
//! x = +-1). After Payne and Hanek: `m 2^(e + A)` times `1 / (2 pi)` held to [`FRAC_BITS`]
//! bits, whose truncation moves the result by less than `2^-96` of a step for any f64.

use std::sync::LazyLock;

use num_bigint::BigUint;

/// Fraction bits of `1 / (2 pi)`: the exponent of an f64 is at most 971 (a 53-bit integer
/// times 2^971), the angle at most [`super::MAX_ANGLE_BITS`] bits, and the 53 + 96 bits more
/// keep the truncation error (below m < 2^53 units) under 2^-96 steps.
pub const FRAC_BITS: u64 = 971 + super::MAX_ANGLE_BITS as u64 + 53 + 96;

/// `floor(2^FRAC_BITS / (2 pi))`, computed once from Machin's formula
/// `pi = 16 atan(1/5) - 4 atan(1/239)` in fixed point with 64 guard bits.
static INV_TWO_PI: LazyLock<BigUint> = LazyLock::new(|| {
    let bits = FRAC_BITS + 64;
    let pi = BigUint::from(16u32) * atan_inv(5, bits) - BigUint::from(4u32) * atan_inv(239, bits);
    // pi is pi 2^bits (within a few units); 2^(FRAC_BITS + bits) / (2 pi 2^bits).
    (BigUint::from(1u32) << (FRAC_BITS + bits)) / (pi << 1)
});

/// `atan(1 / x) 2^bits` (truncated terms; the error is a few units).
fn atan_inv(x: u32, bits: u64) -> BigUint {
    let one = BigUint::from(1u32) << bits;
    let x2 = BigUint::from(x) * x;
    let mut power = one / x; // 2^bits / x^(2k+1)
    let mut sum_pos = BigUint::from(0u32);
    let mut sum_neg = BigUint::from(0u32);
    let mut k = 0u32;
    while power > BigUint::from(0u32) {
        let term = &power / (2 * k + 1);
        if k % 2 == 0 {
            sum_pos += term;
        } else {
            sum_neg += term;
        }
        power /= &x2;
        k += 1;
    }
    sum_pos - sum_neg
}

/// `round(|theta| 2^a / (2 pi)) mod 2^a` with the sign of `theta` applied modulo `2^a`, as an
/// unsigned `a`-bit value (`a` <= [`super::MAX_ANGLE_BITS`]). `theta` must be finite.
pub fn binary_angle(theta: f64, a: u32) -> u64 {
    assert!(theta.is_finite() && (1..=super::MAX_ANGLE_BITS).contains(&a));
    let bits = theta.abs().to_bits();
    let (exp, frac) = ((bits >> 52) as i64, bits & ((1u64 << 52) - 1));
    // |theta| = m 2^e exactly.
    let (m, e) = if exp == 0 { (frac, -1074i64) } else { (frac | (1u64 << 52), exp - 1075) };
    if m == 0 {
        return 0;
    }
    // value = m 2^(e + a) / (2 pi) = m INV_TWO_PI 2^(e + a - FRAC_BITS); shift right by sh.
    let sh = FRAC_BITS as i64 - (e + a as i64);
    let x = BigUint::from(m) * &*INV_TWO_PI;
    let mask = (1u64 << a) - 1;
    // sh >= FRAC_BITS - 971 - MAX_ANGLE_BITS = 149 for every finite f64.
    let sh = sh as u64;
    let q: BigUint = (x + (BigUint::from(1u32) << (sh - 1))) >> sh;
    let r = u64::try_from(&q & BigUint::from(mask)).expect("masked to a bits");
    if theta.is_sign_negative() {
        r.wrapping_neg() & mask
    } else {
        r
    }
}
