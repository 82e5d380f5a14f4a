//! The spatio-velocity contrast sensitivity function and the conversions from screen motion
//! and texture detail to the units it takes.

use serde::{Deserialize, Serialize};


/// Constants of the CSF.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CsfParams {
    pub c0: f64,
    pub c1: f64,
    pub c2: f64,
    /// Smallest retinal velocity (eye drift), deg/s.
    pub drift: f64,
}

impl Default for CsfParams {
    fn default() -> Self {
        CsfParams { c0: 1.14, c1: 0.67, c2: 1.7, drift: 0.15 }
    }
}

/// Contrast sensitivity at spatial frequency `rho` (cycles/degree) and retinal velocity `v`
/// (degrees/second).
pub fn csf(rho: f64, v: f64, p: &CsfParams) -> f64 {
    let v = v.abs().max(p.drift);
    let k = 6.1 + 7.3 * (p.c2 * v / 3.0).log10().abs().powi(3);
    let rho_max = 45.9 / (p.c2 * v + 2.0);
    let a = 2.0 * std::f64::consts::PI * p.c1 * rho;
    let s = p.c0 * k * p.c2 * v * a * a * (-4.0 * std::f64::consts::PI * p.c1 * rho / rho_max).exp();
    // At frequencies so high that a^2 overflows the exponential has long underflowed: the
    // product is inf x 0; the sensitivity there is 0.
    if s.is_nan() && rho.is_finite() && rho > 0.0 {
        0.0
    } else {
        s
    }
}

/// Screen speed (pixels per frame) to degrees per second.
pub fn degrees_per_second(pixels_per_frame: f64, fps: f64, pixels_per_degree: f64) -> f64 {
    pixels_per_frame * fps / pixels_per_degree
}

/// The finest detail a texture shows on screen, in cycles per degree, when the level it is
/// sampled at has `texels_per_pixel` texels per pixel: half a cycle per texel (Nyquist), so
/// 0.5 x texels per pixel (at most 1 texel per pixel after mip-mapping, so at most 0.5 cycles
/// per pixel) times the pixels per degree.
pub fn texture_cycles_per_degree(texels_per_pixel: f64, pixels_per_degree: f64) -> f64 {
    0.5 * texels_per_pixel.min(1.0) * pixels_per_degree
}
