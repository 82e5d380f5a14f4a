//! The paper's analytic power models. Section 3.1.1 (Eq. 6-9): the power of shading one
//! equilateral triangle with Gouraud and with Phong shading, in units of the normalized
//! functional-unit costs (adder 1, multiplier 1.5, divider 4 by default; a subtraction costs an
//! addition).

use serde::{Deserialize, Serialize};

use crate::error::ConfigError;

/// Normalized power of one operation of each functional unit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct UnitCosts {
    pub add: f64,
    pub mul: f64,
    pub div: f64,
}

impl Default for UnitCosts {
    /// The paper's (its reference \[28\]): adder 1, multiplier 1.5, divider 4.
    fn default() -> Self {
        UnitCosts { add: 1.0, mul: 1.5, div: 4.0 }
    }
}

impl UnitCosts {
    pub fn validate(&self) -> Result<(), ConfigError> {
        for (name, v) in [("adder-cost", self.add), ("multiplier-cost", self.mul), ("divider-cost", self.div)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ConfigError::new(name, format!("{v} is not a positive number")));
            }
        }
        Ok(())
    }
}

/// Pixels inside an equilateral triangle of side x pixels, as the paper fits it:
/// p = 0.43 x^2 + 0.13 x - 0.56.
pub fn triangle_pixels(x: f64) -> f64 {
    0.43 * x * x + 0.13 * x - 0.56
}

/// The terms of Eq. 6-8 for one triangle of side x (p pixels).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ShadingPower {
    pub side: f64,
    pub pixels: f64,
    /// Eq. 8: (x + 1)(P_div + P_sub) + (p - (3x - 3)) P_add.
    pub dda: f64,
    /// One dot product, the diffuse coefficient, the ambient addition: 4 P_mul + 3 P_add.
    pub diffuse: f64,
    /// N.H with s = 1: one addition fewer than the diffuse term.
    pub specular: f64,
    /// Eq. 6: P_dda + 3 P_diff.
    pub gouraud: f64,
    /// Eq. 7: 3 P_dda + (P_diff + P_spec) p.
    pub phong: f64,
    /// Eq. 9.
    pub ratio: f64,
}

/// Eq. 6-9 for a triangle of side x pixels.
pub fn shading_power(x: f64, u: &UnitCosts) -> ShadingPower {
    let p = triangle_pixels(x);
    let dda = (x + 1.0) * (u.div + u.add) + (p - (3.0 * x - 3.0)) * u.add;
    let diffuse = 4.0 * u.mul + 3.0 * u.add;
    let specular = diffuse - u.add;
    let gouraud = dda + 3.0 * diffuse;
    let phong = 3.0 * dda + (diffuse + specular) * p;
    ShadingPower { side: x, pixels: p, dda, diffuse, specular, gouraud, phong, ratio: phong / gouraud }
}

/// The smallest side the model holds for (p >= 3, as the paper states).
pub fn min_side() -> f64 {
    // 0.43 x^2 + 0.13 x - 3.56 = 0.
    (-0.13 + (0.13f64 * 0.13 + 4.0 * 0.43 * 3.56).sqrt()) / (2.0 * 0.43)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq_9_at_the_paper_costs() {
        // The paper's closed form, (20p + 6x + 24) / (p + 2x + 35), and Eq. 8's p + 2x + 8.
        for x in [3.0, 4.5, 10.0, 25.0, 100.0] {
            let s = shading_power(x, &UnitCosts::default());
            let p = triangle_pixels(x);
            assert!((s.dda - (p + 2.0 * x + 8.0)).abs() < 1e-12);
            assert!((s.ratio - (20.0 * p + 6.0 * x + 24.0) / (p + 2.0 * x + 35.0)).abs() < 1e-12);
            assert_eq!((s.diffuse, s.specular), (9.0, 8.0));
        }
        assert!((triangle_pixels(min_side()) - 3.0).abs() < 1e-12);
    }

    #[test]
    fn ratio_grows_with_size_and_multiplier_cost() {
        let base = UnitCosts::default();
        let dear = UnitCosts { mul: 3.0, ..base };
        let mut last = 0.0;
        for x in 3..60 {
            let r = shading_power(x as f64, &base).ratio;
            assert!(r > last);
            last = r;
            // A dearer multiplier weighs on Phong's per-pixel lighting, for all but the
            // smallest triangles (at x = 3, p = 3.7, Gouraud's three vertex evaluations
            // weigh about as much).
            if x >= 4 {
                assert!(shading_power(x as f64, &dear).ratio > r, "x = {x}");
            }
        }
        // Large triangles approach 20 (the per-pixel lighting dominates).
        assert!((shading_power(1e6, &base).ratio - 20.0).abs() < 0.01);
        assert_eq!(UnitCosts { div: -1.0, ..base }.validate().unwrap_err().param, "divider-cost");
    }
}
