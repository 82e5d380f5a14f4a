//! The work items of the dual bilinear unit ("beats") and the standard hard cases of the
//! texture filter: fractions 0 and all-ones, equal texels in every pattern, texels 0 and
//! 2^B - 1, weights at the threshold, LOD fraction 0 and all-ones.

use super::filter::{FilterCounters, FilterUnit, Quad, Texel};

/// One input beat of the dual bilinear unit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Beat {
    /// Trilinear mode: level l in unit A, level l + 1 in unit B, blended with `frac`.
    Trilinear { a: Quad, b: Quad, frac: u32 },
    /// Bilinear mode: unit A's pixel and, optionally, unit B's.
    Bilinear { a: Quad, b: Option<Quad> },
}

impl Beat {
    /// Pixels the beat produces.
    pub fn pixels(&self) -> usize {
        match self {
            Beat::Trilinear { .. } | Beat::Bilinear { b: None, .. } => 1,
            Beat::Bilinear { b: Some(_), .. } => 2,
        }
    }

    pub fn is_bilinear(&self) -> bool {
        matches!(self, Beat::Bilinear { .. })
    }

    /// The beats a stream of footprints makes in a unit set to `filter`: in trilinear mode one
    /// beat per footprint (a footprint outside the mip range, which reads one level, is that
    /// level twice with LOD fraction 0: what a trilinear datapath does); in the bilinear (DVS)
    /// mode two consecutive footprints per beat (the last one alone when their number is odd),
    /// each its first level's quad.
    pub fn stream(footprints: &[super::Footprint], filter: super::Filter) -> Vec<Beat> {
        use super::{Filter, Footprint};
        let quad = |f: &Footprint| match f {
            Footprint::Bilinear { quad, .. } => *quad,
            Footprint::Trilinear { a, .. } => *a,
        };
        match filter {
            Filter::Trilinear => footprints
                .iter()
                .map(|f| match *f {
                    Footprint::Trilinear { a, b, frac, .. } => Beat::Trilinear { a, b, frac },
                    Footprint::Bilinear { quad, .. } => Beat::Trilinear { a: quad, b: quad, frac: 0 },
                })
                .collect(),
            Filter::Bilinear => footprints.chunks(2).map(|p| Beat::Bilinear { a: quad(&p[0]), b: p.get(1).map(quad) }).collect(),
        }
    }

    /// The golden outputs: pixel A (the blended one in trilinear mode) and pixel B.
    pub fn emulate(&self, unit: &FilterUnit, ctr: &mut FilterCounters) -> (Texel, Option<Texel>) {
        match self {
            Beat::Trilinear { a, b, frac } => (unit.trilinear(a, b, *frac, ctr), None),
            Beat::Bilinear { a, b } => {
                ctr.bilinear_samples += 1 + b.is_some() as u64;
                (unit.bilinear(a, ctr), b.map(|q| unit.bilinear(&q, ctr)))
            }
        }
    }
}

/// A named quad.
#[derive(Clone, Debug)]
pub struct HardQuad {
    pub name: String,
    pub quad: Quad,
}

/// The hard quads of a unit: every fraction corner with texel extremes, every equal-texel
/// pattern (two equal, two pairs, three, four, equal only in the top N bits), weights at and
/// one below the threshold.
pub fn hard_quads(unit: &FilterUnit) -> Vec<HardQuad> {
    let c = unit.config();
    let max = unit.texel_max();
    let fmax = unit.one() - 1;
    let ch = c.channels as usize;
    let fill = |v: [u16; 4]| -> [[u16; 4]; 4] {
        let mut t = [[0u16; 4]; 4];
        for i in 0..4 {
            for k in 0..ch {
                // Vary the channels a little so they do not all see the same numbers.
                t[i][k] = if k % 2 == 0 { v[i] } else { max - v[i] };
            }
        }
        t
    };
    let mut out = Vec::new();
    let mut push = |name: String, texels: [[u16; 4]; 4], xf: u32, yf: u32| out.push(HardQuad { name, quad: Quad { texels, xf, yf } });
    let half = unit.one() / 2;
    let fracs = [0, 1, half, fmax];
    let patterns: Vec<(&str, [u16; 4])> = vec![
        ("all-zero", [0, 0, 0, 0]),
        ("all-max", [max, max, max, max]),
        ("checker", [0, max, max, 0]),
        ("ramp", [0, max / 3, max / 3 * 2, max]),
        ("one-hot-0", [max, 0, 0, 0]),
        ("one-hot-3", [0, 0, 0, max]),
        ("pair-01", [max / 2, max / 2, 0, max]),
        ("pair-23", [1, max, max / 4, max / 4]),
        ("pair-03", [max / 3, 0, max, max / 3]),
        ("two-pairs", [max / 5, max, max / 5, max]),
        ("three-123", [0, max / 2, max / 2, max / 2]),
        ("three-012", [max, max, max, 0]),
        ("four", [max / 2, max / 2, max / 2, max / 2]),
    ];
    for (name, p) in &patterns {
        for &xf in &fracs {
            for &yf in &fracs {
                push(format!("{name},xf={xf},yf={yf}"), fill(*p), xf, yf);
            }
        }
    }
    // Equal only in the top N bits (merging changes the result), and differing in bit B-N.
    if c.merge_msbs > 0 && c.merge_msbs < c.texel_bits {
        let low = (1u16 << (c.texel_bits - c.merge_msbs)) - 1;
        let top = max & !low;
        push("prefix-equal".into(), fill([top, top | low, top | (low / 2), top | 1]), half / 2 + 1, half + 3);
        let other = top.wrapping_sub(low + 1) & max;
        push("prefix-differs".into(), fill([top, other | low, top, other]), 3, fmax);
    }
    // Weights at the threshold and one below.
    if c.weight_threshold > 0 {
        let one = unit.one();
        let mut found = 0;
        'outer: for xf in 0..one {
            for yf in 0..one {
                let w = unit.weights(xf, yf);
                if w.contains(&c.weight_threshold) || w.contains(&(c.weight_threshold - 1)) {
                    push(format!("weight-at-threshold,xf={xf},yf={yf}"), fill([max, max / 2, max / 3, 1]), xf, yf);
                    found += 1;
                    if found >= 8 {
                        break 'outer;
                    }
                }
            }
        }
    }
    out
}

/// Hard beats: every hard quad bilinear (alone and in pairs), trilinear with LOD fraction 0,
/// 1 and all-ones between hard quads.
pub fn hard_beats(unit: &FilterUnit) -> Vec<(String, Beat)> {
    let q = hard_quads(unit);
    let fmax = unit.one() - 1;
    let mut out = Vec::new();
    for (k, h) in q.iter().enumerate() {
        let other = &q[(k * 7 + 3) % q.len()];
        out.push((format!("bilinear {}", h.name), Beat::Bilinear { a: h.quad, b: Some(other.quad) }));
    }
    out.push((format!("bilinear single {}", q[0].name), Beat::Bilinear { a: q[0].quad, b: None }));
    for (k, h) in q.iter().enumerate() {
        let other = &q[(k * 5 + 1) % q.len()];
        let frac = [0, 1, fmax][k % 3];
        out.push((format!("trilinear {} / {} frac={frac}", h.name, other.name), Beat::Trilinear { a: h.quad, b: other.quad, frac }));
    }
    out
}
