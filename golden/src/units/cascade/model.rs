//! The bit-accurate model of a validated cascade ([`Cascade`]): its derived constants, the two
//! 2D cores, the z scale by canonical signed digits, the error bound and the resolve.

use super::config::CascadeConfig;
use serde::Serialize;

use crate::cordic::{AnglePorts, ErrorBound, ShiftRounding};
use crate::error::{ConfigError, InputError};
use crate::fixed::{cond_neg, round_drop, saturate, wrap};

/// Narrowest output width.
pub const MIN_WIDTH: u32 = crate::cordic::MIN_WIDTH;
/// Widest output width.
pub const MAX_WIDTH: u32 = crate::cordic::MAX_WIDTH;
/// Most input angle bits.
pub const MAX_ANGLE_BITS: u32 = crate::cordic::MAX_ANGLE_BITS;
/// Most iterations of each core.
pub const MAX_ITERATIONS: u32 = crate::cordic::MAX_ITERATIONS;
/// Widest z word (the state plus the z guard bits).
pub const MAX_STATE_BITS: u32 = 62;

/// One canonical signed digit of the z scale M = round(K 2^F): `+-2^exp`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Digit {
    pub exp: u32,
    pub neg: bool,
}

impl Digit {
    /// The shift of this digit's term in the z word: left when >= 0.
    pub fn shift(&self, frac: u32, zg: u32) -> i64 {
        self.exp as i64 - frac as i64 + zg as i64
    }
}

/// A validated cascade: its configuration and every constant derived from it.
#[derive(Clone, Debug)]
pub struct Cascade {
    cfg: CascadeConfig,
    frac: u32,
    state_bits: u32,
    residual_bits: u32,
    z_guard: u32,
    alpha: Vec<i64>,
    c0: i64,
    m: i64,
    digits: Vec<Digit>,
}

/// The canonical signed digits (non-adjacent form) of a positive integer, most significant
/// first.
fn csd(mut m: i64) -> Vec<Digit> {
    let mut out = Vec::new();
    let mut e = 0u32;
    while m != 0 {
        if m & 1 == 1 {
            let d = 2 - (m & 3); // +1 or -1
            out.push(Digit { exp: e, neg: d < 0 });
            m -= d;
        }
        m >>= 1;
        e += 1;
    }
    out.reverse();
    out
}

impl Cascade {
    /// Validate a configuration and derive its constants.
    pub fn new(cfg: CascadeConfig) -> Result<Cascade, ConfigError> {
        let e = ConfigError::new;
        if !(MIN_WIDTH..=MAX_WIDTH).contains(&cfg.width) {
            return Err(e("width", format!("must be in {MIN_WIDTH}..={MAX_WIDTH} (got {})", cfg.width)));
        }
        if !(1..=MAX_ITERATIONS).contains(&cfg.iterations) {
            return Err(e("iterations", format!("must be in 1..={MAX_ITERATIONS} (got {})", cfg.iterations)));
        }
        let amin = crate::cordic::MIN_ANGLE_BITS;
        if !(amin..=MAX_ANGLE_BITS).contains(&cfg.angle_bits) {
            return Err(e("angle-bits", format!("must be in {amin}..={MAX_ANGLE_BITS} (got {})", cfg.angle_bits)));
        }
        let residual_bits = cfg.angle_bits + cfg.angle_guard_bits;
        if residual_bits > crate::cordic::MAX_RESIDUAL_BITS {
            return Err(e("angle-guard-bits", format!("A + angle guard bits = {residual_bits}, over {}", crate::cordic::MAX_RESIDUAL_BITS)));
        }
        for (k, &m) in cfg.modes.iter().enumerate() {
            if !(1..=cfg.iterations).contains(&m) {
                return Err(e("modes", format!("mode {m} is outside 1..=N = 1..={}", cfg.iterations)));
            }
            if k > 0 && m <= cfg.modes[k - 1] {
                return Err(e("modes", "list the modes in increasing order, each once".to_string()));
            }
        }
        let frac = cfg.width - 1 + cfg.guard_bits;
        let state_bits = frac + 2;
        let k = (0..cfg.iterations).map(|i| (1.0 + 0.25f64.powi(i as i32)).sqrt()).product::<f64>();
        let scale = (1u64 << frac.min(62)) as f64;
        let m = (k * scale).round() as i64;
        let digits = csd(m);
        let z_guard = 64 - (digits.len() as u64 - 1).leading_zeros() as u64;
        let z_guard = if digits.len() <= 1 { 0 } else { z_guard as u32 };
        if state_bits + z_guard > MAX_STATE_BITS {
            return Err(e("guard-bits", format!("G = {} makes the z word {} bits wide, over {MAX_STATE_BITS}", cfg.guard_bits, state_bits + z_guard)));
        }
        let unit = std::f64::consts::PI / (1u64 << (residual_bits - 1)) as f64;
        let alpha = (0..cfg.iterations).map(|i| ((0.5f64).powi(i as i32).atan() / unit).round() as i64).collect();
        let c0 = (scale / (k * k)).round() as i64;
        Ok(Cascade { frac, state_bits, residual_bits, z_guard, alpha, c0, m, digits, cfg })
    }

