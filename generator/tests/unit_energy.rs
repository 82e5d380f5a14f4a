//! The measured unit energies: the committed file belongs to today's unit packages, the
//! energy model charges what it holds, and `agr report savings` says which model it used.

mod common;

use common::{root, run, scratch};
use golden::hvp::{EnergyModel, Work};
use golden::energy_table::UnitSource;

#[test]
fn the_committed_unit_energies_are_of_todays_unit_packages() {
    let (u, _) = generator::measure::unit_energy::load(None).unwrap();
    let (cordic, textures) = generator::rtl::presets::unit_energy_packages();
    assert_eq!(u.cordic.len(), 1);
    let c = &u.cordic[0];
    assert_eq!((c.package.as_str(), c.config_hash.as_str()), (cordic.name.as_str(), cordic.core.config().hash().as_str()), "regenerate generator/data/unit_energy.json (agr report unit-energy)");
    let modes: Vec<u32> = c.per_vector_pj.iter().map(|m| m.0).collect();
    assert_eq!(modes, cordic.core.config().modes, "one figure per configured mode");
    let names: Vec<(&str, String)> = textures.iter().map(|t| (t.name.as_str(), t.unit.config().hash())).collect();
    let have: Vec<(&str, String)> = u.textures.iter().map(|t| (t.package.as_str(), t.config_hash.clone())).collect();
    assert_eq!(have, names, "regenerate generator/data/unit_energy.json (agr report unit-energy)");
    // What the measurements say about the hardware, beside the goals: lower modes
    // cost less, the bilinear pixel less than the trilinear one.
    assert!(c.per_vector_pj.windows(2).all(|w| w[0].1 < w[1].1));
    assert!(u.textures.iter().all(|t| t.bilinear_pj < 0.6 * t.trilinear_pj));
}

#[test]
fn the_model_charges_the_measured_energies_and_falls_back_where_none_fits() {
    let (u, _) = generator::measure::unit_energy::load(None).unwrap();
    let c = u.cordic[0].clone();
    let m = EnergyModel { measured: Some(u.clone()), ..Default::default() };
    let at = |iters: u32| Work { cordic_vectors: 100, cordic_iterations: 100 * iters as u64, cordic_config: Some((c.config_hash.clone(), iters)), ..Default::default() };
    let full = m.energy(&at(10)).normals;
    // The anchor: a full-iterations vector costs its operation count.
    assert!((full - 100.0 * 10.0 * 14.0).abs() < 1e-6 * full);
    for (i, pj) in &c.per_vector_pj {
        let want = pj / c.per_vector_pj.last().unwrap().1;
        assert!((m.energy(&at(*i)).normals / full - want).abs() < 1e-12, "{i} iterations");
        assert_eq!(m.cordic_source(&at(*i)), UnitSource::Measured { package: c.package.clone() });
    }
    // 5 iterations are below the measured modes; another configuration was not measured.
    let five = at(5);
    assert!(matches!(m.cordic_source(&five), UnitSource::NotMeasured { .. }));
    assert_eq!(m.energy(&five).normals, EnergyModel::default().energy(&five).normals);
    let other = Work { cordic_config: Some(("0000".into(), 10)), ..at(10) };
    assert!(matches!(m.cordic_source(&other), UnitSource::NotMeasured { reason } if reason.contains("0000")));
    // A texture pixel: trilinear, and bilinear at the DVS supply.
    let t = &u.textures[0];
    let px = |dvs: bool| Work { texture_config: Some((t.config_hash.clone(), 10)), dvs, macs_performed: 999, ..Default::default() };
    assert!((m.energy(&px(false)).texture - 10.0 * t.trilinear_pj / u.adder_pj).abs() < 1e-9);
    assert!((m.energy(&px(true)).texture - 10.0 * t.bilinear_pj / u.adder_pj * m.dvs_factor).abs() < 1e-9);
}

#[test]
fn report_savings_says_which_energy_model_it_used() {
    let scene = root().join("scenes/teapot_adaptive.toml");
    let s = scene.to_str().unwrap();
    let o = run(&["report", "savings", s, "--frames", "0..1", "--format", "json"], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["energy_model"]["unit_energies"].as_str().unwrap().contains("unit_energy.json"));
    let srcs: Vec<&str> = v["energy_model"]["sources"].as_array().unwrap().iter().map(|x| x.as_str().unwrap()).collect();
    assert!(srcs.iter().any(|l| l.starts_with("CORDIC normals: measured (cordic_paper_pipelined_unchecked)")), "{srcs:?}");
    assert!(srcs.iter().any(|l| l.starts_with("texture filter: measured (texture_paper_b8_c1_f8_k0_n0)")), "{srcs:?}");
    let ops = run(&["report", "savings", s, "--frames", "0..1", "--format", "json", "--energy-model", "ops"], None);
    let w: serde_json::Value = serde_json::from_slice(&ops.stdout).unwrap();
    assert!(w["energy_model"]["unit_energies"].is_null());
    assert!(w["energy_model"]["sources"].as_array().unwrap().iter().all(|l| l.as_str().unwrap().contains(": operation counts for")));
    assert_ne!(v["energy"], w["energy"], "the measured model charges differently");
    // A bad file is named with its line.
    let dir = scratch("unit-energy-bad");
    let bad = dir.join("u.json");
    std::fs::write(&bad, "{\n  \"command\": 1\n}\n").unwrap();
    let e = run(&["report", "savings", s, "--frames", "0..1", "--unit-energy", bad.to_str().unwrap()], None);
    let err = String::from_utf8_lossy(&e.stderr);
    assert!(!e.status.success() && err.contains("u.json:2:"), "{err}");
}
