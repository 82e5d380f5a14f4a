//! The energy model ([`EnergyModel`]): the renderer's operation counters turned into the
//! energy the choices cost, from unit costs or from measured unit energies.

use serde::{Deserialize, Serialize};

use super::rules::Curve;
use crate::energy_table::{UnitEnergies, UnitSource};

/// Normalized unit costs and the per-operation energy of each stage; the paper's by default.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EnergyModel {
    pub units: crate::shading_cost::UnitCosts,
    /// Power factor of the bilinear (DVS, half clock) mode: (1.6 / 2.5)^2.
    pub dvs_factor: f64,
    /// Energy of one CORDIC vector as a function of its iterations: per iteration (14
    /// additions, the paper's count) unless `table_3` is set.
    pub cordic_additions_per_iteration: f64,
    /// Use the paper's Table 3 ratios instead (2.24 : 1.21 : 0.5 uJ at 10 : 8 : 6 iterations),
    /// scaled so that 10 iterations cost what the addition count says.
    pub table_3: bool,
    /// Measured unit energies (not part of a scene file: the command line loads them). When
    /// set, the CORDIC vectors and texture pixels of a configuration they hold cost what was
    /// measured, in adder units of [`UnitEnergies::adder_pj`]; `table_3` and the addition
    /// count apply to configurations they do not hold.
    #[serde(skip)]
    pub measured: Option<std::sync::Arc<UnitEnergies>>,
}

impl Default for EnergyModel {
    fn default() -> Self {
        EnergyModel { units: crate::shading_cost::UnitCosts::default(), dvs_factor: (1.6f64 / 2.5).powi(2), cordic_additions_per_iteration: 14.0, table_3: false, measured: None }
    }
}

/// Energy of one object's frame, per unit, in adder units.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Energy {
    pub dda: f64,
    pub lighting: f64,
    pub specular: f64,
    pub normals: f64,
    pub texture: f64,
    pub total: f64,
}

impl Energy {
    pub fn add(&mut self, o: &Energy) {
        self.dda += o.dda;
        self.lighting += o.lighting;
        self.specular += o.specular;
        self.normals += o.normals;
        self.texture += o.texture;
        self.total += o.total;
    }
}

/// The inputs of the energy model for one object (the renderer's counters).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Work {
    pub dda_additions: u64,
    pub lighting_evaluations: u64,
    pub specular_evaluations: u64,
    pub shininess: f64,
    pub fast_phong: bool,
    /// Pixels whose normal was normalized in f64 (3 mul, 3 div, 1 sqrt, 2 add).
    pub normalizations: u64,
    pub cordic_vectors: u64,
    pub cordic_iterations: u64,
    pub macs_performed: u64,
    pub macs_to_add: u64,
    pub blends: u64,
    /// Lerps of the lerp8 arithmetic (1 multiplication, 2 additions each).
    pub lerps: u64,
    pub dvs: bool,
    /// The CORDIC core's configuration hash and the vectors' iterations (CORDIC normals).
    pub cordic_config: Option<(String, u32)>,
    /// The texture unit's configuration hash and the samples it filtered.
    pub texture_config: Option<(String, u64)>,
}

impl EnergyModel {
    /// The measured energy of the work's CORDIC vectors, pJ per vector and per adder unit,
    /// or why the operation count applies.
    fn cordic_measured(&self, w: &Work) -> Result<(f64, f64, &str), UnitSource> {
        let (Some(m), Some((hash, iters))) = (&self.measured, &w.cordic_config) else { return Err(UnitSource::Ops) };
        let c = m.cordic_of(hash).ok_or_else(|| UnitSource::NotMeasured { reason: format!("CORDIC configuration {hash} not measured") })?;
        let pj = c.at(*iters).ok_or_else(|| UnitSource::NotMeasured { reason: format!("{iters} iterations outside the measured modes of {}", c.package) })?;
        Ok((pj, m.adder_pj, &c.package))
    }

