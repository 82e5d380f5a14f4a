//! Golden vectors of the dual bilinear texture filter: the hard beats (every hard quad in
//! bilinear pairs, trilinear with LOD fraction 0, 1 and all-ones), then beats from a real
//! texture sampled over a minified perspective plane, in runs of alternating mode (long runs
//! and single-beat runs, so the testbench switches modes in mid-stream), with now and then a
//! single-pixel bilinear beat and a beat of random texels.

use super::{Layout, VectorFile};
use anyhow::{Context, Result};
use golden::texture::cases::hard_beats;
use golden::texture::stats::{plane_footprints, PlaneView};
use golden::texture::{Beat, FilterCounters, FilterUnit, Footprint, Quad, Texture};
use rand::{Rng, SeedableRng};

/// The field layout: {mode, pair, lod_frac, xf_a, yf_a, T3..T0 of a, xf_b, yf_b, T3..T0 of
/// b, expected a, expected b}; channel c of a texel at bits [c B, (c + 1) B).
pub fn layout(unit: &FilterUnit) -> Layout {
    let c = unit.config();
    let (f, cb) = (c.frac_bits, c.channels * c.texel_bits);
    let g = |n: &str, b: u32| (n.to_string(), b);
    let mut fields = vec![g("mode", 1), g("pair", 1), g("lod_frac", f), g("xf_a", f), g("yf_a", f)];
    for i in (0..4).rev() {
        fields.push(g(&format!("a_t{i}"), cb));
    }
    fields.push(g("xf_b", f));
    fields.push(g("yf_b", f));
    for i in (0..4).rev() {
        fields.push(g(&format!("b_t{i}"), cb));
    }
    fields.push(g("expected_a", cb));
    fields.push(g("expected_b", cb));
    Layout { fields }
}

/// No field is signed.
pub const SIGNED: [bool; 17] = [false; 17];

fn pack(t: &[u16; 4], unit: &FilterUnit) -> i64 {
    let c = unit.config();
    (0..c.channels as usize).fold(0u64, |a, ch| a | ((t[ch] as u64) << (ch as u32 * c.texel_bits))) as i64
}

/// The beats: hard ones, then `count` from the texture (converted to the unit's channels
/// and width) and random quads.
/// The texture in the unit's format and its footprints on a 320 x 240 perspective plane.
fn plane(unit: &FilterUnit, tex: &Texture) -> Result<(Texture, Vec<Footprint>)> {
    let c = unit.config();
    let tex = tex.convert(c.channels, c.texel_bits).context("converting the texture to the unit's format")?;
    let view = PlaneView { width: 320, height: 240, ..Default::default() };
    let fps = plane_footprints(&tex, c, &view).context("sampling the texture")?;
    anyhow::ensure!(!fps.is_empty(), "the texture plane has no samples");
    Ok((tex, fps))
}

/// The quad of a footprint's (first) level.
fn level_quad(fp: &Footprint) -> Quad {
    match fp {
        Footprint::Bilinear { quad, .. } => *quad,
        Footprint::Trilinear { a, .. } => *a,
    }
}

