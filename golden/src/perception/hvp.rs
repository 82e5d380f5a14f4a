//! The perception side of the paper's system (section 4): the spatio-velocity contrast
//! sensitivity function, the conversions from screen motion and texture detail to the units it
//! takes, the decision rules of the adaptive controller as data, and the energy model that
//! turns the renderer's operation counters into the power the choices save.
//!
//! CSF (Kelly 1979 in the form Daly 1998 uses; NOTES.md):
//! `CSF(rho, v) = c0 k c2 v (2 pi c1 rho)^2 exp(-4 pi c1 rho / rho_max)`,
//! `k = 6.1 + 7.3 |log10(c2 v / 3)|^3`, `rho_max = 45.9 / (c2 v + 2)`, c0 = 1.14, c1 = 0.67,
//! c2 = 1.7; rho in cycles per degree, v the retinal velocity in degrees per second. The eye
//! never holds perfectly still: the velocity is floored at Daly's drift of 0.15 deg/s (without
//! it a still object would have zero sensitivity). No smooth-pursuit tracking is modelled: the
//! paper's premise is that the viewer does not follow every moving object.

use serde::{Deserialize, Serialize};

use crate::error::ConfigError;
use crate::unit_energy::{UnitEnergies, UnitSource};

/// Constants of the CSF.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CsfParams {
    pub c0: f64,
    pub c1: f64,
    pub c2: f64,
    /// Smallest retinal velocity (eye drift), deg/s.
    pub drift: f64,
}

impl Default for CsfParams {
    fn default() -> Self {
        CsfParams { c0: 1.14, c1: 0.67, c2: 1.7, drift: 0.15 }
    }
}

/// Contrast sensitivity at spatial frequency `rho` (cycles/degree) and retinal velocity `v`
/// (degrees/second).
pub fn csf(rho: f64, v: f64, p: &CsfParams) -> f64 {
    let v = v.abs().max(p.drift);
    let k = 6.1 + 7.3 * (p.c2 * v / 3.0).log10().abs().powi(3);
    let rho_max = 45.9 / (p.c2 * v + 2.0);
    let a = 2.0 * std::f64::consts::PI * p.c1 * rho;
    let s = p.c0 * k * p.c2 * v * a * a * (-4.0 * std::f64::consts::PI * p.c1 * rho / rho_max).exp();
    // At frequencies so high that a^2 overflows the exponential has long underflowed: the
    // product is inf x 0; the sensitivity there is 0.
    if s.is_nan() && rho.is_finite() && rho > 0.0 {
        0.0
    } else {
        s
    }
}

/// Screen speed (pixels per frame) to degrees per second.
pub fn degrees_per_second(pixels_per_frame: f64, fps: f64, pixels_per_degree: f64) -> f64 {
    pixels_per_frame * fps / pixels_per_degree
}

/// The finest detail a texture shows on screen, in cycles per degree, when the level it is
/// sampled at has `texels_per_pixel` texels per pixel: half a cycle per texel (Nyquist), so
/// 0.5 x texels per pixel (at most 1 texel per pixel after mip-mapping, so at most 0.5 cycles
/// per pixel) times the pixels per degree.
pub fn texture_cycles_per_degree(texels_per_pixel: f64, pixels_per_degree: f64) -> f64 {
    0.5 * texels_per_pixel.min(1.0) * pixels_per_degree
}

/// A piecewise-linear curve through (x, y) points, constant beyond its ends.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Curve {
    pub points: Vec<[f64; 2]>,
}

impl Curve {
    pub fn eval(&self, x: f64) -> f64 {
        let p = &self.points;
        match p.len() {
            0 => f64::INFINITY,
            1 => p[0][1],
            _ => {
                if x <= p[0][0] {
                    return p[0][1];
                }
                for w in p.windows(2) {
                    if x <= w[1][0] {
                        let t = (x - w[0][0]) / (w[1][0] - w[0][0]);
                        return w[0][1] + t * (w[1][1] - w[0][1]);
                    }
                }
                p[p.len() - 1][1]
            }
        }
    }

