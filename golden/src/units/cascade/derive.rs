//! A cascade configuration from the parameters a user gives ([`CascadeParams::resolve`]): the
//! presets and defaults filled in, and, given only a width, the faithful configuration of
//! least iterations, guard bits and angle bits ([`derive_faithful`]).

use super::config::{CascadeConfig, CascadeParams, Derived};
use super::model::{Cascade, MAX_ANGLE_BITS, MAX_STATE_BITS, MAX_WIDTH, MIN_WIDTH};
use crate::cordic::{CordicConfig, Preset, Rounding, RotationParams, ShiftRounding};
use crate::error::ConfigError;

impl CascadeConfig {
    /// The configuration of a preset: `paper` takes the widths, iterations and rounding of
    /// the 3D CORDIC's paper preset (the same W, N, G, A and rounding, so that the two can be
    /// put side by side); `accurate` is derived faithful at 16 bits, as the 3D accurate preset.
    pub fn preset(p: Preset) -> CascadeConfig {
        match p {
            Preset::Paper => CascadeConfig::like(&CordicConfig::preset(Preset::Paper)),
            Preset::Accurate => {
                static ACCURATE: std::sync::OnceLock<CascadeConfig> = std::sync::OnceLock::new();
                ACCURATE
                    .get_or_init(|| derive_faithful(&RotationParams { width: Some(16), ..RotationParams::default() }.into()).expect("the accurate cascade is derivable").0)
                    .clone()
            }
        }
    }
}

impl CascadeParams {
    /// Resolve into a validated configuration; returns what was derived.
    pub fn resolve(&self) -> Result<(CascadeConfig, Vec<Derived>), ConfigError> {
        let o = &self.rotation;
        let (mut cfg, derived) = match o.preset {
            Some(p) => {
                let mut c = CascadeConfig::preset(p);
                c.width = o.width.unwrap_or(c.width);
                c.iterations = o.iterations.unwrap_or(c.iterations);
                c.guard_bits = o.guard_bits.unwrap_or(c.guard_bits);
                c.angle_bits = o.angle_bits.unwrap_or(c.angle_bits);
                c.angle_guard_bits = o.angle_guard_bits.unwrap_or(c.angle_guard_bits);
                c.rounding = o.rounding.unwrap_or(c.rounding);
                c.shift_rounding = o.shift_rounding.unwrap_or(c.shift_rounding);
                // Keep the preset's modes that remain legal, always including N.
                let n = c.iterations;
                if !c.modes.is_empty() {
                    c.modes.retain(|&m| m >= 1 && m <= n);
                    if !c.modes.contains(&n) {
                        c.modes.push(n);
                    }
                }
                (c, Vec::new())
            }
            None => {
                if o.width.is_none() {
                    return Err(ConfigError::new("width", "give --width W or --preset NAME"));
                }
                match (o.iterations, o.guard_bits, o.angle_bits) {
                    (Some(n), Some(g), Some(a)) => {
                        let ga = o.angle_guard_bits.unwrap_or_else(|| default_angle_guard(n));
                        let derived = if o.angle_guard_bits.is_none() {
                            vec![Derived {
                                param: "angle-guard-bits",
                                value: ga.to_string(),
                                why: "default ceil(log2(N)) + 1: the elementary angles' quantization stays within a quarter of an input step".into(),
                            }]
                        } else {
                            Vec::new()
                        };
                        (fill(o, n, g, a, ga), derived)
                    }
                    _ => derive_faithful(self)?,
                }
            }
        };
        if let Some(m) = &self.modes {
            cfg.modes = m.clone();
        }
        if let Some(v) = o.phi_range {
            cfg.phi_range = v;
        }
        Cascade::new(cfg.clone())?;
        Ok((cfg, derived))
    }
}

fn default_angle_guard(iterations: u32) -> u32 {
    32 - iterations.max(1).next_power_of_two().leading_zeros()
}

fn fill(p: &RotationParams, n: u32, g: u32, a: u32, ga: u32) -> CascadeConfig {
    CascadeConfig {
        width: p.width.unwrap_or(16),
        iterations: n,
        guard_bits: g,
        angle_bits: a,
        angle_guard_bits: ga,
        rounding: p.rounding.unwrap_or(Rounding::HalfUp),
        shift_rounding: p.shift_rounding.unwrap_or(ShiftRounding::Truncate),
        phi_range: p.phi_range.unwrap_or_default(),
        modes: Vec::new(),
    }
}

