//! Scene files (TOML): camera, viewing geometry, animation, lights and objects, parsed with
//! serde and validated into a [`Scene`]. Every error names the file, the line and the key.
//!
//! This file holds the scene's types and the validation ([`Scene::parse`]); `spec.rs` the
//! file's serde form (what a scene file may say, with its defaults), `locate.rs` the line
//! lookup that puts a line number into an error, `shapes.rs` the built-in shapes and the UV
//! generation of [`MeshData`].
//!
//! ```toml
//! [camera]
//! position = [0, 2, 8]       # world units
//! look_at = [0, 1, 0]
//! up = [0, 1, 0]             # optional; not zero, not along the view direction
//! fov = 45                   # vertical, degrees
//! viewport = [640, 480]
//! velocity = [0, 0, -2]      # optional, world units per second: the camera (position and
//!                            # look_at together) moves, keeping its direction
//!
//! [viewing]                  # optional: turns pixels into degrees of visual angle
//! distance_m = 0.6           # viewer to display
//! display_width_m = 0.4
//!
//! [animation]                # optional
//! frames = 10
//! fps = 30
//! subframes = 8              # motion-blur sub-frames (for frames with moving objects)
//! shutter = 1.0              # fraction of the frame time the shutter is open
//!
//! [[light]]
//! kind = "directional"       # or "point" with position = [...]
//! direction = [0.4, 0.7, 0.6]   # towards the light
//! color = [1, 1, 1]
//! intensity = 1.0
//!
//! [[object]]
//! name = "teapot"
//! mesh = "../data/teapot.obj"   # relative to the scene file; or shape = "sphere" | "cube" | "plane"
//! position = [0, 0, 0]
//! rotation = [0, 30, 0]      # degrees about x, y, z (applied z, y, x... see `Object::model`)
//! scale = [1, 1, 1]
//! velocity = [2, 0, 0]       # world units per second
//! angular_velocity = [0, 90, 0]   # degrees per second
//! shading = "phong"          # flat | gouraud | phong | fast-phong
//! gouraud_specular = "none"  # none (default: the paper's Eq. 6, no specular at vertices) |
//!                            # vertex (OpenGL's: Blinn specular per vertex, interpolated, added
//!                            # after the texture as GL_SEPARATE_SPECULAR_COLOR does)
//! normals = "cordic"         # linear | slerp | cordic (Phong)
//! pole_axis = "view"         # cordic normals: the camera-space axis of the polar angles' poles:
//!                            # view (z, default) | x | y (see `PoleAxis`)
//! cordic = { preset = "paper", iters = 8 }
//! cull_back = true
//! [object.material]
//! color = [0.8, 0.5, 0.2]
//! ka = 0.1
//! kd = 0.7
//! ks = 0.4
//! shininess = 30
//! texture = "../data/brick.png"
//! wrap = "repeat"            # or clamp
//! filter = "trilinear"       # or bilinear
//! arith = "paper"            # or lerp8
//! k = 0.0                    # MAC weight threshold
//! msbs = 0                   # equal-texel merging
//! uv = "auto"                # auto (the mesh's own, else spherical) | planar | spherical | cylindrical
//! uv_scale = [1, 1]
//! [object.adaptive]          # optional: force a rule of the controller on or off
//! gouraud = "auto"           # auto | on | off; likewise fast_phong, cordic, bilinear
//!
//! [hvp]                      # optional: the controller's rules (golden::hvp::Rules)
//! bilinear_below_csf = 50
//! cordic_iters = [[0, 10], [10, 8], [30, 6]]
//! gouraud_line = { points = [[5, 40], [10, 20], [20, 10], [40, 5], [80, 2.5]] }
//! [[hvp.map]]                # optional: a calibrated control map (`agr hvp calibrate` writes
//! objects = ["teapot"]       # them; golden::hvp::ControlMap) replaces the four rules above
//! distances = [5, 20]        # for the objects it names
//! speeds = [0, 10]
//! modes = [["phong@10", "fast-phong@8"], ["phong@8+bilinear", "gouraud+bilinear"]]
//!
//! [energy]                   # optional: the cost model (golden::hvp::EnergyModel)
//! units = { add = 1, mul = 1.5, div = 4 }
//! ```