    fn validate(&self, name: &'static str) -> Result<(), ConfigError> {
        if self.points.windows(2).any(|w| !(w[1][0] > w[0][0])) || self.points.iter().flatten().any(|v| !v.is_finite()) {
            return Err(ConfigError::new(name, "points must be finite with increasing x"));
        }
        Ok(())
    }
}

/// The decision rules (control maps) of the adaptive controller.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Rules {
    /// Gouraud replaces Phong when the screen speed (pixels per frame) is at or above this
    /// curve of the object's distance (world units): the decision line of Table 1 / Fig. 9.
    pub gouraud_line: Curve,
    /// Fast Phong replaces the specular power for objects moving at least this fast (pixels
    /// per frame): every moving object (Fig. 12).
    pub fast_phong_speed: f64,
    /// CORDIC iterations by motion blur (pixels per frame): (from, iters) steps; Fig. 16:
    /// 10 still, 8 from about 10 pixels of blur, 6 from about 30.
    pub cordic_iters: Vec<(f64, u32)>,
    /// Bilinear replaces trilinear where the CSF at the texture's detail and the object's
    /// retinal velocity is below this (Fig. 17b).
    pub bilinear_below_csf: f64,
    pub csf: CsfParams,
    /// Section 4A: after a scene change, spread the lights over frames, one light per frame
    /// into an accumulation buffer (the clock needed drops by the number of lights).
    pub spread_lights: bool,
    /// Frames at which the scene changes (the accumulation starts over); frame 0 always does.
    pub scene_changes: Vec<u32>,
    /// Calibrated control maps (section 5.3's map per object; written by `agr hvp
    /// calibrate`): an object a map names takes its modes from the map instead of the four
    /// rules above.
    #[serde(rename = "map", skip_serializing_if = "Vec::is_empty")]
    pub maps: Vec<ControlMap>,
}

/// The shading a control-map cell picks for a Phong object.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MapShading {
    Gouraud,
    Phong,
    FastPhong,
}

str_enum!(MapShading { Gouraud = "gouraud", Phong = "phong", FastPhong = "fast-phong" });

/// One cell's modes, written `SHADING[@ITERS][+bilinear]`: `phong@10`, `fast-phong@6+bilinear`,
/// `gouraud` (the iterations of an object with CORDIC normals, the bilinear DVS filter of a
/// textured one; without them the CORDIC runs its full iterations and the filter is
/// trilinear).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct Mode {
    pub shading: MapShading,
    pub iters: Option<u32>,
    pub bilinear: bool,
}

impl std::fmt::Display for Mode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.shading)?;
        if let Some(i) = self.iters {
            write!(f, "@{i}")?;
        }
        if self.bilinear {
            f.write_str("+bilinear")?;
        }
        Ok(())
    }
}

impl std::str::FromStr for Mode {
    type Err = String;
    fn from_str(s: &str) -> Result<Mode, String> {
        let (rest, bilinear) = match s.strip_suffix("+bilinear") {
            Some(r) => (r, true),
            None => (s, false),
        };
        let (shading, iters) = match rest.split_once('@') {
            Some((sh, it)) => (sh, Some(it.parse::<u32>().ok().filter(|&i| i > 0).ok_or_else(|| format!("`{s}`: `{it}` is not a number of iterations"))?)),
            None => (rest, None),
        };
        let shading: MapShading = shading.parse().map_err(|e| format!("`{s}` is not SHADING[@ITERS][+bilinear]: {e}"))?;
        Ok(Mode { shading, iters, bilinear })
    }
}

impl TryFrom<String> for Mode {
    type Error = String;
    fn try_from(s: String) -> Result<Mode, String> {
        s.parse()
    }
}

