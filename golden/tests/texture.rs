//! The texture filter against independent derivations of its two descriptions, its f64
//! reference within the stated bounds, the MAC reductions' counters and exactness, the mip
//! chain, addressing and LOD, and the real textures of the repository's data/ folder.

use std::path::PathBuf;

use golden::texture::cases::{hard_beats, hard_quads};
use golden::texture::stats::{plane_footprints, random_footprints, reduction_row, uniform_weight_cdf, PlaneView};
use golden::texture::{Arith, Filter, FilterConfig, FilterCounters, FilterUnit, Footprint, Lod, Quad, Sampler, Texture, TexturePreset, Wrap};
use proptest::prelude::*;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../data").join(name)
}

fn cfg(arith: Arith, b: u32, c: u32, f: u32) -> FilterConfig {
    FilterConfig { arith, texel_bits: b, channels: c, frac_bits: f, weight_threshold: 0, merge_msbs: 0 }
}

/// Eq. 2 and 12 with exact rationals: weights (1 - x)(1 - y) ... over the common denominator
/// 2^2F, the sum rounded half up by integer division: floor((2 num + den) / (2 den)).
fn paper_bilinear_by_hand(t: [u64; 4], xf: u64, yf: u64, f: u32) -> u64 {
    let den = 1u128 << (2 * f);
    let one = 1u128 << f;
    let (x, y) = (xf as u128, yf as u128);
    let num = t[0] as u128 * (one - x) * (one - y) + t[1] as u128 * x * (one - y) + t[2] as u128 * (one - x) * y + t[3] as u128 * x * y;
    ((2 * num + den) / (2 * den)) as u64
}

/// The lerp8 description, literally, with f64 floor division.
fn lerp_by_hand(v0: i64, v1: i64, w: u32, f: u32) -> i64 {
    let scale = (1u64 << f) as f64;
    v0 + ((w as f64 * (v1 - v0) as f64 + scale / 2.0) / scale).floor() as i64
}

fn quad_strategy(b: u32, c: u32, f: u32) -> impl Strategy<Value = Quad> {
    let max = (1u32 << b) - 1;
    let tex = prop_oneof![Just(0u16), Just(max as u16), 0..=max as u16];
    let frac = prop_oneof![Just(0u32), Just((1 << f) - 1), Just(1 << (f - 1)), 0..(1u32 << f)];
    (proptest::collection::vec(tex, 16), frac.clone(), frac).prop_map(move |(v, xf, yf)| {
        let mut q = Quad { xf, yf, ..Default::default() };
        for i in 0..4 {
            for k in 0..c as usize {
                q.texels[i][k] = v[i * 4 + k];
            }
        }
        q
    })
}

