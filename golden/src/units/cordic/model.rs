//! The bit-accurate model of a validated core ([`Cordic`]): its derived constants, the front
//! end (coarse rotation, the first R iterations from the ROM), one iteration in each adder
//! style, the resolve, and the conversions between radians and the core's binary angles.

use super::config::{AdderStyle, CordicConfig, Preset};
use super::format::AnglePorts;
use super::limits::*;
use super::rom::Rom;
use crate::error::{ConfigError, InputError};
use crate::fixed::{compress4, cond_neg, round_drop, saturate, wrap};

/// A validated CORDIC core: its configuration and every constant derived from it.
#[derive(Clone, Debug)]
pub struct Cordic {
    cfg: CordicConfig,
    frac: u32,
    state_bits: u32,
    residual_bits: u32,
    alpha: Vec<i64>,
    c1: i64,
    c2: i64,
    rom: Rom,
}

/// The decisions and residuals of the angle path before the first datapath iteration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Front {
    /// |theta| >= pi/2: the azimuth residual starts at theta -/+ pi and (x, y, u, v) is negated.
    pub coarse: bool,
    /// Azimuth residual after R iterations (residual units).
    pub theta_res: i64,
    /// Elevation residual after R iterations.
    pub phi_res: i64,
    /// The ROM address: bit 2R = coarse, bits R..2R-1 = p_i negative, bits 0..R-1 = t_i negative.
    pub rom_index: usize,
}

impl Cordic {
    /// Validate a configuration and derive its constants (elementary angles, prescale, ROM).
    pub fn new(cfg: CordicConfig) -> Result<Cordic, ConfigError> {
        let e = ConfigError::new;
        if !(MIN_WIDTH..=MAX_WIDTH).contains(&cfg.width) {
            return Err(e("width", format!("must be in {MIN_WIDTH}..={MAX_WIDTH} (got {})", cfg.width)));
        }
        if !(1..=MAX_ITERATIONS).contains(&cfg.iterations) {
            return Err(e("iterations", format!("must be in 1..={MAX_ITERATIONS} (got {})", cfg.iterations)));
        }
        if !(MIN_ANGLE_BITS..=MAX_ANGLE_BITS).contains(&cfg.angle_bits) {
            return Err(e("angle-bits", format!("must be in {MIN_ANGLE_BITS}..={MAX_ANGLE_BITS} (got {})", cfg.angle_bits)));
        }
        if cfg.rom_iterations > cfg.iterations {
            return Err(e(
                "rom-iterations",
                format!("R = {} exceeds the iterations N = {}", cfg.rom_iterations, cfg.iterations),
            ));
        }
        let rom_log2 = 2 * cfg.rom_iterations + 1;
        if rom_log2 > MAX_ROM_LOG2 && !cfg.force_large_rom {
            return Err(e(
                "rom-iterations",
                format!("R = {} needs a ROM of 2^{rom_log2} entries, over 2^{MAX_ROM_LOG2}; pass --force-large-rom to build it anyway", cfg.rom_iterations),
            ));
        }
        if rom_log2 > MAX_FORCED_ROM_LOG2 {
            return Err(e("rom-iterations", format!("R = {} needs a ROM of 2^{rom_log2} entries, over the hard limit 2^{MAX_FORCED_ROM_LOG2}", cfg.rom_iterations)));
        }
        let frac = cfg.width - 1 + cfg.guard_bits;
        let state_bits = frac + if cfg.adder == AdderStyle::Redundant { 3 } else { 2 };
        if state_bits > MAX_STATE_BITS {
            return Err(e("guard-bits", format!("G = {} makes the state {state_bits} bits wide, over {MAX_STATE_BITS}", cfg.guard_bits)));
        }
        let residual_bits = cfg.angle_bits + cfg.angle_guard_bits;
        if residual_bits > MAX_RESIDUAL_BITS {
            return Err(e("angle-guard-bits", format!("A + angle guard bits = {residual_bits}, over {MAX_RESIDUAL_BITS}")));
        }
        if cfg.modes.is_empty() {
            return Err(e("modes", "give at least one runtime iteration mode".to_string()));
        }
        for (k, &m) in cfg.modes.iter().enumerate() {
            if m < cfg.rom_iterations || m > cfg.iterations {
                return Err(e("modes", format!("mode {m} is outside R..=N = {}..={}", cfg.rom_iterations, cfg.iterations)));
            }
            if k > 0 && m <= cfg.modes[k - 1] {
                return Err(e("modes", "list the modes in increasing order, each once".to_string()));
            }
        }
        // Elementary angles atan(2^-i) in residual units (pi = 2^(residual_bits - 1)).
        let unit = std::f64::consts::PI / (1u64 << (residual_bits - 1)) as f64;
        let alpha = (0..cfg.iterations).map(|i| ((0.5f64).powi(i as i32).atan() / unit).round() as i64).collect();
        let (mut k1, mut k2) = (1.0f64, 1.0f64);
        for i in 0..cfg.iterations {
            let g = 1.0 + 0.25f64.powi(i as i32);
            k2 /= g;
            k1 /= g.sqrt();
        }
        let scale = (1u64 << frac) as f64;
        let mut core = Cordic {
            frac,
            state_bits,
            residual_bits,
            alpha,
            c1: (k1 * scale).round() as i64,
            c2: (k2 * scale).round() as i64,
            rom: Rom::default(),
            cfg,
        };
        core.rom = Rom::build(core.config().rom_iterations, core.rom_word_bits(), |i| core.rom_entry(i));
        Ok(core)
    }

