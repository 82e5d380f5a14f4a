//! The gate-level power flow end to end on small cores (W = 6, modes 4 and 8): Yosys onto the
//! OSU 0.18 um cells, the package's testbench on the netlist (it must PASS), energy from the
//! switching activity. The breakdowns add up, energy rises with activity, a lower runtime mode
//! costs less than the full one (pipelined and iterative, with and without clock gating), a
//! run whose vectors are wrong is an error, and `agr report power` prints it all.

mod common;

use std::path::{Path, PathBuf};

use common::{root, run, scratch};
use generator::rtl::cordic::{CordicRtl, Gating, Resolve};
use generator::rtl::emit::Arch;
use generator::rtl::package::{package_with_testbench, write_package};
use generator::measure::energy::{cordic_workloads, measure, Activity, PackagePower};
use golden::cordic::{Cordic, CordicParams, RotationParams};
use testbench::package::Package;

fn liberty() -> PathBuf {
    testbench::power::default_liberty(&root()).expect("the OSU 0.18 um liberty: run scripts/install-osu018 (scripts/test does)")
}

fn small(arch: Arch, gating: Gating, dir: &Path) -> Package {
    small_resolved(arch, gating, Resolve::default(), dir)
}

fn small_resolved(arch: Arch, gating: Gating, resolve: Resolve, dir: &Path) -> Package {
    let (cfg, _) = CordicParams { rotation: RotationParams { width: Some(6), ..Default::default() }, modes: Some(vec![4, 8]), ..Default::default() }.resolve().unwrap();
    let core = Cordic::new(cfg).unwrap();
    let name = format!("p6_{}_{}_{}", arch.name(), gating.name(), resolve.name());
    let rtl = CordicRtl::new(core, arch, name.clone()).with_gating(gating).with_resolve(resolve);
    let out = dir.join(&name);
    write_package(&out, &package_with_testbench(&rtl).unwrap()).unwrap();
    Package::open(&out).unwrap()
}

fn measure_modes(pkg: &Package, work: &Path, activity: Activity) -> PackagePower {
    let w = cordic_workloads(pkg, 120, 3, activity, &work.join("vectors")).unwrap();
    measure(pkg, &liberty(), work, &w, &|_| {}).unwrap()
}

fn per_vector(p: &PackagePower, iters: u32) -> (f64, f64) {
    p.modes.iter().find(|m| m.iters == Some(iters)).unwrap().per_vector()
}

fn check_sums(p: &PackagePower) {
    for m in &p.modes {
        let e = &m.run.energy;
        let total = e.total();
        let by_cat: f64 = (0..5).map(|c| e.category(c)).sum();
        let by_group: f64 = (0..e.groups.len()).map(|g| e.group(g)).sum();
        assert!((by_cat - total).abs() <= 1e-9 * total && (by_group - total).abs() <= 1e-9 * total, "{}: sums", p.package);
        assert!(total > 0.0 && e.category(0) > 0.0, "{}: clock energy", p.package);
        assert!(e.without_frontend() < total);
        assert_eq!(m.run.vectors, 120, "the testbench PASSed all vectors");
    }
}

#[test]
fn pipelined_core_energy_adds_up_rises_with_activity_and_falls_with_the_mode() {
    let dir = scratch("power-pipelined");
    let pkg = small(Arch::Pipelined, Gating::None, &dir);
    let rnd = measure_modes(&pkg, &dir.join("work"), Activity::Random);
    check_sums(&rnd);
    let zero = measure_modes(&pkg, &dir.join("work"), Activity::Zero);
    let (r8, _) = per_vector(&rnd, 8);
    let (z8, _) = per_vector(&zero, 8);
    // The same clocking, much less data switching.
    assert!(z8 < 0.6 * r8, "zero vectors {z8:.1} pJ against random {r8:.1} pJ");
    // Every stage at or above iters holds: 4 of the 8 iterations cost clearly less than the
    // full 8 (without clock gating every flip-flop still takes the clock, about a quarter of
    // the energy here, and x, y, z are carried to the output).
    let (r4, r4_nf) = per_vector(&rnd, 4);
    let (_, r8_nf) = per_vector(&rnd, 8);
    assert!(r4 < 0.85 * r8, "4 iterations {r4:.1} pJ against 8: {r8:.1} pJ");
    assert!(r4_nf < 0.85 * r8_nf);
    // The parts named by the package's rules all took cells.
    for (g, name) in rnd.groups.iter().enumerate() {
        if name != "control" {
            assert!(rnd.cells[g].0 > 0, "part {name} has no cells");
        }
    }
}

