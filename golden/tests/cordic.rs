//! Properties of the golden 3D CORDIC: measured error never above the computed bound (all
//! angle pairs at small widths, proptest aimed at the hard cases over widths 4..24), no wrap
//! at +-1, ROM and iteration paths bit-identical for every R, the packed ROM equal to the
//! full one, the batch API equal to the per-vector one, the paper's printed Eq. 5 shown wrong,
//! configuration errors that name their parameter.

use golden::cordic::AnglePorts;
use golden::cordic::reference::{error_ulps, float_cordic, unit_vector, Eq5, ErrorStats};
use golden::cordic::{cases, AdderStyle, Cordic, CordicConfig, CordicInput, CordicParams, PhiRange, Preset, RotationParams, Rounding, ShiftRounding};
use proptest::prelude::*;

fn cfg(width: u32, iterations: u32, guard: u32, angle: u32, rom: u32, adder: AdderStyle) -> CordicConfig {
    CordicConfig {
        width,
        iterations,
        guard_bits: guard,
        angle_bits: angle,
        angle_guard_bits: 4,
        rom_iterations: rom,
        adder,
        rounding: Rounding::HalfUp,
        shift_rounding: ShiftRounding::Truncate,
        phi_range: PhiRange::Fold,
        modes: vec![iterations],
        force_large_rom: false,
    }
}

/// Check one raw input against the bound; returns the error in ulps.
fn check(core: &Cordic, theta: i64, phi: i64, iters: u32) -> f64 {
    let out = core.emulate(theta, phi, iters);
    let (th, ph) = core.reference_angles(theta, phi);
    let e = error_ulps(core, out, th, ph);
    let b = core.bound(iters).ulps;
    assert!(e <= b, "{:?}: theta={theta} phi={phi} iters={iters}: error {e} ulps > bound {b}; out={out:?}", core.config());
    // No wrap: a component whose true value is clearly positive (negative) never comes out negative (positive).
    let r = unit_vector(th, ph);
    for k in 0..3 {
        let margin = b * core.ulp();
        if r[k] > margin {
            assert!(out[k] > 0, "wrapped: component {k} = {} for reference {}", out[k], r[k]);
        }
        if r[k] < -margin {
            assert!(out[k] < 0, "wrapped: component {k} = {} for reference {}", out[k], r[k]);
        }
    }
    // |v| within the bound of 1 (each component within b ulps: the norm within sqrt(3) b).
    let norm = out.iter().map(|&v| core.output_value(v).powi(2)).sum::<f64>().sqrt();
    assert!((norm - 1.0).abs() <= 3f64.sqrt() * b * core.ulp(), "norm {norm} off by more than the bound");
    e
}

#[test]
fn exhaustive_small_width_every_rom_depth_adder_and_iters() {
    for adder in AdderStyle::ALL.iter().copied() {
        for rom in [0, 1, 3, 6] {
            let core = Cordic::new(cfg(6, 6, 3, 8, rom, adder)).unwrap();
            let half = 1i64 << 7;
            let pm = core.phi_max_raw();
            let mut every = Vec::new();
            for iters in rom..=6 {
                let mut stats = ErrorStats::default();
                for theta in -half..half {
                    for phi in -pm..=pm {
                        let e = check(&core, theta, phi, iters);
                        stats.count += 1;
                        stats.max = stats.max.max(e);
                        every.push(CordicInput { theta, phi, iters });
                    }
                }
                assert_eq!(stats.count, 256 * (2 * pm as u64 + 1));
            }
            // The batch API (the lane kernel of this adder style) on every input at once.
            let mut out = Vec::new();
            core.emulate_batch(&every, &mut out);
            for (v, o) in every.iter().zip(&out) {
                assert_eq!(*o, core.emulate(v.theta, v.phi, v.iters), "{adder:?} R={rom}: {v:?}");
            }
        }
    }
}

#[test]
fn accurate_preset_is_faithful_on_hard_cases_and_random_radians() {
    let core = Cordic::preset(Preset::Accurate);
    assert!(core.bound(core.config().iterations).faithful);
    for c in cases::hard_cases(&core) {
        let e = check(&core, c.input.theta, c.input.phi, c.input.iters);
        if c.input.iters == core.config().iterations {
            assert!(e <= 1.0, "{}: {e} ulps", c.name);
        }
    }
    // Radians in, compared at the radian input: within 1 ulp.
    let mut rng = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..200_000 {
        let theta = (next() * 2.0 - 1.0) * std::f64::consts::PI;
        let phi = (next() * 2.0 - 1.0) * std::f64::consts::FRAC_PI_2;
        let (t, p) = (core.theta_to_raw(theta).unwrap(), core.phi_to_raw(phi).unwrap());
        let out = core.eval(t, p, core.config().iterations).unwrap();
        let e = error_ulps(&core, out, theta, phi);
        assert!(e <= 1.0, "theta={theta} phi={phi}: {e} ulps");
    }
}

