//! Measured unit energies: the energy of one CORDIC vector per runtime iterations and of one
//! texture pixel per filter mode, for given hardware configurations, as agr's gate-level power
//! flow measured them (`agr report unit-energy` writes the file; the generator embeds the
//! committed `generator/data/unit_energy.json` as its default).
//!
//! [`crate::hvp::EnergyModel`] takes these instead of its operation counts for the units they
//! cover. The rest of the frame (DDA, lighting, specular) has no generated RTL and stays on
//! the operation counts, so both must share one scale: the file's `adder_pj` is the energy of
//! one adder unit of the operation-count model, anchored at the first CORDIC entry: its vector
//! at full iterations costs what the operation count gives it (N x additions per iteration).
//! The anchor is an assumption, stated wherever the figures are printed; what the
//! measurements change is every other mode's and unit's cost relative to it.

use serde::{Deserialize, Serialize};

/// One CORDIC core: energy per vector (pJ) at each measured runtime iterations.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CordicEnergy {
    /// The package measured (its name).
    pub package: String,
    /// [`crate::cordic::CordicConfig::hash`] of its core.
    pub config_hash: String,
    /// N of the core (the full-quality mode).
    pub iterations: u32,
    /// (iterations, pJ per vector), iterations increasing.
    pub per_vector_pj: Vec<(u32, f64)>,
}

/// One texture filter unit: energy per pixel (pJ) in each mode, at the library's supply.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TextureEnergy {
    pub package: String,
    /// [`crate::texture::FilterConfig::hash`] of the unit.
    pub config_hash: String,
    /// One trilinear pixel (one beat).
    pub trilinear_pj: f64,
    /// One bilinear pixel (half a beat of two pixels), before the DVS supply scaling.
    pub bilinear_pj: f64,
    /// The golden model's MACs performed / total over the measured trilinear and bilinear
    /// beats: what the unit's reductions removed there.
    pub macs_performed_fraction: (f64, f64),
}

/// The measured unit energies of one run of the power flow.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnitEnergies {
    /// The command that wrote the file.
    pub command: String,
    /// The standard-cell library (its liberty name).
    pub liberty: String,
    /// Vectors per CORDIC mode, beats per texture mode, and the seed.
    pub vectors: u64,
    pub beats: u64,
    pub seed: u64,
    /// The texture the beats sampled.
    pub texture: String,
    /// Additions per CORDIC iteration of the operation-count model the anchor used.
    pub additions_per_iteration: f64,
    /// pJ of one adder unit: `cordic[0]` at full iterations / (N x additions_per_iteration).
    pub adder_pj: f64,
    pub cordic: Vec<CordicEnergy>,
    pub textures: Vec<TextureEnergy>,
}

/// Why a unit's energy did or did not come from the measurements.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "kebab-case", tag = "kind")]
pub enum UnitSource {
    /// The operation counts (no measurements loaded).
    Ops,
    /// The measured package of the same configuration.
    Measured { package: String },
    /// Measurements are loaded but none fits; the operation counts were used.
    NotMeasured { reason: String },
}

impl std::fmt::Display for UnitSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            UnitSource::Ops => f.write_str("operation counts"),
            UnitSource::Measured { package } => write!(f, "measured ({package})"),
            UnitSource::NotMeasured { reason } => write!(f, "operation counts ({reason})"),
        }
    }
}

impl UnitEnergies {
    /// Parse and check a file's text; `name` (the file) prefixes every error.
    pub fn parse(text: &str, name: &str) -> Result<UnitEnergies, String> {
        let u: UnitEnergies = serde_json::from_str(text).map_err(|e| format!("{name}:{}:{}: {e}", e.line(), e.column()))?;
        u.check().map_err(|e| format!("{name}: {e}"))?;
        Ok(u)
    }

