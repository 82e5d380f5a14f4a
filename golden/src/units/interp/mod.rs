//! The CORDIC vector interpolator of the paper (section 5): the polar angles of two unit
//! normals are interpolated linearly by a DDA (start angles plus a per-step increment), and
//! each step goes through the 3D CORDIC, which returns the normalized vector directly, instead
//! of interpolating x, y, z and normalizing (one square root, three divisions, three
//! multiplications per pixel).
//!
//! # Definitions (the specification of the generated hardware)
//!
//! * Polar form: (theta, phi), A-bit binary angles of the CORDIC (full scale pi); theta the
//!   azimuth over the full circle, phi the elevation in [-pi/2, pi/2].
//! * Cartesian to polar ([`Interp::to_polar`]) is a bit-accurate vectoring-mode CORDIC over the
//!   same elementary angles: the normal (normalized in f64, then quantized to F fraction
//!   bits) is rotated onto the x axis in the (x, y) plane (azimuth; x < 0 first flips both and
//!   adds pi), then the resulting radius, gain-matched to z by a constant multiplication, onto
//!   the axis in the (r, z) plane (elevation). A normal with x = y = 0 after quantization is a
//!   pole: its azimuth is undefined ([`Polar::azimuth_defined`] is false).
//! * A span ([`Span`]) of n >= 1 steps from a to b: the azimuth goes the shorter way round (the
//!   difference of two binary angles modulo 2^A, as a signed number; a difference of exactly pi
//!   goes the negative way), the elevation linearly. The increments carry D extra fraction
//!   bits: inc = round((b - a) 2^D / (n - 1)) (half away from zero; 0 when n = 1). Step k
//!   (k = 0..n-1) has the angles round((a 2^D + k inc) / 2^D), the azimuth wrapped to A bits,
//!   the elevation saturated to [-pi/2, pi/2], and goes through the CORDIC at the configured
//!   iterations. Step 0 is a exactly; step n-1 is within (n - 1) 2^-(D+1) angle steps of b.
//! * Pole rule: an endpoint whose azimuth is undefined takes the other endpoint's azimuth (both
//!   undefined: 0), so a span that starts or ends at a pole is a meridian.

pub mod reference;

use crate::cordic::AnglePorts;
use serde::{Deserialize, Serialize};

use crate::cordic::{Cordic, CordicConfig, CordicInput};
use crate::error::{ConfigError, InputError};
use crate::fixed::{sra, wrap};

/// Most DDA fraction bits.
pub const MAX_DDA_FRAC_BITS: u32 = 24;
/// Most step-counter bits.
pub const MAX_STEP_BITS: u32 = 20;

/// Every parameter of a vector interpolator: the CORDIC it feeds, the DDA increment's extra
/// fraction bits D and the width S of its step counter (spans of up to 2^S - 1 steps).
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InterpConfig {
    pub cordic: CordicConfig,
    pub dda_frac_bits: u32,
    pub step_bits: u32,
}

impl InterpConfig {
    /// Short stable identifier: SHA-256 of the canonical JSON, 16 hex digits.
    pub fn hash(&self) -> String {
        crate::config_hash(self)
    }

    /// An interpolator in front of a CORDIC configuration, with D = S + 2 fraction bits so
    /// that the drift over the longest span stays within a quarter of an angle step.
    /// The CORDIC is taken without range handling (`phi-range unchecked`): the DDA's
    /// elevations are clamped to +-pi/2 ([`Interp::step_angles`]), so fold or clamp logic and
    /// its `err` output would never act.
    pub fn for_cordic(mut cordic: CordicConfig, step_bits: u32) -> InterpConfig {
        cordic.phi_range = crate::cordic::PhiRange::Unchecked;
        InterpConfig { cordic, dda_frac_bits: step_bits + 2, step_bits }
    }

    /// [`InterpConfig::for_cordic`] with D given when it is `Some` (the command line's and
    /// the Python module's parameters).
    pub fn with_dda(cordic: CordicConfig, step_bits: u32, dda_frac_bits: Option<u32>) -> InterpConfig {
        let mut c = InterpConfig::for_cordic(cordic, step_bits);
        if let Some(d) = dda_frac_bits {
            c.dda_frac_bits = d;
        }
        c
    }
}

