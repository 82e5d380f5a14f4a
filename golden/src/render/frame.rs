//! Frames and what the renderer shares: the RGB8 frame with its PSNR (Eq. 10), PNG output, the
//! camera's view matrix, spherical interpolation.

use glam::{DMat4, DVec3, DVec4};

/// An RGB8 frame, row-major, row 0 at the top.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Frame {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<[u8; 3]>,
}

impl Frame {
    /// PSNR (Eq. 10) against a reference: 10 log10(255^2 / MSE) over every channel of every
    /// pixel; infinite for identical frames.
    pub fn psnr(&self, reference: &Frame) -> f64 {
        assert_eq!((self.width, self.height), (reference.width, reference.height));
        let mut se = 0.0;
        for (a, b) in self.rgb.iter().zip(&reference.rgb) {
            for c in 0..3 {
                let d = a[c] as f64 - b[c] as f64;
                se += d * d;
            }
        }
        let mse = se / (3.0 * self.rgb.len() as f64);
        if mse == 0.0 {
            f64::INFINITY
        } else {
            10.0 * (255.0f64 * 255.0 / mse).log10()
        }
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
    fn look_at_puts_the_target_on_the_minus_z_axis() {
        let m = look_at(DVec3::new(1.0, 2.0, 3.0), DVec3::new(1.0, 2.0, -7.0), DVec3::Y);
        let p = m.transform_point3(DVec3::new(1.0, 2.0, -7.0));
        assert!((p - DVec3::new(0.0, 0.0, -10.0)).length() < 1e-12);
        let s = slerp(DVec3::X, DVec3::Y, 0.5);
        assert!((s - DVec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-12);
    }
}
