//! The golden renderer: a [`Scene`] through the bit-accurate units, frame by frame.
//!
//! Per frame: the still objects are drawn once into a base layer (colour and depth); when
//! objects move, each of `subframes` sub-frames copies the base, draws the moving objects at
//! their sub-frame time (spread over the shutter interval) and adds the result into an
//! accumulation buffer whose mean is the frame (motion blur). A still scene draws one
//! sub-frame. Per object and triangle: camera-space transform, optional back-face culling,
//! clipping against the near plane, projection, and the DDA of [`crate::raster`], in
//! horizontal bands of the frame drawn in parallel (rayon; every pixel belongs to one band, so
//! the result does not depend on the thread count).
//!
//! Shading (Eq. 1 with Blinn's N.H; the viewer direction V is constant per object, from the
//! object's centre to the eye, so H is constant per directional light, as the paper assumes):
//!
//! - flat: one evaluation per triangle, face normal at the centroid;
//! - Gouraud: Eq. 1 without the specular term at each vertex, the light intensity
//!   interpolated (the material colour and texture applied per pixel); with
//!   `gouraud_specular = "vertex"` (OpenGL's model) the specular term too, per vertex,
//!   interpolated as a second colour and added after the material colour and texture;
//! - Phong: per pixel with the normal from f64 linear interpolation + normalization, f64
//!   slerp across each span, or the bit-accurate CORDIC vector interpolator over each span
//!   (its polar angles' poles on the object's [`crate::scene::PoleAxis`]);
//! - Fast Phong: Phong with (N.H)^s replaced by Eq. 11. The paper prints Eq. 11 as
//!   ns / ((N.H) - (N.H) ns + ns), which is ns (not 1) at N.H = 1; the operation count it gives
//!   (one multiplication, subtraction, addition and division) is that of Schlick's
//!   t / (n - n t + t) with t = N.H, which is what this uses.
//!
//! Textures are sampled through the bit-accurate [`Sampler`], with perspective-correct
//! coordinates and the LOD from their screen-space derivatives; the texel modulates the
//! material colour. Normals and Gouraud intensities are interpolated linearly in screen space,
//! as the paper's DDA does.

mod draw;
mod frame_pass;
mod options;
mod output;

pub use frame_pass::render_frame;
pub use options::*;
pub use output::{sheet, to_frame};
