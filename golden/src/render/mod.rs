//! The golden renderer: the software around the units that turns a scene into frames through
//! them.
//!
//! - [`scene`]: scene files (TOML), validated into a [`scene::Scene`];
//! - [`mesh`]: OBJ meshes with vertex normals;
//! - [`raster`]: the paper's DDA scan conversion;
//! - [`renderer`]: the frame loop, shading through the bit-accurate units, operation counters
//!   and unit traces;
//! - [`calibrate`]: the control maps of the adaptive controller measured on rendered frames;
//! - [`adaptive`]: the perception-driven adaptive renderer (the HVP rules of
//!   [`crate::perception`] choose each object's modes per frame);
//! - [`frame`]: the RGB8 frame with its PSNR, PNG output, the camera's view matrix, spherical
//!   interpolation (its items are re-exported here);
//! - [`normal_angles`]: the paper's Fig. 14 study of the interpolator over a mesh's edges;
//! - [`memory`]: the bound on what a render holds per pixel;
//! - [`visible`]: the error as the eye sees it (weighted band by band with the CSF).
//!
//! The renderer uses the units' public API ([`crate::units`]) and the perception models; the
//! units never use it.

pub mod adaptive;
pub mod calibrate;
pub mod frame;
pub mod normal_angles;
pub mod memory;
pub mod mesh;
pub mod raster;
pub mod renderer;
pub mod scene;
pub mod visible;

pub use frame::*;