#[test]
fn paper_preset_error_decreases_with_iterations() {
    let core = Cordic::preset(Preset::Paper);
    let a = core.config().angle_bits;
    let pm = core.phi_max_raw();
    let mut last = f64::INFINITY;
    for &m in &core.config().modes {
        let mut stats = ErrorStats::default();
        for theta in (-(1i64 << (a - 1))..(1i64 << (a - 1))).step_by(3) {
            for phi in (-pm..=pm).step_by(3) {
                stats.add(&core, theta, phi, m);
            }
        }
        assert!(stats.max <= core.bound(m).ulps);
        assert!(stats.max < last, "iters {m}: max error {} not below {last}", stats.max);
        last = stats.max;
    }
}

#[test]
fn rom_path_equals_iteration_path_for_every_rom_depth() {
    for adder in AdderStyle::ALL.iter().copied() {
        for rom in 0..=8 {
            let core = Cordic::new(cfg(8, 8, 2, 9, rom, adder)).unwrap();
            let half = 1i64 << 8;
            let pm = core.phi_max_raw();
            for theta in (-half..half).step_by(5) {
                for phi in (-pm..=pm).step_by(3) {
                    for iters in rom..=8 {
                        assert_eq!(core.emulate(theta, phi, iters), core.emulate_without_rom(theta, phi, iters),
                            "R={rom} {adder}: theta={theta} phi={phi} iters={iters}");
                    }
                }
            }
            let packed = core.rom().packed();
            for (i, e) in core.rom().entries().iter().enumerate() {
                assert_eq!(packed.lookup(i), *e, "packed entry {i}");
            }
            assert!(rom == 0 || packed.bits() < core.rom().bits());
        }
    }
}

#[test]
fn rom_sizes_reproduce_the_papers_table_2() {
    // Table 2 of the paper: "n * 6 * 10 bit" for R = 2..5 is 1.9, 7.7, 30.7, 122.9 Kb.
    let paper_kbits = [1.9, 7.7, 30.7, 122.9];
    for (k, r) in (2..=5).enumerate() {
        let core = Cordic::new(cfg(10, 10, 0, 12, r, AdderStyle::Tree)).unwrap();
        let entries = core.rom().entries().len() as f64;
        let kbits = entries * 6.0 * 10.0 / 1000.0;
        assert!((kbits - paper_kbits[k]).abs() < 0.05, "R={r}: {kbits} Kb vs the paper's {}", paper_kbits[k]);
        assert_eq!(core.rom().address_bits(), 2 * r + 1);
    }
}

#[test]
fn batch_equals_per_vector() {
    for preset in [Preset::Accurate, Preset::Paper] {
        for adder in AdderStyle::ALL.iter().copied() {
            for sr in ShiftRounding::ALL.iter().copied() {
                let mut c = CordicConfig::preset(preset);
                c.adder = adder;
                c.shift_rounding = sr;
                let core = Cordic::new(c).unwrap();
                let mut inputs: Vec<CordicInput> = cases::hard_cases(&core).into_iter().map(|c| c.input).collect();
                let a = core.config().angle_bits;
                let mut s = 12345u64;
                for _ in 0..5000 {
                    s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    let theta = golden::fixed::wrap((s >> 20) as i64, a);
                    let phi = ((s >> 8) as i64 % (2 * core.phi_max_raw() + 1)) - core.phi_max_raw();
                    let iters = (s >> 60) as u32 + core.config().rom_iterations;
                    inputs.push(CordicInput { theta, phi, iters });
                }
                let mut out = Vec::new();
                core.emulate_batch(&inputs, &mut out);
                for (v, o) in inputs.iter().zip(&out) {
                    assert_eq!(*o, core.emulate(v.theta, v.phi, v.iters), "{v:?}");
                }
            }
        }
    }
}

