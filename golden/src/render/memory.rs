//! What a render holds per pixel at its peak, as a bound that `agr render` checks before it
//! starts (and that a test measures against the process's peak resident memory).
//!
//! Per pixel, in bytes (a colour is a `DVec3`, 24; a depth an `f64`, 8; an RGB8 pixel 3):
//!
//! - one [`render_frame`](crate::renderer::render_frame) at its peak: a still frame holds its
//!   colour and depth buffers and the RGB frame, 35; a frame with moving objects (motion blur
//!   by sub-frames) holds the still objects' colour and depth, the accumulator and one
//!   sub-frame's colour and depth, 88;
//! - the frames kept while the next is drawn: the approximation's RGB frame, 3 (the
//!   un-rounded colours are dropped once a frame is rounded, except where a spread-lights run
//!   keeps them);
//! - with `[hvp] spread_lights`: the accumulation buffer, one colour per light, 24 L;
//! - with `--sheet`: the three-panel sheet and the copy its PNG encoder takes, 18.
//!
//! The reference frame is drawn after the approximation, so the two peaks do not add. What does
//! not grow with the pixel count (meshes, textures, ROMs) is not in the bound.

/// What a render keeps, for [`bytes_per_pixel`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderMemory {
    /// Some object moves (motion blur by sub-frames).
    pub moving: bool,
    /// Lights in a spread-lights accumulation buffer (0 without one).
    pub spread_lights: u32,
    /// A difference sheet is written.
    pub sheet: bool,
}

/// A colour (`DVec3`).
pub const COLOUR: u64 = 24;
/// A depth (`f64`).
pub const DEPTH: u64 = 8;
/// An RGB8 pixel.
pub const RGB: u64 = 3;

impl RenderMemory {
    /// The peak of one frame's render, bytes per pixel.
    pub fn frame_peak(moving: bool) -> u64 {
        if moving {
            // still objects' colour + depth, accumulator, one sub-frame's colour + depth
            (COLOUR + DEPTH) + COLOUR + (COLOUR + DEPTH)
        } else {
            COLOUR + DEPTH + RGB
        }
    }

    /// The bound, bytes per pixel.
    pub fn bytes_per_pixel(&self) -> u64 {
        Self::frame_peak(self.moving) + RGB + COLOUR * self.spread_lights as u64 + if self.sheet { 2 * 3 * RGB } else { 0 }
    }

    /// The bound for a `width` x `height` frame, bytes.
    pub fn bytes(&self, width: u32, height: u32) -> u64 {
        self.bytes_per_pixel() * width as u64 * height as u64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_parts_add_up() {
        let still = RenderMemory { moving: false, spread_lights: 0, sheet: false };
        assert_eq!(still.bytes_per_pixel(), 38);
        assert_eq!(RenderMemory { moving: true, sheet: true, ..still }.bytes_per_pixel(), 88 + 3 + 18);
        assert_eq!(RenderMemory { spread_lights: 4, ..still }.bytes(10, 10), (38 + 96) * 100);
    }
}