    /// A preset cascade.
    pub fn preset(p: crate::cordic::Preset) -> Cascade {
        Cascade::new(CascadeConfig::preset(p)).expect("presets are valid")
    }

    pub fn config(&self) -> &CascadeConfig {
        &self.cfg
    }
    /// F: internal fraction bits.
    pub fn frac_bits(&self) -> u32 {
        self.frac
    }
    /// n: bits of one state word.
    pub fn state_bits(&self) -> u32 {
        self.state_bits
    }
    /// Bits of the angle residual path.
    pub fn residual_bits(&self) -> u32 {
        self.residual_bits
    }
    /// Gz: extra fraction bits of the z word.
    pub fn z_guard_bits(&self) -> u32 {
        self.z_guard
    }
    /// Bits of the z word: n + Gz.
    pub fn z_bits(&self) -> u32 {
        self.state_bits + self.z_guard
    }
    /// The quantized elementary angles, residual units.
    pub fn alpha(&self) -> &[i64] {
        &self.alpha
    }
    /// The prescale round(2^F / K^2) the elevation core starts from.
    pub fn c0(&self) -> i64 {
        self.c0
    }
    /// The z scale round(K 2^F).
    pub fn z_scale(&self) -> i64 {
        self.m
    }
    /// Its canonical signed digits, most significant first.
    pub fn digits(&self) -> &[Digit] {
        &self.digits
    }
    /// One residual unit in radians.
    pub fn residual_unit(&self) -> f64 {
        std::f64::consts::PI / (1u64 << (self.residual_bits - 1)) as f64
    }
    /// Latency in clocks: N per core and the output stage (in every mode: a stage a vector
    /// does not run passes its operands through).
    pub fn latency(&self) -> u32 {
        2 * self.cfg.iterations + 1
    }
    /// The core has an `iters` input (its configuration lists runtime modes).
    pub fn has_iters(&self) -> bool {
        !self.cfg.modes.is_empty()
    }
    /// The runtime modes, each a count of iterations per core: N alone for a core without
    /// an `iters` input.
    pub fn modes(&self) -> Vec<u32> {
        if self.has_iters() { self.cfg.modes.clone() } else { vec![self.cfg.iterations] }
    }
    /// Bits of the runtime `iters` input (holds 0..=N).
    pub fn iters_bits(&self) -> u32 {
        32 - self.cfg.iterations.leading_zeros()
    }
    /// The iterations a vector that asks for `iters` really gets in each core: 1..=N (the
    /// hardware's comparators: 0 acts as 1, above N as N).
    pub fn effective_iters(&self, iters: u32) -> u32 {
        iters.clamp(1, self.cfg.iterations)
    }