/// A batch whose lanes all take one iteration count (a sweep of one mode) runs only the
/// iterations that count takes, and gives the per-vector results all the same, for counts
/// below R and above N too (clamped as the RTL clamps them).
#[test]
fn batch_of_one_mode_equals_per_vector_at_every_count() {
    for preset in [Preset::Accurate, Preset::Paper] {
        for adder in AdderStyle::ALL.iter().copied() {
            let core = Cordic::new(CordicConfig { adder, ..CordicConfig::preset(preset) }).unwrap();
            let (r, n) = (core.config().rom_iterations, core.config().iterations);
            let angles: Vec<(i64, i64)> = cases::hard_cases(&core).into_iter().map(|c| (c.input.theta, c.input.phi)).collect();
            for iters in r.saturating_sub(1)..=n + 1 {
                let inputs: Vec<CordicInput> = angles.iter().map(|&(theta, phi)| CordicInput { theta, phi, iters }).collect();
                let mut out = Vec::new();
                core.emulate_batch(&inputs, &mut out);
                for (v, o) in inputs.iter().zip(&out) {
                    assert_eq!(*o, core.emulate(v.theta, v.phi, v.iters), "{v:?}");
                }
            }
        }
    }
}

#[test]
fn exact_unit_results_saturate_and_never_wrap() {
    for preset in [Preset::Paper, Preset::Accurate] {
        let core = Cordic::preset(preset);
        let w = core.config().width;
        let max = (1i64 << (w - 1)) - 1;
        let n = core.config().iterations;
        let b = core.bound(n).ulps;
        let a = core.config().angle_bits;
        let pm = core.phi_max_raw();
        // x = 1 at (0, 0); y = 1 at (pi/2, 0); z = 1 at the north pole: all saturate to max.
        for (theta, phi, k) in [(0, 0, 0), (1i64 << (a - 2), 0, 1), (0, pm, 2), (-(1i64 << (a - 1)), pm, 2)] {
            let out = core.emulate(theta, phi, n);
            assert!(out[k] > 0 && out[k] <= max && (max - out[k]) as f64 <= b, "{preset}: {out:?}");
        }
        // -1 is representable: x = -1 at theta = -pi, z = -1 at the south pole.
        for (theta, phi, k) in [(-(1i64 << (a - 1)), 0, 0), (0, -pm, 2)] {
            let out = core.emulate(theta, phi, n);
            assert!(out[k] < 0 && (out[k] + max + 1) as f64 <= b, "{preset}: {out:?}");
        }
    }
}

