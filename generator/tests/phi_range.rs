//! The elevation range handling (`--phi-range fold|clamp|unchecked`) of the 3D CORDIC and the
//! 2D-CORDIC cascade on both simulators: every input (every A-bit phi) of small cores, the
//! architectures and pipelining options the flag passes through, AXI4-Stream with err in
//! TUSER, the ports and the command line; and mutants of the range logic and of the flag's
//! path that the testbench must catch.

mod common;
use common::{mutant, root, run, verify};

use golden::cordic::{AnglePorts, PhiRange};

#[test]
fn every_input_of_small_cores_fold_and_clamp_on_both_simulators() {
    // A = 4 and 6: every port word of phi (half of them beyond +-pi/2) at every count.
    for (range, arch) in [("fold", "pipelined"), ("clamp", "pipelined"), ("fold", "iterative"), ("clamp", "iterative")] {
        let out = verify(&["cordic", "--width", "6", "--iterations", "5", "--guard-bits", "2", "--angle-bits", "6", "--rom-iterations", "2", "--modes", "2,4,5", "--arch", arch, "--phi-range", range, "--exhaustive", "--no-synth"], &format!("rtl-range-{range}-{arch}"));
        let core = golden::cordic::Cordic::new(golden::cordic::CordicParams {
            rotation: golden::cordic::RotationParams { width: Some(6), iterations: Some(5), guard_bits: Some(2), angle_bits: Some(6), phi_range: Some(range.parse().unwrap()), ..Default::default() },
            rom_iterations: Some(2),
            modes: Some(vec![2, 4, 5]),
            ..Default::default()
        }.resolve().unwrap().0).unwrap();
        // Every azimuth x every phi word x every count, and the hard cases.
        let all = (1u64 << 6) * (1u64 << 6) * 4 + golden::cordic::cases::hard_cases(&core).len() as u64;
        assert!(out.contains(&format!("verilator PASS {all} vectors checked")), "{range} {arch}: {out}");
    }
    for range in ["fold", "clamp"] {
        verify(&["cordic2d-cascade", "--width", "6", "--iterations", "4", "--guard-bits", "2", "--angle-bits", "6", "--modes", "1,3,4", "--phi-range", range, "--exhaustive", "--no-synth"], &format!("rtl-range-cascade-{range}"));
    }
}

#[test]
fn range_handling_through_the_pipelining_options_and_axi4_stream() {
    // The flag beside front stages, the ROM read register, two stages per iteration with
    // control copies, the ECP5 block RAM, clock gating, and the wrappers' TUSER.
    let cases: &[&[&str]] = &[
        &["cordic", "--preset", "paper", "--arch", "pipelined", "--front-steps", "2", "--rom-register", "--count", "20000"],
        &["cordic", "--preset", "paper", "--arch", "pipelined", "--resolve", "output", "--control-copies", "--iteration-stages", "2", "--phi-range", "clamp", "--count", "20000"],
        &["cordic", "--preset", "paper", "--arch", "iterative", "--front-steps", "1", "--count", "20000"],
        &["cordic", "--preset", "paper", "--target", "ecp5", "--count", "20000"],
        &["cordic", "--preset", "paper", "--arch", "iterative", "--clock-gating", "latch", "--rom-register", "--phi-range", "clamp", "--count", "20000"],
        &["cordic", "--preset", "paper", "--interface", "axis", "--count", "20000"],
        &["cordic2d-cascade", "--preset", "paper", "--interface", "axis", "--phi-range", "clamp", "--count", "20000"],
        &["cordic", "--preset", "paper", "--arch", "pipelined", "--phi-range", "unchecked", "--count", "20000"],
    ];
    for (k, args) in cases.iter().enumerate() {
        let mut a = args.to_vec();
        a.push("--no-synth");
        verify(&a, &format!("rtl-range-opt{k}"));
    }
}

