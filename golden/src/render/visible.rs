//! The visible error of an approximation: its error weighted band by band with the
//! spatio-velocity CSF the controller decides with ([`crate::hvp::csf`]), so that the metric a
//! calibration measures and the controller's model of the eye agree.
//!
//! Over a rectangle of the frame, the luma error e = Y(approximation) - Y(reference) (BT.601,
//! 0..=255) is split into octave bands by a filter-subtract-decimate pyramid: level 0 is e;
//! band k is G_k - B(G_k) and G_k+1 = B(G_k) taken at every other pixel and row, B the
//! separable binomial filter [1, 4, 6, 4, 1] / 16 (edge pixels repeated), down to a level under
//! 5 pixels wide or high or the sixth band; the last level's G is the residual band. Band k's
//! response 1 - cos^4(pi f) peaks at the level's Nyquist frequency; its centre frequency is taken
//! as 0.375 cycles per sample, 0.375 / 2^k cycles per pixel of the frame (the residual: 0.375 /
//! 2^K at level K), times the pixels per degree: rho_k in cycles per degree. Each band's mean
//! square is weighted by (C(rho_k, v) / S)^2, v the retinal velocity of what the rectangle
//! shows and S the peak sensitivity of the still eye (the largest CSF(rho, 0) over rho, with the
//! CSF's drift floor). C is the CSF made low-pass: at least S (1 - rho / rho_S), rho_S the
//! frequency of the still eye's peak, because the CSF's fall towards 0 cycles per degree is a
//! threshold property of gratings, and a change of brightness over a whole region (the
//! residual band) is plainly visible, moving or not. The visible PSNR is 10 log10(255^2 / sum of weighted band mean squares): an
//! error at the frequencies the still eye sees best, or a change of brightness, counts fully;
//! one the eye cannot resolve at that velocity hardly at all.

use crate::hvp::{csf, CsfParams};
use crate::render::{Frame, Rect};

/// The bands of the pyramid at most.
const MAX_BANDS: usize = 6;

/// The centre frequency of band 0, cycles per sample of its level.
const BAND_CENTRE: f64 = 0.375;

/// The peak sensitivity of the still eye: the largest CSF(rho, 0) over rho in 0.05..64 cycles
/// per degree (a log grid of 2000 points; the CSF is smooth and single-peaked).
pub fn still_peak(p: &CsfParams) -> f64 {
    still_peak_at(p).1
}

/// The CSF made low-pass (see the module doc): the larger of CSF(rho, v) and the still eye's
/// brightness sensitivity S (1 - rho / rho_S), which falls from S at 0 cycles per degree to 0 at
/// the frequency rho_S of the still eye's peak, so that a change of brightness is seen in full
/// at any velocity. The peak is found on the grid of [`still_peak`].
pub fn low_pass_csf(rho: f64, v: f64, p: &CsfParams) -> f64 {
    low_pass_at(rho, v, p, still_peak_at(p))
}

/// [`low_pass_csf`] with the still eye's peak (frequency, sensitivity) already found.
fn low_pass_at(rho: f64, v: f64, p: &CsfParams, (rho_s, s): (f64, f64)) -> f64 {
    csf(rho, v, p).max(s * (1.0 - rho / rho_s).max(0.0))
}

/// The still eye's peak: its frequency (cycles per degree) and sensitivity, on the grid of
/// [`still_peak`].
fn still_peak_at(p: &CsfParams) -> (f64, f64) {
    let grid = |i: usize| 0.05 * (64.0f64 / 0.05).powf(i as f64 / 1999.0);
    (0..2000).map(|i| (grid(i), csf(grid(i), 0.0, p))).fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a })
}

/// A 2D array of samples, row-major.
struct Level {
    w: usize,
    h: usize,
    v: Vec<f64>,
}

impl Level {
    /// B: the binomial filter along rows, then along columns, edges repeated.
    fn blur(&self) -> Level {
        const K: [f64; 5] = [1.0 / 16.0, 4.0 / 16.0, 6.0 / 16.0, 4.0 / 16.0, 1.0 / 16.0];
        let (w, h) = (self.w as i64, self.h as i64);
        let at = |v: &[f64], x: i64, y: i64| v[(y.clamp(0, h - 1) * w + x.clamp(0, w - 1)) as usize];
        let mut rows = vec![0.0; self.v.len()];
        for y in 0..h {
            for x in 0..w {
                rows[(y * w + x) as usize] = (0..5).map(|k| K[k] * at(&self.v, x + k as i64 - 2, y)).sum();
            }
        }
        let mut out = vec![0.0; self.v.len()];
        for y in 0..h {
            for x in 0..w {
                out[(y * w + x) as usize] = (0..5).map(|k| K[k] * at(&rows, x, y + k as i64 - 2)).sum();
            }
        }
        Level { w: self.w, h: self.h, v: out }
    }

    fn mean_square(&self) -> f64 {
        self.v.iter().map(|e| e * e).sum::<f64>() / self.v.len().max(1) as f64
    }
}

/// One band of the error: its centre frequency (cycles per pixel of the frame) and mean square.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    pub cycles_per_pixel: f64,
    pub mean_square: f64,
}