    #[inline(always)]
    fn shr(&self, v: i64, k: u32) -> i64 {
        self.cfg.shift_rounding.shift(v, k)
    }

    /// One 2D iteration on (x, y, r): returns the new values.
    #[inline(always)]
    pub fn step(&self, (x, y, r): (i64, i64, i64), i: u32) -> (i64, i64, i64) {
        let n = self.state_bits;
        let d_neg = r < 0;
        let x1 = wrap(x + cond_neg(self.shr(y, i), !d_neg), n);
        let y1 = wrap(y + cond_neg(self.shr(x, i), d_neg), n);
        (x1, y1, r - cond_neg(self.alpha[i as usize], d_neg))
    }

    /// The elevation core in `iters` iterations (1..=N): (x1, y1) = (cos phi, sin phi) / K
    /// for a raw phi (wrapped to A bits).
    pub fn elevation(&self, phi: i64, iters: u32) -> (i64, i64) {
        let mut s = (self.c0, 0, wrap(phi, self.cfg.angle_bits) << self.cfg.angle_guard_bits);
        for i in 0..self.effective_iters(iters) {
            s = self.step(s, i);
        }
        (s.0, s.1)
    }

    /// The coarse rotation of the azimuth: (|theta| >= pi/2, the residual it starts from).
    pub fn azimuth_start(&self, theta: i64) -> (bool, i64) {
        let a = self.cfg.angle_bits;
        let theta = wrap(theta, a);
        let coarse = ((theta >> (a - 1)) & 1) != ((theta >> (a - 2)) & 1);
        let theta = if coarse { wrap(theta ^ (1i64 << (a - 1)), a) } else { theta };
        (coarse, theta << self.cfg.angle_guard_bits)
    }

    /// The azimuth core in `iters` iterations on the elevation core's x:
    /// (cos phi cos theta, cos phi sin theta).
    pub fn azimuth(&self, x1: i64, theta: i64, iters: u32) -> (i64, i64) {
        let (coarse, r) = self.azimuth_start(theta);
        let mut s = (wrap(cond_neg(x1, coarse), self.state_bits), 0, r);
        for i in 0..self.effective_iters(iters) {
            s = self.step(s, i);
        }
        (s.0, s.1)
    }

    /// The z word after the first `k` digits of the scale (k = all: y1 K, F + Gz fraction bits).
    pub fn z_partial(&self, y1: i64, k: usize) -> i64 {
        let (nz, zg) = (self.z_bits(), self.z_guard);
        let mut acc = 0i64;
        for d in &self.digits[..k] {
            let s = d.shift(self.frac, zg);
            let t = if s >= 0 { wrap(y1 << s, nz) } else { self.shr(y1, (-s) as u32) };
            acc = wrap(acc + cond_neg(t, d.neg), nz);
        }
        acc
    }

    /// The bit-exact result for raw inputs (theta and phi wrapped to A bits) at N iterations
    /// in each core.
    pub fn emulate(&self, theta: i64, phi: i64) -> [i64; 3] {
        self.emulate_at(theta, phi, self.cfg.iterations)
    }

    /// The bit-exact result for raw inputs (theta and phi wrapped to A bits, then folded or
    /// clamped by the core's range handling) at `iters` iterations in each core (clamped to
    /// 1..=N as the hardware does): the specification of the generated RTL. The `err` output
    /// is [`AnglePorts::range_input`]'s flag.
    pub fn emulate_at(&self, theta: i64, phi: i64, iters: u32) -> [i64; 3] {
        let (theta, phi, _) = self.range_input(theta, phi);
        let (x1, y1) = self.elevation(phi, iters);
        let (x, y) = self.azimuth(x1, theta, iters);
        let z = self.z_partial(y1, self.digits.len());
        let (g, w, mode) = (self.cfg.guard_bits, self.cfg.width, self.cfg.rounding);
        [saturate(round_drop(x, g, mode), w), saturate(round_drop(y, g, mode), w), saturate(round_drop(z, g + self.z_guard, mode), w)]
    }