impl From<Mode> for String {
    fn from(m: Mode) -> String {
        m.to_string()
    }
}

impl Mode {
    /// The decision this mode is (`full_iters` when it names no iterations).
    pub fn decision(&self, full_iters: u32) -> Decision {
        Decision { gouraud: self.shading == MapShading::Gouraud, fast_phong: self.shading == MapShading::FastPhong, cordic_iters: self.iters.unwrap_or(full_iters), bilinear: self.bilinear }
    }
}

/// A calibrated control map: the modes of the objects it names by distance (rows) and screen
/// speed (columns). An observation takes the cell of the largest grid distance and the largest
/// grid speed at or below its own (a nearer or slower cell, where the error was measured as
/// no smaller); one nearer than the first distance or slower than the first speed is outside
/// the map and renders at full quality.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlMap {
    /// The objects (by name) the map is for.
    pub objects: Vec<String>,
    /// World units, increasing.
    pub distances: Vec<f64>,
    /// Pixels per frame, increasing.
    pub speeds: Vec<f64>,
    /// One row per distance, one mode per speed.
    pub modes: Vec<Vec<Mode>>,
    /// The energy calibration measured for each cell's mode at the cell's point, % of full
    /// quality (what the controller expects a decision to cost); empty in a hand-written map.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub energy_pct: Vec<Vec<f64>>,
}

impl ControlMap {
    fn validate(&self, k: usize) -> Result<(), ConfigError> {
        let inc = |v: &[f64]| !v.is_empty() && v.iter().all(|x| x.is_finite() && *x >= 0.0) && v.windows(2).all(|w| w[1] > w[0]);
        if self.objects.is_empty() {
            return Err(ConfigError::new("map", format!("map {k}: `objects` must name at least one object")));
        }
        if !inc(&self.distances) || !inc(&self.speeds) {
            return Err(ConfigError::new("map", format!("map {k}: `distances` and `speeds` must be non-negative, finite and increasing")));
        }
        if self.modes.len() != self.distances.len() || self.modes.iter().any(|r| r.len() != self.speeds.len()) {
            return Err(ConfigError::new("map", format!("map {k}: `modes` needs {} rows (one per distance) of {} modes (one per speed)", self.distances.len(), self.speeds.len())));
        }
        if !self.energy_pct.is_empty()
            && (self.energy_pct.len() != self.distances.len() || self.energy_pct.iter().any(|r| r.len() != self.speeds.len() || r.iter().any(|e| !(e.is_finite() && *e >= 0.0))))
        {
            return Err(ConfigError::new("map", format!("map {k}: `energy_pct` needs {} rows of {} non-negative percentages, as `modes`", self.distances.len(), self.speeds.len())));
        }
        Ok(())
    }

    /// The cell an observation falls in (row, column), or None outside the map.
    pub fn cell(&self, distance: f64, speed_px: f64) -> Option<(usize, usize)> {
        let r = self.distances.iter().rposition(|&d| d <= distance)?;
        let c = self.speeds.iter().rposition(|&s| s <= speed_px)?;
        Some((r, c))
    }
}

impl Default for Rules {
    /// The paper's rules. The Gouraud line's points are ours: the paper draws the line in
    /// Fig. 9 without printing its values; these put it where Table 1's far and fast teapots
    /// switch (faster objects switch sooner when farther away).
    fn default() -> Self {
        Rules {
            gouraud_line: Curve { points: vec![[5.0, 40.0], [10.0, 20.0], [20.0, 10.0], [40.0, 5.0], [80.0, 2.5]] },
            fast_phong_speed: 0.5,
            cordic_iters: vec![(0.0, 10), (10.0, 8), (30.0, 6)],
            bilinear_below_csf: 50.0,
            csf: CsfParams::default(),
            spread_lights: false,
            scene_changes: vec![0],
            maps: Vec::new(),
        }
    }
}

