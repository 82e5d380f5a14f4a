//! The serde form of a scene file: what each table may say and its defaults. [`super::Scene::parse`]
//! validates it into the scene's types.

use std::path::PathBuf;

use serde::Deserialize;

use super::types::{one, Animation, GouraudSpecular, NormalMode, PoleAxis, ShadingMode, Viewing};
use super::shapes::UvMap;
use crate::cordic::Preset;
use crate::texture::{Arith, Filter, Wrap};

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct SceneSpec {
    pub(super) camera: CameraSpec,
    #[serde(default)]
    pub(super) viewing: Viewing,
    #[serde(default)]
    pub(super) animation: Animation,
    #[serde(default = "default_background")]
    pub(super) background: [f64; 3],
    /// Ambient light intensity I_a.
    #[serde(default = "one")]
    pub(super) ambient: f64,
    #[serde(default, rename = "light")]
    pub(super) lights: Vec<LightSpec>,
    #[serde(default, rename = "object")]
    pub(super) objects: Vec<ObjectSpec>,
    /// The adaptive controller's decision rules (the paper's by default).
    #[serde(default)]
    pub(super) hvp: crate::hvp::Rules,
    /// The energy model's unit costs (the paper's by default).
    #[serde(default)]
    pub(super) energy: crate::hvp::EnergyModel,
}

fn default_background() -> [f64; 3] {
    [0.0, 0.0, 0.0]
}
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub(super) struct CameraSpec {
    pub(super) position: [f64; 3],
    pub(super) look_at: [f64; 3],
    #[serde(default = "up")]
    pub(super) up: [f64; 3],
    pub(super) fov: f64,
    pub(super) viewport: [u32; 2],
    #[serde(default)]
    pub(super) velocity: [f64; 3],
}

fn up() -> [f64; 3] {
    [0.0, 1.0, 0.0]
}

#[derive(Deserialize, Debug, Clone)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub(super) enum LightSpec {
    Directional {
        direction: [f64; 3],
        #[serde(default = "white")]
        color: [f64; 3],
        #[serde(default = "one")]
        intensity: f64,
    },
    Point {
        position: [f64; 3],
        #[serde(default = "white")]
        color: [f64; 3],
        #[serde(default = "one")]
        intensity: f64,
    },
}

fn white() -> [f64; 3] {
    [1.0, 1.0, 1.0]
}

#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub(super) enum ShapeSpec {
    Sphere,
    Cube,
    Plane,
}

#[derive(Deserialize, Debug, Clone, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct CordicSpec {
    pub(super) preset: Option<Preset>,
    pub(super) width: Option<u32>,
    pub(super) rom_iterations: Option<u32>,
    pub(super) iters: Option<u32>,
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub(super) struct MaterialSpec {
    #[serde(default = "grey")]
    pub(super) color: [f64; 3],
    #[serde(default = "ka")]
    pub(super) ka: f64,
    #[serde(default = "kd")]
    pub(super) kd: f64,
    #[serde(default = "ks")]
    pub(super) ks: f64,
    #[serde(default = "shininess")]
    pub(super) shininess: f64,
    pub(super) texture: Option<PathBuf>,
    #[serde(default = "repeat")]
    pub(super) wrap: Wrap,
    #[serde(default = "trilinear")]
    pub(super) filter: Filter,
    #[serde(default = "paper")]
    pub(super) arith: Arith,
    #[serde(default)]
    pub(super) k: f64,
    #[serde(default)]
    pub(super) msbs: u32,
    #[serde(default = "auto")]
    pub(super) uv: UvMap,
    #[serde(default = "uv_scale")]
    pub(super) uv_scale: [f64; 2],
}

fn grey() -> [f64; 3] {
    [0.8, 0.8, 0.8]
}
fn ka() -> f64 {
    0.1
}
fn kd() -> f64 {
    0.7
}
fn ks() -> f64 {
    0.3
}
fn shininess() -> f64 {
    20.0
}
fn repeat() -> Wrap {
    Wrap::Repeat
}
fn trilinear() -> Filter {
    Filter::Trilinear
}
fn paper() -> Arith {
    Arith::Paper
}
fn auto() -> UvMap {
    UvMap::Auto
}
fn uv_scale() -> [f64; 2] {
    [1.0, 1.0]
}

impl Default for MaterialSpec {
    fn default() -> Self {
        toml::from_str("").expect("every material field has a default")
    }
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub(super) struct ObjectSpec {
    pub(super) name: String,
    pub(super) mesh: Option<PathBuf>,
    pub(super) shape: Option<ShapeSpec>,
    /// Subdivisions of a built-in shape.
    pub(super) segments: Option<u32>,
    #[serde(default)]
    pub(super) position: [f64; 3],
    #[serde(default)]
    pub(super) rotation: [f64; 3],
    #[serde(default = "white")]
    pub(super) scale: [f64; 3],
    #[serde(default)]
    pub(super) velocity: [f64; 3],
    #[serde(default)]
    pub(super) angular_velocity: [f64; 3],
    #[serde(default = "phong")]
    pub(super) shading: ShadingMode,
    #[serde(default)]
    pub(super) gouraud_specular: GouraudSpecular,
    #[serde(default = "linear")]
    pub(super) normals: NormalMode,
    #[serde(default)]
    pub(super) pole_axis: PoleAxis,
    pub(super) cordic: Option<CordicSpec>,
    #[serde(default)]
    pub(super) cull_back: bool,
    #[serde(default)]
    pub(super) material: MaterialSpec,
    /// Force each adaptive rule on or off for this object (default: the controller decides).
    #[serde(default)]
    pub(super) adaptive: crate::hvp::Overrides,
}

fn phong() -> ShadingMode {
    ShadingMode::Phong
}
fn linear() -> NormalMode {
    NormalMode::Linear
}
