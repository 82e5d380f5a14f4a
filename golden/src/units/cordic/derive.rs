//! A configuration from the parameters a user gives ([`CordicParams::resolve`]): the presets
//! and defaults filled in, and, given only a width, the faithful configuration of least
//! iterations, guard bits and angle bits ([`derive_faithful`]).

use super::bound::ErrorBound;
use super::config::{AdderStyle, CordicConfig, CordicParams, Derived, Preset, Rounding, RotationParams, ShiftRounding};
use super::limits::{MAX_ANGLE_BITS, MAX_STATE_BITS, MAX_WIDTH, MIN_ANGLE_BITS, MIN_WIDTH};
use super::model::Cordic;
use super::range::PhiRange;
use crate::error::ConfigError;

impl CordicConfig {
    /// The configuration of a preset.
    pub fn preset(p: Preset) -> CordicConfig {
        match p {
            Preset::Paper => CordicConfig {
                width: 10,
                iterations: 10,
                guard_bits: 4,
                angle_bits: 12,
                angle_guard_bits: 4,
                rom_iterations: 5,
                adder: AdderStyle::Redundant,
                rounding: Rounding::HalfUp,
                shift_rounding: ShiftRounding::Truncate,
                phi_range: PhiRange::Fold,
                modes: vec![6, 8, 10],
                force_large_rom: false,
            },
            Preset::Accurate => {
                // Derived under the redundant adder (the larger rounding error), so the
                // preset stays faithful whichever adder style a package asks for. The search
                // runs once per process.
                static ACCURATE: std::sync::OnceLock<CordicConfig> = std::sync::OnceLock::new();
                ACCURATE
                    .get_or_init(|| {
                        let mut c = derive_faithful(&CordicParams {
                            rotation: RotationParams { width: Some(16), ..RotationParams::default() },
                            rom_iterations: Some(4),
                            adder: Some(AdderStyle::Redundant),
                            ..CordicParams::default()
                        })
                        .expect("the accurate preset is derivable")
                        .0;
                        c.adder = AdderStyle::Compressor;
                        c
                    })
                    .clone()
            }
        }
    }
}

impl CordicParams {
    /// Resolve into a validated configuration; returns what was derived.
    pub fn resolve(&self) -> Result<(CordicConfig, Vec<Derived>), ConfigError> {
        let (mut cfg, derived) = match self.rotation.preset {
            Some(p) => {
                let mut c = CordicConfig::preset(p);
                let o = self;
                if let Some(v) = o.rotation.width {
                    c.width = v;
                }
                if let Some(v) = o.rotation.iterations {
                    c.iterations = v;
                }
                if let Some(v) = o.rotation.guard_bits {
                    c.guard_bits = v;
                }
                if let Some(v) = o.rotation.angle_bits {
                    c.angle_bits = v;
                }
                if let Some(v) = o.rotation.angle_guard_bits {
                    c.angle_guard_bits = v;
                }
                if let Some(v) = o.rom_iterations {
                    c.rom_iterations = v;
                }
                if let Some(v) = o.adder {
                    c.adder = v;
                }
                if let Some(v) = o.rotation.rounding {
                    c.rounding = v;
                }
                if let Some(v) = o.rotation.shift_rounding {
                    c.shift_rounding = v;
                }
                if let Some(v) = &o.modes {
                    c.modes = v.clone();
                } else if o.rotation.iterations.is_some() || o.rom_iterations.is_some() {
                    // Keep the preset's modes that remain legal, always including N.
                    let (r, n) = (c.rom_iterations, c.iterations);
                    c.modes.retain(|&m| m >= r && m <= n);
                    if !c.modes.contains(&n) {
                        c.modes.push(n);
                    }
                }
                c.force_large_rom |= o.force_large_rom;
                (c, Vec::new())
            }
            None => {
                if self.rotation.width.is_none() {
                    return Err(ConfigError::new("width", "give --width W or --preset NAME"));
                }
                let all_given = self.rotation.iterations.is_some()
                    && self.rotation.guard_bits.is_some()
                    && self.rotation.angle_bits.is_some();
                if all_given {
                    let c = fill_defaults(self, self.rotation.iterations.unwrap(), self.rotation.guard_bits.unwrap(),
                        self.rotation.angle_bits.unwrap(), None);
                    let derived = if self.rotation.angle_guard_bits.is_none() {
                        vec![Derived {
                            param: "angle-guard-bits",
                            value: c.angle_guard_bits.to_string(),
                            why: "default ceil(log2(N)) + 1: the elementary angles' quantization stays within a quarter of an input step".into(),
                        }]
                    } else {
                        Vec::new()
                    };
                    (c, derived)
                } else {
                    derive_faithful(self)?
                }
            }
        };
        if let Some(v) = self.rotation.phi_range {
            cfg.phi_range = v;
        }
        Cordic::new(cfg.clone())?;
        Ok((cfg, derived))
    }
}

