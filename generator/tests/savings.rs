//! Savings that are true: `agr report savings` counts as converted only the texture samples
//! the controller moved from trilinear to bilinear, and charges the DVS supply only to a unit
//! in its bilinear mode.

mod common;

use common::{run, scratch};

/// A still plane whose brick texture is magnified (every sample bilinear in either mode),
/// with the bilinear rule as given.
fn plane(dir: &std::path::Path, bilinear: &str) -> std::path::PathBuf {
    let p = dir.join(format!("plane_{bilinear}.toml"));
    let brick = common::root().join("data/brick.png");
    std::fs::write(
        &p,
        format!(
            "[camera]\nposition = [0, 0, 1.2]\nlook_at = [0, 0, 0]\nfov = 40\nviewport = [160, 120]\n\n[[light]]\nkind = \"directional\"\ndirection = [0, 0, 1]\n\n\
             [[object]]\nname = \"plane\"\nshape = \"plane\"\nrotation = [90, 0, 0]\n[object.material]\ntexture = \"{}\"\nfilter = \"trilinear\"\nuv_scale = [0.05, 0.05]\n[object.adaptive]\nbilinear = \"{bilinear}\"\n",
            brick.display()
        ),
    )
    .unwrap();
    p
}

fn savings(scene: &std::path::Path) -> serde_json::Value {
    let o = run(&["report", "savings", scene.to_str().unwrap(), "--frames", "0..1", "--format", "json"], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn magnified_samples_of_a_trilinear_unit_are_neither_converted_nor_at_the_dvs_supply() {
    let d = scratch("savings-magnified");
    let kept = savings(&plane(&d, "off"));
    let t = &kept["texture"];
    assert!(t["reference_bilinear"].as_u64().unwrap() > 1000, "the plane is magnified: {t}");
    assert_eq!(t["reference_trilinear"].as_u64(), Some(0), "{t}");
    assert_eq!((t["converted"].as_u64(), t["conversion_pct"].as_f64()), (Some(0), Some(0.0)), "the controller kept trilinear: {t}");
    assert_eq!(t["bilinear_dvs"].as_u64(), Some(0), "{t}");
    assert_eq!(t["table_4_model_mw"]["saved_pct"].as_f64(), Some(0.0), "{t}");
    assert_eq!(kept["saved_pct"].as_f64(), Some(0.0), "{kept}");
    // Put in the bilinear (DVS) mode, the same samples run at the lower supply, and none of
    // them was converted (the reference filtered none trilinearly).
    let dvs = savings(&plane(&d, "on"));
    let t = &dvs["texture"];
    assert_eq!(t["bilinear_dvs"], t["reference_bilinear"], "{t}");
    assert_eq!(t["converted"].as_u64(), Some(0), "{t}");
    assert!(t["table_4_model_mw"]["saved_pct"].as_f64().unwrap() > 50.0, "{t}");
}

#[test]
fn converted_samples_are_the_references_trilinear_ones_where_the_controller_chose_bilinear() {
    // The moving textured cubes: the controller puts them in the bilinear mode in some frames.
    let o = run(&["report", "savings", common::root().join("scenes/cube_textured_moving.toml").to_str().unwrap(), "--frames", "0..1", "--format", "json"], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let t = &v["texture"];
    let (conv, ref_tri) = (t["converted"].as_u64().unwrap(), t["reference_trilinear"].as_u64().unwrap());
    assert!(conv <= ref_tri, "{t}");
    let pct = t["conversion_pct"].as_f64().unwrap();
    assert!((pct - 100.0 * conv as f64 / ref_tri.max(1) as f64).abs() < 1e-9, "{t}");
    for obj in v["objects"].as_array().unwrap() {
        let c = obj["converted_samples"].as_u64().unwrap();
        assert!(c == 0 || obj["bilinear_dvs_samples"].as_u64().unwrap() > 0, "{obj}");
    }
}

/// The teapot of the data folder in a scene of one object, with `extra` object keys.
fn teapot(dir: &std::path::Path, name: &str, extra: &str) -> std::path::PathBuf {
    let p = dir.join(format!("{name}.toml"));
    let mesh = common::root().join("data/teapot.obj");
    std::fs::write(
        &p,
        format!(
            "[camera]\nposition = [0, 3, 10]\nlook_at = [0, 1, 0]\nfov = 40\nviewport = [200, 150]\n\n[[light]]\nkind = \"directional\"\ndirection = [0.4, 0.7, 0.6]\n\n\
             [[object]]\nname = \"{name}\"\nmesh = \"{}\"\n{extra}\n",
            mesh.display()
        ),
    )
    .unwrap();
    p
}

#[test]
fn the_controllers_saving_is_against_the_scenes_own_modes_and_never_negative() {
    let d = scratch("savings-own-modes");
    // Gouraud by the scene's choice, still: the controller changes nothing and saves nothing;
    // what Gouraud saves against full quality is the scene's, said apart.
    let v = savings(&teapot(&d, "gouraud", "shading = \"gouraud\"\n[object.material]\nks = 0.5\nshininess = 30"));
    assert_eq!(v["saved_pct"].as_f64(), Some(0.0), "{v}");
    assert!(v["own_modes_saved_pct"].as_f64().unwrap() != 0.0, "{v}");
    assert!(v["mean_psnr_own_modes_db"].is_null(), "the controller changed nothing: {v}");
    // Moving fast with a low exponent: Fast Phong would cost more than the exact power, so it
    // is withheld, and the decision says why.
    let v = savings(&teapot(&d, "shiny4", "velocity = [40, 0, 0]\n[object.material]\nks = 0.5\nshininess = 4"));
    assert!(v["withheld"].as_array().unwrap().iter().any(|w| w.as_str().unwrap().contains("fast-phong")), "{v}");
    assert!(v["saved_pct"].as_f64().unwrap() >= 0.0, "{v}");
    // Every example scene: no object costs more than in its own modes, and where the
    // controller converted nothing no conversion is counted.
    for e in std::fs::read_dir(common::root().join("scenes")).unwrap() {
        let p = e.unwrap().path();
        let v = savings(&p);
        for o in v["objects"].as_array().unwrap() {
            assert!(o["saved_pct"].as_f64().unwrap() >= 0.0, "{}: {o}", p.display());
            if o["bilinear_dvs_samples"].as_u64().unwrap_or(0) == 0 {
                assert_eq!(o["converted_samples"].as_u64().unwrap_or(0), 0, "{}: {o}", p.display());
            }
        }
    }
}

/// With calibrated rules each decision says the energy its map cell expected beside the
/// energy the frame measured (report.json, the savings report and the sheet's notes); without
/// a map there is nothing to expect.
#[test]
fn a_calibrated_decision_says_what_it_was_expected_to_cost_and_what_it_cost() {
    let d = scratch("savings-expected");
    let s = teapot(&d, "t", "velocity = [6, 0, 0]\n[object.material]\nks = 0.5\nshininess = 30");
    let rules = d.join("rules.toml");
    let o = run(&["hvp", "calibrate", s.to_str().unwrap(), "--min-psnr", "30", "--distances", "4,8,16", "--speeds", "0,4,16", "--out", rules.to_str().unwrap()], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&rules).unwrap();
    assert!(text.contains("energy_pct"), "{text}");
    let o = run(&["report", "savings", s.to_str().unwrap(), "--rules", rules.to_str().unwrap(), "--frames", "0..1", "--format", "json"], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let t = &v["objects"][0];
    let (x, m) = (t["expected_energy_pct"].as_f64(), t["measured_energy_pct"].as_f64());
    assert!(t["frames_with_expected_energy"].as_u64() == Some(1) && x.is_some_and(|x| x > 0.0 && x <= 100.0) && m.is_some_and(|m| m > 0.0), "{t}");
    assert!(savings(&s)["objects"][0]["expected_energy_pct"].is_null(), "no map, no expectation");
    let out = d.join("frames");
    let o = run(&["render", s.to_str().unwrap(), "--adaptive", "--rules", rules.to_str().unwrap(), "--sheet", "--frames", "0..1", "--out", out.to_str().unwrap()], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rep: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let dec = &rep["frames"][0]["objects"][0]["decision"];
    assert!(dec["expected_energy_pct"].is_number() && dec["measured_energy_pct"].is_number() && dec["why"][0].as_str().unwrap().contains("control map"), "{dec}");
    // The sheet has room for the notes under its panels and scale.
    let (frame, sheet) = (image::open(out.join("frame_0000.png")).unwrap(), image::open(out.join("sheet_0000.png")).unwrap());
    assert!(sheet.height() > frame.height() + 60, "{} against {}", sheet.height(), frame.height());
}
