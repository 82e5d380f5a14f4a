//! The vector interpolator's golden model: polar conversion within its stated bound, the
//! named hard cases (seam, poles, antipodes, identical endpoints, n = 1, the longest span),
//! and proptest over endpoints aimed at them: no NaN, no wrap, every output within the CORDIC
//! bound of unit length and of the exact polar path.

use golden::cordic::AnglePorts;
use glam::DVec3;
use golden::cordic::{CordicConfig, Preset};
use golden::interp::reference::{angle_between, from_polar, polar_path, slerp};
use golden::interp::{Interp, InterpConfig, Polar};
use proptest::prelude::*;

fn interp(p: Preset) -> Interp {
    Interp::new(InterpConfig::for_cordic(CordicConfig::preset(p), 12)).unwrap()
}

fn dir(v: [i64; 3], it: &Interp) -> DVec3 {
    let c = it.cordic();
    DVec3::new(c.output_value(v[0]), c.output_value(v[1]), c.output_value(v[2]))
}

/// Check a span: step 0 is the CORDIC of a's angles, every output is unit within the CORDIC
/// bound, and within the DDA + CORDIC bound of the exact polar path.
fn check_span(it: &Interp, a: Polar, b: Polar, steps: u32) -> Vec<DVec3> {
    let c = it.cordic();
    let n = c.config().iterations;
    let span = it.setup(a, b, steps).unwrap();
    let out = it.emulate_span(&span, n);
    assert_eq!(out.len(), steps as usize);
    assert_eq!(out[0], c.emulate(span.theta0, span.phi0, n));
    let comp = c.bound(n).ulps * c.ulp();
    // The endpoints after the pole rule, in radians.
    let (ta, tb) = match (a.azimuth_defined, b.azimuth_defined) {
        (true, true) => (a.theta, b.theta),
        (false, true) => (b.theta, b.theta),
        (true, false) => (a.theta, a.theta),
        (false, false) => (0, 0),
    };
    let (ta, tb, pa, pb) = (c.raw_to_radians(ta), c.raw_to_radians(tb), c.raw_to_radians(a.phi), c.raw_to_radians(b.phi));
    let dda = std::f64::consts::SQRT_2 * it.drift_bound_steps(steps) * c.angle_step();
    let mut dirs = Vec::new();
    for (k, v) in out.iter().enumerate() {
        let d = dir(*v, it);
        assert!(d.is_finite());
        assert!((d.length() - 1.0).abs() <= 3f64.sqrt() * comp, "step {k}: |v| = {}", d.length());
        let t = if steps == 1 { 0.0 } else { k as f64 / (steps - 1) as f64 };
        let p = polar_path(ta, pa, tb, pb, t);
        let e = (d - p).length();
        assert!(e <= 3f64.sqrt() * comp + dda, "step {k} of {steps}: {e} from the polar path (bound {})", 3f64.sqrt() * comp + dda);
        dirs.push(d);
    }
    dirs
}

#[test]
fn polar_conversion_is_within_its_bound_and_rejects_bad_normals() {
    // The presets, the smallest width and a wide one (whose z times gain needs 128 bits).
    for it in polar_cores() {
        let c = it.cordic();
        let bound = it.polar_bound();
        let mut named: Vec<[f64; 3]> = vec![
            [1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0],
            [-1.0, 1e-9, 0.0], [-1.0, -1e-9, 0.0], [1e-9, 0.0, 1.0], [-1e-9, 1e-9, -1.0], [1.0, 1.0, 1.0], [-1.0, -1.0, -1.0],
            [3.0, 4.0, 0.0], [0.0, 0.0, 7.0],
        ];
        let mut s = 11u64;
        for _ in 0..50_000 {
            let mut r = || {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
            };
            named.push([r(), r(), r()]);
        }
        for n in named {
            let v = DVec3::from_array(n);
            if v.length() < 1e-6 {
                continue;
            }
            let pol = it.to_polar(n).unwrap();
            assert!(pol.phi.abs() <= c.phi_max_raw());
            let back = from_polar(c.raw_to_radians(pol.theta), c.raw_to_radians(pol.phi));
            let e = angle_between(back, v.normalize());
            assert!(e <= bound, "W = {}: {n:?}: direction error {e} > bound {bound}", c.config().width);
        }
        assert!(!it.to_polar([0.0, 0.0, 1.0]).unwrap().azimuth_defined);
        assert!(it.to_polar([0.0, 1e-3, 1.0]).unwrap().azimuth_defined);
        for bad in [[0.0, 0.0, 0.0], [f64::NAN, 0.0, 1.0], [f64::INFINITY, 0.0, 0.0]] {
            assert_eq!(it.to_polar(bad).unwrap_err().field, "normal");
        }
    }
}