fn default_angle_guard(iterations: u32) -> u32 {
    32 - iterations.max(1).next_power_of_two().leading_zeros() // ceil(log2(N)) + 1
}

fn fill_defaults(p: &CordicParams, n: u32, g: u32, a: u32, ga: Option<u32>) -> CordicConfig {
    let r = p.rom_iterations.unwrap_or(0);
    CordicConfig {
        width: p.rotation.width.unwrap_or(16),
        iterations: n,
        guard_bits: g,
        angle_bits: a,
        angle_guard_bits: p.rotation.angle_guard_bits.or(ga).unwrap_or_else(|| default_angle_guard(n)),
        rom_iterations: r,
        adder: p.adder.unwrap_or(AdderStyle::Compressor),
        rounding: p.rotation.rounding.unwrap_or(Rounding::HalfUp),
        shift_rounding: p.rotation.shift_rounding.unwrap_or(ShiftRounding::Truncate),
        phi_range: p.rotation.phi_range.unwrap_or_default(),
        modes: p.modes.clone().unwrap_or_else(|| vec![n]),
        force_large_rom: p.force_large_rom,
    }
}

/// Largest values the faithful search tries.
const SEARCH_MAX_ITERATIONS: u32 = 40;
const SEARCH_MAX_GUARD: u32 = 20;
const SEARCH_MAX_ANGLE_GUARD: u32 = 10;