use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{DMat4, DVec3};
use serde::Deserialize;

use crate::cordic::{CordicParams, Preset};
use crate::interp::{Interp, InterpConfig};
use crate::texture::{FilterConfig, FilterUnit, Sampler, Texture};

mod locate;
mod shapes;
mod spec;

use locate::locate;
pub use shapes::MeshData;
use spec::*;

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

fn d3(v: [f64; 3]) -> DVec3 {
    DVec3::from_array(v)
}

fn one() -> f64 {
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

/// How texture coordinates are made for a mesh without its own.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum UvMap {
    Auto,
    Planar,
    Spherical,
    Cylindrical,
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

impl Scene {
    /// Whether `o` moves on screen: it moves, or the camera does (either way it is drawn
    /// at every motion-blur sub-frame).
    pub fn in_motion(&self, o: &Object) -> bool {
        o.moving() || self.camera.moving()
    }

    /// Read and validate a scene file.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let file = path.display().to_string();
        // No key: the file itself could not be read.
        let text = std::fs::read_to_string(path).map_err(|e| SceneError { file: file.clone(), line: None, key: String::new(), message: e.to_string() })?;
        Scene::parse(&text, path)
    }

    /// Parse scene text; relative paths are relative to `path`'s folder.
    pub fn parse(text: &str, path: &Path) -> Result<Scene, SceneError> {
        let file = path.display().to_string();
        let de = toml::Deserializer::new(text);
        let spec: SceneSpec = serde_path_to_error::deserialize(de).map_err(|e| {
            let key = e.path().to_string();
            let inner = e.into_inner();
            let line = inner.span().map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1).or_else(|| locate(text, &key));
            SceneError { file: file.clone(), line, key, message: inner.message().trim().to_string() }
        })?;
        let err = |key: String, message: String| SceneError { file: file.clone(), line: locate(text, &key), key, message };
        let dir = path.parent().unwrap_or(Path::new("."));
        let c = &spec.camera;
        if !(c.fov > 0.0 && c.fov < 180.0) {
            return Err(err("camera.fov".into(), format!("{} is not in (0, 180) degrees", c.fov)));
        }
        if c.viewport.iter().any(|&v| v == 0 || v > 8192) {
            return Err(err("camera.viewport".into(), format!("{:?} must be 1..=8192 pixels each way", c.viewport)));
        }
        if c.velocity.iter().any(|v| !(v.is_finite() && v.abs() <= MAX_COORD)) {
            return Err(err("camera.velocity".into(), format!("{:?} must be finite world units per second, each at most {MAX_COORD:e}", c.velocity)));
        }
        if d3(c.position) == d3(c.look_at) {
            return Err(err("camera.look_at".into(), "equals the camera position".into()));
        }
        // The view matrix needs an up vector that is not along the view direction (else every
        // pixel would be black and no error said so).
        let (view, up) = (d3(c.look_at) - d3(c.position), d3(c.up));
        if !up.is_finite() || view.cross(up).length() <= 1e-9 * view.length() * up.length() {
            return Err(err("camera.up".into(), format!("{:?} is zero or along the view direction (from position to look_at); give an up vector across it", c.up)));
        }
        let a = &spec.animation;
        if a.frames == 0 || !(a.fps > 0.0) || a.subframes == 0 || a.subframes > 256 || !(a.shutter > 0.0 && a.shutter <= 1.0) {
            return Err(err("animation".into(), "frames and subframes (at most 256) must be positive, fps positive, shutter in (0, 1]".into()));
        }
        if !(spec.viewing.distance_m > 0.0 && spec.viewing.display_width_m > 0.0) {
            return Err(err("viewing".into(), "distance_m and display_width_m must be positive".into()));
        }
        let mut lights = Vec::new();
        for (i, l) in spec.lights.iter().enumerate() {
            lights.push(match l {
                LightSpec::Directional { direction, color, intensity } => {
                    let d = d3(*direction);
                    if !(d.length() > 0.0) {
                        return Err(err(format!("light[{i}].direction"), "has no direction".into()));
                    }
                    Light::Directional { direction: d.normalize(), color: d3(*color) * *intensity }
                }
                LightSpec::Point { position, color, intensity } => Light::Point { position: d3(*position), color: d3(*color) * *intensity },
            });
        }
        let mut objects = Vec::new();
        for (i, o) in spec.objects.iter().enumerate() {
            let key = |k: &str| format!("object[{i}].{k}");
            // A name is how rules, control maps and reports find an object: one object each.
            if let Some(first) = spec.objects[..i].iter().position(|p| p.name == o.name) {
                return Err(err(key("name"), format!("`{}` is the name of object[{first}] already: every object needs a name of its own", o.name)));
            }
            if let Some(sg) = o.segments.filter(|&sg| sg == 0 || sg > MAX_SEGMENTS) {
                return Err(err(key("segments"), format!("{sg} is outside 1..={MAX_SEGMENTS}")));
            }
            let n = o.segments.unwrap_or(16);
            let mut mesh = match (&o.mesh, o.shape) {
                (Some(m), None) => {
                    let p = dir.join(m);
                    let mesh = crate::mesh::Mesh::load_obj(&p).map_err(|e| err(key("mesh"), e.to_string()))?;
                    // The file's normals when it has them, else area-weighted ones.
                    let normals = match &mesh.normals {
                        Some(n) => n.clone(),
                        None => mesh.vertex_normals().into_iter().map(|n| n.unwrap_or(DVec3::Y)).collect(),
                    };
                    MeshData { positions: mesh.positions, normals, uvs: mesh.uvs, triangles: mesh.triangles }
                }
                (None, Some(ShapeSpec::Sphere)) => MeshData::sphere(n.max(8)),
                (None, Some(ShapeSpec::Cube)) => MeshData::cube(o.segments.unwrap_or(1)),
                (None, Some(ShapeSpec::Plane)) => MeshData::plane(o.segments.unwrap_or(1)),
                _ => return Err(err(key("mesh"), "give exactly one of `mesh` (an OBJ file) and `shape` (sphere, cube, plane)".into())),
            };
            // Placement and motion: finite and within MAX_COORD (1e300 overflowed the
            // transforms into NaN pixels without a word), and no scale of 0 (a degenerate
            // model matrix).
            for (k, v) in [("position", o.position), ("rotation", o.rotation), ("scale", o.scale), ("velocity", o.velocity), ("angular_velocity", o.angular_velocity)] {
                if v.iter().any(|x| !x.is_finite() || x.abs() > MAX_COORD) {
                    return Err(err(key(k), format!("{v:?}: every component must be a finite number of magnitude at most {MAX_COORD:e}")));
                }
            }
            if o.scale.contains(&0.0) {
                return Err(err(key("scale"), format!("{:?}: a scale of 0 flattens the object", o.scale)));
            }
            let m = &o.material;
            for (k, v) in [("ka", m.ka), ("kd", m.kd), ("ks", m.ks)] {
                if !(v >= 0.0 && v.is_finite()) {
                    return Err(err(key(&format!("material.{k}")), format!("{v} must be a non-negative number")));
                }
            }
            if !(m.shininess >= 1.0) {
                return Err(err(key("material.shininess"), format!("{} must be at least 1", m.shininess)));
            }
            let texture = match &m.texture {
                None => None,
                Some(t) => {
                    let p = dir.join(t);
                    let tex = Texture::load(&p).map_err(|e| err(key("material.texture"), e.to_string()))?;
                    if !(0.0..=1.0).contains(&m.k) {
                        return Err(err(key("material.k"), format!("{} is outside [0, 1]", m.k)));
                    }
                    let mut cfg = FilterConfig::preset(crate::texture::TexturePreset::Paper);
                    cfg.arith = m.arith;
                    cfg.channels = tex.channels;
                    cfg.texel_bits = tex.bits;
                    cfg.weight_threshold = FilterConfig::threshold_raw(m.k, cfg.frac_bits);
                    cfg.merge_msbs = m.msbs;
                    if m.msbs > tex.bits {
                        return Err(err(key("material.msbs"), format!("{} is more than the texture's {} bits per texel", m.msbs, tex.bits)));
                    }
                    let unit = FilterUnit::new(cfg).map_err(|e| err(key(&format!("material.{}", e.param)), e.message))?;
                    if mesh.uvs.is_none() || m.uv != UvMap::Auto {
                        mesh.generate_uvs(m.uv);
                    }
                    Some((Arc::new(tex), Sampler { unit, filter: m.filter, wrap: m.wrap }))
                }
            };
            let cordic = match (o.normals, &o.cordic) {
                (NormalMode::Cordic, spec) => {
                    let s = spec.clone().unwrap_or_default();
                    let params = CordicParams { preset: s.preset.or(if s.width.is_none() { Some(Preset::Paper) } else { None }), width: s.width, rom_iterations: s.rom_iterations, ..Default::default() };
                    let (cfg, _) = params.resolve().map_err(|e| err(key(&format!("cordic.{}", e.param)), e.message))?;
                    let interp = Interp::new(InterpConfig::for_cordic(cfg.clone(), 12)).map_err(|e| err(key(&format!("cordic.{}", e.param)), e.message))?;
                    let iters = s.iters.unwrap_or(cfg.iterations);
                    if iters < cfg.rom_iterations || iters > cfg.iterations {
                        return Err(err(key("cordic.iters"), format!("{iters} is outside {}..={}", cfg.rom_iterations, cfg.iterations)));
                    }
                    Some((Arc::new(interp), iters))
                }
                (_, Some(_)) => return Err(err(key("cordic"), "applies only with normals = \"cordic\"".into())),
                _ => None,
            };
            objects.push(Object {
                name: o.name.clone(),
                mesh: Arc::new(mesh),
                position: d3(o.position),
                rotation: d3(o.rotation),
                scale: d3(o.scale),
                velocity: d3(o.velocity),
                angular_velocity: d3(o.angular_velocity),
                shading: o.shading,
                gouraud_specular: o.gouraud_specular,
                normals: o.normals,
                pole_axis: o.pole_axis,
                cordic,
                cull_back: o.cull_back,
                material: Material { color: d3(m.color), ka: m.ka, kd: m.kd, ks: m.ks, shininess: m.shininess, texture, uv_scale: m.uv_scale },
                overrides: o.adaptive,
            });
        }
        spec.hvp.validate().map_err(|e| err(format!("hvp.{}", e.param), e.message))?;
        for (k, m) in spec.hvp.maps.iter().enumerate() {
            if let Some(n) = m.objects.iter().find(|n| !objects.iter().any(|o: &Object| &o.name == *n)) {
                return Err(err("hvp.map".into(), format!("map {k} is for object `{n}`, which the scene does not have")));
            }
        }
        spec.energy.units.validate().map_err(|e| err(format!("energy.units.{}", e.param), e.message))?;
        Ok(Scene {
            file: path.to_path_buf(),
            camera: Camera { position: d3(c.position), look_at: d3(c.look_at), up: d3(c.up), fov_deg: c.fov, width: c.viewport[0], height: c.viewport[1], velocity: d3(c.velocity) },
            viewing: spec.viewing,
            animation: spec.animation,
            background: d3(spec.background),
            ambient: spec.ambient,
            lights,
            objects,
            rules: spec.hvp,
            energy: spec.energy,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = "[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 45\nviewport = [64, 48]\n\n[[light]]\nkind = \"directional\"\ndirection = [0, 0, 1]\n\n[[object]]\nname = \"a\"\nshape = \"sphere\"\n\n[[object]]\nname = \"b\"\nshape = \"cube\"\n[object.material]\nks = 0.5\n";

    #[test]
    fn parses_and_names_file_line_and_key_on_errors() {
        let s = Scene::parse(BASE, Path::new("s.toml")).unwrap();
        assert_eq!(s.objects.len(), 2);
        assert_eq!(s.objects[1].material.ks, 0.5);
        let bad = BASE.replace("ks = 0.5", "ks = \"x\"");
        let e = Scene::parse(&bad, Path::new("s.toml")).unwrap_err();
        assert_eq!((e.key.as_str(), e.line), ("object[1].material.ks", Some(19)), "{e}");
        let bad = BASE.replace("ks = 0.5", "ks = -1");
        let e = Scene::parse(&bad, Path::new("s.toml")).unwrap_err();
        assert_eq!((e.key.as_str(), e.line), ("object[1].material.ks", Some(19)), "{e}");
        let bad = BASE.replace("fov = 45", "fov = 200");
        let e = Scene::parse(&bad, Path::new("s.toml")).unwrap_err();
        assert_eq!((e.key.as_str(), e.line), ("camera.fov", Some(4)), "{e}");
        assert!(e.to_string().starts_with("s.toml:4: `camera.fov`"), "{e}");
        let bad = BASE.replace("shape = \"cube\"", "shape = \"cube\"\ncolour = 1");
        let e = Scene::parse(&bad, Path::new("s.toml")).unwrap_err();
        assert!(e.message.contains("colour") && e.line == Some(18), "{e}");
        let bad = BASE.replace("shape = \"sphere\"", "mesh = \"nope.obj\"");
        let e = Scene::parse(&bad, Path::new("s.toml")).unwrap_err();
        assert_eq!(e.key, "object[0].mesh");
        assert!(e.message.contains("nope.obj"), "{e}");
        // An up vector along the view direction (looking straight down with the default up,
        // or an explicit up of zero or along the view) leaves no view matrix.
        for (from, to) in [("position = [0, 0, 5]", "position = [0, 5, 0]"), ("fov = 45", "fov = 45\nup = [0, 0, 0]"), ("fov = 45", "fov = 45\nup = [0, 0, -2]")] {
            let e = Scene::parse(&BASE.replace(from, to), Path::new("s.toml")).unwrap_err();
            assert_eq!(e.key, "camera.up", "{to}: {e}");
        }
        // Placement and motion out of range, or a zero scale: errors naming the key and line.
        for (to, key) in [("scale = [0, 0, 0]", "object[1].scale"), ("velocity = [1e300, 0, 0]", "object[1].velocity"), ("position = [0, nan, 0]", "object[1].position"), ("angular_velocity = [0, inf, 0]", "object[1].angular_velocity")] {
            let e = Scene::parse(&BASE.replace("shape = \"cube\"", &format!("shape = \"cube\"\n{to}")), Path::new("s.toml")).unwrap_err();
            assert_eq!((e.key.as_str(), e.line), (key, Some(18)), "{to}: {e}");
        }
        let e = Scene::parse(&BASE.replace("fov = 45", "fov = 45\nup = [0, 0, 1]"), Path::new("s.toml")).unwrap_err();
        assert_eq!(e.line, Some(5), "{e}");
        assert!(Scene::parse(&BASE.replace("fov = 45", "fov = 45\nup = [1, 1, 0]"), Path::new("s.toml")).is_ok());
    }

    #[test]
    fn a_control_map_in_the_scene_names_its_objects() {
        let map = "\n[[hvp.map]]\nobjects = [\"a\"]\ndistances = [1]\nspeeds = [0]\nmodes = [[\"gouraud\"]]\n";
        let s = Scene::parse(&format!("{BASE}{map}"), Path::new("s.toml")).unwrap();
        assert_eq!(s.rules.map_for("a").unwrap().modes[0][0].to_string(), "gouraud");
        let e = Scene::parse(&format!("{BASE}{}", map.replace("[\"a\"]", "[\"z\"]")), Path::new("s.toml")).unwrap_err();
        assert!(e.key == "hvp.map" && e.message.contains("`z`"), "{e}");
        let e = Scene::parse(&format!("{BASE}{}", map.replace("gouraud", "gouraud@")), Path::new("s.toml")).unwrap_err();
        assert!(e.key.starts_with("hvp.map") && e.line == Some(25), "{e:?}");
    }

    #[test]
    fn pixels_per_degree_from_the_viewing_geometry() {
        // 0.4 m over 640 px at 0.6 m: tan(1 deg) 0.6 / (0.4 / 640) = 16.76 px per degree.
        let v = Viewing::default();
        assert!((v.pixels_per_degree(640) - 16.757).abs() < 0.01);
    }
}
