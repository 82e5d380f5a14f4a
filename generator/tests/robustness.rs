//! The parsers of the generator crate, tried with what a user can hand them: an `agr eval`
//! input line of arbitrary bytes, and a valid line with one value broken. None panics, and a
//! refusal says what is wrong in the input's own terms (a field by its name, a column).

use proptest::prelude::*;

#[derive(serde::Deserialize, Debug)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct In {
    theta: f64,
    phi: f64,
    iters: Option<u32>,
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, ..ProptestConfig::default() })]

    #[test]
    fn an_eval_line_of_arbitrary_bytes_is_answered_or_refused(bytes in proptest::collection::vec(any::<u8>(), 0..200)) {
        if let Err(e) = generator::cli::json::parse_record::<In>(&bytes) {
            let m = format!("{e:#}");
            prop_assert!(!m.is_empty() && !m.contains("struct In") && !m.contains("line 1 column"), "{}", m);
        }
    }

    #[test]
    fn an_eval_line_with_one_value_broken_names_the_field(field in 0usize..3, value in prop_oneof![Just("null"), Just("\"x\""), Just("[]"), Just("{}"), Just("-1"), Just("1e400"), Just("4294967296"), Just("true")]) {
        let v = serde_json::json!({"theta": 0.5, "phi": 0.25, "iters": 8});
        let keys = ["theta", "phi", "iters"];
        let text = v.to_string().replace(&format!("\"{}\":{}", keys[field], v[keys[field]]), &format!("\"{}\":{value}", keys[field]));
        match generator::cli::json::parse_record::<In>(text.as_bytes()) {
            Ok(r) => prop_assert!(r.theta.is_finite() && r.phi.is_finite()),
            Err(e) => {
                let m = format!("{e:#}");
                prop_assert!(m.contains(keys[field]) || m.contains("column"), "{}: {}", text, m);
            }
        }
    }
}

/// A scene with two objects for the rules files below to name.
fn rules_scene() -> (std::path::PathBuf, golden::scene::Scene) {
    let d = std::env::temp_dir().join(format!("agr-robust-rules-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let scene = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/teapot_distances.toml");
    (d, golden::scene::Scene::load(&scene).unwrap_or_else(|e| panic!("{e:#}")))
}

/// The rules `agr hvp calibrate` would write for the scene: the defaults and one map.
fn valid_rules(scene: &golden::scene::Scene) -> String {
    let mut r = golden::hvp::Rules::default();
    r.maps.push(golden::hvp::ControlMap { objects: vec![scene.objects[0].name.clone()], distances: vec![5.0, 20.0], speeds: vec![0.0, 10.0], modes: vec![vec!["phong".parse().unwrap(); 2]; 2], energy_pct: vec![vec![100.0, 60.0]; 2] });
    toml::to_string(&r).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn a_rules_file_of_arbitrary_text_is_refused_naming_it(text in "\\PC{0,300}") {
        let (d, scene) = rules_scene();
        let f = d.join("arbitrary.toml");
        std::fs::write(&f, &text).unwrap();
        if let Err(e) = generator::cli::args::load_rules(&f, &scene) {
            prop_assert!(format!("{e:#}").contains("arbitrary.toml"), "{:#}", e);
        }
    }

    #[test]
    fn a_rules_file_with_one_value_broken_names_the_file_and_the_key(line in 0usize..64, value in prop_oneof![Just("-1"), Just("\"x\""), Just("[]"), Just("1e400"), Just("nan"), Just("{}"), Just("[[\"phong@x\"]]"), Just("true")]) {
        let (d, scene) = rules_scene();
        let text = valid_rules(&scene);
        let lines: Vec<&str> = text.lines().collect();
        let k = line % lines.len();
        let Some((key, _)) = lines[k].split_once(" = ") else { return Ok(()) };
        let mut broken: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
        broken[k] = format!("{key} = {value}");
        let f = d.join("broken.toml");
        std::fs::write(&f, broken.join("\n")).unwrap();
        if let Err(e) = generator::cli::args::load_rules(&f, &scene) {
            let m = format!("{e:#}");
            prop_assert!(m.contains("broken.toml") && (m.contains(key.trim()) || m.contains(&format!(":{}", k + 1))), "{}: {}", broken[k], m);
        }
    }
}

#[test]
fn the_rules_the_mutations_start_from_are_valid() {
    let (d, scene) = rules_scene();
    let f = d.join("valid.toml");
    std::fs::write(&f, valid_rules(&scene)).unwrap();
    let r = generator::cli::args::load_rules(&f, &scene).unwrap_or_else(|e| panic!("{e:#}"));
    assert_eq!(r.maps.len(), 1);
}