#[test]
fn clock_gating_the_iterative_core_and_early_resolve_save_in_lower_modes() {
    let dir = scratch("power-gated");
    let mut ratio = Vec::new();
    for (arch, gating, resolve) in [
        (Arch::Pipelined, Gating::Latch, Resolve::Early),
        (Arch::Pipelined, Gating::Latch, Resolve::Output),
        (Arch::Iterative, Gating::None, Resolve::Early),
        (Arch::Iterative, Gating::Latch, Resolve::Early),
    ] {
        let pkg = small_resolved(arch, gating, resolve, &dir);
        let p = measure_modes(&pkg, &dir.join("work"), Activity::Random);
        check_sums(&p);
        let (r4, r4_nf) = per_vector(&p, 4);
        let (r8, r8_nf) = per_vector(&p, 8);
        assert!(r4 < 0.75 * r8, "{}: 4 iterations {r4:.1} pJ against 8: {r8:.1} pJ", p.package);
        ratio.push(r4_nf / r8_nf);
    }
    // Resolving a vector in the first stage it does not run, and carrying its W-bit result
    // instead of its state, saves in the lower mode what carrying the state costs.
    assert!(ratio[0] < ratio[1] - 0.03, "4 / 8 without the front end: early resolve {:.3}, output {:.3}", ratio[0], ratio[1]);
}

