//! The cascade's properties: measured error within the stated bound (exhaustive at small
//! widths, hard cases and random inputs at large ones), the canonical digits, saturation at
//! +-1, and the model against a direct evaluation of its own algorithm statement.

use crate::cordic::AnglePorts;
use super::*;
use crate::cordic::ShiftRounding;
use crate::fixed::{round_drop, saturate};
use crate::cordic::Preset;
use crate::fixed::Rounding;
use proptest::prelude::*;

fn core(w: u32, n: u32, g: u32, a: u32, ga: u32, sr: ShiftRounding, r: Rounding) -> Cascade {
    Cascade::new(CascadeConfig { width: w, iterations: n, guard_bits: g, angle_bits: a, angle_guard_bits: ga, rounding: r, shift_rounding: sr, phi_range: crate::cordic::PhiRange::Fold, modes: Vec::new() }).unwrap()
}

/// [`core`] with runtime modes 1..=N.
fn core_with_modes(w: u32, n: u32, g: u32, a: u32, ga: u32, sr: ShiftRounding, r: Rounding) -> Cascade {
    let mut cfg = core(w, n, g, a, ga, sr, r).config().clone();
    cfg.modes = (1..=n).collect();
    Cascade::new(cfg).unwrap()
}

fn every_input(c: &Cascade) -> impl Iterator<Item = (i64, i64)> + '_ {
    let a = c.config().angle_bits;
    let half = 1i64 << (a - 1);
    let pm = c.phi_max_raw();
    (-half..half).flat_map(move |t| (-pm..=pm).map(move |p| (t, p)))
}

#[test]
fn canonical_digits_rebuild_the_scale_with_no_two_adjacent() {
    for n in 1..=40 {
        for g in [0, 3, 12] {
            let c = core(16, n, g, 16, 4, ShiftRounding::Truncate, Rounding::HalfUp);
            let sum: i64 = c.digits().iter().map(|d| if d.neg { -(1i64 << d.exp) } else { 1i64 << d.exp }).sum();
            assert_eq!(sum, c.z_scale(), "N {n} G {g}");
            for w in c.digits().windows(2) {
                assert!(w[0].exp >= w[1].exp + 2, "adjacent digits {w:?}");
            }
            // The z guard bits make the truncated terms lose at most one internal ulp.
            assert!(c.digits().len() as u64 <= 1u64 << c.z_guard_bits());
        }
    }
}

/// The algorithm as the module docs state it, in f64-free integer steps written apart from
/// the model (one loop over both cores, the z sum as one exact product then truncation per
/// term), at N iterations in each core.
fn by_statement(c: &Cascade, theta: i64, phi: i64) -> [i64; 3] {
    by_statement_at(c, theta, phi, c.config().iterations)
}

/// [`by_statement`] at `m` iterations in each core (1..=N), the z scale still K of N.
fn by_statement_at(c: &Cascade, theta: i64, phi: i64, m: u32) -> [i64; 3] {
    let cfg = c.config();
    let (n, f, a, ga) = (c.state_bits(), c.frac_bits(), cfg.angle_bits, cfg.angle_guard_bits);
    let sh = |v: i64, k: u32| -> i64 {
        let q = v >> k.min(63);
        if cfg.shift_rounding == ShiftRounding::HalfUp && k > 0 { q + ((v >> (k - 1)) & 1) } else { q }
    };
    let w = |v: i64, bits: u32| -> i64 { (v << (64 - bits)) >> (64 - bits) };
    let rotate = |mut x: i64, mut y: i64, mut r: i64| -> (i64, i64) {
        for i in 0..m {
            let d = if r >= 0 { 1 } else { -1 };
            let (xs, ys) = (sh(x, i), sh(y, i));
            x = w(x - d * ys, n);
            y = w(y + d * xs, n);
            r -= d * c.alpha()[i as usize];
        }
        (x, y)
    };
    let (x1, y1) = rotate(c.c0(), 0, w(phi, a) * (1 << ga));
    let t = w(theta, a);
    let top = (t >> (a - 1)) & 1;
    let next = (t >> (a - 2)) & 1;
    let (start, rt) = if top != next { (w(-x1, n), w(t + if t < 0 { 1 << (a - 1) } else { -(1 << (a - 1)) }, a)) } else { (x1, t) };
    let (x, y) = rotate(start, 0, rt * (1 << ga));
    let zg = c.z_guard_bits();
    let mut z = 0i64;
    for d in c.digits() {
        let s = d.exp as i64 - f as i64 + zg as i64;
        let term = if s >= 0 { y1 * (1 << s) } else { sh(y1, (-s) as u32) };
        z = w(z + if d.neg { -term } else { term }, n + zg);
    }
    let out = |v: i64, drop: u32| saturate(round_drop(v, drop, cfg.rounding), cfg.width);
    [out(x, cfg.guard_bits), out(y, cfg.guard_bits), out(z, cfg.guard_bits + zg)]
}

