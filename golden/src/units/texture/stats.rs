//! Statistics of the MAC reductions like the paper's Figs. 19-22: the fraction of MACs
//! removed against the weight threshold k and against the merged MSBs N, and the
//! distribution of the absolute error against the unreduced filter, over the samples of a
//! textured, minified plane seen in perspective, or over uniformly random fractions.

use serde::Serialize;

use super::config::FilterConfig;
use super::filter::{FilterCounters, FilterUnit, Quad};
use super::sampler::{Footprint, Lod, Sampler, Texture, Wrap};
use crate::error::ConfigError;

/// A ground plane seen from above it, textured with a repeating texture.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct PlaneView {
    /// Viewport in pixels.
    pub width: u32,
    pub height: u32,
    /// Vertical field of view, degrees.
    pub fov_deg: f64,
    /// Eye height above the plane (world units).
    pub eye_height: f64,
    /// Downward pitch of the view direction, degrees.
    pub pitch_deg: f64,
    /// World units per texture repeat.
    pub tile: f64,
}

impl Default for PlaneView {
    /// 640 x 480, 60 degrees, eye 1 unit up, looking 20 degrees down, a texture repeat every
    /// 0.25 units: from about one texel per pixel at the bottom to deeply minified at the
    /// horizon.
    fn default() -> Self {
        PlaneView { width: 640, height: 480, fov_deg: 60.0, eye_height: 1.0, pitch_deg: 20.0, tile: 0.25 }
    }
}

impl PlaneView {
    /// (s, t) of the plane under pixel centre (px, py), if the ray hits it.
    fn st(&self, px: f64, py: f64) -> Option<(f64, f64)> {
        let tan = (self.fov_deg.to_radians() / 2.0).tan();
        let aspect = self.width as f64 / self.height as f64;
        let x = (2.0 * px / self.width as f64 - 1.0) * tan * aspect;
        let y = (1.0 - 2.0 * py / self.height as f64) * tan;
        let p = self.pitch_deg.to_radians();
        let (dx, dy, dz) = (x, y * p.cos() - p.sin(), y * p.sin() + p.cos());
        if dy >= -1e-9 {
            return None;
        }
        let d = self.eye_height / -dy;
        Some((d * dx / self.tile, d * dz / self.tile))
    }

    /// Every pixel that sees the plane: (s, t) and the derivatives to the next pixel right
    /// and down.
    pub fn samples(&self) -> Vec<(f64, f64, Lod)> {
        let mut out = Vec::new();
        for py in 0..self.height {
            for px in 0..self.width {
                let (cx, cy) = (px as f64 + 0.5, py as f64 + 0.5);
                let (Some((s, t)), Some((sx, tx)), Some((sy, ty))) = (self.st(cx, cy), self.st(cx + 1.0, cy), self.st(cx, cy + 1.0)) else {
                    continue;
                };
                out.push((s, t, Lod::Derivatives { ds_dx: sx - s, dt_dx: tx - t, ds_dy: sy - s, dt_dy: ty - t }));
            }
        }
        out
    }
}

/// The footprints of a texture on the plane (trilinear inside the mip range).
pub fn plane_footprints(tex: &Texture, base: &FilterConfig, view: &PlaneView) -> Result<Vec<Footprint>, crate::InputError> {
    let sampler = Sampler {
        unit: FilterUnit::new(FilterConfig { weight_threshold: 0, merge_msbs: 0, ..base.clone() }).map_err(|e| crate::InputError::new("config", e.to_string()))?,
        filter: super::sampler::Filter::Trilinear,
        wrap: Wrap::Repeat,
    };
    view.samples().into_iter().map(|(s, t, lod)| sampler.footprint(tex, s, t, lod)).collect()
}