/// S of the interpolator presets and the command line's default: spans of up to 4095 steps.
pub const DEFAULT_STEP_BITS: u32 = 12;

/// A validated interpolator.
#[derive(Clone, Debug)]
pub struct Interp {
    cfg: InterpConfig,
    cordic: Cordic,
    /// round(prod sqrt(1 + 2^-2i) 2^F): the gain of the azimuth vectoring, applied to z.
    gain: i64,
}

/// A normal in the CORDIC's angle format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Polar {
    pub theta: i64,
    pub phi: i64,
    /// False at a pole (x = y = 0 after quantization): theta is then 0 and means nothing.
    pub azimuth_defined: bool,
}

/// Normals per lane group of [`Interp::to_polar_batch`].
pub const POLAR_LANES: usize = 8;

/// One DDA span as the hardware takes it: start angles, per-step increments (with D extra
/// fraction bits), step count.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Span {
    pub theta0: i64,
    pub phi0: i64,
    pub dtheta: i64,
    pub dphi: i64,
    pub steps: u32,
}

impl Interp {
    pub fn new(cfg: InterpConfig) -> Result<Interp, ConfigError> {
        let cordic = Cordic::new(cfg.cordic.clone())?;
        if cfg.cordic.phi_range != crate::cordic::PhiRange::Unchecked {
            return Err(ConfigError::new("phi-range", "the interpolator's CORDIC takes no range handling: its elevations are clamped to +-pi/2 by the DDA (give unchecked)"));
        }
        if !(1..=MAX_STEP_BITS).contains(&cfg.step_bits) {
            return Err(ConfigError::new("step-bits", format!("must be in 1..={MAX_STEP_BITS} (got {})", cfg.step_bits)));
        }
        if cfg.dda_frac_bits > MAX_DDA_FRAC_BITS {
            return Err(ConfigError::new("dda-frac-bits", format!("must be at most {MAX_DDA_FRAC_BITS} (got {})", cfg.dda_frac_bits)));
        }
        let (_, g) = crate::cordic::gains(cfg.cordic.iterations);
        let gain = (g * (1u64 << cordic.frac_bits()) as f64).round() as i64;
        Ok(Interp { cfg, cordic, gain })
    }

    pub fn config(&self) -> &InterpConfig {
        &self.cfg
    }
    pub fn cordic(&self) -> &Cordic {
        &self.cordic
    }
    /// Longest span.
    pub fn max_steps(&self) -> u32 {
        (1u32 << self.cfg.step_bits) - 1
    }
    /// Bits of the azimuth increment, signed: the wrapped A-bit difference (in [-pi, pi))
    /// with D fraction bits (its accumulator wraps as the angle does).
    pub fn dtheta_bits(&self) -> u32 {
        self.cfg.cordic.angle_bits + self.cfg.dda_frac_bits
    }

    /// Bits of the elevation increment, signed: a difference in [-pi, pi] with D fraction bits.
    pub fn dphi_bits(&self) -> u32 {
        self.cfg.cordic.angle_bits + self.cfg.dda_frac_bits + 1
    }

    /// z gain-matched to the vectored radius: (z gain) >> F, the product in 128 bits (z and
    /// the gain have F + 1 bits each, so at wide widths the product needs more than 64).
    #[inline(always)]
    fn gain_z(&self, z: i64) -> i64 {
        ((z as i128 * self.gain as i128) >> self.cordic.frac_bits()) as i64
    }