#[test]
fn the_model_is_its_algorithm_statement() {
    for sr in [ShiftRounding::Truncate, ShiftRounding::HalfUp] {
        for (w, n, g) in [(4, 3, 0), (6, 5, 2), (8, 8, 3), (10, 10, 4)] {
            let c = core(w, n, g, 8, 3, sr, Rounding::HalfUp);
            for (t, p) in every_input(&c) {
                assert_eq!(c.emulate(t, p), by_statement(&c, t, p), "W {w} theta {t} phi {p}");
            }
        }
    }
}

#[test]
fn exhaustive_small_cores_stay_within_their_bound() {
    for sr in [ShiftRounding::Truncate, ShiftRounding::HalfUp] {
        for r in Rounding::ALL.iter().copied() {
            for (w, n, g, a) in [(4, 1, 0, 4), (4, 4, 1, 6), (6, 6, 2, 8), (8, 9, 3, 10), (10, 10, 4, 12)] {
                let c = core(w, n, g, a, 4, sr, r);
                let b = c.bound();
                let worst = every_input(&c).map(|(t, p)| c.error_ulps(t, p)).fold(0.0, f64::max);
                assert!(worst <= b.ulps, "W {w} N {n}: measured {worst} over the bound {}", b.ulps);
            }
        }
    }
}

#[test]
fn the_presets_stay_within_their_bound_and_the_accurate_one_is_faithful() {
    let paper = Cascade::preset(Preset::Paper);
    let p3 = crate::cordic::CordicConfig::preset(Preset::Paper);
    assert_eq!((paper.config().width, paper.config().iterations, paper.config().guard_bits), (p3.width, p3.iterations, p3.guard_bits));
    let b = paper.bound();
    let worst = every_input(&paper).map(|(t, p)| paper.error_ulps(t, p)).fold(0.0, f64::max);
    assert!(worst <= b.ulps, "paper: {worst} > {}", b.ulps);
    let acc = Cascade::preset(Preset::Accurate);
    assert!(acc.bound().faithful);
    assert_eq!(acc.config().width, 16);
    // Hard cases and a stride through every input.
    let mut worst = 0.0f64;
    for (_, t, p, m) in acc.hard_cases() {
        worst = worst.max(acc.error_ulps_at(t, p, m));
    }
    // A deterministic spread over the input space (an LCG), 200,000 inputs.
    let a = acc.config().angle_bits;
    let (half, pm) = (1i64 << (a - 1), acc.phi_max_raw());
    let mut s = 12345u64;
    for _ in 0..200_000 {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let t = ((s >> 20) % (2 * half as u64)) as i64 - half;
        let p = ((s >> 5) % (2 * pm as u64 + 1)) as i64 - pm;
        worst = worst.max(acc.error_ulps(t, p));
    }
    assert!(worst <= acc.bound().ulps, "accurate: {worst} > {}", acc.bound().ulps);
    assert!(worst <= 1.0 + 1e-9);
}

#[test]
fn results_of_one_saturate_and_never_wrap() {
    for c in [Cascade::preset(Preset::Paper), Cascade::preset(Preset::Accurate), core(4, 4, 0, 4, 2, ShiftRounding::Truncate, Rounding::HalfUp)] {
        let max = (1i64 << (c.config().width - 1)) - 1;
        let pm = c.phi_max_raw();
        let pi = 1i64 << (c.config().angle_bits - 1);
        let [x, _, _] = c.emulate(0, 0);
        assert!(x >= max - 1, "x at (0, 0) = {x}");
        let [_, _, z] = c.emulate(0, pm);
        assert!(z >= max - 1, "z at the pole = {z}");
        let [_, _, z] = c.emulate(0, -pm);
        assert!(z <= -max + 1, "z at the south pole = {z}");
        let [x, _, _] = c.emulate(-pi, 0);
        assert!(x <= -max + 1, "x at theta = -pi: {x}");
        let [_, y, _] = c.emulate(pi / 2, 0);
        assert!(y >= max - 1, "y at theta = pi/2: {y}");
    }
}