fn widths() -> impl Strategy<Value = (u32, u32)> {
    prop_oneof![Just((1u32, 1u32)), Just((16, 12)), Just((8, 8)), (1u32..=16, 1u32..=12)]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    /// The paper arithmetic is Eq. 2 / 12 rounded half up, at every width.
    #[test]
    fn paper_bilinear_is_eq_2((b, f, q) in widths().prop_flat_map(|(b, f)| (Just(b), Just(f), quad_strategy(b, 4, f)))) {
        let unit = FilterUnit::new(cfg(Arith::Paper, b, 4, f)).unwrap();
        let mut ctr = FilterCounters::default();
        let got = unit.bilinear(&q, &mut ctr);
        for c in 0..4 {
            let t = [q.texels[0][c] as u64, q.texels[1][c] as u64, q.texels[2][c] as u64, q.texels[3][c] as u64];
            prop_assert_eq!(got[c] as u64, paper_bilinear_by_hand(t, q.xf as u64, q.yf as u64, f));
            prop_assert!(got[c] <= unit.texel_max());
        }
        prop_assert_eq!(ctr.macs_performed, 16);
        prop_assert_eq!(ctr.macs_total, 16);
    }

    /// lerp8: v0 + floor((w (v1 - v0) + 128) / 256), along s, then t, then between levels.
    #[test]
    fn lerp8_is_its_description((b, f) in widths(), qa in quad_strategy(8, 2, 8), qb in quad_strategy(8, 2, 8), frac in 0u32..256) {
        let _ = (b, f);
        let unit = FilterUnit::new(cfg(Arith::Lerp8, 8, 2, 8)).unwrap();
        let mut ctr = FilterCounters::default();
        let got = unit.trilinear(&qa, &qb, frac, &mut ctr);
        let bil = |q: &Quad, c: usize| {
            let t = |i: usize| q.texels[i][c] as i64;
            let top = lerp_by_hand(t(0), t(1), q.xf, 8);
            let bot = lerp_by_hand(t(2), t(3), q.xf, 8);
            lerp_by_hand(top, bot, q.yf, 8)
        };
        for c in 0..2 {
            let want = lerp_by_hand(bil(&qa, c), bil(&qb, c), frac, 8);
            prop_assert_eq!(got[c] as i64, want);
        }
        prop_assert_eq!(ctr.lerps, 2 * 3 * 2 + 2);
    }

    /// Merging on all B bits is exact (Eq. 13), and the counters always add up.
    #[test]
    fn full_width_merging_is_exact(q in quad_strategy(8, 4, 8), pattern in 0usize..6, k in prop_oneof![Just(0u32), 0u32..20000]) {
        let mut q = q;
        // Force equal texels in some pattern.
        let pats: [&[usize]; 6] = [&[0, 1], &[2, 3], &[0, 3], &[1, 2, 3], &[0, 1, 2, 3], &[0, 2]];
        for c in 0..4 {
            let v = q.texels[pats[pattern][0]][c];
            for &i in pats[pattern] {
                q.texels[i][c] = v;
            }
        }
        let base = FilterConfig::preset(TexturePreset::Paper);
        let merged = FilterUnit::new(FilterConfig { merge_msbs: 8, ..base.clone() }).unwrap();
        let plain = FilterUnit::new(base.clone()).unwrap();
        let mut cm = FilterCounters::default();
        let mut cp = FilterCounters::default();
        prop_assert_eq!(merged.bilinear(&q, &mut cm), plain.bilinear(&q, &mut cp));
        prop_assert!(cm.macs_to_add >= 4 * (pats[pattern].len() as u64 - 1));
        let both = FilterUnit::new(FilterConfig { merge_msbs: 5, weight_threshold: k, ..base }).unwrap();
        let mut cb = FilterCounters::default();
        both.bilinear(&q, &mut cb);
        prop_assert_eq!(cb.macs_total, cb.macs_performed + cb.macs_skipped + cb.macs_to_add);
    }

    /// Sampling, both arithmetics, both filters, both wrap modes: within the stated bound of
    /// the exact f64 sample.
    #[test]
    fn samples_within_bound(arith in prop_oneof![Just(Arith::Paper), Just(Arith::Lerp8)], (b, f) in widths(), filter in prop_oneof![Just(Filter::Bilinear), Just(Filter::Trilinear)],
                            wrap in prop_oneof![Just(Wrap::Repeat), Just(Wrap::Clamp)], s in prop_oneof![-2.0..3.0f64, Just(0.0), Just(1.0), Just(-0.5)], t in -2.0..3.0f64,
                            lod in prop_oneof![-1.0..6.0f64, Just(0.0), Just(5.0), Just(2.999999)], seed in any::<u32>()) {
        let f = if arith == Arith::Lerp8 { f.max(1) } else { f };
        let tex = random_texture(32, 16, 2, b, seed);
        let unit = FilterUnit::new(cfg(arith, b, 2, f)).unwrap();
        let sampler = Sampler { unit, filter, wrap };
        let mut ctr = FilterCounters::default();
        let got = sampler.sample(&tex, s, t, Lod::Explicit(lod), &mut ctr).unwrap();
        let exact = sampler.sample_f64(&tex, s, t, Lod::Explicit(lod)).unwrap();
        let bound = sampler.bound(&tex, Lod::Explicit(lod)).unwrap();
        for c in 0..2 {
            prop_assert!((got[c] as f64 - exact[c]).abs() <= bound, "channel {c}: {} vs {} (bound {bound})", got[c], exact[c]);
        }
    }
}

fn random_texture(w: u32, h: u32, c: u32, b: u32, seed: u32) -> Texture {
    let mut x = seed as u64 | 1;
    let max = (1u64 << b) - 1;
    let data = (0..w * h * c)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x % (max + 1)) as u16
        })
        .collect();
    Texture::new(w, h, c, b, data).unwrap()
}