/// Derive the parameters the user did not give (iterations N, guard bits G, angle bits A,
/// angle guard bits) so that every component is within 1 ulp of the output of the f64
/// reference at the radian input (faithful), by the deterministic bound of
/// [`Cordic::bound`]. Minimizes N first (time), then G (area), then A, then the angle
/// guard bits.
pub fn derive_faithful(p: &CordicParams) -> Result<(CordicConfig, Vec<Derived>), ConfigError> {
    let w = p.rotation.width.ok_or_else(|| ConfigError::new("width", "a width is needed to derive a faithful core"))?;
    if !(MIN_WIDTH..=MAX_WIDTH).contains(&w) {
        return Err(ConfigError::new("width", format!("must be in {}..={} (got {w})", MIN_WIDTH, MAX_WIDTH)));
    }
    let a_max = MAX_ANGLE_BITS;
    let g_max = SEARCH_MAX_GUARD.min(MAX_STATE_BITS.saturating_sub(w + 3));
    // The first reason a candidate could not be built: when none can, that is the error (a
    // parameter out of range, a ROM too large), not "no faithful core".
    let first_error: std::cell::RefCell<Option<ConfigError>> = std::cell::RefCell::new(None);
    let built_any = std::cell::Cell::new(false);
    // A candidate configuration and its error bound at N.
    let candidate = |n: u32, g: u32, a: u32, ga: u32| -> Option<(ErrorBound, CordicConfig)> {
        let mut c = fill_defaults(p, n, g, a, Some(ga));
        c.width = w;
        // The searched N start at R, so a given R > N is the user's (and `Cordic::new` says so).
        c.modes.retain(|&m| m >= c.rom_iterations && m <= n);
        if c.modes.is_empty() {
            c.modes = vec![n];
        }
        let core = match Cordic::new(c.clone()) {
            Ok(core) => core,
            Err(e) => {
                first_error.borrow_mut().get_or_insert(e);
                return None;
            }
        };
        built_any.set(true);
        Some((core.bound(n), c))
    };
    let faithful = |n: u32, g: u32, a: u32, ga: u32| candidate(n, g, a, ga).filter(|(b, _)| b.faithful).map(|(_, c)| c);
    let n_range: Vec<u32> = match p.rotation.iterations {
        Some(n) => vec![n],
        None => (p.rom_iterations.unwrap_or(1).max(1)..=SEARCH_MAX_ITERATIONS).collect(),
    };
    let g_range = |fixed: Option<u32>| -> Vec<u32> { fixed.map(|v| vec![v]).unwrap_or_else(|| (0..=g_max).collect()) };
    let a_range: Vec<u32> = p.rotation.angle_bits.map(|v| vec![v]).unwrap_or_else(|| (MIN_ANGLE_BITS..=a_max).collect());
    let ga_range: Vec<u32> = p.rotation.angle_guard_bits.map(|v| vec![v]).unwrap_or_else(|| (0..=SEARCH_MAX_ANGLE_GUARD).collect());
    let (gm, am, gam) = (*g_range(p.rotation.guard_bits).last().unwrap(), *a_range.last().unwrap(), *ga_range.last().unwrap());
    for &n in &n_range {
        if faithful(n, gm, am, gam).is_none() {
            continue;
        }
        let g = *g_range(p.rotation.guard_bits).iter().find(|&&g| faithful(n, g, am, gam).is_some()).unwrap();
        let a = *a_range.iter().find(|&&a| faithful(n, g, a, gam).is_some()).unwrap();
        let ga = *ga_range.iter().find(|&&ga| faithful(n, g, a, ga).is_some()).unwrap();
        let cfg = faithful(n, g, a, ga).unwrap();
        let mut derived = Vec::new();
        let why = "smallest value for which the error bound (radians in) is at most 1 ulp";
        if p.rotation.iterations.is_none() {
            derived.push(Derived { param: "iterations", value: n.to_string(), why: why.into() });
        }
        if p.rotation.guard_bits.is_none() {
            derived.push(Derived { param: "guard-bits", value: g.to_string(), why: why.into() });
        }
        if p.rotation.angle_bits.is_none() {
            derived.push(Derived { param: "angle-bits", value: a.to_string(), why: why.into() });
        }
        if p.rotation.angle_guard_bits.is_none() {
            derived.push(Derived { param: "angle-guard-bits", value: ga.to_string(), why: why.into() });
        }
        return Ok((cfg, derived));
    }
    if let Some(n) = p.rotation.iterations {
        // No faithful core at this N: the guard and angle bits that minimise the error bound
        // for radian inputs (the one faithfulness is judged by) at N. The least bound is the
        // one with every guard and angle bit at its search maximum; each parameter in turn
        // takes the smallest value that keeps the bound within a third of 0.01 ulps more of
        // it (more bits shave off ever less), so the result is within 0.01 ulps of it. Said
        // to be not faithful.
        let at = |g: u32, a: u32, ga: u32| candidate(n, g, a, ga).map(|(b, c)| (b.radians_ulps, c));
        const TOLERANCE_ULPS: f64 = 0.01;
        let least = at(gm, am, gam).map(|(b, _)| b);
        let step = |vals: &[u32], k: f64, f: &dyn Fn(u32) -> Option<(f64, CordicConfig)>| -> Option<u32> {
            let limit = least? + TOLERANCE_ULPS * k / 3.0;
            vals.iter().copied().find(|&v| f(v).is_some_and(|(b, _)| b <= limit))
        };
        if let Some(g) = step(&g_range(p.rotation.guard_bits), 1.0, &|g| at(g, am, gam)) {
            if let Some(a) = step(&a_range, 2.0, &|a| at(g, a, gam)) {
                if let Some(ga) = step(&ga_range, 3.0, &|ga| at(g, a, ga)) {
                    if let Some((ulps, cfg)) = at(g, a, ga) {
                        let binary = candidate(n, g, a, ga).map(|(b, _)| b.ulps).unwrap_or(ulps);
                        let why = format!(
                            "smallest error bound at N = {n} for radian inputs: {ulps:.3} ulps ({binary:.3} for binary-angle inputs); NOT faithful (no core within 1 ulp exists at width {w} with N = {n})"
                        );
                        let mut derived = Vec::new();
                        for (param, given, value) in [("guard-bits", p.rotation.guard_bits, g), ("angle-bits", p.rotation.angle_bits, a), ("angle-guard-bits", p.rotation.angle_guard_bits, ga)] {
                            if given.is_none() {
                                derived.push(Derived { param, value: value.to_string(), why: why.clone() });
                            }
                        }
                        return Ok((cfg, derived));
                    }
                }
            }
        }
    }
    if !built_any.get() {
        if let Some(e) = first_error.into_inner() {
            return Err(e);
        }
    }
    if p.rotation.rounding == Some(Rounding::Truncate) {
        return Err(ConfigError::new(
            "rounding",
            format!("a truncated result is up to 1 ulp off by itself, so no faithful core exists at width {w}: use half-up or half-even, or give every parameter"),
        ));
    }
    let param = if p.rotation.iterations.is_some() {
        "iterations"
    } else if p.rotation.guard_bits.is_some() {
        "guard-bits"
    } else {
        "angle-bits"
    };
    Err(ConfigError::new(
        param,
        format!(
            "no faithful (<= 1 ulp) core exists at width {w} with the parameters given within the search limits \
             (N <= {SEARCH_MAX_ITERATIONS}, G <= {g_max}, A <= {a_max}, angle guard <= {SEARCH_MAX_ANGLE_GUARD}); give every parameter to build a non-faithful core"
        ),
    ))
}