#[test]
fn derivation_errors_name_the_parameter() {
    let e = CascadeParams::from(crate::cordic::RotationParams { width: Some(16), rounding: Some(Rounding::Truncate), ..Default::default() }).resolve().unwrap_err();
    assert_eq!(e.param, "rounding");
    let e = CascadeParams::from(crate::cordic::RotationParams { width: Some(40), ..Default::default() }).resolve().unwrap_err();
    assert_eq!(e.param, "width");
    let e = CascadeParams::from(crate::cordic::RotationParams { width: Some(16), iterations: Some(3), ..Default::default() }).resolve().unwrap_err();
    assert_eq!(e.param, "iterations");
    // At 32 bits a faithful cascade needs more than 32 angle bits: the width rules it out.
    let e = CascadeParams::from(crate::cordic::RotationParams { width: Some(32), ..Default::default() }).resolve().unwrap_err();
    assert_eq!(e.param, "width");
    assert!(e.message.contains("A <= 32"), "{}", e.message);
    let e = Cascade::new(CascadeConfig { iterations: 0, ..CascadeConfig::preset(Preset::Paper) }).unwrap_err();
    assert_eq!(e.param, "iterations");
    for bad in [vec![0, 10], vec![11], vec![8, 6], vec![6, 6]] {
        let e = Cascade::new(CascadeConfig { modes: bad.clone(), ..CascadeConfig::preset(Preset::Paper) }).unwrap_err();
        assert_eq!(e.param, "modes", "{bad:?}");
    }
}

#[test]
fn runtime_modes_are_the_statement_at_each_count_and_clamp_as_the_ports_do() {
    for sr in [ShiftRounding::Truncate, ShiftRounding::HalfUp] {
        for (w, n, g) in [(4, 3, 0), (6, 5, 2), (8, 8, 3)] {
            let c = core_with_modes(w, n, g, 8, 3, sr, Rounding::HalfUp);
            let top = (1u32 << c.iters_bits()) - 1;
            for (t, p) in every_input(&c) {
                for m in 1..=n {
                    assert_eq!(c.emulate_at(t, p, m), by_statement_at(&c, t, p, m), "W {w} N {n} m {m} theta {t} phi {p}");
                }
                assert_eq!(c.emulate_at(t, p, 0), c.emulate_at(t, p, 1), "iters 0 acts as 1");
                assert_eq!(c.emulate_at(t, p, top), c.emulate(t, p), "iters {top} acts as N");
            }
        }
    }
}

#[test]
fn every_mode_of_small_cores_stays_within_its_bound_exhaustively() {
    for sr in [ShiftRounding::Truncate, ShiftRounding::HalfUp] {
        for (w, n, g, a) in [(4, 4, 1, 6), (8, 9, 3, 10), (10, 10, 4, 12)] {
            let c = core_with_modes(w, n, g, a, 4, sr, Rounding::HalfUp);
            let mut prev = f64::INFINITY;
            for m in 1..=n {
                let b = c.bound_at(m);
                assert_eq!(b.iters, m);
                let worst = every_input(&c).map(|(t, p)| c.error_ulps_at(t, p, m)).fold(0.0, f64::max);
                assert!(worst <= b.ulps, "W {w} N {n} mode {m}: measured {worst} over the bound {}", b.ulps);
                // More iterations never loosen the angle part of the bound.
                assert!(b.residual <= prev, "mode {m}: the residual grows");
                prev = b.residual;
            }
            assert_eq!(c.bound_at(n), c.bound());
        }
    }
}

#[test]
fn the_paper_cascade_takes_the_3d_cores_modes_and_resolve_keeps_them_legal() {
    let paper = Cascade::preset(Preset::Paper);
    assert_eq!(paper.config().modes, crate::cordic::CordicConfig::preset(Preset::Paper).modes);
    assert!(paper.has_iters());
    for m in paper.modes() {
        let worst = every_input(&paper).map(|(t, p)| paper.error_ulps_at(t, p, m)).fold(0.0, f64::max);
        assert!(worst <= paper.bound_at(m).ulps, "paper mode {m}: {worst} > {}", paper.bound_at(m).ulps);
    }
    // The accurate 3D preset has the one mode N: the cascade like it has no iters input.
    assert!(!Cascade::preset(Preset::Accurate).has_iters());
    assert_eq!(Cascade::preset(Preset::Accurate).modes(), vec![Cascade::preset(Preset::Accurate).config().iterations]);
    let rot = |n: u32| crate::cordic::RotationParams { preset: Some(Preset::Paper), iterations: Some(n), ..Default::default() };
    let (cfg, _) = CascadeParams::from(rot(7)).resolve().unwrap();
    assert_eq!(cfg.modes, vec![6, 7]);
    let (cfg, _) = CascadeParams { rotation: rot(10), modes: Some(vec![2, 5]) }.resolve().unwrap();
    assert_eq!(cfg.modes, vec![2, 5]);
    let e = CascadeParams { rotation: rot(10), modes: Some(vec![12]) }.resolve().unwrap_err();
    assert_eq!(e.param, "modes");
    // Inputs: iters is checked against the modes' range.
    assert_eq!(paper.eval(0, 0, 0).unwrap_err().field, "iters");
    assert_eq!(paper.eval(0, 0, 11).unwrap_err().field, "iters");
    assert_eq!(Cascade::preset(Preset::Accurate).eval(0, 0, 3).unwrap_err().field, "iters");
}