#[test]
fn the_err_port_follows_the_range_handling_and_the_interpolator_refuses_it() {
    let base = root().join("target").join("agr-tests").join("range-ports");
    for (range, err) in [("fold", true), ("clamp", true), ("unchecked", false)] {
        for (core, extra) in [("cordic", "--arch=iterative"), ("cordic2d-cascade", "--interface=axis")] {
            let dir = base.join(format!("{core}-{range}"));
            let _ = std::fs::remove_dir_all(&dir);
            let o = run(&["generate", core, "--preset", "paper", extra, "--phi-range", range, "--out", dir.to_str().unwrap()], None);
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            let p: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.join("params.json")).unwrap()).unwrap();
            assert_eq!(p["config"]["phi_range"], range);
            let outputs = p["ports"]["outputs"].as_object().unwrap();
            let has = if extra.contains("axis") { outputs.contains_key("m_axis_tuser") } else { outputs.contains_key("err") };
            assert_eq!(has, err, "{core} {range}: {outputs:?}");
            let sheet = std::fs::read_to_string(dir.join("datasheet.md")).unwrap();
            // The datasheet says what happens beyond +-pi/2.
            let says = match (err, extra.contains("axis")) {
                (true, false) => format!("it is {range}ed and err is raised"),
                (true, true) => "m_axis_tuser = err".to_string(),
                (false, false) => "the result is unspecified".to_string(),
                (false, true) => "m_axis_tdata".to_string(),
            };
            assert_eq!(sheet.contains("m_axis_tuser"), err && extra.contains("axis"), "{core} {range}");
            assert!(sheet.contains(&says), "{core} {range}: no `{says}` in the datasheet");
            let range_module = std::fs::read_dir(&dir).unwrap().any(|e| e.unwrap().file_name().to_string_lossy().ends_with("_range.v"));
            assert_eq!(range_module, err, "{core} {range}");
        }
    }
    let o = run(&["generate", "vinterp", "--preset", "paper", "--phi-range", "fold", "--out", base.join("vinterp").to_str().unwrap()], None);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("phi-range"), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!base.join("vinterp").exists());
}

#[test]
fn eval_reports_err_and_the_folded_result() {
    // phi = 2 rad is beyond pi/2: folded, the result is the unit vector of (0.3, 2); clamped, the pole.
    let line = "{\"theta\": 0.3, \"phi\": 2.0}\n";
    for (cmd, range) in [("cordic", "fold"), ("cordic", "clamp"), ("cordic2d-cascade", "fold")] {
        let o = run(&["eval", cmd, "--preset", "paper", "--phi-range", range], Some(line));
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["err"], true, "{v}");
        let (x, z) = (v["x"].as_f64().unwrap(), v["z"].as_f64().unwrap());
        let (xr, zr) = if range == "fold" { (2f64.cos() * 0.3f64.cos(), 2f64.sin()) } else { (0.0, 1.0) };
        assert!((x - xr).abs() < 0.02 && (z - zr).abs() < 0.02, "{cmd} {range}: {v}");
    }
    let o = run(&["eval", "cordic", "--preset", "paper", "--phi-range", "unchecked"], Some(line));
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("`phi`"));
    // An in-range phi: err false, and the unchecked core gives the same result without it.
    let inside = "{\"theta\": 0.3, \"phi\": 1.0}\n";
    let f: serde_json::Value = serde_json::from_slice(&run(&["eval", "cordic", "--preset", "paper"], Some(inside)).stdout).unwrap();
    let u: serde_json::Value = serde_json::from_slice(&run(&["eval", "cordic", "--preset", "paper", "--phi-range", "unchecked"], Some(inside)).stdout).unwrap();
    assert_eq!(f["err"], false);
    assert_eq!(f["raw"], u["raw"]);
    assert!(u.get("err").is_none());
}

#[test]
fn mutants_of_the_range_logic_and_the_flags_path_are_caught() {
    use testbench::vectors::{cascade as vca, cordic as vc};
    let core = golden::cordic::Cordic::preset(golden::cordic::Preset::Paper);
    let inputs = vc::inputs(&core, 3000, 5, false).unwrap();
    let file = vc::file(&core, &inputs, 5);
    let pm = core.phi_max_raw();
    // err that forgets the words below -pi/2: only those vectors fail.
    mutant("rtl-range-mutant-below", &["cordic", "--preset", "paper"], "_range.v", "assign err = above | below;", "assign err = above;", &file, |k| inputs[k].phi < -pm);
    // A fold that keeps theta: x and y of the folded vectors are wrong (not z, not err).
    mutant("rtl-range-mutant-theta", &["cordic", "--preset", "paper", "--arch", "iterative", "--front-steps", "2"], "_range.v", "{ theta[11] ^ err, theta[10:0] }", "theta", &file, |k| core.range_input(inputs[k].theta, inputs[k].phi).2);
    // The cascade's flag one register short: a vector's result comes out with the flag of the
    // one sampled an enabled edge after it (the next vector, or a bubble's 0).
    let cas = golden::cascade::Cascade::preset(golden::cordic::Preset::Paper);
    let cin = vca::inputs(&cas, 3000, 6, false, None).unwrap();
    let cfile = vca::file(&cas, &cin, 6);
    let lat = 2 * cas.config().iterations + 1;
    let flag = |k: usize| cas.range_input(cin[k].0, cin[k].1).2;
    mutant("rtl-range-mutant-delay", &["cordic2d-cascade", "--preset", "paper"], "cordic2d_cascade_paper.v", &format!("err <= err_d[{}];", lat - 2), &format!("err <= err_d[{}];", lat - 3), &cfile, |k| flag(k) || (k + 1 < cin.len() && flag(k + 1)));
    assert_eq!(PhiRange::default(), PhiRange::Fold, "the documented default");
}