#[test]
fn lerp8_sampler_addresses_as_described() {
    // S = round(s * size * 256) - 128, integer part S >> 8, weight S & 255, level weight
    // trunc(frac(lod) * 256): computed here with f64 floor, independently of the sampler.
    let tex = random_texture(64, 32, 1, 8, 99);
    let unit = FilterUnit::new(cfg(Arith::Lerp8, 8, 1, 8)).unwrap();
    let sampler = Sampler { unit, filter: Filter::Trilinear, wrap: Wrap::Repeat };
    let mut n = 0;
    for k in 0..4000 {
        let s = (k as f64 * 0.61803).fract() * 3.0 - 1.0;
        let t = (k as f64 * 0.41421).fract() * 3.0 - 1.0;
        let lod = (k as f64 * 0.7071).fract() * 4.5 + 0.01;
        let bil = |level: usize| -> i64 {
            let l = &tex.levels[level];
            let coord = |c: f64, size: u32| {
                let v = (c * size as f64 * 256.0).round() - 128.0;
                let i = (v / 256.0).floor();
                (i as i64, (v - i * 256.0) as u32)
            };
            let (i0, wx) = coord(s, l.width);
            let (j0, wy) = coord(t, l.height);
            let at = |i: i64, j: i64| tex.texel(level, i.rem_euclid(l.width as i64) as u32, j.rem_euclid(l.height as i64) as u32)[0] as i64;
            let top = lerp_by_hand(at(i0, j0), at(i0 + 1, j0), wx, 8);
            let bot = lerp_by_hand(at(i0, j0 + 1), at(i0 + 1, j0 + 1), wx, 8);
            lerp_by_hand(top, bot, wy, 8)
        };
        let l = lod.floor() as usize;
        let want = lerp_by_hand(bil(l), bil(l + 1), ((lod - lod.floor()) * 256.0).floor() as u32, 8);
        let got = sampler.sample(&tex, s, t, Lod::Explicit(lod), &mut FilterCounters::default()).unwrap();
        assert_eq!(got[0] as i64, want, "s={s} t={t} lod={lod}");
        n += 1;
    }
    assert_eq!(n, 4000);
}

#[test]
fn mip_chain_averages_blocks() {
    let tex = random_texture(16, 4, 3, 8, 5);
    assert_eq!(tex.level_count(), 5, "16x4, 8x2, 4x1, 2x1, 1x1");
    let sizes: Vec<(u32, u32)> = tex.levels.iter().map(|l| (l.width, l.height)).collect();
    assert_eq!(sizes, vec![(16, 4), (8, 2), (4, 1), (2, 1), (1, 1)]);
    for l in 1..tex.level_count() {
        let (pw, ph) = (tex.levels[l - 1].width, tex.levels[l - 1].height);
        for y in 0..tex.levels[l].height {
            for x in 0..tex.levels[l].width {
                for c in 0..3 {
                    let at = |xx: u32, yy: u32| tex.texel(l - 1, xx.min(pw - 1), yy.min(ph - 1))[c] as u32;
                    let want = (at(2 * x, 2 * y) + at(2 * x + 1, 2 * y) + at(2 * x, 2 * y + 1) + at(2 * x + 1, 2 * y + 1) + 2) / 4;
                    assert_eq!(tex.texel(l, x, y)[c] as u32, want);
                }
            }
        }
    }
    let e = Texture::new(12, 8, 1, 8, vec![0; 96]).unwrap_err();
    assert_eq!(e.field, "size");
}

#[test]
fn wrap_across_the_edge_and_texel_centres() {
    let tex = random_texture(8, 8, 1, 8, 3);
    let mk = |wrap| Sampler { unit: FilterUnit::new(cfg(Arith::Paper, 8, 1, 8)).unwrap(), filter: Filter::Bilinear, wrap };
    // s = 0 lies halfway between texel 7 (repeat) or texel 0 (clamp) and texel 0.
    let q = mk(Wrap::Repeat).quad(&tex, 0, 0.0, 0.0);
    assert_eq!((q.xf, q.yf), (128, 128));
    assert_eq!(q.texels[0][0], tex.texel(0, 7, 7)[0]);
    assert_eq!(q.texels[3][0], tex.texel(0, 0, 0)[0]);
    let q = mk(Wrap::Clamp).quad(&tex, 0, 0.0, 0.0);
    assert_eq!(q.texels[0][0], tex.texel(0, 0, 0)[0]);
    assert_eq!(q.texels[1][0], tex.texel(0, 0, 0)[0]);
    // A texel centre samples the texel exactly.
    let mut ctr = FilterCounters::default();
    let v = mk(Wrap::Repeat).sample(&tex, 2.5 / 8.0, 5.5 / 8.0, Lod::Explicit(0.0), &mut ctr).unwrap();
    assert_eq!(v[0], tex.texel(0, 2, 5)[0]);
    // Row 0 is t = 0.
    let v = mk(Wrap::Clamp).sample(&tex, 0.5 / 8.0, 0.5 / 8.0, Lod::Explicit(-3.0), &mut ctr).unwrap();
    assert_eq!(v[0], tex.levels[0].data[0]);
}