/// The package `agr generate cordic --width 6` writes (modes: 8), which a scene's
/// `cordic = { width = 6 }` matches.
fn generated_w6(dir: &Path) -> Package {
    let out = dir.join("w6");
    let o = run(&["generate", "cordic", "--width", "6", "--out", out.to_str().unwrap()], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    Package::open(&out).unwrap()
}

#[test]
fn a_run_that_does_not_pass_is_an_error_and_the_report_prints_the_ratios_of_random_and_scene_vectors() {
    let dir = scratch("power-fail");
    let pkg = generated_w6(&dir);
    let work = dir.join("work");
    let w = cordic_workloads(&pkg, 20, 1, Activity::Random, &work.join("vectors")).unwrap();
    // Corrupt one expected value (the last hex digit of the last vector).
    let text = std::fs::read_to_string(&w[0].path).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    // The last vector: the last line before the memory's padding word (`@` address).
    let pad = lines.iter().position(|l| l.starts_with('@')).unwrap_or(lines.len());
    let k = (0..pad).rev().find(|&k| !lines[k].starts_with("//")).unwrap();
    let last = &mut lines[k];
    let c = last.pop().unwrap();
    last.push(if c == '0' { '1' } else { '0' });
    std::fs::write(&w[0].path, lines.join("\n") + "\n").unwrap();
    let e = measure(&pkg, &liberty(), &work, &w[..1], &|_| {}).unwrap_err();
    assert!(format!("{e:#}").contains("did not PASS"), "{e:#}");

    let o = run(&["report", "power", "--package", pkg.dir.to_str().unwrap(), "--vectors", "40", "--build", work.to_str().unwrap(), "--format", "json"], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let modes = v[0]["power"]["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 1, "the package's one configured mode");
    // The paper's Table 3 belongs beside the paper's core only, not beside a W = 6 one.
    assert!(v[0]["paper_table_3_uj"].is_null(), "{}", v[0]["paper_table_3_uj"]);
    let md = run(&["report", "power", "--package", pkg.dir.to_str().unwrap(), "--vectors", "40", "--build", work.to_str().unwrap()], None);
    let s = String::from_utf8_lossy(&md.stdout);
    assert!(s.contains("ratio without front end and ROM") && s.contains("stage 1 (iteration 0)"), "{s}");
    assert!(s.contains("40 random vectors") && s.contains("area (um^2"), "{s}");
    let row = s.lines().find(|l| l.starts_with(&format!("| {} |", pkg.name))).unwrap_or_else(|| panic!("{s}"));
    let paper_cell = row.split('|').map(str::trim).nth(9).unwrap();
    assert_eq!(paper_cell, "-", "{row}");
    // A liberty that is not a file is named.
    let bad = run(&["report", "power", "--package", pkg.dir.to_str().unwrap(), "--liberty", "/nonexistent.lib"], None);
    assert!(!bad.status.success() && String::from_utf8_lossy(&bad.stderr).contains("liberty"));

    // A scene's workload: two CORDIC-normal balls at 4 and 8 iterations of the W = 6 core.
    let scene = dir.join("balls.toml");
    std::fs::write(
        &scene,
        "[camera]\nposition = [0, 0, 6]\nlook_at = [0, 0, 0]\nfov = 30\nviewport = [64, 48]\n\n[[light]]\nkind = \"directional\"\ndirection = [0, 0, 1]\n\n\
         [[object]]\nname = \"four\"\nshape = \"sphere\"\nposition = [-1.1, 0, 0]\nnormals = \"cordic\"\ncordic = { width = 6, iters = 4 }\n\n\
         [[object]]\nname = \"eight\"\nshape = \"sphere\"\nposition = [1.1, 0, 0]\nnormals = \"cordic\"\ncordic = { width = 6, iters = 8 }\n",
    )
    .unwrap();
    let trace = dir.join("trace");
    let r = run(&["render", scene.to_str().unwrap(), "--out", dir.join("frames").to_str().unwrap(), "--trace", trace.to_str().unwrap()], None);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let m = generator::measure::trace::read_manifest(&trace).unwrap();
    // The scene's CORDIC is the interpolator's, without range handling (its DDA keeps phi
    // within +-pi/2); the trace matches the package (which folds) on the rest of the configuration.
    let mut traced = generator::measure::energy::package_core(&pkg).unwrap().config().clone();
    assert_eq!(traced.phi_range, golden::cordic::PhiRange::Fold);
    traced.phi_range = golden::cordic::PhiRange::Unchecked;
    let hash = traced.hash();
    let entries: Vec<(Option<u32>, u64, &str)> = m.entries.iter().map(|e| (e.iters, e.vectors, e.config_hash.as_str())).collect();
    assert_eq!(entries.len(), 2, "{entries:?}");
    assert!(entries.iter().all(|e| e.2 == hash && e.1 > 40), "{entries:?}");
    assert_eq!((entries[0].0, entries[1].0), (Some(4), Some(8)));
    let t = run(&["report", "power", "--package", pkg.dir.to_str().unwrap(), "--trace", trace.to_str().unwrap(), "--vectors", "40", "--build", work.to_str().unwrap(), "--format", "json"], None);
    assert!(t.status.success(), "{}", String::from_utf8_lossy(&t.stderr));
    let v: serde_json::Value = serde_json::from_slice(&t.stdout).unwrap();
    let modes = v[0]["power"]["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 2);
    let pj = |k: usize| -> f64 { modes[k]["run"]["energy"]["by_group"].as_array().unwrap().iter().flat_map(|g| g.as_array().unwrap().iter().map(|x| x.as_f64().unwrap())).sum() };
    for (k, iters) in [(0, 4), (1, 8)] {
        assert_eq!(modes[k]["iters"].as_u64(), Some(iters));
        assert_eq!(modes[k]["run"]["vectors"].as_u64(), Some(40), "40 trace vectors PASSed");
        assert!(modes[k]["label"].as_str().unwrap().contains("trace: 40 of"));
    }
    assert!(pj(0) < pj(1), "the scene's 4-iteration vectors cost less than its 8-iteration ones");
    // A package of another configuration has no trace there: named, before any work.
    let other = small(Arch::Pipelined, Gating::None, &dir);
    let e = run(&["report", "power", "--package", other.dir.to_str().unwrap(), "--trace", trace.to_str().unwrap(), "--build", work.to_str().unwrap()], None);
    let err = String::from_utf8_lossy(&e.stderr);
    assert!(!e.status.success() && err.contains("no trace of package p6_pipelined_none"), "{err}");
}