#[test]
fn printed_eq5_fails_and_corrected_eq5_preserves_the_norm() {
    let mut worst = [0.0f64; 2];
    let mut s = 99u64;
    for _ in 0..2000 {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let theta = ((s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * std::f64::consts::PI;
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let phi = ((s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * std::f64::consts::FRAC_PI_2;
        let r = unit_vector(theta, phi);
        for (k, eq) in [Eq5::Printed, Eq5::Corrected].into_iter().enumerate() {
            let v = float_cordic(theta, phi, 16, eq);
            for j in 0..3 {
                worst[k] = worst[k].max((v[j] - r[j]).abs());
            }
        }
    }
    assert!(worst[0] > 0.1, "printed Eq. 5 error only {}", worst[0]);
    assert!(worst[1] < 1e-4, "corrected Eq. 5 error {}", worst[1]);
}

#[test]
fn configuration_errors_name_the_parameter() {
    let bad = |c: CordicConfig| Cordic::new(c).unwrap_err().param;
    assert_eq!(bad(cfg(8, 5, 2, 10, 6, AdderStyle::Tree)), "rom-iterations");
    assert_eq!(bad(cfg(3, 5, 2, 10, 0, AdderStyle::Tree)), "width");
    assert_eq!(bad(cfg(8, 0, 2, 10, 0, AdderStyle::Tree)), "iterations");
    assert_eq!(bad(cfg(8, 12, 2, 10, 10, AdderStyle::Tree)), "rom-iterations"); // 2^21 entries
    let mut c = cfg(8, 12, 2, 10, 10, AdderStyle::Tree);
    c.force_large_rom = true;
    assert!(Cordic::new(c).is_ok());
    let mut c = cfg(8, 6, 2, 10, 2, AdderStyle::Tree);
    c.modes = vec![1, 6];
    assert_eq!(bad(c), "modes");
    assert_eq!(bad(cfg(30, 20, 40, 10, 0, AdderStyle::Tree)), "guard-bits");
    let p = CordicParams { rotation: RotationParams { width: Some(8), rounding: Some(Rounding::Truncate), ..Default::default() }, ..Default::default() };
    assert_eq!(p.resolve().unwrap_err().param, "rounding");
    let p = CordicParams { rotation: RotationParams { iterations: Some(5), ..Default::default() }, ..Default::default() };
    assert_eq!(p.resolve().unwrap_err().param, "width");
    let core = Cordic::preset(Preset::Paper);
    assert_eq!(core.eval(0, 0, 4).unwrap_err().field, "iters");
    // The paper preset folds an elevation beyond +-pi/2: any A-bit word and any finite radian
    // angle is an input; the same core unchecked refuses them, naming phi.
    let pm = core.phi_max_raw();
    assert!(core.eval(0, pm + 1, 10).is_ok());
    assert_eq!(core.eval(0, 2 * pm, 10).unwrap_err().field, "phi");
    assert_eq!(core.phi_to_raw(2.0).unwrap(), core.theta_to_raw(2.0).unwrap());
    let mut c = core.config().clone();
    c.phi_range = PhiRange::Unchecked;
    let unchecked = Cordic::new(c).unwrap();
    assert_eq!(unchecked.eval(0, pm + 1, 10).unwrap_err().field, "phi");
    assert_eq!(unchecked.phi_to_raw(2.0).unwrap_err().field, "phi");
    assert!(unchecked.eval(0, pm, 10).is_ok());
    assert_eq!(core.theta_to_raw(f64::NAN).unwrap_err().field, "theta");
}

#[test]
fn width_only_derives_a_faithful_core() {
    for w in [4, 8, 12, 16, 20, 24] {
        let (c, derived) = CordicParams { rotation: RotationParams { width: Some(w), ..Default::default() }, ..Default::default() }.resolve().unwrap();
        let core = Cordic::new(c).unwrap();
        assert!(core.bound(core.config().iterations).faithful, "W={w}");
        assert!(derived.iter().any(|d| d.param == "iterations"));
        // One fewer iteration is no longer faithful: N is minimal.
        let mut fewer = core.config().clone();
        fewer.iterations -= 1;
        fewer.modes = vec![fewer.iterations];
        if let Ok(f) = Cordic::new(fewer) {
            assert!(!f.bound(f.config().iterations).faithful, "W={w}: N-1 is faithful too");
        }
    }
}

/// Raw angles aimed at the hard cases: exact -pi, +-pi/2 and their neighbours, 0, the poles.
fn theta_strategy(a: u32) -> impl Strategy<Value = i64> {
    let pi = 1i64 << (a - 1);
    let h = pi / 2;
    prop_oneof![
        Just(-pi),
        Just(pi - 1),
        (-3i64..=3).prop_map(move |d| h + d),
        (-3i64..=3).prop_map(move |d| -h + d),
        (-3i64..=3),
        (-pi..pi),
    ]
}

/// Elevations aimed at the poles and zero; with range handling also just past the poles and
/// at the ends of the A-bit word.
fn phi_strategy(a: u32, range: PhiRange) -> BoxedStrategy<i64> {
    let (pm, half) = (1i64 << (a - 2), 1i64 << (a - 1));
    let legal = prop_oneof![Just(pm), Just(-pm), (0i64..4).prop_map(move |d| pm - d), (0i64..4).prop_map(move |d| d - pm), (-2i64..=2), (-pm..=pm)];
    if range.has_err() {
        prop_oneof![3 => legal, 1 => (1i64..4).prop_map(move |d| pm + d), 1 => (1i64..4).prop_map(move |d| -pm - d), 1 => (0i64..3).prop_map(move |d| half - 1 - d), 1 => (0i64..3).prop_map(move |d| d - half), 1 => -half..half].boxed()
    } else {
        legal.boxed()
    }
}

fn config_strategy() -> impl Strategy<Value = CordicConfig> {
    (4u32..=24, 0u32..=6, 0u32..=4, 0u32..=4, 0usize..3, 0usize..3, 0usize..2, 0usize..3).prop_flat_map(
        |(w, extra_n, g, extra_a, adder, rounding, sr, range)| {
            let n = (w + extra_n).min(28);
            (0u32..=n.min(5)).prop_map(move |rom| CordicConfig {
                width: w,
                iterations: n,
                guard_bits: g + 2,
                angle_bits: (w + extra_a).min(30),
                angle_guard_bits: 4,
                rom_iterations: rom,
                adder: AdderStyle::ALL[adder],
                rounding: Rounding::ALL[rounding],
                shift_rounding: ShiftRounding::ALL[sr],
                phi_range: PhiRange::ALL[range],
                modes: vec![n],
                force_large_rom: false,
            })
        },
    )
}

fn case_strategy() -> impl Strategy<Value = (CordicConfig, Vec<(i64, i64)>)> {
    config_strategy().prop_flat_map(|c| {
        let (a, range) = (c.angle_bits, c.phi_range);
        (Just(c), proptest::collection::vec((theta_strategy(a), phi_strategy(a, range)), 100))
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn error_within_bound_at_hard_cases((c, angles) in case_strategy()) {
        let core = Cordic::new(c).unwrap();
        let (r, n) = (core.config().rom_iterations, core.config().iterations);
        for (theta, phi) in angles {
            for iters in r..=n {
                check(&core, theta, phi, iters);
            }
            prop_assert_eq!(core.emulate(theta, phi, n), core.emulate_without_rom(theta, phi, n));
        }
    }

    /// The batch API (a lane kernel where the words fit 31 bits, padded remainders) equals the
    /// per-vector model on the hard-case-aimed angles at every runtime iteration count.
    #[test]
    fn batch_equals_per_vector_at_hard_cases((c, angles) in case_strategy(), cut in 0usize..40) {
        let core = Cordic::new(c).unwrap();
        let (r, n) = (core.config().rom_iterations, core.config().iterations);
        let inputs: Vec<CordicInput> = angles.iter().flat_map(|&(theta, phi)| (r..=n).map(move |iters| CordicInput { theta, phi, iters })).collect();
        let inputs = &inputs[..inputs.len().saturating_sub(cut)];
        let mut out = Vec::new();
        core.emulate_batch(inputs, &mut out);
        prop_assert_eq!(out.len(), inputs.len());
        for (v, o) in inputs.iter().zip(&out) {
            prop_assert_eq!(*o, core.emulate(v.theta, v.phi, v.iters), "{:?}", v);
        }
    }
}

/// Far from [-pi, pi] a radian azimuth is reduced exactly: the binary angle is the one nearest
/// the exact input, checked against libm's sin and cos (which reduce exactly) and by the
/// accurate preset's "within 1 ulp at the radian input" claim, at magnitudes up to f64::MAX.
#[test]
fn large_radian_azimuths_are_reduced_exactly() {
    use golden::cordic::reduce::binary_angle;
    let core = Cordic::preset(Preset::Accurate);
    let a = core.config().angle_bits;
    let full = (1u64 << a) as f64;
    let mut thetas = vec![4.0, -4.0, 1e6, 1e12, -1e12, 1e15, 1e16, 1e22, 1e100, 1e300, -1e300, f64::MAX, -f64::MAX];
    thetas.extend((0..60).map(|k| 1.37f64.powi(k * 12) * if k % 2 == 0 { 1.0 } else { -1.0 }));
    let mut checked = 0;
    for &theta in &thetas {
        if theta.abs() <= std::f64::consts::PI {
            continue;
        }
        // The angle libm sees, in binary-angle steps (libm's error is far below a step).
        let steps = theta.sin().atan2(theta.cos()) / (2.0 * std::f64::consts::PI) * full;
        let frac = steps - steps.floor();
        if (frac - 0.5).abs() < 1e-3 {
            continue; // too close to a tie for the f64 check
        }
        let want = (steps.round().rem_euclid(full)) as u64;
        assert_eq!(binary_angle(theta, a), want, "theta = {theta:e}");
        // Sign symmetry: -theta is the negated angle modulo 2^A.
        assert_eq!(binary_angle(-theta, a), want.wrapping_neg() & ((1u64 << a) - 1), "-theta = {:e}", -theta);
        for phi in [0.0, 0.7, -1.2] {
            let (t, p) = (core.theta_to_raw(theta).unwrap(), core.phi_to_raw(phi).unwrap());
            let out = core.eval(t, p, core.config().iterations).unwrap();
            let e = error_ulps(&core, out, theta, phi);
            assert!(e <= 1.0, "theta={theta:e} phi={phi}: {e} ulps");
        }
        checked += 1;
    }
    assert!(checked > 60, "{checked} magnitudes checked");
    // Within [-pi, pi] the direct conversion is kept, and it agrees with the exact reduction
    // away from ties.
    for k in 0..2000 {
        let theta = -3.14 + k as f64 * 0.00314;
        let steps = theta / (2.0 * std::f64::consts::PI) * full;
        if (steps - steps.floor() - 0.5).abs() < 1e-6 {
            continue;
        }
        let raw = core.theta_to_raw(theta).unwrap();
        assert_eq!(raw.rem_euclid(1 << a) as u64, binary_angle(theta, a), "theta = {theta}");
    }
}

/// A width and N with no faithful core: the guard and angle bits that minimise the bound at N
/// are derived and the result says it is not faithful (it used to be refused until every
/// parameter was given).
#[test]
fn no_faithful_core_at_the_given_n_derives_the_least_error() {
    let (cfg, derived) = CordicParams { rotation: RotationParams { width: Some(7), iterations: Some(8), ..Default::default() }, ..Default::default() }.resolve().unwrap();
    assert_eq!((cfg.width, cfg.iterations), (7, 8));
    let core = Cordic::new(cfg.clone()).unwrap();
    let b = core.bound(8);
    assert!(!b.faithful && b.ulps > 1.0);
    let names: Vec<&str> = derived.iter().map(|d| d.param).collect();
    assert_eq!(names, ["guard-bits", "angle-bits", "angle-guard-bits"]);
    assert!(derived.iter().all(|d| d.why.contains("NOT faithful")));
    // Within a few hundredths of an ulp of the most bits the search allows.
    let most = CordicConfig { guard_bits: 20, angle_bits: 32, angle_guard_bits: 10, ..cfg.clone() };
    let b_most = Cordic::new(most).unwrap().bound(8).ulps;
    assert!(b.ulps <= b_most + 0.03, "{} against {b_most}", b.ulps);
    // Without N there is nothing to trade: still an error naming the parameter.
    assert!(CordicParams { rotation: RotationParams { width: Some(7), rounding: Some(Rounding::Truncate), ..Default::default() }, ..Default::default() }.resolve().is_err());
}

/// An out-of-range elevation, folded, gives the bit-exact result of the folded in-range words
/// (the same point of the sphere, so within the bound of the reference at the raw angles);
/// clamped, the result at the pole; the err flag is high exactly for such words. Every input
/// of a small core, at every iteration count.
#[test]
fn out_of_range_elevations_fold_or_clamp_exhaustively() {
    for range in [PhiRange::Fold, PhiRange::Clamp] {
        let mut c = cfg(8, 8, 3, 8, 2, AdderStyle::Redundant);
        c.modes = vec![2, 5, 8];
        c.phi_range = range;
        let core = Cordic::new(c).unwrap();
        let (half, pm) = (1i64 << 7, core.phi_max_raw());
        let mut out_of_range = 0;
        for iters in [2, 5, 8] {
            for theta in -half..half {
                for phi in -half..half {
                    let (t, p, err) = core.range_input(theta, phi);
                    assert_eq!(err, phi > pm || phi < -pm);
                    assert!((-pm..=pm).contains(&p));
                    let out = core.emulate(theta, phi, iters);
                    assert_eq!(out, core.emulate(t, p, iters), "{range}: ({theta}, {phi})");
                    if !err {
                        assert_eq!((t, p), (theta, phi));
                        continue;
                    }
                    out_of_range += 1;
                    match range {
                        PhiRange::Fold => {
                            // Within the bound of the reference at the raw (unfolded) angles.
                            let r = (core.raw_to_radians(theta), core.raw_to_radians(phi));
                            let e = error_ulps(&core, out, r.0, r.1);
                            assert!(e <= core.bound(iters).ulps, "fold ({theta}, {phi}) iters={iters}: {e} ulps");
                        }
                        _ => assert_eq!((t, p), (theta, pm * phi.signum())),
                    }
                }
            }
        }
        assert_eq!(out_of_range, 3 * 256 * (256 - 2 * pm as usize - 1));
    }
}

#[test]
fn the_datapath_hash_ignores_the_range_handling_only() {
    use golden::cordic::{CordicConfig, PhiRange, Preset};
    let paper = CordicConfig::preset(Preset::Paper);
    let with = |r: PhiRange| CordicConfig { phi_range: r, ..paper.clone() };
    let hashes: Vec<String> = PhiRange::ALL.iter().map(|&r| with(r).datapath_hash()).collect();
    assert!(hashes.windows(2).all(|w| w[0] == w[1]), "{hashes:?}");
    // The configurations themselves differ, and so does another datapath.
    assert_ne!(with(PhiRange::Fold).hash(), with(PhiRange::Unchecked).hash());
    assert_ne!(CordicConfig { width: paper.width + 1, ..paper.clone() }.datapath_hash(), paper.datapath_hash());
    assert_eq!(with(PhiRange::Unchecked).datapath_hash(), with(PhiRange::Unchecked).hash());
}
