//! Frames and what the renderer shares: the RGB8 frame with its PSNR (Eq. 10) and SSIM, over
//! the whole frame or a rectangle of it, PNG output, the camera's view matrix, spherical
//! interpolation.
//!
//! SSIM is Wang, Bovik, Sheikh and Simoncelli's (IEEE TIP 13(4), 2004) on the frame's luma
//! (BT.601: 0.299 R + 0.587 G + 0.114 B, in 0..=255): an 11 x 11 Gaussian window of
//! sigma 1.5 around every pixel, C1 = (0.01 L)^2, C2 = (0.03 L)^2 with L = 255, the local
//! (co)variances as window-weighted means; the window's pixels past the frame's edge repeat
//! the edge pixel. The SSIM of a rectangle is the mean of the local SSIMs centred in it.
//! (The `image-compare` crate's SSIM sums the (co)variances over 8 x 8 blocks instead of
//! averaging them, which is not this index; `dssim` is AGPL and a multi-scale variant.)

use glam::{DMat4, DVec3, DVec4};

/// An RGB8 frame, row-major, row 0 at the top.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Frame {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<[u8; 3]>,
}

/// A rectangle of pixels: columns x0..x1, rows y0..y1 (ends exclusive).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Rect {
    pub x0: u32,
    pub y0: u32,
    pub x1: u32,
    pub y1: u32,
}

impl Rect {
    /// The whole of a width x height frame.
    pub fn full(width: u32, height: u32) -> Rect {
        Rect { x0: 0, y0: 0, x1: width, y1: height }
    }

    pub fn is_empty(&self) -> bool {
        self.x1 <= self.x0 || self.y1 <= self.y0
    }

    pub fn pixels(&self) -> u64 {
        if self.is_empty() {
            0
        } else {
            (self.x1 - self.x0) as u64 * (self.y1 - self.y0) as u64
        }
    }

    /// The rectangle grown by `m` pixels each way, within a width x height frame.
    pub fn grown(&self, m: u32, width: u32, height: u32) -> Rect {
        Rect { x0: self.x0.saturating_sub(m), y0: self.y0.saturating_sub(m), x1: (self.x1 + m).min(width), y1: (self.y1 + m).min(height) }
    }
}

/// SSIM's constants (see the module doc).
const SSIM_RADIUS: i64 = 5;
const SSIM_SIGMA: f64 = 1.5;

impl Frame {
    /// PSNR (Eq. 10) against a reference: 10 log10(255^2 / MSE) over every channel of every
    /// pixel; infinite for identical frames.
    pub fn psnr(&self, reference: &Frame) -> f64 {
        self.psnr_in(reference, Rect::full(self.width, self.height))
    }

    /// [`Frame::psnr`] over the pixels of `r` only (infinite for an empty rectangle).
    pub fn psnr_in(&self, reference: &Frame, r: Rect) -> f64 {
        assert_eq!((self.width, self.height), (reference.width, reference.height));
        assert!(r.x1 <= self.width && r.y1 <= self.height, "rectangle {r:?} outside the {} x {} frame", self.width, self.height);
        let mut se = 0.0;
        for y in r.y0..r.y1 {
            for x in r.x0..r.x1 {
                let i = (y * self.width + x) as usize;
                let (a, b) = (self.rgb[i], reference.rgb[i]);
                for c in 0..3 {
                    let d = a[c] as f64 - b[c] as f64;
                    se += d * d;
                }
            }
        }
        let mse = se / (3.0 * r.pixels().max(1) as f64);
        if mse == 0.0 {
            f64::INFINITY
        } else {
            10.0 * (255.0f64 * 255.0 / mse).log10()
        }
    }

    /// The frame's luma (BT.601), row-major.
    fn luma(&self) -> Vec<f64> {
        self.rgb.iter().map(|p| 0.299 * p[0] as f64 + 0.587 * p[1] as f64 + 0.114 * p[2] as f64).collect()
    }

    /// SSIM against a reference over the whole frame (1 for identical frames).
    pub fn ssim(&self, reference: &Frame) -> f64 {
        self.ssim_in(reference, Rect::full(self.width, self.height))
    }

