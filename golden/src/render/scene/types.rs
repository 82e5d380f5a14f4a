//! The types of a loaded scene: camera, lights, objects and their materials, shading and
//! normal modes, animation, and the error a bad scene file gets.

use std::path::PathBuf;
use std::sync::Arc;

use glam::{DMat4, DVec3};
use serde::Deserialize;

use crate::interp::Interp;
use super::shapes::MeshData;
use crate::texture::{Sampler, Texture};


/// Largest magnitude of an object's position, rotation (degrees), scale, velocity (units per
/// second) and angular velocity (degrees per second) components.
pub const MAX_COORD: f64 = 1e9;

/// Most segments a built-in shape takes (a sphere of 1,024 has half a million vertices).
pub const MAX_SEGMENTS: u32 = 1024;

/// A scene that cannot be used: file, line (when known), key, what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}{}: {}{message}", line.map(|l| format!(":{l}")).unwrap_or_default(), if key.is_empty() { String::new() } else { format!("`{key}`: ") })]
pub struct SceneError {
    pub file: String,
    pub line: Option<usize>,
    pub key: String,
    pub message: String,
}

pub(super) fn d3(v: [f64; 3]) -> DVec3 {
    DVec3::from_array(v)
}

pub(super) fn one() -> f64 {
    1.0
}

/// The viewing geometry that turns pixels into degrees of visual angle.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Viewing {
    /// Viewer to display, metres.
    pub distance_m: f64,
    /// Width of the displayed viewport, metres.
    pub display_width_m: f64,
}

impl Default for Viewing {
    fn default() -> Self {
        Viewing { distance_m: 0.6, display_width_m: 0.4 }
    }
}

impl Viewing {
    /// Pixels per degree of visual angle at the centre of a viewport `width` pixels wide.
    pub fn pixels_per_degree(&self, width: u32) -> f64 {
        let px_m = self.display_width_m / width as f64;
        1.0f64.to_radians().tan() * self.distance_m / px_m
    }
}

/// Frames, rate, motion blur.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Animation {
    #[serde(default = "one_u32")]
    pub frames: u32,
    #[serde(default = "fps")]
    pub fps: f64,
    #[serde(default = "subframes")]
    pub subframes: u32,
    #[serde(default = "one")]
    pub shutter: f64,
}

fn one_u32() -> u32 {
    1
}
fn fps() -> f64 {
    30.0
}
fn subframes() -> u32 {
    8
}

impl Default for Animation {
    fn default() -> Self {
        Animation { frames: 1, fps: 30.0, subframes: 8, shutter: 1.0 }
    }
}

/// A light: colour times intensity, and where it is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Light {
    /// Towards the light, unit length.
    Directional { direction: DVec3, color: DVec3 },
    Point { position: DVec3, color: DVec3 },
}

/// Shading algorithm of an object.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ShadingMode {
    /// One lighting evaluation per triangle (at its centroid, face normal).
    Flat,
    /// Eq. 1 per vertex without the specular term, intensities interpolated.
    Gouraud,
    /// Eq. 1 per pixel, the normal interpolated.
    Phong,
    /// Phong with the specular power replaced by Eq. 11.
    FastPhong,
}

/// The specular term of a Gouraud object.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum GouraudSpecular {
    /// None: the paper's vertex model (Eq. 6) has no specular term, so a Gouraud object with
    /// k_s > 0 loses its highlight.
    #[default]
    None,
    /// OpenGL's fixed-function model: Eq. 1's specular term (Blinn's N.H) per vertex and light,
    /// interpolated as a separate colour and added after the material colour and texture
    /// (`GL_SEPARATE_SPECULAR_COLOR`), as the Phong pixels add it.
    Vertex,
}

/// The camera-space axis the CORDIC vector interpolator's polar angles have their poles on.
/// The hardware is the same for each: the axis is a relabelling of x, y, z (a cyclic one, so
/// handedness is kept) before the polar conversion and after the rotation.
///
/// Linear interpolation of (theta, phi) between two normals near a pole goes around the pole
/// instead of across it, so the normals there are the least accurate. Normals that face the
/// viewer cluster around the view axis: `view` (the default, the first implementation's
/// choice) puts the poles in the middle of every surface that faces the camera; `x` and `y`,
/// perpendicular to the view direction, put them on the silhouette, where normals are
/// perpendicular to the view.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PoleAxis {
    /// The view axis (camera-space z).
    #[default]
    View,
    /// Camera-space x (horizontal on screen): poles on the left and right silhouettes.
    X,
    /// Camera-space y (vertical on screen): poles on the top and bottom silhouettes.
    Y,
}