    /// A preset core.
    pub fn preset(p: Preset) -> Cordic {
        Cordic::new(CordicConfig::preset(p)).expect("presets are valid")
    }

    pub fn config(&self) -> &CordicConfig {
        &self.cfg
    }
    /// F: internal fraction bits.
    pub fn frac_bits(&self) -> u32 {
        self.frac
    }
    /// n: bits of one internal state word (of each word of a carry-save pair).
    pub fn state_bits(&self) -> u32 {
        self.state_bits
    }
    /// Bits of one ROM word: the values after R iterations lie in (-2, 2), so F + 2.
    pub fn rom_word_bits(&self) -> u32 {
        self.frac + 2
    }
    /// Bits of the angle residual path (A + angle guard bits; full scale +-pi).
    pub fn residual_bits(&self) -> u32 {
        self.residual_bits
    }
    /// Bits of the runtime `iters` input (holds 0..=N).
    pub fn iters_bits(&self) -> u32 {
        32 - self.cfg.iterations.leading_zeros()
    }
    /// The quantized elementary angles atan(2^-i), i < N, in residual units.
    pub fn alpha(&self) -> &[i64] {
        &self.alpha
    }
    /// Prescale of the (w, z) group: round(prod K_i * 2^F).
    pub fn c1(&self) -> i64 {
        self.c1
    }
    /// Prescale of the (x, y, u, v) group: round(prod K_i^2 * 2^F).
    pub fn c2(&self) -> i64 {
        self.c2
    }
    /// The first-iterations ROM (full layout).
    pub fn rom(&self) -> &Rom {
        &self.rom
    }
    /// The iterations a vector that asks for `iters` really gets: R..=N (the hardware's
    /// behaviour; [`Cordic::eval`] rejects values outside that range).
    pub fn effective_iters(&self, iters: u32) -> u32 {
        iters.clamp(self.cfg.rom_iterations, self.cfg.iterations)
    }

    /// Start state (before any iteration): x = c2, w = c1.
    pub fn start_state(&self) -> [i64; 6] {
        let mut s = [0i64; 6];
        s[X] = self.c2;
        s[W] = self.c1;
        s
    }

    /// Coarse rotation and initial residuals for raw angles (wrapped to A bits, then folded
    /// or clamped by the range handling).
    fn initial_residuals(&self, theta: i64, phi: i64) -> (bool, i64, i64) {
        let a = self.cfg.angle_bits;
        let (theta, phi, _) = self.range_input(theta, phi);
        let coarse = ((theta >> (a - 1)) & 1) != ((theta >> (a - 2)) & 1);
        let theta = if coarse { wrap(theta ^ (1i64 << (a - 1)), a) } else { theta };
        let g = self.cfg.angle_guard_bits;
        (coarse, theta << g, phi << g)
    }

    /// One decision step of the angle path: returns (t negative, p negative) and updates the residuals.
    #[inline(always)]
    fn decide(&self, i: usize, rt: &mut i64, rp: &mut i64) -> (bool, bool) {
        let t_neg = *rt < 0;
        let p_neg = *rp >= 0;
        let a = self.alpha[i];
        *rt -= cond_neg(a, t_neg);
        *rp += cond_neg(a, p_neg);
        (t_neg, p_neg)
    }