#[test]
fn seam_span_goes_the_short_way_round() {
    let it = interp(Preset::Paper);
    let c = it.cordic();
    let d = |deg: f64| deg.to_radians();
    let a = it.to_polar(from_polar(d(178.0), d(10.0)).to_array()).unwrap();
    let b = it.to_polar(from_polar(d(-178.0), d(20.0)).to_array()).unwrap();
    let span = it.setup(a, b, 9).unwrap();
    assert!(span.dtheta > 0, "the short way from 178 to -178 degrees increases theta");
    for k in 0..9 {
        let (t, _) = it.step_angles(&span, k);
        let deg = c.raw_to_radians(t).to_degrees();
        assert!(deg.abs() >= 177.0, "step {k} at {deg} degrees: went the long way");
    }
    let dirs = check_span(&it, a, b, 9);
    for w in dirs.windows(2) {
        assert!(angle_between(w[0], w[1]) < d(2.0), "a jump between steps: went the long way");
    }
}

#[test]
fn pole_endpoint_takes_the_other_azimuth() {
    let it = interp(Preset::Accurate);
    let north = it.to_polar([0.0, 0.0, 1.0]).unwrap();
    let b = it.to_polar(from_polar(0.7, 0.1).to_array()).unwrap();
    for (x, y) in [(north, b), (b, north)] {
        let span = it.setup(x, y, 17).unwrap();
        assert_eq!(span.dtheta, 0);
        assert_eq!(span.theta0, b.theta);
        let dirs = check_span(&it, x, y, 17);
        // A meridian: every step has the azimuth of b.
        for d in &dirs[..16] {
            if d.x.hypot(d.y) > 1e-3 {
                assert!((d.y.atan2(d.x) - 0.7).abs() < 1e-3, "{d:?}");
            }
        }
    }
    // Both at poles: azimuth 0, a meridian through the equator.
    let south = it.to_polar([0.0, 0.0, -1.0]).unwrap();
    let span = it.setup(north, south, 5).unwrap();
    assert_eq!((span.theta0, span.dtheta), (0, 0));
    check_span(&it, north, south, 5);
}

#[test]
fn near_pole_endpoints_on_opposite_sides_stay_near_the_pole() {
    let it = interp(Preset::Accurate);
    let a = it.to_polar([0.01, 0.0, 1.0]).unwrap();
    let b = it.to_polar([-0.01, 1e-6, 1.0]).unwrap();
    let dirs = check_span(&it, a, b, 33);
    for d in dirs {
        assert!(d.z > 0.9999 * 0.99995, "left the pole: {d:?}");
    }
}

#[test]
fn antipodal_identical_single_step_and_longest_spans() {
    for p in [Preset::Paper, Preset::Accurate] {
        let it = interp(p);
        let c = it.cordic();
        let n = c.config().iterations;
        // Antipodal on the equator: the azimuth difference is exactly pi and goes the negative way.
        let a = it.to_polar([1.0, 0.0, 0.0]).unwrap();
        let b = it.to_polar([-1.0, 0.0, 0.0]).unwrap();
        let span = it.setup(a, b, 65).unwrap();
        assert!(span.dtheta < 0);
        check_span(&it, a, b, 65);
        // Antipodal off the equator.
        let a = it.to_polar([0.3, 0.4, 0.5]).unwrap();
        let b = it.to_polar([-0.3, -0.4, -0.5]).unwrap();
        check_span(&it, a, b, 100);
        // Identical endpoints: every step is the same vector.
        let span = it.setup(a, a, 40).unwrap();
        let out = it.emulate_span(&span, n);
        assert!(out.iter().all(|v| *v == out[0]));
        // One step: the start.
        let span = it.setup(a, b, 1).unwrap();
        assert_eq!(it.emulate_span(&span, n), vec![c.emulate(a.theta, a.phi, n)]);
        // The longest span: no drift past the bound at the far end.
        let b = it.to_polar([-0.9, 0.1, -0.2]).unwrap();
        let steps = it.max_steps();
        let span = it.setup(a, b, steps).unwrap();
        let (t, ph) = it.step_angles(&span, steps - 1);
        let drift = it.drift_bound_steps(steps);
        let dt = golden::fixed::wrap(t - b.theta, c.config().angle_bits).abs() as f64;
        assert!(dt <= drift && (ph - b.phi).abs() as f64 <= drift, "drift {dt} / {} steps > {drift}", (ph - b.phi).abs());
        check_span(&it, a, b, steps);
        assert!(it.setup(a, b, 0).is_err() && it.setup(a, b, steps + 1).is_err());
    }
}