crate::str_enum!(PoleAxis { View = "view", X = "x", Y = "y" });

impl PoleAxis {
    /// Camera-space vector to the interpolator's frame (the pole axis becomes its z).
    pub fn to_frame(self, v: [f64; 3]) -> [f64; 3] {
        match self {
            PoleAxis::View => v,
            PoleAxis::X => [v[1], v[2], v[0]],
            PoleAxis::Y => [v[2], v[0], v[1]],
        }
    }

    /// The interpolator's frame back to camera space (the inverse of [`PoleAxis::to_frame`]).
    pub fn from_frame(self, v: [f64; 3]) -> [f64; 3] {
        match self {
            PoleAxis::View => v,
            PoleAxis::X => [v[2], v[0], v[1]],
            PoleAxis::Y => [v[1], v[2], v[0]],
        }
    }
}

/// Where a Phong pixel's normal comes from.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum NormalMode {
    /// f64 linear interpolation, then normalization.
    Linear,
    /// f64 spherical interpolation over each span.
    Slerp,
    /// The bit-accurate CORDIC vector interpolator.
    Cordic,
}


/// An object's material; the texture comes with its sampler.
#[derive(Clone, Debug)]
pub struct Material {
    pub color: DVec3,
    pub ka: f64,
    pub kd: f64,
    pub ks: f64,
    pub shininess: f64,
    pub texture: Option<(Arc<Texture>, Sampler)>,
    pub uv_scale: [f64; 2],
}

/// A validated object.
#[derive(Clone, Debug)]
pub struct Object {
    pub name: String,
    pub mesh: Arc<MeshData>,
    pub position: DVec3,
    /// Degrees about x, y, z.
    pub rotation: DVec3,
    pub scale: DVec3,
    pub velocity: DVec3,
    pub angular_velocity: DVec3,
    pub shading: ShadingMode,
    /// The specular term when the object is drawn Gouraud (its own mode or the controller's).
    pub gouraud_specular: GouraudSpecular,
    pub normals: NormalMode,
    /// The axis of the CORDIC normals' poles.
    pub pole_axis: PoleAxis,
    /// The CORDIC interpolator and its runtime iterations (Phong with `normals = "cordic"`).
    pub cordic: Option<(Arc<Interp>, u32)>,
    pub cull_back: bool,
    pub material: Material,
    pub overrides: crate::hvp::Overrides,
}

impl Object {
    /// Whether the object moves.
    pub fn moving(&self) -> bool {
        self.velocity != DVec3::ZERO || self.angular_velocity != DVec3::ZERO
    }

    /// Object to world at time t (seconds): scale, then rotation about x, y, z (in that order),
    /// then translation; motion adds velocity t and angular velocity t.
    pub fn model(&self, t: f64) -> DMat4 {
        let r = (self.rotation + self.angular_velocity * t) * (std::f64::consts::PI / 180.0);
        DMat4::from_translation(self.position + self.velocity * t)
            * DMat4::from_rotation_z(r.z)
            * DMat4::from_rotation_y(r.y)
            * DMat4::from_rotation_x(r.x)
            * DMat4::from_scale(self.scale)
    }
}

/// The camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub position: DVec3,
    pub look_at: DVec3,
    pub up: DVec3,
    pub fov_deg: f64,
    pub width: u32,
    pub height: u32,
    /// World units per second: position and look_at move together (the camera travels
    /// without turning).
    pub velocity: DVec3,
}

impl Camera {
    /// The eye at time `t`, seconds.
    pub fn eye(&self, t: f64) -> DVec3 {
        self.position + self.velocity * t
    }

    /// The view matrix at time `t`.
    pub fn view(&self, t: f64) -> DMat4 {
        crate::render::look_at(self.eye(t), self.look_at + self.velocity * t, self.up)
    }

    pub fn moving(&self) -> bool {
        self.velocity != DVec3::ZERO
    }
}

/// A validated scene.
#[derive(Clone, Debug)]
pub struct Scene {
    pub file: PathBuf,
    pub camera: Camera,
    pub viewing: Viewing,
    pub animation: Animation,
    pub background: DVec3,
    pub ambient: f64,
    pub lights: Vec<Light>,
    pub objects: Vec<Object>,
    pub rules: crate::hvp::Rules,
    pub energy: crate::hvp::EnergyModel,
}