    /// Check that raw inputs are in the documented ranges: the angles, and `iters` in 1..=N
    /// (N alone for a core without an `iters` input).
    pub fn check_input(&self, theta: i64, phi: i64, iters: u32) -> Result<(), InputError> {
        let n = self.cfg.iterations;
        if !self.has_iters() && iters != n {
            return Err(InputError::new("iters", format!("{iters}: this cascade has no runtime modes, every vector runs N = {n}")));
        }
        if !(1..=n).contains(&iters) {
            return Err(InputError::new("iters", format!("{iters} is outside 1..=N = 1..={n}")));
        }
        self.check_angles(theta, phi)
    }

    /// [`Cascade::emulate_at`] for checked inputs.
    pub fn eval(&self, theta: i64, phi: i64, iters: u32) -> Result<[i64; 3], InputError> {
        self.check_input(theta, phi, iters)?;
        Ok(self.emulate_at(theta, phi, iters))
    }

    /// Largest component error in output ulps against the f64 unit vector at the raw angles
    /// (after the range handling: folded, the same point; clamped, the pole), at N iterations.
    pub fn error_ulps(&self, theta: i64, phi: i64) -> f64 {
        self.error_ulps_at(theta, phi, self.cfg.iterations)
    }

    /// [`Cascade::error_ulps`] at `iters` iterations in each core.
    pub fn error_ulps_at(&self, theta: i64, phi: i64, iters: u32) -> f64 {
        crate::cordic::reference::port_error_ulps(self, self.emulate_at(theta, phi, iters), theta, phi)
    }

    /// The named hard cases (the 3D CORDIC's angles: wrap at +-pi, the coarse boundary, the
    /// poles, results of exactly +-1, the diagonals), as (name, theta, phi, iters): at N
    /// alone, or, for a core with an `iters` input, at every count 1..=N and at the port's
    /// values outside it (0 and its largest, which act as 1 and N).
    pub fn hard_cases(&self) -> Vec<(String, i64, i64, u32)> {
        let a = self.cfg.angle_bits;
        let n = self.cfg.iterations;
        let counts: Vec<u32> = if self.has_iters() {
            let top = (1u32 << self.iters_bits()) - 1;
            std::iter::once(0).chain(1..=n).chain((top > n).then_some(top)).collect()
        } else {
            vec![n]
        };
        let mut out = Vec::new();
        for &iters in &counts {
            for (tn, theta) in crate::cordic::cases::named_thetas(a) {
                for (pn, phi) in crate::cordic::cases::named_phis_for(a, self.cfg.phi_range) {
                    let name = if self.has_iters() { format!("{tn},{pn},iters={iters}") } else { format!("{tn},{pn}") };
                    out.push((name, theta, phi, iters));
                }
            }
        }
        out
    }
}

/// The deterministic worst-case error bound (the 3D CORDIC's adapted): against the f64 unit
/// vector at the binary input angles every component is within
///
/// ```text
/// x, y: |c0 K^2 - 1| + sqrt(e_theta^2 + e_phi^2) + (K + 1) E 2^-F
/// z:    |c0 K M - 1| + e_phi + M E 2^-F + (truncated z terms) 2^-(F+Gz)
/// ```
///
/// (c0, M as reals, both those of N; K the gain of the m iterations a vector runs in each core,
/// m = N unless the core has runtime modes), e = worst final residual + elementary-angle
/// quantization over those m iterations, E the rounding
/// recurrence of one 2D core, E' = sqrt(1 + 2^-2i) E + sqrt(2) tau from i = 1 (tau = 1 internal
/// ulp truncated, 1/2 rounded), the elevation core's error carried through the azimuth core
/// (gain K) and into z (gain M); plus the output rounding, and never less than 1 ulp. In the
/// 3D CORDIC's form, with the output rounding of z apart.
impl Cascade {
    /// The worst-case error bound at N iterations.
    pub fn bound(&self) -> ErrorBound {
        self.bound_at(self.cfg.iterations)
    }