/// How one rule applies to an object: decided by the controller, never, or always.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Force {
    #[default]
    Auto,
    Off,
    On,
}

str_enum!(Force { Auto = "auto", Off = "off", On = "on" });

/// Per-object forcing of each rule.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Overrides {
    pub gouraud: Force,
    pub fast_phong: Force,
    pub cordic: Force,
    pub bilinear: Force,
}

impl Overrides {
    /// Each rule by its command-line name (`agr hvp decide --force NAME=MODE`).
    pub fn by_name(&mut self) -> [(&'static str, &mut Force); 4] {
        [("gouraud", &mut self.gouraud), ("fast-phong", &mut self.fast_phong), ("cordic", &mut self.cordic), ("bilinear", &mut self.bilinear)]
    }

    /// The rules' command-line names.
    pub fn names() -> Vec<&'static str> {
        Overrides::default().by_name().into_iter().map(|(n, _)| n).collect()
    }
}

/// What the controller knows of an object in a frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Observation {
    /// Screen speed, pixels per frame.
    pub speed_px: f64,
    /// Distance from the camera, world units.
    pub distance: f64,
    /// Retinal velocity, degrees per second.
    pub velocity_deg_s: f64,
    /// Texture detail on screen, cycles per degree (None without a texture).
    pub rho_cpd: Option<f64>,
}

/// What the rules pick.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Decision {
    pub gouraud: bool,
    pub fast_phong: bool,
    /// CORDIC iterations (the most when the rule is off).
    pub cordic_iters: u32,
    pub bilinear: bool,
}