    /// SSIM against a reference: the mean local SSIM of the pixels of `r` (see the module
    /// doc; 1 for an empty rectangle).
    pub fn ssim_in(&self, reference: &Frame, r: Rect) -> f64 {
        assert_eq!((self.width, self.height), (reference.width, reference.height));
        assert!(r.x1 <= self.width && r.y1 <= self.height, "rectangle {r:?} outside the {} x {} frame", self.width, self.height);
        if r.is_empty() {
            return 1.0;
        }
        let (w, h) = (self.width as i64, self.height as i64);
        let (a, b) = (self.luma(), reference.luma());
        let g: Vec<f64> = (-SSIM_RADIUS..=SSIM_RADIUS).map(|k| (-((k * k) as f64) / (2.0 * SSIM_SIGMA * SSIM_SIGMA)).exp()).collect();
        let gs: f64 = g.iter().sum();
        let g: Vec<f64> = g.iter().map(|v| v / gs).collect();
        let (c1, c2) = ((0.01f64 * 255.0).powi(2), (0.03f64 * 255.0).powi(2));
        // The Gaussian is separable: filter the five moments (x, y, xx, yy, xy) along the
        // rows of the rectangle's band (its rows and the window's reach above and below,
        // repeated at the frame's edge), then down the columns.
        let cols = (r.x1 - r.x0) as usize;
        let band: Vec<i64> = (r.y0 as i64 - SSIM_RADIUS..r.y1 as i64 + SSIM_RADIUS).collect();
        let mut rows = vec![[0.0f64; 5]; band.len() * cols];
        for (j, &y) in band.iter().enumerate() {
            let row = y.clamp(0, h - 1) * w;
            for x in 0..cols {
                let m = &mut rows[j * cols + x];
                for (i, gx) in g.iter().enumerate() {
                    let k = (row + (r.x0 as i64 + x as i64 + i as i64 - SSIM_RADIUS).clamp(0, w - 1)) as usize;
                    let (p, q) = (a[k], b[k]);
                    m[0] += gx * p;
                    m[1] += gx * q;
                    m[2] += gx * p * p;
                    m[3] += gx * q * q;
                    m[4] += gx * p * q;
                }
            }
        }
        let mut sum = 0.0;
        for y in 0..(r.y1 - r.y0) as usize {
            for x in 0..cols {
                let mut m = [0.0f64; 5];
                for (j, gy) in g.iter().enumerate() {
                    let v = &rows[(y + j) * cols + x];
                    for k in 0..5 {
                        m[k] += gy * v[k];
                    }
                }
                let [mx, my, xx, yy, xy] = m;
                let (vx, vy, cxy) = (xx - mx * mx, yy - my * my, xy - mx * my);
                sum += ((2.0 * mx * my + c1) * (2.0 * cxy + c2)) / ((mx * mx + my * my + c1) * (vx + vy + c2));
            }
        }
        sum / r.pixels() as f64
    }
}

/// The right-handed view matrix: the camera at `eye` looks down its -z axis at `target`.
pub fn look_at(eye: DVec3, target: DVec3, up: DVec3) -> DMat4 {
    let f = (target - eye).normalize();
    let s = f.cross(up).normalize();
    let u = s.cross(f);
    DMat4::from_cols(
        DVec4::new(s.x, u.x, -f.x, 0.0),
        DVec4::new(s.y, u.y, -f.y, 0.0),
        DVec4::new(s.z, u.z, -f.z, 0.0),
        DVec4::new(-s.dot(eye), -u.dot(eye), f.dot(eye), 1.0),
    )
}

/// Spherical interpolation of unit vectors (the shorter arc; a, b when they coincide).
pub fn slerp(a: DVec3, b: DVec3, t: f64) -> DVec3 {
    let d = a.dot(b).clamp(-1.0, 1.0);
    let om = d.acos();
    if om < 1e-9 {
        return a;
    }
    let s = om.sin();
    if s.abs() < 1e-9 {
        return (a * (1.0 - t) + b * t).normalize_or_zero();
    }
    a * (((1.0 - t) * om).sin() / s) + b * ((t * om).sin() / s)
}