    /// The angle path up to the ROM: coarse flag, the first R decisions as the ROM address,
    /// and the residuals after them.
    pub fn front(&self, theta: i64, phi: i64) -> Front {
        let (coarse, mut rt, mut rp) = self.initial_residuals(theta, phi);
        let r = self.cfg.rom_iterations as usize;
        let mut index = (coarse as usize) << (2 * r);
        for i in 0..r {
            let (t_neg, p_neg) = self.decide(i, &mut rt, &mut rp);
            index |= (t_neg as usize) << i;
            index |= (p_neg as usize) << (r + i);
        }
        Front { coarse, theta_res: rt, phi_res: rp, rom_index: index }
    }

    #[inline(always)]
    fn shr(&self, v: i64, k: u32) -> i64 {
        self.cfg.shift_rounding.shift(v, k)
    }

    /// One iteration on a resolved state (tree and compressor styles).
    #[inline(always)]
    pub fn step_resolved(&self, st: &mut [i64; 6], i: u32, t_neg: bool, p_neg: bool) {
        let n = self.state_bits;
        let (k1, k2) = (i, 2 * i);
        let [x, y, z, u, v, w] = *st;
        let tp_neg = t_neg ^ p_neg;
        let add4 = |a: i64, b: i64, nb: bool, c: i64, nc: bool, d: i64, nd: bool| {
            wrap(a + cond_neg(b, nb) + cond_neg(c, nc) + cond_neg(d, nd), n)
        };
        let (x1, y1, u1, v1) = (self.shr(x, k1), self.shr(y, k1), self.shr(u, k1), self.shr(v, k1));
        let (x2, y2, u2, v2) = (self.shr(x, k2), self.shr(y, k2), self.shr(u, k2), self.shr(v, k2));
        st[X] = add4(x, u1, p_neg, y1, !t_neg, v2, !tp_neg);
        st[Y] = add4(y, v1, p_neg, x1, t_neg, u2, tp_neg);
        st[U] = add4(u, x1, !p_neg, v1, !t_neg, y2, tp_neg);
        st[V] = add4(v, y1, !p_neg, u1, t_neg, x2, !tp_neg);
        st[W] = wrap(w + cond_neg(self.shr(z, k1), p_neg), n);
        st[Z] = wrap(z + cond_neg(self.shr(w, k1), !p_neg), n);
    }

    /// One iteration on a carry-save state (`redundant` style): sum words `s`, carry words `c`.
    #[inline(always)]
    pub fn step_redundant(&self, s: &mut [i64; 6], c: &mut [i64; 6], i: u32, t_neg: bool, p_neg: bool) {
        let n = self.state_bits;
        let (k1, k2) = (i, 2 * i);
        let tp_neg = t_neg ^ p_neg;
        let (s0, c0) = (*s, *c);
        let sh = |j: usize, k: u32, neg: bool| -> (i64, i64) {
            let m = -(neg as i64);
            (self.shr(s0[j], k) ^ m, self.shr(c0[j], k) ^ m)
        };
        // 8:2 compression of (own pair, three signed shifted pairs): two 4:2 compressors, then
        // one; each negated pair is (~s, ~c) plus 2, injected as the two carry-ins of one compressor.
        let add4 = |own: usize, b: (usize, u32, bool), cc: (usize, u32, bool), d: (usize, u32, bool)| {
            let (bs, bc) = sh(b.0, b.1, b.2);
            let (cs, ccy) = sh(cc.0, cc.1, cc.2);
            let (ds, dc) = sh(d.0, d.1, d.2);
            let (as1, ac1) = compress4(s0[own], c0[own], bs, bc, b.2, b.2, n);
            let (as2, ac2) = compress4(cs, ccy, ds, dc, cc.2, cc.2, n);
            normalize(compress4(as1, ac1, as2, ac2, d.2, d.2, n), n)
        };
        let add2 = |own: usize, b: (usize, u32, bool)| {
            let (bs, bc) = sh(b.0, b.1, b.2);
            normalize(compress4(s0[own], c0[own], bs, bc, b.2, b.2, n), n)
        };
        let put = |s: &mut [i64; 6], c: &mut [i64; 6], j: usize, (a, b): (i64, i64)| {
            s[j] = a;
            c[j] = b;
        };
        put(s, c, X, add4(X, (U, k1, p_neg), (Y, k1, !t_neg), (V, k2, !tp_neg)));
        put(s, c, Y, add4(Y, (V, k1, p_neg), (X, k1, t_neg), (U, k2, tp_neg)));
        put(s, c, U, add4(U, (X, k1, !p_neg), (V, k1, !t_neg), (Y, k2, tp_neg)));
        put(s, c, V, add4(V, (Y, k1, !p_neg), (U, k1, t_neg), (X, k2, !tp_neg)));
        put(s, c, W, add2(W, (Z, k1, p_neg)));
        put(s, c, Z, add2(Z, (W, k1, !p_neg)));
    }