#[test]
fn lod_selects_levels_as_the_paper_assumes() {
    let tex = random_texture(16, 16, 1, 8, 8);
    let s = Sampler { unit: FilterUnit::new(cfg(Arith::Paper, 8, 1, 8)).unwrap(), filter: Filter::Trilinear, wrap: Wrap::Repeat };
    let at = |lod: f64| s.footprint(&tex, 0.3, 0.7, Lod::Explicit(lod)).unwrap();
    assert!(matches!(at(-1.0), Footprint::Bilinear { level: 0, .. }));
    assert!(matches!(at(0.0), Footprint::Bilinear { level: 0, .. }));
    assert!(matches!(at(4.0), Footprint::Bilinear { level: 4, .. }), "the last level is bilinear");
    assert!(matches!(at(9.0), Footprint::Bilinear { level: 4, .. }));
    assert!(matches!(at(1.0), Footprint::Trilinear { level: 1, frac: 0, .. }));
    assert!(matches!(at(1.5), Footprint::Trilinear { level: 1, frac: 128, .. }));
    assert!(matches!(at(3.99999), Footprint::Trilinear { level: 3, frac: 255, .. }));
    // From derivatives: two texels per pixel is level 1.
    let d = Lod::Derivatives { ds_dx: 2.0 / 16.0, dt_dx: 0.0, ds_dy: 0.0, dt_dy: 1.0 / 16.0 };
    assert_eq!(Sampler::lod_value(&tex, d).unwrap(), 1.0);
    let b = Sampler { filter: Filter::Bilinear, ..s.clone() };
    assert!(matches!(b.footprint(&tex, 0.1, 0.1, Lod::Explicit(1.49)).unwrap(), Footprint::Bilinear { level: 1, .. }));
    assert!(matches!(b.footprint(&tex, 0.1, 0.1, Lod::Explicit(1.5)).unwrap(), Footprint::Bilinear { level: 2, .. }));
    let e = s.footprint(&tex, f64::NAN, 0.0, Lod::Explicit(0.0)).unwrap_err();
    assert_eq!(e.field, "s");
}

#[test]
fn hard_cases_have_their_known_answers() {
    for preset in TexturePreset::ALL {
        let unit = FilterUnit::new(FilterConfig::preset(*preset)).unwrap();
        let max = unit.texel_max();
        for h in hard_quads(&unit) {
            let mut ctr = FilterCounters::default();
            let v = unit.bilinear(&h.quad, &mut ctr);
            for c in 0..4 {
                let t: Vec<u16> = (0..4).map(|i| h.quad.texels[i][c]).collect();
                let (lo, hi) = (*t.iter().min().unwrap(), *t.iter().max().unwrap());
                if *preset != TexturePreset::PaperReduced {
                    assert!(v[c] >= lo && v[c] <= hi, "{}: {} outside [{lo}, {hi}]", h.name, v[c]);
                    if h.quad.xf == 0 && h.quad.yf == 0 {
                        assert_eq!(v[c], t[0], "{}: fractions 0 give T0", h.name);
                    }
                    if lo == hi {
                        assert_eq!(v[c], lo, "{}: equal texels give themselves", h.name);
                    }
                }
                assert!(v[c] <= max);
            }
        }
        for (name, beat) in hard_beats(&unit) {
            if let golden::texture::Beat::Trilinear { a, b, frac: 0 } = beat {
                let mut ctr = FilterCounters::default();
                let (p, _) = beat.emulate(&unit, &mut ctr);
                assert_eq!(p, unit.bilinear(&a, &mut ctr), "{name}: LOD fraction 0 is level l");
                let _ = b;
            }
        }
    }
}