/// The extension of a PNG being written by [`save_png`] (renamed over the target when done).
pub const PNG_TEMP_EXTENSION: &str = "agr-tmp.png";

/// Save a frame as PNG, atomically (temporary file, then rename).
pub fn save_png(frame: &Frame, path: &std::path::Path) -> Result<(), image::ImageError> {
    let mut img = image::RgbImage::new(frame.width, frame.height);
    for (i, p) in frame.rgb.iter().enumerate() {
        img.put_pixel(i as u32 % frame.width, i as u32 / frame.width, image::Rgb(*p));
    }
    let tmp = path.with_extension(PNG_TEMP_EXTENSION);
    // A failed write (a full disk) leaves no partial temporary behind.
    if let Err(e) = img.save(&tmp) {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    std::fs::rename(&tmp, path).map_err(image::ImageError::IoError)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn psnr_of_identical_frames_is_infinite_and_eq_10_otherwise() {
        let a = Frame { width: 2, height: 1, rgb: vec![[10, 20, 30], [40, 50, 60]] };
        let mut b = a.clone();
        assert_eq!(a.psnr(&b), f64::INFINITY);
        b.rgb[0][0] = 13;
        let mse = 9.0 / 6.0;
        assert!((a.psnr(&b) - 10.0 * (65025.0f64 / mse).log10()).abs() < 1e-12);
    }

    #[test]
    fn ssim_is_one_for_equal_frames_and_the_luminance_term_for_flat_ones() {
        let flat = |v: u8| Frame { width: 20, height: 15, rgb: vec![[v; 3]; 300] };
        assert_eq!(flat(90).ssim(&flat(90)), 1.0);
        // Flat frames have no variance: SSIM reduces to (2 mx my + C1) / (mx^2 + my^2 + C1).
        let c1 = 6.5025;
        let (x, y) = (100.0, 120.0);
        let want = (2.0 * x * y + c1) / (x * x + y * y + c1);
        assert!((flat(100).ssim(&flat(120)) - want).abs() < 1e-9, "{} vs {want}", flat(100).ssim(&flat(120)));
        // A checkerboard against its inverse (same mean 127.5, variance 127.5^2, covariance
        // -127.5^2 in a window that is half each, up to the window's weights): strongly negative.
        let board = |inv: bool| Frame { width: 16, height: 16, rgb: (0..256).map(|i| if ((i % 16 + i / 16) % 2 == 0) != inv { [255; 3] } else { [0; 3] }).collect() };
        assert!(board(false).ssim(&board(true)) < -0.9);
        // A rectangle: a change outside it does not count; inside, it lowers SSIM and PSNR.
        let (a, mut b) = (board(false), board(false));
        b.rgb[0] = [128; 3];
        let far = Rect { x0: 8, y0: 8, x1: 16, y1: 16 };
        assert_eq!((a.ssim_in(&b, far), a.psnr_in(&b, far)), (1.0, f64::INFINITY));
        let near = Rect { x0: 0, y0: 0, x1: 4, y1: 4 };
        assert!(a.ssim_in(&b, near) < 1.0);
        let mse = (127.0f64 * 127.0) * 3.0 / (3.0 * 16.0);
        assert!((a.psnr_in(&b, near) - 10.0 * (65025.0 / mse).log10()).abs() < 1e-12);
        assert!((a.psnr(&b) - 10.0 * (65025.0 / (mse * 16.0 / 256.0)).log10()).abs() < 1e-12);
    }

    #[test]
    fn look_at_puts_the_target_on_the_minus_z_axis() {
        let m = look_at(DVec3::new(1.0, 2.0, 3.0), DVec3::new(1.0, 2.0, -7.0), DVec3::Y);
        let p = m.transform_point3(DVec3::new(1.0, 2.0, -7.0));
        assert!((p - DVec3::new(0.0, 0.0, -10.0)).length() < 1e-12);
        let s = slerp(DVec3::X, DVec3::Y, 0.5);
        assert!((s - DVec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-12);
    }
}
