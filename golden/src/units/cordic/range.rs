//! What a 3D rotation core does with an elevation port word beyond +-pi/2 ([`PhiRange`]),
//! shared by the 3D CORDIC and the 2D-CORDIC cascade. The handling is a map of the raw port
//! words onto the legal range, applied before the angle path, plus a flag that the core
//! registers beside its result (the `err` output).

use serde::{Deserialize, Serialize};

use crate::fixed::wrap;

/// The handling of an out-of-range elevation: a raw phi outside [-2^(A-2), 2^(A-2)], that is
/// beyond +-pi/2 (the A-bit word is any value in [-pi, pi)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PhiRange {
    /// Fold over the pole: (theta, phi) becomes (theta + pi, sign(phi) pi - phi), the same
    /// point of the sphere, so the result is the correct unit vector for any port word; `err`
    /// flags that the fold happened.
    #[default]
    Fold,
    /// Clamp phi to the nearer pole (+-pi/2), theta unchanged; `err` flags the clamp.
    Clamp,
    /// No handling and no `err` output: the core's result for such a word is unspecified (the
    /// golden model defines it as the angle path run on the word as it is); `agr eval` refuses it.
    Unchecked,
}

crate::str_enum!(PhiRange { Fold = "fold", Clamp = "clamp", Unchecked = "unchecked" });

impl PhiRange {
    /// Does the core have the `err` output (fold and clamp)?
    pub fn has_err(self) -> bool {
        self != PhiRange::Unchecked
    }

    /// Is an A-bit raw elevation (wrapped to A bits) outside [-pi/2, pi/2]?
    pub fn out_of_range(phi: i64, a: u32) -> bool {
        let pm = 1i64 << (a - 2);
        let p = wrap(phi, a);
        p > pm || p < -pm
    }

    /// The port words the angle path sees, and the `err` flag, for raw port words (each
    /// wrapped to A bits first, as the ports do). For an in-range phi (and with `unchecked`)
    /// the words pass unchanged and the flag is low.
    pub fn apply(self, theta: i64, phi: i64, a: u32) -> (i64, i64, bool) {
        let (t, p) = (wrap(theta, a), wrap(phi, a));
        if self == PhiRange::Unchecked || !Self::out_of_range(p, a) {
            return (t, p, false);
        }
        let (half, pm) = (1i64 << (a - 1), 1i64 << (a - 2));
        match self {
            // pi - phi for phi > pi/2 and -pi - phi for phi < -pi/2 are both -phi + 2^(A-1)
            // modulo 2^A: a negation with the top bit flipped; theta + pi flips theta's top bit.
            PhiRange::Fold => (wrap(t ^ half, a), wrap(wrap(-p, a) ^ half, a), true),
            PhiRange::Clamp => (t, if p > 0 { pm } else { -pm }, true),
            PhiRange::Unchecked => unreachable!("returned above"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fold keeps the point of the sphere: the unit vector of the folded angles equals the one
    /// of the original angles (f64), for every word of small widths; clamp lands on a pole.
    #[test]
    fn fold_keeps_the_point_and_clamp_lands_on_the_pole() {
        for a in [3u32, 4, 5, 8] {
            let unit = std::f64::consts::PI / (1u64 << (a - 1)) as f64;
            let v = |t: i64, p: i64| {
                let (t, p) = (t as f64 * unit, p as f64 * unit);
                [p.cos() * t.cos(), p.cos() * t.sin(), p.sin()]
            };
            let (half, pm) = (1i64 << (a - 1), 1i64 << (a - 2));
            for theta in -half..half {
                for phi in -half..half {
                    let out = phi > pm || phi < -pm;
                    let (t, p, e) = PhiRange::Fold.apply(theta, phi, a);
                    assert_eq!(e, out, "a={a} phi={phi}");
                    assert!((-pm..=pm).contains(&p) && (-half..half).contains(&t), "a={a} ({theta}, {phi}) -> ({t}, {p})");
                    let (u, w) = (v(theta, phi), v(t, p));
                    for k in 0..3 {
                        assert!((u[k] - w[k]).abs() < 1e-12, "a={a} ({theta}, {phi}) -> ({t}, {p}): {u:?} vs {w:?}");
                    }
                    let (ct, cp, ce) = PhiRange::Clamp.apply(theta, phi, a);
                    assert_eq!(ce, out);
                    assert_eq!(ct, theta);
                    assert_eq!(cp, if out { pm * phi.signum() } else { phi });
                    assert_eq!(PhiRange::Unchecked.apply(theta, phi, a), (theta, phi, false));
                }
            }
        }
    }
}