    /// Every figure positive and finite, the iterations of each core increasing and ending at
    /// N, at least one core, and `adder_pj` what the anchor gives.
    pub fn check(&self) -> Result<(), String> {
        let pos = |what: String, v: f64| if v.is_finite() && v > 0.0 { Ok(()) } else { Err(format!("{what} = {v} is not a positive energy")) };
        let first = self.cordic.first().ok_or("no CORDIC entry (`cordic` is empty): the anchor of `adder_pj` needs one")?;
        pos("additions_per_iteration".into(), self.additions_per_iteration)?;
        pos("adder_pj".into(), self.adder_pj)?;
        for c in &self.cordic {
            if c.per_vector_pj.is_empty() {
                return Err(format!("cordic `{}`: no measured mode", c.package));
            }
            for w in c.per_vector_pj.windows(2) {
                if w[1].0 <= w[0].0 {
                    return Err(format!("cordic `{}`: iterations {} after {} (must increase)", c.package, w[1].0, w[0].0));
                }
            }
            for (i, e) in &c.per_vector_pj {
                pos(format!("cordic `{}` at {i} iterations", c.package), *e)?;
            }
            if c.per_vector_pj.last().map(|m| m.0) != Some(c.iterations) {
                return Err(format!("cordic `{}`: the full mode ({} iterations) is not measured", c.package, c.iterations));
            }
        }
        for t in &self.textures {
            pos(format!("texture `{}` trilinear_pj", t.package), t.trilinear_pj)?;
            pos(format!("texture `{}` bilinear_pj", t.package), t.bilinear_pj)?;
            for v in [t.macs_performed_fraction.0, t.macs_performed_fraction.1] {
                if !(0.0..=1.0).contains(&v) {
                    return Err(format!("texture `{}`: MAC fraction {v} is outside [0, 1]", t.package));
                }
            }
        }
        let want = Self::anchor(first, self.additions_per_iteration);
        if (self.adder_pj - want).abs() > 1e-9 * want {
            return Err(format!("adder_pj = {} but the anchor (cordic `{}`) gives {want}", self.adder_pj, first.package));
        }
        Ok(())
    }

    /// pJ of one adder unit from the anchor core.
    pub fn anchor(c: &CordicEnergy, additions_per_iteration: f64) -> f64 {
        let full = c.per_vector_pj.last().map(|m| m.1).unwrap_or(f64::NAN);
        full / (c.iterations as f64 * additions_per_iteration)
    }

    /// The CORDIC entry of a configuration.
    pub fn cordic_of(&self, config_hash: &str) -> Option<&CordicEnergy> {
        self.cordic.iter().find(|c| c.config_hash == config_hash)
    }

    /// The texture entry of a configuration.
    pub fn texture_of(&self, config_hash: &str) -> Option<&TextureEnergy> {
        self.textures.iter().find(|t| t.config_hash == config_hash)
    }
}

impl CordicEnergy {
    /// pJ per vector at `iters`: a measured mode, or linear between the two measured modes
    /// around it; `None` outside the measured range.
    pub fn at(&self, iters: u32) -> Option<f64> {
        let m = &self.per_vector_pj;
        if let Some(&(_, e)) = m.iter().find(|(i, _)| *i == iters) {
            return Some(e);
        }
        let k = m.iter().position(|(i, _)| *i > iters)?;
        if k == 0 {
            return None;
        }
        let ((i0, e0), (i1, e1)) = (m[k - 1], m[k]);
        Some(e0 + (e1 - e0) * (iters - i0) as f64 / (i1 - i0) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> UnitEnergies {
        let c = CordicEnergy { package: "p".into(), config_hash: "h".into(), iterations: 10, per_vector_pj: vec![(6, 500.0), (8, 900.0), (10, 1400.0)] };
        UnitEnergies {
            command: "agr report unit-energy".into(),
            liberty: "lib".into(),
            vectors: 10,
            beats: 10,
            seed: 1,
            texture: "t.png".into(),
            additions_per_iteration: 14.0,
            adder_pj: 10.0,
            cordic: vec![c],
            textures: vec![],
        }
    }

    #[test]
    fn modes_between_measurements_are_interpolated_and_outside_them_refused() {
        let u = sample();
        let c = &u.cordic[0];
        assert_eq!(c.at(8), Some(900.0));
        assert_eq!(c.at(7), Some(700.0));
        assert_eq!(c.at(9), Some(1150.0));
        assert_eq!(c.at(5), None);
        assert_eq!(c.at(11), None);
        u.check().unwrap();
    }

    #[test]
    fn a_file_that_cannot_be_right_is_refused_naming_what() {
        let mut u = sample();
        u.adder_pj = 11.0;
        assert!(u.check().unwrap_err().contains("adder_pj"));
        let mut u = sample();
        u.cordic[0].per_vector_pj[1].1 = -1.0;
        assert!(u.check().unwrap_err().contains("at 8 iterations"));
        let mut u = sample();
        u.cordic[0].per_vector_pj.swap(0, 1);
        assert!(u.check().unwrap_err().contains("must increase"));
        let mut u = sample();
        u.cordic[0].per_vector_pj.pop();
        assert!(u.check().unwrap_err().contains("full mode"));
        let mut u = sample();
        u.cordic.clear();
        assert!(u.check().unwrap_err().contains("anchor"));
        let e = UnitEnergies::parse("{\n \"command\": 3\n}", "x.json").unwrap_err();
        assert!(e.starts_with("x.json:2:"), "{e}");
    }
}