#[test]
fn small_gamma_paths_stay_close_to_slerp() {
    // The paper's Fig. 14 point: below 30 degrees between the normals, the polar path is
    // close to the great circle. Measured here at 30 degrees, away from the poles.
    let it = interp(Preset::Accurate);
    let c = it.cordic();
    let n = c.config().iterations;
    let va = from_polar(0.2, 0.3);
    let vb = from_polar(0.2 + 0.5236 / 0.3f64.cos(), 0.3);
    let (a, b) = (it.to_polar(va.to_array()).unwrap(), it.to_polar(vb.to_array()).unwrap());
    let span = it.setup(a, b, 11).unwrap();
    let out = it.emulate_span(&span, n);
    let g = angle_between(va, vb);
    assert!((g - 0.5236).abs() < 0.01);
    // Along a latitude circle the polar path bows away from the great circle by about
    // (d theta)^2 / 8 sin(phi) cos(phi) at the middle: 0.0124 rad here.
    let dtheta = 0.5236 / 0.3f64.cos();
    let sagitta = dtheta * dtheta / 8.0 * 0.3f64.sin() * 0.3f64.cos();
    let tol = 3f64.sqrt() * c.bound(n).ulps * c.ulp() + 2.0 * c.angle_step();
    let (ta, pa, tb, pb) = (c.raw_to_radians(a.theta), c.raw_to_radians(a.phi), c.raw_to_radians(b.theta), c.raw_to_radians(b.phi));
    let mut worst = 0.0f64;
    for (k, v) in out.iter().enumerate() {
        let t = k as f64 / 10.0;
        let dev = angle_between(dir(*v, &it), slerp(va, vb, t));
        let ref_dev = angle_between(polar_path(ta, pa, tb, pb, t), slerp(va, vb, t));
        assert!(dev <= ref_dev + tol, "step {k}: {dev} rad from slerp, the f64 polar path {ref_dev}");
        worst = worst.max(ref_dev);
    }
    assert!(worst <= 1.1 * sagitta && worst >= 0.8 * sagitta, "polar path deviation {worst}, expected about {sagitta}");
    assert!(worst < 1f64.to_radians(), "below 30 degrees the deviation stays under a degree");
}

fn polar_strategy() -> impl Strategy<Value = [f64; 3]> {
    let unit = (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0).prop_filter("direction", |(x, y, z)| x * x + y * y + z * z > 1e-4);
    prop_oneof![
        unit.prop_map(|(x, y, z)| [x, y, z]),
        // Near the seam (x < 0, y about 0), near the poles, on the axes.
        (-1.0f64..-0.1, -1e-3f64..1e-3, -1.0f64..1.0).prop_map(|(x, y, z)| [x, y, z]),
        (-1e-3f64..1e-3, -1e-3f64..1e-3, prop_oneof![Just(1.0), Just(-1.0)]).prop_map(|(x, y, z)| [x, y, z]),
        prop_oneof![Just([1.0, 0.0, 0.0]), Just([-1.0, 0.0, 0.0]), Just([0.0, 0.0, 1.0]), Just([0.0, 0.0, -1.0]), Just([0.0, -1.0, 0.0])],
    ]
}

/// Widths whose words fit the i32 lanes (W = 4, the presets) and one that does not (W = 28,
/// the scalar path), with every adder style's guard bits.
fn polar_cores() -> Vec<Interp> {
    let mut v = vec![interp(Preset::Paper), interp(Preset::Accurate)];
    for w in [4, 28] {
        let (cfg, _) = golden::cordic::CordicParams { rotation: golden::cordic::RotationParams { width: Some(w), ..Default::default() }, ..Default::default() }.resolve().unwrap();
        v.push(Interp::new(InterpConfig::for_cordic(cfg, 12)).unwrap());
    }
    v
}