impl Rules {
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.gouraud_line.validate("gouraud_line")?;
        if self.cordic_iters.is_empty() || self.cordic_iters.windows(2).any(|w| !(w[1].0 > w[0].0)) {
            return Err(ConfigError::new("cordic_iters", "give (blur, iters) steps with increasing blur"));
        }
        for (name, v) in [("bilinear_below_csf", self.bilinear_below_csf), ("fast_phong_speed", self.fast_phong_speed)] {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(ConfigError::new(name, format!("{v} must be a non-negative, finite threshold")));
            }
        }
        for (k, m) in self.maps.iter().enumerate() {
            m.validate(k)?;
            if let Some(n) = m.objects.iter().find(|n| self.maps[..k].iter().any(|p| p.objects.contains(n))) {
                return Err(ConfigError::new("map", format!("map {k}: object `{n}` is in an earlier map too")));
            }
        }
        Ok(())
    }

    /// The control map that names an object, if one does.
    pub fn map_for(&self, name: &str) -> Option<&ControlMap> {
        self.maps.iter().find(|m| m.objects.iter().any(|n| n == name))
    }

    /// [`Rules::decide`] for the object `name`: from its control map when one names it (full
    /// quality outside the map), else from the rules; then the forcing.
    pub fn decide_object(&self, name: &str, o: &Observation, f: &Overrides) -> Decision {
        let Some(m) = self.map_for(name) else { return self.decide(o, f) };
        let full_iters = self.cordic_iters[0].1;
        let auto = match m.cell(o.distance, o.speed_px) {
            Some((r, c)) => m.modes[r][c].decision(full_iters),
            None => Decision { gouraud: false, fast_phong: false, cordic_iters: full_iters, bilinear: false },
        };
        self.force(auto, f)
    }

    /// The energy, % of full quality, that the control map naming `name` expects of its
    /// decision at `o` (calibration's measurement for the cell's mode); None without a map,
    /// outside it, or for a map with no energies.
    pub fn expected_energy_pct(&self, name: &str, o: &Observation) -> Option<f64> {
        let m = self.map_for(name)?;
        let (r, c) = m.cell(o.distance, o.speed_px)?;
        m.energy_pct.get(r)?.get(c).copied()
    }

    /// A decision with the per-object forcing applied.
    pub(crate) fn force(&self, auto: Decision, f: &Overrides) -> Decision {
        let pick = |force: Force, auto: bool| match force {
            Force::Auto => auto,
            Force::On => true,
            Force::Off => false,
        };
        let full_iters = self.cordic_iters[0].1;
        Decision {
            gouraud: pick(f.gouraud, auto.gouraud),
            fast_phong: pick(f.fast_phong, auto.fast_phong),
            cordic_iters: match f.cordic {
                Force::Auto => auto.cordic_iters,
                Force::On => self.cordic_iters.iter().map(|s| s.1).min().unwrap_or(full_iters),
                Force::Off => full_iters,
            },
            bilinear: pick(f.bilinear, auto.bilinear),
        }
    }

    /// Why [`Rules::decide_object`] decides as it does for `name`: one line per rule, naming
    /// what was observed and the threshold it was held against (or the control map's cell, or
    /// the forcing), e.g. `gouraud: 9.6 px/frame >= 3.6 at 55.0 units`.
    pub fn explain(&self, name: &str, o: &Observation, f: &Overrides) -> Vec<String> {
        let forced = |rule: &str, force: Force| match force {
            Force::Auto => None,
            Force::On => Some(format!("{rule}: forced on")),
            Force::Off => Some(format!("{rule}: forced off")),
        };
        let cmp = |a: f64, b: f64| if a >= b { ">=" } else { "<" };
        let mut v = Vec::new();
        if let Some((k, m)) = self.maps.iter().enumerate().find(|(_, m)| m.objects.iter().any(|n| n == name)) {
            v.push(match m.cell(o.distance, o.speed_px) {
                Some((r, c)) => format!("control map {k}: cell at {} units and {} px/frame (observed {:.1} units, {:.1} px/frame): {}", m.distances[r], m.speeds[c], o.distance, o.speed_px, m.modes[r][c]),
                None => format!("control map {k}: {:.1} units, {:.1} px/frame is outside the map: full quality", o.distance, o.speed_px),
            });
        } else {
            let line = self.gouraud_line.eval(o.distance);
            v.push(forced("gouraud", f.gouraud).unwrap_or_else(|| format!("gouraud: {:.1} px/frame {} {line:.1} at {:.1} units", o.speed_px, cmp(o.speed_px, line), o.distance)));
            v.push(forced("fast-phong", f.fast_phong).unwrap_or_else(|| format!("fast-phong: {:.1} px/frame {} {:.1}", o.speed_px, cmp(o.speed_px, self.fast_phong_speed), self.fast_phong_speed)));
            v.push(match f.cordic {
                Force::Auto => format!("cordic: {} iterations for a blur of {:.1} px/frame", self.iters_for_blur(o.speed_px), o.speed_px),
                force => forced("cordic", force).unwrap_or_default(),
            });
            v.push(forced("bilinear", f.bilinear).unwrap_or_else(|| match o.rho_cpd {
                Some(rho) => {
                    let s = csf(rho, o.velocity_deg_s, &self.csf);
                    format!("bilinear: CSF {s:.1} at {rho:.1} cycles/degree and {:.1} degrees/s {} {:.1}", o.velocity_deg_s, if s < self.bilinear_below_csf { "<" } else { ">=" }, self.bilinear_below_csf)
                }
                None => "bilinear: no texture".to_string(),
            }));
        }
        v
    }

    /// The CORDIC iterations for a blur of `px` pixels.
    pub fn iters_for_blur(&self, px: f64) -> u32 {
        self.cordic_iters.iter().rev().find(|(from, _)| px >= *from).map(|s| s.1).unwrap_or(self.cordic_iters[0].1)
    }

    /// Apply the rules (not the control maps: [`Rules::decide_object`]) to an observation,
    /// with per-object forcing.
    pub fn decide(&self, o: &Observation, f: &Overrides) -> Decision {
        let sensitivity = o.rho_cpd.map(|rho| csf(rho, o.velocity_deg_s, &self.csf));
        let auto = Decision {
            gouraud: o.speed_px >= self.gouraud_line.eval(o.distance),
            fast_phong: o.speed_px >= self.fast_phong_speed && o.speed_px > 0.0,
            cordic_iters: self.iters_for_blur(o.speed_px),
            bilinear: sensitivity.is_some_and(|s| s < self.bilinear_below_csf),
        };
        self.force(auto, f)
    }

    /// The CORDIC iterations the rules use (the distinct iterations of `cordic_iters`,
    /// most first): the candidates a calibration tries.
    pub fn iteration_modes(&self) -> Vec<u32> {
        let mut v: Vec<u32> = self.cordic_iters.iter().map(|s| s.1).collect();
        v.sort_unstable_by(|a, b| b.cmp(a));
        v.dedup();
        v
    }
}