#[test]
fn config_errors_name_the_parameter() {
    let base = FilterConfig::preset(TexturePreset::Paper);
    let bad = |c: FilterConfig| FilterUnit::new(c).unwrap_err().param;
    assert_eq!(bad(FilterConfig { texel_bits: 0, ..base.clone() }), "texel-bits");
    assert_eq!(bad(FilterConfig { texel_bits: 17, ..base.clone() }), "texel-bits");
    assert_eq!(bad(FilterConfig { frac_bits: 13, ..base.clone() }), "frac-bits");
    assert_eq!(bad(FilterConfig { channels: 5, ..base.clone() }), "channels");
    assert_eq!(bad(FilterConfig { merge_msbs: 9, ..base.clone() }), "msbs");
    assert_eq!(bad(FilterConfig { weight_threshold: 65537, ..base.clone() }), "k");
    assert_eq!(bad(FilterConfig { arith: Arith::Lerp8, merge_msbs: 4, ..base }), "arith");
}

#[test]
fn weight_threshold_counts_match_the_uniform_law() {
    // The exact discrete probability that a weight is below k_raw, by enumerating every
    // (xf, yf), against the counters on 400,000 random fractions and the paper's k (1 - ln k).
    let base = FilterConfig { channels: 1, ..FilterConfig::preset(TexturePreset::Paper) };
    let fps = random_footprints(&base, 400_000, 7);
    for k in [0.05, 0.1, 0.2] {
        let raw = FilterConfig::threshold_raw(k, 8);
        let mut below = 0u64;
        for x in 0..256u64 {
            for y in 0..256u64 {
                for w in [(256 - x) * (256 - y), x * (256 - y), (256 - x) * y, x * y] {
                    below += (w < raw as u64) as u64;
                }
            }
        }
        let exact = below as f64 / (4.0 * 65536.0);
        let row = reduction_row(&FilterConfig { weight_threshold: raw, ..base.clone() }, &fps).unwrap();
        let measured = row.skipped_pct / 100.0;
        assert!((measured - exact).abs() < 0.004, "k={k}: measured {measured}, exact {exact}");
        assert!((exact - uniform_weight_cdf(k)).abs() < 0.01, "k={k}: discrete {exact}, continuous {}", uniform_weight_cdf(k));
        assert_eq!(row.counters.macs_total, row.counters.macs_performed + row.counters.macs_skipped + row.counters.macs_to_add);
    }
    assert!((uniform_weight_cdf(0.05) - 0.1998).abs() < 1e-3);
    assert!((uniform_weight_cdf(0.2) - 0.5219).abs() < 1e-3);
}

#[test]
fn real_textures_load_and_reductions_behave() {
    let brick = Texture::load(&data("brick.png")).unwrap();
    assert_eq!((brick.channels, brick.levels[0].width, brick.level_count()), (1, 512, 10));
    let astro = Texture::load(&data("astronaut.png")).unwrap();
    assert_eq!((astro.channels, astro.levels[0].height), (4, 512));
    assert!(astro.levels[0].data.chunks(4).all(|p| p[3] == 255));
    let view = PlaneView { width: 160, height: 120, ..Default::default() };
    let base = FilterConfig { channels: 1, ..FilterConfig::preset(TexturePreset::Paper) };
    let fps = plane_footprints(&brick, &base, &view).unwrap();
    assert!(fps.len() > 8000);
    assert!(fps.iter().filter(|f| matches!(f, Footprint::Trilinear { .. })).count() > fps.len() / 2, "the plane is mostly minified");
    // More merged bits, fewer merges; exact at N = 8.
    let mut last = f64::INFINITY;
    for n in 1..=8 {
        let r = reduction_row(&FilterConfig { merge_msbs: n, ..base.clone() }, &fps).unwrap();
        assert!(r.to_add_pct <= last, "N={n}");
        last = r.to_add_pct;
        if n == 8 {
            assert_eq!(r.error.max, 0);
            assert!(r.to_add_pct > 1.0, "real textures have equal neighbours");
        }
    }
    // A higher threshold skips more.
    let mut last = -1.0;
    for k in [0.0, 0.02, 0.05, 0.1, 0.2] {
        let r = reduction_row(&FilterConfig { weight_threshold: FilterConfig::threshold_raw(k, 8), ..base.clone() }, &fps).unwrap();
        assert!(r.skipped_pct >= last);
        last = r.skipped_pct;
        if k == 0.0 {
            assert_eq!((r.skipped_pct, r.error.max), (0.0, 0));
        }
    }
    let missing = Texture::load(&data("nope.png")).unwrap_err();
    assert!(missing.to_string().contains("nope.png"));
}