#[test]
fn polar_batch_equals_one_at_a_time_at_named_cases() {
    let mut normals: Vec<[f64; 3]> = vec![[0.0; 3], [f64::NAN, 0.0, 1.0], [f64::INFINITY, 0.0, 0.0], [1e-300, 0.0, 0.0], [1e300, 1e300, 1e300], [f64::MAX, f64::MAX, 0.0]];
    for s in [1.0, -1.0] {
        normals.extend([[s, 0.0, 0.0], [0.0, s, 0.0], [0.0, 0.0, s], [s, 1e-9, 0.0], [s, -1e-9, 0.5], [1e-9, 1e-9, s], [-0.6, s * 1e-12, 0.8]]);
    }
    for k in 0..1000 {
        let t = k as f64 * 0.0137;
        normals.push([t.cos() * (t * 0.7).cos(), t.sin() * (t * 0.7).cos(), (t * 0.7).sin()]);
    }
    for it in polar_cores() {
        for len in [normals.len(), 1, 7, 8, 9] {
            let mut out = Vec::new();
            it.to_polar_batch(&normals[..len], &mut out);
            assert_eq!(out.len(), len);
            for (n, o) in normals.iter().zip(&out) {
                assert_eq!(*o, it.to_polar(*n).ok(), "{n:?} at W = {}", it.cordic().config().width);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn polar_batch_equals_one_at_a_time(normals in proptest::collection::vec(polar_strategy(), 1..40)) {
        for it in polar_cores() {
            let mut out = Vec::new();
            it.to_polar_batch(&normals, &mut out);
            for (n, o) in normals.iter().zip(&out) {
                prop_assert_eq!(*o, it.to_polar(*n).ok(), "{:?}", n);
            }
        }
    }

    #[test]
    fn spans_are_unit_and_follow_the_polar_path(a in polar_strategy(), b in polar_strategy(), steps in prop_oneof![Just(1u32), Just(2u32), 3u32..64, Just(4095u32)], antipode: bool, paper: bool) {
        let it = interp(if paper { Preset::Paper } else { Preset::Accurate });
        let b = if antipode { [-a[0], -a[1], -a[2]] } else { b };
        let (pa, pb) = (it.to_polar(a).unwrap(), it.to_polar(b).unwrap());
        check_span(&it, pa, pb, steps);
    }
}

#[test]
fn teapot_gamma_statistics_match_the_papers_fig_14() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/teapot.obj");
    let mesh = golden::mesh::Mesh::load_obj(&path).unwrap();
    let it = interp(Preset::Accurate);
    let n = it.cordic().config().iterations;
    let rep = golden::render::normal_angles::gamma_report(&it, &mesh, 16, n, 5.0, golden::scene::PoleAxis::View).unwrap();
    assert_eq!(rep.edges + rep.skipped, mesh.edges().len() as u64);
    let total: u64 = rep.bins.iter().map(|b| b.edges).sum();
    assert_eq!(total, rep.edges);
    assert!((rep.bins.last().unwrap().cumulative - 1.0).abs() < 1e-9);
    // The paper: over 90% of gamma below 30 degrees on its teapot.
    assert!(rep.below_30_deg > 0.9, "{}", rep.below_30_deg);
    // The CORDIC interpolator follows the exact polar path: per bin, its largest deviation
    // from slerp is the f64 polar path's within the CORDIC's error (converted to degrees).
    let c = it.cordic();
    let tol = ((3f64.sqrt() * c.bound(n).ulps * c.ulp()) + 2.0 * c.angle_step()).to_degrees();
    for b in &rep.bins {
        assert!((b.cordic_max_deg - b.polar_max_deg).abs() <= tol, "{b:?}");
    }
    // The poles on another axis of the mesh: the same edges and angles between normals (a
    // relabelling is a rotation; a gamma at a bin edge may round into the next bin), and the
    // CORDIC still follows that axis's polar path.
    for axis in [golden::scene::PoleAxis::X, golden::scene::PoleAxis::Y] {
        let other = golden::render::normal_angles::gamma_report(&it, &mesh, 16, n, 5.0, axis).unwrap();
        assert_eq!((other.edges, other.skipped, other.pole_axis), (rep.edges, rep.skipped, axis));
        assert!((other.below_30_deg - rep.below_30_deg).abs() <= 2.0 / rep.edges as f64);
        for b in &other.bins {
            assert!((b.cordic_max_deg - b.polar_max_deg).abs() <= tol, "{axis:?}: {b:?}");
        }
    }
}