pub fn beats(unit: &FilterUnit, tex: &Texture, count: u64, seed: u64) -> Result<Vec<Beat>> {
    let c = unit.config();
    let mut out: Vec<Beat> = hard_beats(unit).into_iter().map(|(_, b)| b).collect();
    let (tex, fps) = plane(unit, tex)?;
    let hard = out.len();
    // Named samples of the texture: across the wrap seam (repeat) and at the clamped edge,
    // the last mip level (bilinear, 1 x 1), trilinear into the last level, and the LOD
    // fraction just below the top of a level (all-ones).
    let last = tex.level_count() as f64 - 1.0;
    for wrap in [golden::texture::Wrap::Repeat, golden::texture::Wrap::Clamp] {
        let sampler = golden::texture::Sampler { unit: unit.clone(), filter: golden::texture::Filter::Trilinear, wrap };
        for (s, t, lod) in [(0.0, 0.0, 0.0), (1.0 - 1e-9, 0.5, 0.3), (-0.001, 1.0, 1.7), (0.5, 0.5, last), (0.3, 0.9, last - 0.5), (0.7, 0.2, 2.0 - 1e-9), (0.25, 0.75, 1.0)] {
            let fp = sampler.footprint(&tex, s, t, golden::texture::Lod::Explicit(lod)).context("a named texture sample")?;
            out.push(match fp {
                Footprint::Bilinear { quad, .. } => Beat::Bilinear { a: quad, b: Some(quad) },
                Footprint::Trilinear { a, b, frac, .. } => Beat::Trilinear { a, b, frac },
            });
        }
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let random_quad = |rng: &mut rand_chacha::ChaCha8Rng| {
        let mut q = Quad { xf: rng.random_range(0..unit.one()), yf: rng.random_range(0..unit.one()), ..Default::default() };
        for i in 0..4 {
            for ch in 0..c.channels as usize {
                q.texels[i][ch] = rng.random_range(0..=unit.texel_max());
            }
        }
        q
    };
    let mut pos = rng.random_range(0..fps.len());
    let mut next_fp = |rng: &mut rand_chacha::ChaCha8Rng| {
        pos = (pos + 1 + rng.random_range(0..16usize)) % fps.len();
        fps[pos]
    };
    let target = hard + 14 + count as usize;
    let mut bilinear = true;
    while out.len() < target {
        let run = if rng.random_range(0..4) == 0 { rng.random_range(1..=3) } else { rng.random_range(1..=300) };
        for _ in 0..run {
            if out.len() >= target {
                break;
            }
            let random = rng.random_range(0..10) == 0;
            let beat = if bilinear {
                let a = if random { random_quad(&mut rng) } else { level_quad(&next_fp(&mut rng)) };
                let b = if rng.random_range(0..20) == 0 { None } else { Some(level_quad(&next_fp(&mut rng))) };
                Beat::Bilinear { a, b }
            } else if random {
                Beat::Trilinear { a: random_quad(&mut rng), b: random_quad(&mut rng), frac: rng.random_range(0..unit.one()) }
            } else {
                // A footprint inside the mip range; one outside it is filtered as level l
                // twice with fraction 0 (what a trilinear-only datapath does).
                match next_fp(&mut rng) {
                    Footprint::Trilinear { a, b, frac, .. } => Beat::Trilinear { a, b, frac },
                    Footprint::Bilinear { quad, .. } => Beat::Trilinear { a: quad, b: quad, frac: 0 },
                }
            };
            out.push(beat);
        }
        bilinear = !bilinear;
    }
    Ok(out)
}

/// Keep shard k of m (1-based).
pub fn shard(v: Vec<Beat>, shard: Option<(u64, u64)>) -> Vec<Beat> {
    super::cordic::shard(v, shard)
}

/// `count` beats all in one mode from the texture on the perspective plane, for the power
/// flow: trilinear beats of the footprints inside the mip range (one outside it is level l
/// twice with fraction 0), or bilinear beats of two pixels each (the DVS mode).
pub fn beats_in_mode(unit: &FilterUnit, tex: &Texture, count: u64, seed: u64, bilinear: bool) -> Result<Vec<Beat>> {
    let (_, fps) = plane(unit, tex)?;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut pos = rng.random_range(0..fps.len());
    let mut next = |rng: &mut rand_chacha::ChaCha8Rng| {
        pos = (pos + 1 + rng.random_range(0..16usize)) % fps.len();
        fps[pos]
    };
    Ok((0..count)
        .map(|_| {
            if bilinear {
                Beat::Bilinear { a: level_quad(&next(&mut rng)), b: Some(level_quad(&next(&mut rng))) }
            } else {
                match next(&mut rng) {
                    Footprint::Trilinear { a, b, frac, .. } => Beat::Trilinear { a, b, frac },
                    Footprint::Bilinear { quad, .. } => Beat::Trilinear { a: quad, b: quad, frac: 0 },
                }
            }
        })
        .collect())
}

/// The beat of one vector line (the inverse of [`file`]); `None` when a field holds what
/// no beat of this unit writes.
pub fn beat_of_row(unit: &FilterUnit, row: &[i64]) -> Option<Beat> {
    let c = unit.config();
    if row.len() != SIGNED.len() {
        return None;
    }
    let mask = (1i64 << c.texel_bits) - 1;
    let texels = |v: &[i64]| -> [[u16; 4]; 4] {
        let mut t = [[0u16; 4]; 4];
        for (i, q) in t.iter_mut().enumerate() {
            // The file holds T3..T0.
            let packed = v[3 - i];
            for (ch, x) in q.iter_mut().enumerate().take(c.channels as usize) {
                *x = ((packed >> (ch as u32 * c.texel_bits)) & mask) as u16;
            }
        }
        t
    };
    let one = unit.one() as i64;
    if [row[2], row[3], row[4], row[9], row[10]].iter().any(|&f| !(0..one).contains(&f)) {
        return None;
    }
    let qa = Quad { texels: texels(&row[5..9]), xf: row[3] as u32, yf: row[4] as u32 };
    let qb = Quad { texels: texels(&row[11..15]), xf: row[9] as u32, yf: row[10] as u32 };
    match (row[0], row[1]) {
        (0, 0) => Some(Beat::Trilinear { a: qa, b: qb, frac: row[2] as u32 }),
        (1, 0) => Some(Beat::Bilinear { a: qa, b: None }),
        (1, 1) => Some(Beat::Bilinear { a: qa, b: Some(qb) }),
        _ => None,
    }
}

/// The vector file of some beats, expected outputs from the golden model.
pub fn file(unit: &FilterUnit, beats: &[Beat], seed: u64) -> VectorFile {
    let mut ctr = FilterCounters::default();
    let vectors = beats
        .iter()
        .map(|beat| {
            let (pa, pb) = beat.emulate(unit, &mut ctr);
            let (mode, pair, frac, qa, qb) = match beat {
                Beat::Trilinear { a, b, frac } => (0, 0, *frac, *a, *b),
                Beat::Bilinear { a, b } => (1, b.is_some() as i64, 0, *a, b.unwrap_or_default()),
            };
            let mut v = vec![mode, pair, frac as i64, qa.xf as i64, qa.yf as i64];
            v.extend((0..4).rev().map(|i| pack(&qa.texels[i], unit)));
            v.push(qb.xf as i64);
            v.push(qb.yf as i64);
            v.extend((0..4).rev().map(|i| pack(&qb.texels[i], unit)));
            v.push(pack(&pa, unit));
            v.push(pack(&pb.unwrap_or_default(), unit));
            v
        })
        .collect();
    VectorFile { core: "texture".into(), config_hash: unit.config().hash(), seed, layout: layout(unit), vectors }
}

#[cfg(test)]
mod tests {
    use golden::texture::{Beat, FilterConfig, FilterUnit, Texture, TexturePreset};

    #[test]
    fn vector_lines_give_back_their_beats() {
        for p in [TexturePreset::Paper, TexturePreset::PaperReduced] {
            let unit = FilterUnit::new(FilterConfig::preset(p)).unwrap();
            let data: Vec<u16> = (0..16 * 16 * 4).map(|i| ((i * 53) % 256) as u16).collect();
            let tex = Texture::new(16, 16, 4, 8, data).unwrap();
            let beats = super::beats(&unit, &tex, 300, 5).unwrap();
            let f = super::file(&unit, &beats, 5);
            let back: Vec<Beat> = f.vectors.iter().map(|r| super::beat_of_row(&unit, r).unwrap()).collect();
            // A bilinear beat without a second pixel writes quad b as zeros and reads back None.
            assert_eq!(back, beats);
            let mut bad = f.vectors[0].clone();
            bad[0] = 0;
            bad[1] = 1;
            assert_eq!(super::beat_of_row(&unit, &bad), None, "trilinear mode with a pair");
        }
    }

    #[test]
    fn texture_beats_hold_the_named_samples_and_switch_modes() {
        let unit = FilterUnit::new(FilterConfig::preset(TexturePreset::Paper)).unwrap();
        let data: Vec<u16> = (0..16 * 16).map(|i| ((i * 37) % 256) as u16).collect();
        let tex = Texture::new(16, 16, 1, 8, data).unwrap();
        let beats = super::beats(&unit, &tex, 2000, 3).unwrap();
        let fmax = unit.one() - 1;
        assert!(beats.iter().any(|b| matches!(b, Beat::Trilinear { frac, .. } if *frac == fmax)), "LOD fraction all-ones");
        assert!(beats.iter().any(|b| matches!(b, Beat::Trilinear { frac: 0, .. })), "LOD fraction 0");
        // The 1 x 1 level: four equal texels (the grey value replicated to all channels).
        let top = tex.levels.last().unwrap().data[0];
        assert!(beats.iter().any(|b| matches!(b, Beat::Bilinear { a, .. } if a.texels.iter().all(|t| t[0] == top && t[3] == top))));
        let switches = beats.windows(2).filter(|w| w[0].is_bilinear() != w[1].is_bilinear()).count();
        assert!(switches > 10, "{switches} mode switches");
        assert!(beats.iter().any(|b| matches!(b, Beat::Bilinear { b: None, .. })), "a single-pixel bilinear beat");
    }
}
