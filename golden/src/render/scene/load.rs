//! A scene from its TOML file ([`Scene::parse`], [`Scene::load`]): the file's tables checked and
//! turned into the scene's types, meshes and textures found relative to the file.

use std::path::Path;
use std::sync::Arc;

use glam::DVec3;

use crate::cordic::{CordicParams, Preset, RotationParams};
use crate::interp::{Interp, InterpConfig};
use crate::texture::{FilterConfig, FilterUnit, Sampler, Texture};

use super::locate::locate;
use super::shapes::{MeshData, UvMap};
use super::spec::*;
use super::types::*;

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
                    let params = CordicParams { rotation: RotationParams { preset: s.preset.or(if s.width.is_none() { Some(Preset::Paper) } else { None }), width: s.width, ..Default::default() }, rom_iterations: s.rom_iterations, ..Default::default() };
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