    /// The worst-case error bound of a vector that runs `iters` iterations in each core
    /// (clamped to 1..=N): the sums and gains over the iterations run, with the prescale c0
    /// and the z scale M of N.
    pub fn bound_at(&self, iters: u32) -> ErrorBound {
        let cfg = &self.cfg;
        let n = self.effective_iters(iters);
        let alpha = &self.alpha[..n as usize];
        let unit = self.residual_unit();
        let u = 0.5f64.powi(self.frac as i32);
        let mut b = (1i64 << (self.residual_bits - 2)) as f64;
        for &a in alpha {
            b = (a as f64).max(b - a as f64);
        }
        let quant: f64 = alpha.iter().enumerate().map(|(i, &a)| (a as f64 * unit - 0.5f64.powi(i as i32).atan()).abs()).sum();
        let residual = b * unit;
        let k: f64 = (0..n).map(|i| (1.0 + 0.25f64.powi(i as i32)).sqrt()).product();
        let (c0, m) = (self.c0 as f64 * u, self.m as f64 * u);
        let scale_xy = (c0 * k * k - 1.0).abs();
        let scale_z = (c0 * k * m - 1.0).abs();
        let tau = match cfg.shift_rounding {
            ShiftRounding::Truncate => 1.0,
            ShiftRounding::HalfUp => 0.5,
        };
        let mut e = 0.0f64;
        for i in 1..n {
            e = (1.0 + 0.25f64.powi(i as i32)).sqrt() * e + std::f64::consts::SQRT_2 * tau;
        }
        let right = self.digits.iter().filter(|d| d.shift(self.frac, self.z_guard) < 0).count() as f64;
        let rounding_xy = (k + 1.0) * e * u;
        let rounding_z = m * e * u + right * tau * u * 0.5f64.powi(self.z_guard as i32);
        let out_round = |g: u32| crate::cordic::output_rounding_ulps(cfg.rounding, g);
        let (or_xy, or_z) = (out_round(cfg.guard_bits), out_round(cfg.guard_bits + self.z_guard));
        let ulp = self.ulp();
        let d = |angle: f64| -> f64 {
            let dxy = (scale_xy + std::f64::consts::SQRT_2 * angle + rounding_xy) / ulp + or_xy;
            let dz = (scale_z + angle + rounding_z) / ulp + or_z;
            dxy.max(dz).max(1.0)
        };
        let (ulps, radians_ulps, faithful) = crate::cordic::bound_totals(residual + quant, 0.5 * self.angle_step(), d);
        ErrorBound { iters: n, residual, alpha_quantization: quant, scale_xy, scale_z, rounding_xy, rounding_z, output_rounding_ulps: or_xy, output_rounding_z_ulps: Some(or_z), ulps, radians_ulps, faithful }
    }

    /// Every derived constant, for reports and `params.json`.
    pub fn derived_values(&self) -> serde_json::Value {
        let mut v = self.constants();
        if self.has_iters() {
            v["iters_bits"] = self.iters_bits().into();
        }
        v
    }

    fn constants(&self) -> serde_json::Value {
        serde_json::json!({
            "frac_bits": self.frac,
            "state_bits": self.state_bits,
            "residual_bits": self.residual_bits,
            "z_guard_bits": self.z_guard,
            "z_bits": self.z_bits(),
            "c0": self.c0,
            "z_scale": self.m,
            "z_digits": self.digits,
            "alpha": self.alpha,
        })
    }
}

impl AnglePorts for Cascade {
    fn angle_bits(&self) -> u32 {
        self.cfg.angle_bits
    }
    fn width(&self) -> u32 {
        self.cfg.width
    }
    fn phi_range(&self) -> crate::cordic::PhiRange {
        self.cfg.phi_range
    }
}