    /// Run iterations `from..to` with the decisions of the angle path on a resolved state;
    /// returns the resolved state. With `trace`, pushes the resolved state after each iteration.
    #[inline(always)]
    fn run(&self, mut st: [i64; 6], from: u32, to: u32, rt: &mut i64, rp: &mut i64, mut trace: Option<&mut Vec<[i64; 6]>>) -> [i64; 6] {
        let n = self.state_bits;
        if self.cfg.adder == AdderStyle::Redundant {
            let mut c = [0i64; 6];
            for i in from..to {
                let (t_neg, p_neg) = self.decide(i as usize, rt, rp);
                self.step_redundant(&mut st, &mut c, i, t_neg, p_neg);
                if let Some(tr) = trace.as_deref_mut() {
                    tr.push(std::array::from_fn(|j| wrap(st[j] + c[j], n)));
                }
            }
            std::array::from_fn(|j| wrap(st[j] + c[j], n))
        } else {
            for i in from..to {
                let (t_neg, p_neg) = self.decide(i as usize, rt, rp);
                self.step_resolved(&mut st, i, t_neg, p_neg);
                if let Some(tr) = trace.as_deref_mut() {
                    tr.push(st);
                }
            }
            st
        }
    }

    /// Run the first R iterations with given decisions (the ROM's contents), then apply the
    /// coarse negation; the result is resolved and sign-extended to the state width.
    pub(crate) fn rom_entry(&self, index: usize) -> [i64; 6] {
        let r = self.cfg.rom_iterations;
        let st = self.start_state();
        let mut st = if self.cfg.adder == AdderStyle::Redundant {
            let mut c = [0i64; 6];
            let mut s = st;
            for i in 0..r {
                let t_neg = (index >> i) & 1 == 1;
                let p_neg = (index >> (r + i)) & 1 == 1;
                self.step_redundant(&mut s, &mut c, i, t_neg, p_neg);
            }
            std::array::from_fn(|j| wrap(s[j] + c[j], self.state_bits))
        } else {
            let mut s = st;
            for i in 0..r {
                self.step_resolved(&mut s, i, (index >> i) & 1 == 1, (index >> (r + i)) & 1 == 1);
            }
            s
        };
        if (index >> (2 * r)) & 1 == 1 {
            for j in [X, Y, U, V] {
                st[j] = -st[j];
            }
        }
        st
    }

    /// Resolved state -> rounded, saturated W-bit outputs (x, y, z).
    #[inline(always)]
    fn output(&self, st: &[i64; 6]) -> [i64; 3] {
        let g = self.cfg.guard_bits;
        let w = self.cfg.width;
        let f = |v: i64| saturate(round_drop(v, g, self.cfg.rounding), w);
        [f(st[X]), f(st[Y]), f(st[Z])]
    }

    /// The bit-exact result for raw inputs: theta and phi are A-bit binary angles (wrapped to A
    /// bits, then folded or clamped by the core's range handling), iters is clamped to R..=N
    /// as the hardware does. This is the specification of the generated RTL; its `err`
    /// output is [`AnglePorts::range_input`]'s flag.
    pub fn emulate(&self, theta: i64, phi: i64, iters: u32) -> [i64; 3] {
        let fr = self.front(theta, phi);
        let (mut rt, mut rp) = (fr.theta_res, fr.phi_res);
        let st = self.rom.entry(fr.rom_index);
        let st = self.run(st, self.cfg.rom_iterations, self.effective_iters(iters), &mut rt, &mut rp, None);
        self.output(&st)
    }

    /// The same result computed without the ROM: all iterations run through the datapath, the
    /// coarse negation applied after iteration R. Bit-identical to [`Cordic::emulate`].
    pub fn emulate_without_rom(&self, theta: i64, phi: i64, iters: u32) -> [i64; 3] {
        let (coarse, mut rt, mut rp) = self.initial_residuals(theta, phi);
        let r = self.cfg.rom_iterations;
        let mut st = self.run(self.start_state(), 0, r, &mut rt, &mut rp, None);
        if coarse {
            for j in [X, Y, U, V] {
                st[j] = -st[j];
            }
        }
        let st = self.run(st, r, self.effective_iters(iters), &mut rt, &mut rp, None);
        self.output(&st)
    }