    /// Cartesian to polar by vectoring CORDIC (see the module docs).
    pub fn to_polar(&self, n: [f64; 3]) -> Result<Polar, InputError> {
        if n.iter().any(|v| !v.is_finite()) {
            return Err(InputError::new("normal", format!("{n:?} is not finite")));
        }
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if !(len > 0.0) || !len.is_finite() {
            return Err(InputError::new("normal", format!("{n:?} has no direction (length {len})")));
        }
        let f = self.cordic.frac_bits();
        let q = |v: f64| (v / len * (1u64 << f) as f64).round() as i64;
        let (mut x, mut y, z) = (q(n[0]), q(n[1]), q(n[2]));
        let c = &self.cfg.cordic;
        let ga = c.angle_guard_bits;
        let res_pi = 1i64 << (self.cordic.residual_bits() - 1);
        let alpha = self.cordic.alpha();
        let round_angle = |acc: i64| -> i64 { sra(acc + (1i64 << ga >> 1), ga) };
        let azimuth_defined = x != 0 || y != 0;
        let mut acc = 0i64;
        if x < 0 {
            x = -x;
            y = -y;
            acc = res_pi;
        }
        for (i, &a) in alpha.iter().enumerate() {
            let i = i as u32;
            let (nx, ny) = if y >= 0 { (x + sra(y, i), y - sra(x, i)) } else { (x - sra(y, i), y + sra(x, i)) };
            acc += if y >= 0 { a } else { -a };
            x = nx;
            y = ny;
        }
        let theta = if azimuth_defined { wrap(round_angle(acc), c.angle_bits) } else { 0 };
        // Elevation: (r, z) with z gain-matched to the radius.
        let mut r = x;
        let mut zz = self.gain_z(z);
        let mut acc = 0i64;
        for (i, &a) in alpha.iter().enumerate() {
            let i = i as u32;
            let up = zz >= 0;
            let (nr, nz) = if up { (r + sra(zz, i), zz - sra(r, i)) } else { (r - sra(zz, i), zz + sra(r, i)) };
            acc += if up { a } else { -a };
            r = nr;
            zz = nz;
        }
        let pm = self.cordic.phi_max_raw();
        let phi = round_angle(acc).clamp(-pm, pm);
        Ok(Polar { theta, phi, azimuth_defined })
    }