#[test]
fn faithful_derivations_are_minimal_in_iterations() {
    for w in [4u32, 8, 12, 16, 20] {
        let (cfg, _) = CascadeParams::from(crate::cordic::RotationParams { width: Some(w), ..Default::default() }).resolve().unwrap();
        let c = Cascade::new(cfg.clone()).unwrap();
        assert!(c.bound().faithful, "W {w}");
        if cfg.iterations > 1 {
            // One iteration fewer is not faithful at any guard bits the search allows.
            let fewer = CascadeParams::from(crate::cordic::RotationParams { width: Some(w), iterations: Some(cfg.iterations - 1), ..Default::default() }).resolve();
            assert!(fewer.is_err(), "W {w}: N - 1 also faithful");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    /// Random configurations, inputs aimed at the hard places (the wrap, the coarse boundary,
    /// the poles) and anywhere: the error never exceeds the bound, and the model is total.
    #[test]
    fn random_cores_stay_within_their_bound(
        w in 4u32..=24, n in 1u32..=24, g in 0u32..=8, a in 4u32..=20, ga in 0u32..=6,
        half_up in any::<bool>(), r in 0usize..3,
        tsel in 0usize..4, psel in 0usize..3, tu in any::<u64>(), pu in any::<u64>(), mu in any::<u32>(),
    ) {
        let sr = if half_up { ShiftRounding::HalfUp } else { ShiftRounding::Truncate };
        let c = core(w, n, g, a, ga, sr, Rounding::ALL[r]);
        let pi = 1i64 << (a - 1);
        let pm = c.phi_max_raw();
        let near = |centre: i64, u: u64| centre + (u % 7) as i64 - 3;
        let theta = match tsel {
            0 => near(-pi + 3, tu),
            1 => near(pi / 2, tu),
            2 => near(-pi / 2, tu),
            _ => (tu % (2 * pi as u64)) as i64 - pi,
        }.clamp(-pi, pi - 1);
        let phi = match psel {
            0 => near(pm - 3, pu),
            1 => near(-pm + 3, pu),
            _ => (pu % (2 * pm as u64 + 1)) as i64 - pm,
        }.clamp(-pm, pm);
        let e = c.error_ulps(theta, phi);
        prop_assert!(e <= c.bound().ulps, "err {} > bound {}", e, c.bound().ulps);
        prop_assert_eq!(c.emulate(theta, phi), by_statement(&c, theta, phi));
        // One runtime mode of the same core, the fewest iterations and one included.
        let m = if mu % 4 == 0 { 1 } else { 1 + mu % n };
        let cm = core_with_modes(w, n, g, a, ga, sr, Rounding::ALL[r]);
        let e = cm.error_ulps_at(theta, phi, m);
        prop_assert!(e <= cm.bound_at(m).ulps, "mode {}: err {} > bound {}", m, e, cm.bound_at(m).ulps);
        prop_assert_eq!(cm.emulate_at(theta, phi, m), by_statement_at(&cm, theta, phi, m));
    }
}

/// Out-of-range elevations: folded, the bit-exact result of the folded words and within the
/// bound of the reference at the raw angles; clamped, the result at the pole; every input of a
/// small cascade with modes, at every count.
#[test]
fn out_of_range_elevations_fold_or_clamp_exhaustively() {
    use crate::cordic::PhiRange;
    for range in [PhiRange::Fold, PhiRange::Clamp] {
        let mut cfg = core_with_modes(8, 6, 3, 8, 3, ShiftRounding::Truncate, Rounding::HalfUp).config().clone();
        cfg.phi_range = range;
        let c = Cascade::new(cfg).unwrap();
        let (half, pm) = (1i64 << 7, c.phi_max_raw());
        for iters in 1..=6 {
            for theta in -half..half {
                for phi in (-half..-pm).chain(pm + 1..half) {
                    let (t, p, err) = c.range_input(theta, phi);
                    assert!(err && (-pm..=pm).contains(&p));
                    let out = c.emulate_at(theta, phi, iters);
                    assert_eq!(out, c.emulate_at(t, p, iters), "{range}: ({theta}, {phi})");
                    if range == PhiRange::Fold {
                        let r = crate::cordic::reference::unit_vector(c.raw_to_radians(theta), c.raw_to_radians(phi));
                        let e = (0..3).map(|k| (out[k] as f64 * c.ulp() - r[k]).abs() / c.ulp()).fold(0.0, f64::max);
                        assert!(e <= c.bound_at(iters).ulps, "fold ({theta}, {phi}) iters={iters}: {e}");
                    } else {
                        assert_eq!(p, pm * phi.signum());
                    }
                }
            }
        }
    }
}