/// Normalized unit costs and the per-operation energy of each stage; the paper's by default.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EnergyModel {
    pub units: crate::power::UnitCosts,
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
        EnergyModel { units: crate::power::UnitCosts::default(), dvs_factor: (1.6f64 / 2.5).powi(2), cordic_additions_per_iteration: 14.0, table_3: false, measured: None }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csf_reproduces_the_hand_computed_values() {
        // NOTES.md: v = 1: CSF(1) = 108.2, CSF(4) = 226.0, CSF(10) = 24.1; v = 10: CSF(1) = 97.1, CSF(4) = 0.04.
        let p = CsfParams::default();
        for (rho, v, want, tol) in [(1.0, 1.0, 108.2, 0.05), (4.0, 1.0, 226.0, 0.05), (10.0, 1.0, 24.1, 0.05), (1.0, 10.0, 97.1, 0.05), (4.0, 10.0, 0.04, 0.005)] {
            let got = csf(rho, v, &p);
            assert!((got - want).abs() <= tol, "CSF({rho}, {v}) = {got}, NOTES.md says {want}");
        }
        assert!(csf(4.0, 0.0, &p) > 0.0, "the drift floor keeps a still object visible");
    }

    #[test]
    fn rules_pick_the_papers_modes() {
        let r = Rules::default();
        let still = Observation { speed_px: 0.0, distance: 5.0, velocity_deg_s: 0.0, rho_cpd: Some(8.0) };
        let d = r.decide(&still, &Overrides::default());
        assert_eq!(d, Decision { gouraud: false, fast_phong: false, cordic_iters: 10, bilinear: false });
        let fast_far = Observation { speed_px: 35.0, distance: 60.0, velocity_deg_s: 60.0, rho_cpd: Some(8.0) };
        let d = r.decide(&fast_far, &Overrides::default());
        assert_eq!(d, Decision { gouraud: true, fast_phong: true, cordic_iters: 6, bilinear: true });
        assert_eq!(r.iters_for_blur(9.9), 10);
        assert_eq!(r.iters_for_blur(10.0), 8);
        assert_eq!(r.iters_for_blur(29.0), 8);
        let forced = Overrides { gouraud: Force::Off, bilinear: Force::Off, cordic: Force::Off, fast_phong: Force::On };
        assert_eq!(r.decide(&fast_far, &forced), Decision { gouraud: false, fast_phong: true, cordic_iters: 10, bilinear: false });
        assert_eq!(r.decide(&still, &Overrides { gouraud: Force::On, ..Default::default() }).gouraud, true);
    }

    #[test]
    fn a_control_map_picks_the_nearer_slower_cell_and_full_quality_outside() {
        let m = ControlMap {
            objects: vec!["t".into()],
            distances: vec![5.0, 20.0],
            speeds: vec![0.0, 10.0],
            modes: vec![vec!["phong@10".parse().unwrap(), "fast-phong@8".parse().unwrap()], vec!["phong@8+bilinear".parse().unwrap(), "gouraud+bilinear".parse().unwrap()]],
            energy_pct: Vec::new(),
        };
        let r = Rules { maps: vec![m.clone()], ..Rules::default() };
        r.validate().unwrap();
        let obs = |distance: f64, speed_px: f64| Observation { speed_px, distance, velocity_deg_s: 0.0, rho_cpd: None };
        let none = Overrides::default();
        assert_eq!(m.cell(19.9, 9.9), Some((0, 0)));
        assert_eq!(m.cell(20.0, 10.0), Some((1, 1)));
        assert_eq!(m.cell(500.0, 500.0), Some((1, 1)));
        assert_eq!((m.cell(4.9, 3.0), m.cell(30.0, -1.0)), (None, None));
        let full = Decision { gouraud: false, fast_phong: false, cordic_iters: 10, bilinear: false };
        assert_eq!(r.decide_object("t", &obs(4.0, 50.0), &none), full, "nearer than the map: full quality");
        assert_eq!(r.decide_object("t", &obs(30.0, 12.0), &none), Decision { gouraud: true, fast_phong: false, cordic_iters: 10, bilinear: true });
        assert_eq!(r.decide_object("t", &obs(6.0, 12.0), &none), Decision { gouraud: false, fast_phong: true, cordic_iters: 8, bilinear: false });
        assert_eq!(r.decide_object("t", &obs(6.0, 12.0), &Overrides { cordic: Force::Off, ..none }).cordic_iters, 10);
        // An object the map does not name follows the rules.
        assert_eq!(r.decide_object("u", &obs(30.0, 12.0), &none), r.decide(&obs(30.0, 12.0), &none));
        // The text form round-trips through TOML; bad maps name the key.
        let text = toml::to_string(&r).unwrap();
        assert_eq!(toml::from_str::<Rules>(&text).unwrap(), r, "{text}");
        for bad in ["phong@x", "gourad", "phong@0", "phong+trilinear"] {
            assert!(bad.parse::<Mode>().is_err(), "{bad}");
        }
        let short = Rules { maps: vec![ControlMap { modes: vec![vec![]], ..m.clone() }], ..Rules::default() };
        assert!(short.validate().unwrap_err().message.starts_with("map 0: `modes` needs 2 rows"));
        let twice = Rules { maps: vec![m.clone(), m], ..Rules::default() };
        assert!(twice.validate().unwrap_err().message.contains("object `t` is in an earlier map"));
    }

    #[test]
    fn energy_follows_the_work() {
        let m = EnergyModel::default();
        let w = Work { lighting_evaluations: 10, specular_evaluations: 10, shininess: 256.0, ..Default::default() };
        let e = m.energy(&w);
        assert_eq!(e.lighting, 90.0);
        assert_eq!(e.specular, 120.0, "8 multiplications for s = 256");
        let f = m.energy(&Work { fast_phong: true, ..w.clone() });
        assert_eq!(f.specular, 75.0, "Eq. 11: 1 + 1 + 1.5 + 4 = 7.5");
        let c10 = m.energy(&Work { cordic_vectors: 1, cordic_iterations: 10, ..Default::default() }).normals;
        let c6 = m.energy(&Work { cordic_vectors: 1, cordic_iterations: 6, ..Default::default() }).normals;
        assert_eq!((c10, c6), (140.0, 84.0));
        let t3 = EnergyModel { table_3: true, ..m.clone() };
        let r = t3.energy(&Work { cordic_vectors: 1, cordic_iterations: 6, ..Default::default() }).normals / c10;
        assert!((r - 0.5 / 2.24).abs() < 1e-12, "Table 3: 6 iterations cost 22% of 10");
        let tex = Work { macs_performed: 8, blends: 1, ..Default::default() };
        assert!((m.energy(&Work { dvs: true, ..tex.clone() }).texture - 0.4096 * m.energy(&tex).texture).abs() < 1e-12);
    }
}
