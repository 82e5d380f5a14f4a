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

mod load;
mod locate;
mod shapes;
mod spec;
mod types;

pub use shapes::{MeshData, UvMap};
pub use types::*;

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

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
