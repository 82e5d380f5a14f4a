//! Golden vectors of a vector interpolator: named hard spans (the seam, the poles, antipodes,
//! identical endpoints, one step, the longest span) then seeded random spans; one line per
//! output vector, the span's inputs repeated on each of its steps.

use super::{Layout, VectorFile};
use anyhow::Result;
use golden::interp::{reference::from_polar, Interp, Span};
use rand::{Rng, SeedableRng};

/// The field layout.
pub fn layout(it: &Interp) -> Layout {
    let c = &it.config().cordic;
    let (a, s) = (c.angle_bits, it.config().step_bits);
    let w = c.width;
    let f = |n: &str, b: u32| (n.to_string(), b);
    Layout {
        fields: vec![
            f("theta0", a), f("phi0", a), f("dtheta", it.dtheta_bits()), f("dphi", it.dphi_bits()), f("steps", s),
            f("iters", it.cordic().iters_bits()), f("k", s), f("x", w), f("y", w), f("z", w),
        ],
    }
}

/// Which fields are signed.
pub const SIGNED: [bool; 10] = [true, true, true, true, false, false, false, true, true, true];

/// The named hard spans, at N and at R iterations.
pub fn hard_spans(it: &Interp) -> Result<Vec<(String, Span, u32)>> {
    let d = |deg: f64| deg.to_radians();
    let p = |v: [f64; 3]| it.to_polar(v);
    let pv = |t: f64, ph: f64| it.to_polar(from_polar(t, ph).to_array());
    let cases: Vec<(&str, golden::interp::Polar, golden::interp::Polar, u32)> = vec![
        ("seam", pv(d(178.0), d(10.0))?, pv(d(-178.0), d(20.0))?, 9),
        ("seam-reverse", pv(d(-179.0), d(-5.0))?, pv(d(179.0), d(5.0))?, 17),
        ("from-north-pole", p([0.0, 0.0, 1.0])?, pv(0.7, 0.1)?, 17),
        ("to-south-pole", pv(-2.0, 0.3)?, p([0.0, 0.0, -1.0])?, 17),
        ("pole-to-pole", p([0.0, 0.0, 1.0])?, p([0.0, 0.0, -1.0])?, 5),
        ("near-pole-opposite", p([0.01, 0.0, 1.0])?, p([-0.01, 1e-6, 1.0])?, 33),
        ("antipodal-equator", p([1.0, 0.0, 0.0])?, p([-1.0, 0.0, 0.0])?, 65),
        ("antipodal", p([0.3, 0.4, 0.5])?, p([-0.3, -0.4, -0.5])?, 100),
        ("identical", pv(0.4, -0.6)?, pv(0.4, -0.6)?, 40),
        ("one-step", pv(1.0, 0.2)?, pv(-1.0, 0.5)?, 1),
        ("longest", p([0.3, 0.4, 0.5])?, p([-0.9, 0.1, -0.2])?, it.max_steps()),
    ];
    let c = &it.config().cordic;
    let mut out = Vec::new();
    for (name, a, b, n) in cases {
        let span = it.setup(a, b, n.min(it.max_steps()))?;
        out.push((format!("{name},iters={}", c.iterations), span, c.iterations));
        out.push((format!("{name},iters={}", c.rom_iterations), span, c.rom_iterations));
    }
    Ok(out)
}

/// Hard spans, then `count` random spans (random endpoints, 1 to 64 steps, now and then a
/// long one; random iters in R..=N).
pub fn spans(it: &Interp, count: u64, seed: u64) -> Result<Vec<(Span, u32)>> {
    let mut v: Vec<(Span, u32)> = hard_spans(it)?.into_iter().map(|(_, s, i)| (s, i)).collect();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let c = &it.config().cordic;
    let target = v.len() + count as usize;
    while v.len() < target {
        let mut unit = || loop {
            let p = [rng.random_range(-1.0..1.0f64), rng.random_range(-1.0..1.0f64), rng.random_range(-1.0..1.0f64)];
            if p.iter().map(|x| x * x).sum::<f64>() > 1e-4 {
                break p;
            }
        };
        let (a, b) = (unit(), unit());
        let steps = if rng.random_range(0..50) == 0 { rng.random_range(1..=it.max_steps().min(2000)) } else { rng.random_range(1..=it.max_steps().min(64)) };
        let iters = rng.random_range(c.rom_iterations..=c.iterations);
        v.push((it.setup(it.to_polar(a)?, it.to_polar(b)?, steps)?, iters));
    }
    Ok(v)
}

/// Keep shard k of m (1-based) of the spans.
pub fn shard_spans(v: Vec<(Span, u32)>, shard: Option<(u64, u64)>) -> Vec<(Span, u32)> {
    super::cordic::shard(v, shard)
}

/// The lines of some spans, expected outputs from the golden model.
pub fn file(it: &Interp, spans: &[(Span, u32)], seed: u64) -> VectorFile {
    let mut vectors = Vec::new();
    for (s, iters) in spans {
        for (k, o) in it.emulate_span(s, *iters).iter().enumerate() {
            vectors.push(vec![s.theta0, s.phi0, s.dtheta, s.dphi, s.steps as i64, *iters as i64, k as i64, o[0], o[1], o[2]]);
        }
    }
    VectorFile { core: "vinterp".into(), config_hash: it.config().hash(), seed, layout: layout(it), vectors }
}