/// Largest values the faithful search tries (those of the 3D CORDIC's search).
const SEARCH_MAX_ITERATIONS: u32 = 40;
const SEARCH_MAX_GUARD: u32 = 20;
const SEARCH_MAX_ANGLE_GUARD: u32 = 10;

/// Derive the parameters not given (N, G, A, angle guard bits) so that every component is
/// within 1 ulp of the f64 reference at the radian input by [`Cascade::bound`]:
/// minimizes N first (time), then G (area), then A, then the angle guard bits, as the 3D
/// CORDIC's derivation does.
pub fn derive_faithful(p: &CascadeParams) -> Result<(CascadeConfig, Vec<Derived>), ConfigError> {
    let p = &p.rotation;
    let w = p.width.ok_or_else(|| ConfigError::new("width", "a width is needed to derive a faithful core"))?;
    if !(MIN_WIDTH..=MAX_WIDTH).contains(&w) {
        return Err(ConfigError::new("width", format!("must be in {}..={} (got {w})", MIN_WIDTH, MAX_WIDTH)));
    }
    if p.rounding == Some(Rounding::Truncate) {
        return Err(ConfigError::new(
            "rounding",
            format!("a truncated result is up to 1 ulp off by itself, so no faithful core exists at width {w}: use half-up or half-even, or give every parameter"),
        ));
    }
    let g_max = SEARCH_MAX_GUARD.min(MAX_STATE_BITS.saturating_sub(w + 2));
    let faithful = |n: u32, g: u32, a: u32, ga: u32| -> Option<CascadeConfig> {
        let mut c = fill(p, n, g, a, ga);
        c.width = w;
        let core = Cascade::new(c.clone()).ok()?;
        core.bound().faithful.then_some(c)
    };
    let range = |given: Option<u32>, lo: u32, hi: u32| -> Vec<u32> { given.map(|v| vec![v]).unwrap_or_else(|| (lo..=hi).collect()) };
    let ns = range(p.iterations, 1, SEARCH_MAX_ITERATIONS);
    let gs = range(p.guard_bits, 0, g_max);
    let as_ = range(p.angle_bits, crate::cordic::MIN_ANGLE_BITS, MAX_ANGLE_BITS);
    let gas = range(p.angle_guard_bits, 0, SEARCH_MAX_ANGLE_GUARD);
    let (gm, am, gam) = (*gs.last().unwrap(), *as_.last().unwrap(), *gas.last().unwrap());
    for &n in &ns {
        if faithful(n, gm, am, gam).is_none() {
            continue;
        }
        let g = *gs.iter().find(|&&g| faithful(n, g, am, gam).is_some()).unwrap();
        let a = *as_.iter().find(|&&a| faithful(n, g, a, gam).is_some()).unwrap();
        let ga = *gas.iter().find(|&&ga| faithful(n, g, a, ga).is_some()).unwrap();
        let cfg = faithful(n, g, a, ga).unwrap();
        let why = "smallest value for which the error bound (radians in) is at most 1 ulp";
        let derived = [("iterations", p.iterations, n), ("guard-bits", p.guard_bits, g), ("angle-bits", p.angle_bits, a), ("angle-guard-bits", p.angle_guard_bits, ga)]
            .into_iter()
            .filter(|(_, given, _)| given.is_none())
            .map(|(param, _, v)| Derived { param, value: v.to_string(), why: why.into() })
            .collect();
        return Ok((cfg, derived));
    }
    // The parameter that rules the core out: the one given, else the width itself.
    let param = if p.iterations.is_some() {
        "iterations"
    } else if p.guard_bits.is_some() {
        "guard-bits"
    } else if p.angle_bits.is_some() {
        "angle-bits"
    } else {
        "width"
    };
    let a_max = MAX_ANGLE_BITS;
    Err(ConfigError::new(
        param,
        format!(
            "no faithful (<= 1 ulp) cascade exists at width {w} with the parameters given within the search limits \
             (N <= {SEARCH_MAX_ITERATIONS}, G <= {g_max}, A <= {a_max}, angle guard <= {SEARCH_MAX_ANGLE_GUARD}); give every parameter to build a non-faithful one"
        ),
    ))
}