    /// The state after each iteration (resolved), for debugging and for the hardware's stage
    /// registers: entry 0 is the ROM output (after R iterations), entry k after R + k.
    pub fn trace(&self, theta: i64, phi: i64, iters: u32) -> Vec<[i64; 6]> {
        let fr = self.front(theta, phi);
        let (mut rt, mut rp) = (fr.theta_res, fr.phi_res);
        let st = self.rom.entry(fr.rom_index);
        let mut out = vec![st];
        self.run(st, self.cfg.rom_iterations, self.effective_iters(iters), &mut rt, &mut rp, Some(&mut out));
        out
    }

    /// Check that raw inputs are in the documented ranges.
    pub fn check_input(&self, theta: i64, phi: i64, iters: u32) -> Result<(), InputError> {
        self.check_angles(theta, phi)?;
        let (r, n) = (self.cfg.rom_iterations, self.cfg.iterations);
        if !(r..=n).contains(&iters) {
            return Err(InputError::new("iters", format!("{iters} is outside R..=N = {r}..={n}")));
        }
        Ok(())
    }

    /// [`Cordic::emulate`] for checked inputs.
    pub fn eval(&self, theta: i64, phi: i64, iters: u32) -> Result<[i64; 3], InputError> {
        self.check_input(theta, phi, iters)?;
        Ok(self.emulate(theta, phi, iters))
    }




}

/// The gains of `iters` iterations: prod (1 + 2^-2i) of the (x, y, u, v) group and its square
/// root, the gain of (z, w).
pub fn gains(iters: u32) -> (f64, f64) {
    let (mut gxy, mut gz) = (1.0f64, 1.0f64);
    for i in 0..iters {
        let g = 1.0 + 0.25f64.powi(i as i32);
        gxy *= g;
        gz *= g.sqrt();
    }
    (gxy, gz)
}

impl Cordic {
    /// One residual unit in radians (pi = 2^(residual bits - 1) units).
    pub fn residual_unit(&self) -> f64 {
        std::f64::consts::PI / (1u64 << (self.residual_bits - 1)) as f64
    }

    /// Sum over the first `iters` elementary angles of |quantized - exact|, radians.
    pub fn alpha_quantization(&self, iters: u32) -> f64 {
        let unit = self.residual_unit();
        self.alpha[..iters as usize].iter().enumerate().map(|(i, &a)| (a as f64 * unit - 0.5f64.powi(i as i32).atan()).abs()).sum()
    }
}

/// The constants derived from a configuration, as reports and package metadata list them.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct DerivedValues {
    pub frac_bits: u32,
    pub state_bits: u32,
    pub residual_bits: u32,
    pub rom_word_bits: u32,
    pub iters_bits: u32,
    pub c1: i64,
    pub c2: i64,
    pub alpha: Vec<i64>,
}

impl Cordic {
    /// Every derived constant, for reports and `params.json`.
    pub fn derived_values(&self) -> DerivedValues {
        DerivedValues {
            frac_bits: self.frac_bits(),
            state_bits: self.state_bits(),
            residual_bits: self.residual_bits(),
            rom_word_bits: self.rom_word_bits(),
            iters_bits: self.iters_bits(),
            c1: self.c1(),
            c2: self.c2(),
            alpha: self.alpha().to_vec(),
        }
    }
}

/// One input vector of the core: raw binary angles and the runtime iteration count.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub struct CordicInput {
    pub theta: i64,
    pub phi: i64,
    pub iters: u32,
}

/// Carry-save normalization (see the module docs): flip the top bit of both words when their
/// top three bits say that s + c wrapped past +-2^n.
#[inline(always)]
pub fn normalize((s, c): (i64, i64), n: u32) -> (i64, i64) {
    let t = (s >> (n - 3)) + (c >> (n - 3));
    let (s, c) = if !(-3..=1).contains(&t) {
        let m = 1i64 << (n - 1);
        (wrap(s ^ m, n), wrap(c ^ m, n))
    } else {
        (s, c)
    };
    debug_assert!(crate::fixed::fits(s + c, n - 1), "carry-save pair out of range after normalization");
    (s, c)
}

impl AnglePorts for Cordic {
    fn angle_bits(&self) -> u32 {
        self.cfg.angle_bits
    }
    fn width(&self) -> u32 {
        self.cfg.width
    }
    fn phi_range(&self) -> super::PhiRange {
        self.cfg.phi_range
    }
}