    /// [`Interp::to_polar`] of many normals: `out[k]` is `to_polar(n[k]).ok()`. Where the
    /// words fit 31 bits (the vectored x, y, radius and z: F + 3 bits; the angle
    /// accumulators: the residual width), the two vectoring passes run in i32 lanes of
    /// [`POLAR_LANES`], branch-free (each rotation's direction is a sign mask), with an AVX2
    /// copy chosen at run time; the quantization to F bits and the gain multiplication of z
    /// are the scalar model's, per lane. Bit-identical to the scalar model (tests).
    pub fn to_polar_batch(&self, n: &[[f64; 3]], out: &mut Vec<Option<Polar>>) {
        out.clear();
        if self.cordic.frac_bits() + 3 > 31 || self.cordic.residual_bits() > 31 {
            out.extend(n.iter().map(|v| self.to_polar(*v).ok()));
            return;
        }
        out.resize(n.len(), None);
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU supports AVX2, checked just above.
                unsafe { self.polar_avx2(n, out) };
                return;
            }
        }
        self.polar_lanes(n, out);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn polar_avx2(&self, n: &[[f64; 3]], out: &mut [Option<Polar>]) {
        self.polar_lanes(n, out)
    }

    #[inline(always)]
    fn polar_lanes(&self, n: &[[f64; 3]], out: &mut [Option<Polar>]) {
        const L: usize = POLAR_LANES;
        let f = self.cordic.frac_bits();
        let c = &self.cfg.cordic;
        let ga = c.angle_guard_bits;
        let res_pi = 1i32 << (self.cordic.residual_bits() - 1);
        let alpha = self.cordic.alpha();
        let pm = self.cordic.phi_max_raw();
        for (chunk, o) in n.chunks(L).zip(out.chunks_mut(L)) {
            let (mut x, mut y, mut zz, mut acc) = ([0i32; L], [0i32; L], [0i32; L], [0i32; L]);
            let mut ok = [false; L];
            for (l, v) in chunk.iter().enumerate() {
                if v.iter().any(|e| !e.is_finite()) {
                    continue;
                }
                let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                if !(len > 0.0) || !len.is_finite() {
                    continue;
                }
                ok[l] = true;
                let q = |e: f64| (e / len * (1u64 << f) as f64).round() as i64;
                let (qx, qy, qz) = (q(v[0]), q(v[1]), q(v[2]));
                let neg = qx < 0;
                x[l] = (if neg { -qx } else { qx }) as i32;
                y[l] = (if neg { -qy } else { qy }) as i32;
                acc[l] = if neg { res_pi } else { 0 };
                zz[l] = self.gain_z(qz) as i32;
            }
            let defined: [bool; L] = std::array::from_fn(|l| x[l] != 0 || y[l] != 0);
            // Azimuth: rotate (x, y) onto the x axis; then elevation: (r, z) onto the r axis.
            for (i, &a) in alpha.iter().enumerate() {
                let (k, a) = ((i as u32).min(31), a as i32);
                for l in 0..L {
                    let m = !(y[l] >> 31); // -1 where y >= 0: x + y >> i, y - x >> i, acc + a
                    let (sx, sy) = (x[l] >> k, y[l] >> k);
                    x[l] = x[l].wrapping_add(sy ^ !m).wrapping_sub(!m);
                    y[l] = y[l].wrapping_sub(sx ^ !m).wrapping_add(!m);
                    acc[l] = acc[l].wrapping_add(a ^ !m).wrapping_sub(!m);
                }
            }
            let theta_acc = acc;
            let mut acc = [0i32; L];
            let mut r = x;
            for (i, &a) in alpha.iter().enumerate() {
                let (k, a) = ((i as u32).min(31), a as i32);
                for l in 0..L {
                    let m = !(zz[l] >> 31); // -1 where z >= 0
                    let (sr, sz) = (r[l] >> k, zz[l] >> k);
                    r[l] = r[l].wrapping_add(sz ^ !m).wrapping_sub(!m);
                    zz[l] = zz[l].wrapping_sub(sr ^ !m).wrapping_add(!m);
                    acc[l] = acc[l].wrapping_add(a ^ !m).wrapping_sub(!m);
                }
            }
            let round_angle = |v: i32| -> i64 { sra(v as i64 + (1i64 << ga >> 1), ga) };
            for (l, o) in o.iter_mut().enumerate() {
                *o = ok[l].then(|| Polar {
                    theta: if defined[l] { wrap(round_angle(theta_acc[l]), c.angle_bits) } else { 0 },
                    phi: round_angle(acc[l]).clamp(-pm, pm),
                    azimuth_defined: defined[l],
                });
            }
        }
    }

    /// The span of `steps` steps from a to b (pole rule, shorter way round, increments).
    pub fn setup(&self, a: Polar, b: Polar, steps: u32) -> Result<Span, InputError> {
        if steps == 0 || steps > self.max_steps() {
            return Err(InputError::new("steps", format!("{steps} is outside 1..={}", self.max_steps())));
        }
        let ab = self.cfg.cordic.angle_bits;
        let (ta, tb) = match (a.azimuth_defined, b.azimuth_defined) {
            (true, true) => (a.theta, b.theta),
            (false, true) => (b.theta, b.theta),
            (true, false) => (a.theta, a.theta),
            (false, false) => (0, 0),
        };
        let dt = wrap(tb - ta, ab);
        let dp = b.phi - a.phi;
        let d = self.cfg.dda_frac_bits;
        let inc = |delta: i64| -> i64 {
            if steps == 1 {
                return 0;
            }
            let num = (delta as i128) << d;
            let den = (steps - 1) as i128;
            // Round half away from zero.
            let q = (num.abs() * 2 + den) / (2 * den);
            (if num < 0 { -q } else { q }) as i64
        };
        Ok(Span { theta0: ta, phi0: a.phi, dtheta: inc(dt), dphi: inc(dp), steps })
    }

    /// Check a span against the hardware's ports: theta0 an A-bit binary angle, phi0 in
    /// [-pi/2, pi/2], the increments signed numbers of [`Interp::dtheta_bits`] and
    /// [`Interp::dphi_bits`] bits, steps in 1..=2^S - 1. The error names the field.
    pub fn check_span(&self, s: &Span) -> Result<(), InputError> {
        let a = self.cfg.cordic.angle_bits;
        let half = 1i64 << (a - 1);
        if !(-half..half).contains(&s.theta0) {
            return Err(InputError::new("theta0", format!("{} is outside {}..={}", s.theta0, -half, half - 1)));
        }
        let pm = self.cordic.phi_max_raw();
        if !(-pm..=pm).contains(&s.phi0) {
            return Err(InputError::new("phi0", format!("{} is outside {}..={pm} (-pi/2..=pi/2)", s.phi0, -pm)));
        }
        for (name, v, ib) in [("dtheta", s.dtheta, self.dtheta_bits()), ("dphi", s.dphi, self.dphi_bits())] {
            let lim = 1i64 << (ib - 1);
            if !(-lim..lim).contains(&v) {
                return Err(InputError::new(name, format!("{v} does not fit in {ib} signed bits")));
            }
        }
        if s.steps == 0 || s.steps > self.max_steps() {
            return Err(InputError::new("steps", format!("{} is outside 1..={}", s.steps, self.max_steps())));
        }
        Ok(())
    }

    /// The angles of step k of a span (raw), as the DDA produces them.
    pub fn step_angles(&self, s: &Span, k: u32) -> (i64, i64) {
        let d = self.cfg.dda_frac_bits;
        let half = (1i64 << d) >> 1;
        let t = sra((s.theta0 << d) + k as i64 * s.dtheta + half, d);
        let p = sra((s.phi0 << d) + k as i64 * s.dphi + half, d);
        let pm = self.cordic.phi_max_raw();
        (wrap(t, self.cfg.cordic.angle_bits), p.clamp(-pm, pm))
    }

    /// The CORDIC's inputs of every step of a span at `iters` iterations.
    pub fn span_inputs(&self, s: &Span, iters: u32) -> Vec<CordicInput> {
        (0..s.steps)
            .map(|k| {
                let (theta, phi) = self.step_angles(s, k);
                CordicInput { theta, phi, iters }
            })
            .collect()
    }

    /// Every step of a span through the CORDIC at `iters` iterations: raw (x, y, z), through
    /// the batch API ([`Cordic::emulate_batch`], bit-identical to one vector at a time).
    pub fn emulate_span(&self, s: &Span, iters: u32) -> Vec<[i64; 3]> {
        self.emulate_inputs(&self.span_inputs(s, iters))
    }

    /// [`Cordic::emulate_batch`] of some inputs.
    pub fn emulate_inputs(&self, inputs: &[CordicInput]) -> Vec<[i64; 3]> {
        let mut out = Vec::with_capacity(inputs.len());
        self.cordic.emulate_batch(inputs, &mut out);
        out
    }

    /// The stated bound (radians) on the direction error of [`Interp::to_polar`]: the
    /// vectoring residual (the last elementary angle) plus the elementary-angle quantization
    /// plus the final rounding to A bits, on each angle (sqrt 2 for both), plus the shift
    /// rounding, 4 internal ulps per iteration scaled by the squared gain. Tests check that
    /// measurement never exceeds it.
    pub fn polar_bound(&self) -> f64 {
        let c = &self.cordic;
        let n = self.cfg.cordic.iterations;
        let last = c.alpha()[n as usize - 1] as f64 * c.residual_unit();
        let quant = c.alpha_quantization(n);
        let g = self.gain as f64 * 0.5f64.powi(c.frac_bits() as i32);
        std::f64::consts::SQRT_2 * (last + quant + 0.5 * c.angle_step()) + 4.0 * (n + 1) as f64 * g * g * 0.5f64.powi(c.frac_bits() as i32)
    }

    /// Largest deviation, in angle steps, of step n-1 from b caused by the rounded increment:
    /// (n - 1) / 2 increments' rounding of 2^-(D+1) each, plus the final rounding.
    pub fn drift_bound_steps(&self, steps: u32) -> f64 {
        (steps.saturating_sub(1)) as f64 * 0.5f64.powi(self.cfg.dda_frac_bits as i32 + 1) + 0.5
    }
}
