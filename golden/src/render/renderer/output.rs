//! The frame as 8-bit pixels ([`to_frame`]) and the side-by-side sheet of a reference, its
//! approximation and their difference ([`sheet`]).

use glam::DVec3;

use crate::render::Frame;

/// Camera-space near plane.

/// Clamp and round linear colours to an RGB8 frame.
pub fn to_frame(linear: &[DVec3], width: u32, height: u32) -> Frame {
    #[cfg(target_arch = "x86_64")]
    {
        if std::is_x86_feature_detected!("sse4.1") {
            // SAFETY: the CPU supports SSE4.1, checked just above.
            return unsafe { to_frame_sse41(linear, width, height) };
        }
    }
    to_frame_portable(linear, width, height)
}

/// [`to_frame`] compiled with SSE4.1, where `f64::round` (half away from zero, the same
/// function) is an instruction sequence instead of a libm call.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "sse4.1")]
unsafe fn to_frame_sse41(linear: &[DVec3], width: u32, height: u32) -> Frame {
    to_frame_portable(linear, width, height)
}

#[inline(always)]
fn to_frame_portable(linear: &[DVec3], width: u32, height: u32) -> Frame {
    let q = |v: f64| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    Frame { width, height, rgb: linear.iter().map(|c| [q(c.x), q(c.y), q(c.z)]).collect() }
}


/// A sheet of three frames side by side: reference, approximation, and their absolute
/// difference amplified by `gain`.
pub fn sheet(reference: &Frame, approx: &Frame, gain: f64) -> Frame {
    let (w, h) = (reference.width, reference.height);
    let mut rgb = vec![[0u8; 3]; (3 * w * h) as usize];
    for y in 0..h {
        for x in 0..w {
            let i = (y * w + x) as usize;
            let o = (y * 3 * w) as usize;
            rgb[o + x as usize] = reference.rgb[i];
            rgb[o + (w + x) as usize] = approx.rgb[i];
            rgb[o + (2 * w + x) as usize] = [0, 1, 2].map(|k| ((reference.rgb[i][k] as f64 - approx.rgb[i][k] as f64).abs() * gain).min(255.0) as u8);
        }
    }
    Frame { width: 3 * w, height: h, rgb }
}
