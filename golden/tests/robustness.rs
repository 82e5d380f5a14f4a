//! Every parser of the golden crate, tried with what a user can hand it: arbitrary bytes, and
//! valid inputs with one value broken. None panics or hangs, and each refusal names the file
//! (and, for a scene, the line and the key).

use std::path::{Path, PathBuf};

use golden::scene::Scene;
use proptest::prelude::*;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../data").join(name)
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("agr-robust-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A valid scene that uses every section: camera, animation, viewing, lights of both kinds,
/// a mesh, the three shapes, a texture, CORDIC normals, adaptive overrides, rules.
const SCENE: &str = r#"[camera]
position = [0, 2, 8]
look_at = [0, 0, 0]
fov = 45
viewport = [64, 48]

[animation]
frames = 2
fps = 30
subframes = 2

[viewing]
distance_m = 0.6
display_width_m = 0.4

[[light]]
kind = "directional"
direction = [0.3, 0.8, 0.5]

[[light]]
kind = "point"
position = [2, 3, 4]
intensity = 0.5

[[object]]
name = "teapot"
mesh = "teapot.obj"
normals = "cordic"
velocity = [3, 0, 0]
[object.material]
ks = 0.5
shininess = 30

[[object]]
name = "cube"
shape = "cube"
segments = 2
angular_velocity = [0, 90, 0]
[object.material]
texture = "brick.png"
filter = "trilinear"
k = 0.05
[object.adaptive]
bilinear = "off"

[[object]]
name = "ball"
shape = "sphere"
scale = [1, 1, 1]

[hvp]
fast_phong_speed = 0.5
"#;

/// Values a user might type where a value goes.
fn a_value() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("0".to_string()),
        Just("-1".to_string()),
        Just("1e309".to_string()),
        Just("4294967296".to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("\"\"".to_string()),
        Just("\"x\"".to_string()),
        Just("[]".to_string()),
        Just("[1, 2]".to_string()),
        Just("[1e300, -1e300, 0]".to_string()),
        Just("{}".to_string()),
        Just("true".to_string()),
        (-1e12f64..1e12).prop_map(|v| format!("{v}")),
        any::<u32>().prop_map(|v| v.to_string()),
        "[a-z/._]{0,12}".prop_map(|s| format!("\"{s}\"")),
    ]
}

fn check_scene_error(text: &str, file: &Path) {
    match Scene::parse(text, file) {
        Ok(_) => {}
        Err(e) => {
            let m = e.to_string();
            assert!(m.starts_with(&file.display().to_string()), "the error names the file: {m}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn a_scene_of_arbitrary_text_is_refused_naming_the_file(text in "\\PC{0,400}") {
        check_scene_error(&text, &data("robust.toml"));
    }

    #[test]
    fn a_scene_with_one_value_broken_is_refused_naming_its_line(line in 0usize..64, value in a_value()) {
        let lines: Vec<&str> = SCENE.lines().collect();
        let k = line % lines.len();
        let Some((key, _)) = lines[k].split_once(" = ") else { return Ok(()) };
        let mut broken: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
        broken[k] = format!("{key} = {value}");
        let text = broken.join("\n");
        let file = data("robust.toml");
        if let Err(e) = Scene::parse(&text, &file) {
            let m = e.to_string();
            prop_assert!(m.starts_with(&file.display().to_string()), "{}", m);
            // A refusal that names a line names one of the file's.
            if let Some(l) = e.line {
                prop_assert!(l >= 1 && l <= broken.len(), "{}", m);
            }
        }
    }

    #[test]
    fn an_obj_of_arbitrary_bytes_is_refused_naming_the_file(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        let d = scratch("obj");
        let p = d.join("m.obj");
        std::fs::write(&p, &bytes).unwrap();
        if let Err(e) = golden::mesh::Mesh::load_obj(&p) {
            prop_assert!(e.to_string().contains("m.obj"), "{}", e);
        }
    }

    #[test]
    fn an_obj_with_one_line_broken_is_refused_or_read(line in 0usize..40, junk in "[-0-9a-z /.]{0,20}") {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\nf 1/1/1 2/2/1 3/3/1\nf 2/2/1 4/1/1 3/3/1\n";
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        let k = line % lines.len();
        lines[k] = junk;
        let d = scratch("obj1");
        let p = d.join("b.obj");
        std::fs::write(&p, lines.join("\n")).unwrap();
        match golden::mesh::Mesh::load_obj(&p) {
            Ok(m) => prop_assert!(m.triangles.iter().all(|t| t.iter().all(|&i| (i as usize) < m.positions.len()))),
            Err(e) => prop_assert!(e.to_string().contains("b.obj"), "{}", e),
        }
    }

    #[test]
    fn a_png_with_bytes_changed_is_refused_naming_the_file(at in 0usize..4000, byte in any::<u8>(), cut in proptest::option::of(0usize..4000)) {
        let mut bytes = std::fs::read(data("brick.png")).unwrap();
        let k = at % bytes.len();
        bytes[k] = byte;
        if let Some(c) = cut {
            bytes.truncate(c.min(bytes.len()));
        }
        let d = scratch("png");
        let p = d.join("t.png");
        std::fs::write(&p, &bytes).unwrap();
        if let Err(e) = golden::texture::Texture::load(&p) {
            prop_assert!(e.to_string().contains("t.png"), "{}", e);
        }
    }

    #[test]
    fn unit_energies_of_arbitrary_text_are_refused_naming_the_file(text in "\\PC{0,300}") {
        if let Err(e) = golden::energy_table::UnitEnergies::parse(&text, "u.json") {
            prop_assert!(e.contains("u.json"), "{}", e);
        }
    }
}

/// The named hard cases of the scene format: a shape of 4e9 segments (which would allocate
/// without end) and of 0, a missing mesh file, a texture that is not a PNG.
#[test]
fn scene_hard_cases_are_refused_before_any_work() {
    let base = |obj: &str| format!("[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 45\nviewport = [64, 48]\n\n[[light]]\nkind = \"directional\"\ndirection = [0, 0, 1]\n\n[[object]]\nname = \"a\"\n{obj}\n");
    let file = data("hard.toml");
    for (obj, key) in [
        ("shape = \"sphere\"\nsegments = 4000000000", "object[0].segments"),
        ("shape = \"plane\"\nsegments = 0", "object[0].segments"),
        ("mesh = \"no-such.obj\"", "object[0].mesh"),
        ("shape = \"cube\"\n[object.material]\ntexture = \"teapot.obj\"", "object[0].material.texture"),
    ] {
        let e = Scene::parse(&base(obj), &file).unwrap_err();
        assert_eq!(e.key, key, "{e}");
        assert!(e.line.is_some() && e.to_string().contains("hard.toml:"), "{e}");
    }
}

#[test]
fn the_scene_the_mutations_start_from_is_valid() {
    let s = Scene::parse(SCENE, &data("robust.toml")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.objects.len(), 3);
}