/// Uniformly random fractions and texels (bilinear footprints), from a seeded generator.
pub fn random_footprints(base: &FilterConfig, count: u64, seed: u64) -> Vec<Footprint> {
    // SplitMix64: small, fixed, and enough for uniform fractions.
    let mut state = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut next = move || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    };
    let fmask = (1u64 << base.frac_bits) - 1;
    let tmask = (1u64 << base.texel_bits) - 1;
    (0..count)
        .map(|_| {
            let mut q = Quad { xf: (next() & fmask) as u32, yf: (next() & fmask) as u32, ..Default::default() };
            for i in 0..4 {
                for c in 0..base.channels as usize {
                    q.texels[i][c] = (next() & tmask) as u16;
                }
            }
            Footprint::Bilinear { level: 0, quad: q }
        })
        .collect()
}

/// The distribution of per-pixel absolute error (largest over the channels).
#[derive(Clone, Debug, Default, Serialize)]
pub struct ErrorDist {
    pub pixels: u64,
    pub max: u32,
    pub mean: f64,
    /// (e, percent of pixels with error <= e).
    pub within: Vec<(u32, f64)>,
}

/// Error levels at which [`ErrorDist::within`] is reported.
pub const ERROR_LEVELS: [u32; 10] = [0, 1, 2, 3, 4, 6, 8, 12, 16, 32];

/// One configuration's result.
#[derive(Clone, Debug, Serialize)]
pub struct ReductionRow {
    /// The threshold as a real weight and raw.
    pub k: f64,
    pub k_raw: u32,
    pub msbs: u32,
    pub counters: FilterCounters,
    /// Percent of the MACs skipped, turned into additions, and removed (both).
    pub skipped_pct: f64,
    pub to_add_pct: f64,
    pub removed_pct: f64,
    pub error: ErrorDist,
}

/// Filter every footprint with `cfg` and with its unreduced form; count and compare.
pub fn reduction_row(cfg: &FilterConfig, fps: &[Footprint]) -> Result<ReductionRow, ConfigError> {
    let unit = FilterUnit::new(cfg.clone())?;
    let plain = FilterUnit::new(FilterConfig { weight_threshold: 0, merge_msbs: 0, ..cfg.clone() })?;
    let mk = |u: FilterUnit| Sampler { unit: u, filter: super::sampler::Filter::Trilinear, wrap: Wrap::Repeat };
    let (sr, sp) = (mk(unit), mk(plain));
    let mut ctr = FilterCounters::default();
    let mut scratch = FilterCounters::default();
    let mut hist = vec![0u64; (1usize << cfg.texel_bits) + 1];
    let mut sum = 0u64;
    for fp in fps {
        let a = sr.filter_footprint(fp, &mut ctr);
        let b = sp.filter_footprint(fp, &mut scratch);
        let e = (0..cfg.channels as usize).map(|c| (a[c] as i32 - b[c] as i32).unsigned_abs()).max().unwrap_or(0);
        hist[e as usize] += 1;
        sum += e as u64;
    }
    let n = fps.len() as u64;
    let pct = |x: u64, of: u64| if of == 0 { 0.0 } else { 100.0 * x as f64 / of as f64 };
    let mut within = Vec::new();
    for &lvl in &ERROR_LEVELS {
        let cnt: u64 = hist.iter().take(lvl as usize + 1).sum();
        within.push((lvl, pct(cnt, n)));
    }
    let max = hist.iter().rposition(|&c| c > 0).unwrap_or(0) as u32;
    let t = ctr.macs_total;
    Ok(ReductionRow {
        k: cfg.threshold(),
        k_raw: cfg.weight_threshold,
        msbs: cfg.merge_msbs,
        skipped_pct: pct(ctr.macs_skipped, t),
        to_add_pct: pct(ctr.macs_to_add, t),
        removed_pct: pct(ctr.macs_skipped + ctr.macs_to_add, t),
        counters: ctr,
        error: ErrorDist { pixels: n, max, mean: if n == 0 { 0.0 } else { sum as f64 / n as f64 }, within },
    })
}

/// P(W_i <= k) for a weight that is the product of two independent uniform [0, 1] factors:
/// k (1 - ln k). The paper's expectation for uniformly random fractions.
pub fn uniform_weight_cdf(k: f64) -> f64 {
    if k <= 0.0 {
        0.0
    } else if k >= 1.0 {
        1.0
    } else {
        k * (1.0 - k.ln())
    }
}