    /// The measured energy of the work's texture pixels in its mode (before the DVS supply
    /// scaling), pJ per pixel and per adder unit, or why the operation count applies.
    fn texture_measured(&self, w: &Work) -> Result<(f64, f64, &str), UnitSource> {
        let (Some(m), Some((hash, _))) = (&self.measured, &w.texture_config) else { return Err(UnitSource::Ops) };
        let t = m.texture_of(hash).ok_or_else(|| UnitSource::NotMeasured { reason: format!("texture unit configuration {hash} not measured") })?;
        // Every sample of a trilinear-mode unit is a trilinear beat (one outside the mip
        // range runs with LOD fraction 0); the DVS mode filters bilinear pairs.
        Ok((if w.dvs { t.bilinear_pj } else { t.trilinear_pj }, m.adder_pj, &t.package))
    }

    fn source(r: Result<(f64, f64, &str), UnitSource>) -> UnitSource {
        match r {
            Ok((_, _, package)) => UnitSource::Measured { package: package.to_string() },
            Err(s) => s,
        }
    }

    /// Where the CORDIC energy of some work comes from.
    pub fn cordic_source(&self, w: &Work) -> UnitSource {
        Self::source(self.cordic_measured(w))
    }

    /// Where the texture energy of some work comes from.
    pub fn texture_source(&self, w: &Work) -> UnitSource {
        Self::source(self.texture_measured(w))
    }

    /// Energy of some work.
    /// One specular evaluation: Fast Phong's (Eq. 11: a multiplication, two additions and a
    /// division) or the exact power's (by squaring: ceil(log2 n) multiplications).
    pub fn specular_cost(&self, shininess: f64, fast_phong: bool) -> f64 {
        let u = &self.units;
        if fast_phong { u.mul + 2.0 * u.add + u.div } else { shininess.log2().ceil().max(1.0) * u.mul }
    }

    /// Does Fast Phong cost less than the exact power `shininess` (else the controller keeps
    /// the exact power: at low exponents squaring is cheaper than Eq. 11's division)?
    pub fn fast_phong_saves(&self, shininess: f64) -> bool {
        self.specular_cost(shininess, true) < self.specular_cost(shininess, false)
    }

    pub fn energy(&self, w: &Work) -> Energy {
        let u = &self.units;
        let dda = w.dda_additions as f64 * u.add;
        let lighting = w.lighting_evaluations as f64 * (4.0 * u.mul + 3.0 * u.add);
        let per_spec = self.specular_cost(w.shininess, w.fast_phong);
        let specular = w.specular_evaluations as f64 * per_spec;
        let cordic = if let Ok((pj, adder_pj, _)) = self.cordic_measured(w) {
            w.cordic_vectors as f64 * pj / adder_pj * u.add
        } else if self.table_3 && w.cordic_vectors > 0 {
            let iters = w.cordic_iterations as f64 / w.cordic_vectors as f64;
            let ratio = Curve { points: vec![[6.0, 0.5 / 2.24], [8.0, 1.21 / 2.24], [10.0, 1.0]] }.eval(iters);
            w.cordic_vectors as f64 * ratio * 10.0 * self.cordic_additions_per_iteration * u.add
        } else {
            w.cordic_iterations as f64 * self.cordic_additions_per_iteration * u.add
        };
        let normals = cordic + w.normalizations as f64 * (3.0 * u.mul + 4.0 * u.div + 2.0 * u.add);
        let samples = w.texture_config.as_ref().map_or(0, |t| t.1);
        let measured_tex = self.texture_measured(w).ok().map(|(pj, adder_pj, _)| samples as f64 * pj / adder_pj * u.add);
        let tex = measured_tex.unwrap_or_else(|| w.macs_performed as f64 * (u.mul + u.add) + w.macs_to_add as f64 * u.add + w.blends as f64 * (2.0 * u.mul + u.add) + w.lerps as f64 * (u.mul + 2.0 * u.add));
        let texture = tex * if w.dvs { self.dvs_factor } else { 1.0 };
        Energy { dda, lighting, specular, normals, texture, total: dda + lighting + specular + normals + texture }
    }
}