/// The octave bands of the luma error of `a` against `reference` over `r` (see the module doc).
pub fn error_bands(a: &Frame, reference: &Frame, r: Rect) -> Vec<Band> {
    assert_eq!((a.width, a.height), (reference.width, reference.height));
    if r.is_empty() {
        return Vec::new();
    }
    let luma = |p: [u8; 3]| 0.299 * p[0] as f64 + 0.587 * p[1] as f64 + 0.114 * p[2] as f64;
    let (w, h) = ((r.x1 - r.x0) as usize, (r.y1 - r.y0) as usize);
    let mut v = Vec::with_capacity(w * h);
    for y in r.y0..r.y1 {
        for x in r.x0..r.x1 {
            let i = (y * a.width + x) as usize;
            v.push(luma(a.rgb[i]) - luma(reference.rgb[i]));
        }
    }
    let mut g = Level { w, h, v };
    let mut out = Vec::new();
    let mut k = 0;
    while k + 1 < MAX_BANDS && g.w >= 5 && g.h >= 5 {
        let b = g.blur();
        let band = Level { w: g.w, h: g.h, v: g.v.iter().zip(&b.v).map(|(x, y)| x - y).collect() };
        out.push(Band { cycles_per_pixel: BAND_CENTRE / (1u64 << k) as f64, mean_square: band.mean_square() });
        let (nw, nh) = (g.w.div_ceil(2), g.h.div_ceil(2));
        let mut d = Vec::with_capacity(nw * nh);
        for y in (0..g.h).step_by(2) {
            for x in (0..g.w).step_by(2) {
                d.push(b.v[y * g.w + x]);
            }
        }
        g = Level { w: nw, h: nh, v: d };
        k += 1;
    }
    out.push(Band { cycles_per_pixel: BAND_CENTRE / (1u64 << k) as f64, mean_square: g.mean_square() });
    out
}

/// The visible PSNR (dB; infinite for no visible error) of `a` against `reference` over `r`,
/// for content moving at `velocity_deg_s` seen at `pixels_per_degree`.
pub fn visible_psnr(a: &Frame, reference: &Frame, r: Rect, pixels_per_degree: f64, velocity_deg_s: f64, p: &CsfParams) -> f64 {
    // The still eye's peak, found once for every band.
    let still = still_peak_at(p);
    let mse: f64 = error_bands(a, reference, r)
        .iter()
        .map(|b| {
            let wgt = low_pass_at(b.cycles_per_pixel * pixels_per_degree, velocity_deg_s, p, still) / still.1;
            wgt * wgt * b.mean_square
        })
        .sum();
    if mse == 0.0 {
        f64::INFINITY
    } else {
        10.0 * (255.0f64 * 255.0 / mse).log10()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(w: u32, h: u32, v: u8) -> Frame {
        Frame { width: w, height: h, rgb: vec![[v; 3]; (w * h) as usize] }
    }

    #[test]
    fn a_change_of_brightness_is_seen_in_full_still_or_moving() {
        let p = CsfParams::default();
        // A region 40% darker: its visible PSNR is within a decibel of its plain PSNR (the
        // residual band, at 0.2 cycles per degree, keeps over 90% of the still eye's peak
        // sensitivity), and motion does not hide it.
        let (a, b) = (flat(96, 64, 120), flat(96, 64, 200));
        let r = Rect::full(96, 64);
        let plain = a.psnr_in(&b, r);
        let ppd = 16.757;
        let still = visible_psnr(&a, &b, r, ppd, 0.0, &p);
        assert!(still >= plain && still < plain + 1.0, "still {still} dB, plain {plain} dB");
        for v in [2.0, 20.0] {
            let moving = visible_psnr(&a, &b, r, ppd, v, &p);
            assert!(moving < plain + 1.0, "at {v} deg/s: {moving} dB against plain {plain} dB");
        }
    }

    #[test]
    fn a_uniform_error_is_all_residual_and_weighted_by_the_low_pass_csf_there() {
        let p = CsfParams::default();
        let (a, b) = (flat(64, 48, 110), flat(64, 48, 100));
        let r = Rect::full(64, 48);
        let bands = error_bands(&a, &b, r);
        // 64 x 48 -> 32 x 24 -> 16 x 12 -> 8 x 6 -> 4 x 3: four bands of nothing, a residual of 10.
        assert_eq!(bands.len(), 5);
        for band in &bands[..4] {
            assert!(band.mean_square < 1e-18, "{band:?}");
        }
        assert!((bands[4].mean_square - 100.0).abs() < 1e-9 && bands[4].cycles_per_pixel == 0.375 / 16.0);
        let ppd = 16.757;
        for v in [0.0, 2.0, 20.0] {
            let wgt = low_pass_csf(0.375 / 16.0 * ppd, v, &p) / still_peak(&p);
            let want = 10.0 * (65025.0 / (wgt * wgt * 100.0)).log10();
            assert!((visible_psnr(&a, &b, r, ppd, v, &p) - want).abs() < 1e-9);
        }
        assert_eq!(visible_psnr(&a, &a, r, ppd, 0.0, &p), f64::INFINITY);
    }

    #[test]
    fn fine_detail_lost_on_a_moving_object_is_less_visible_than_on_a_still_one() {
        let p = CsfParams::default();
        // A 2-pixel checkerboard against flat grey of its mean: all error in the finest band.
        let w = 64u32;
        let board = Frame { width: w, height: w, rgb: (0..w * w).map(|i| if ((i % w) / 2 + (i / w) / 2) % 2 == 0 { [160; 3] } else { [96; 3] }).collect() };
        let grey = flat(w, w, 128);
        let r = Rect::full(w, w);
        let bands = error_bands(&grey, &board, r);
        let fine: f64 = bands[..2].iter().map(|b| b.mean_square).sum();
        assert!(fine > 0.9 * bands.iter().map(|b| b.mean_square).sum::<f64>(), "{bands:?}");
        let ppd = 16.757;
        let (still, moving) = (visible_psnr(&grey, &board, r, ppd, 0.0, &p), visible_psnr(&grey, &board, r, ppd, 20.0, &p));
        assert!(moving > still + 10.0, "still {still} dB, moving {moving} dB");
        // Never below the plain PSNR by more than the bands' overlap allows: the weights are
        // at most 1.
        assert!(still > grey.psnr_in(&board, r) - 3.0);
    }
}
