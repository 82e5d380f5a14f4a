//! The adaptive controller's decision rules as data ([`Rules`]): the curves and lines, the
//! calibrated control maps, the per-object forcing, and the decision for an observation.

use serde::{Deserialize, Serialize};

use crate::error::ConfigError;
use super::csf::*;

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
