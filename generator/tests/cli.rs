//! The command line: `agr eval cordic`, `agr cordic info`, `agr vectors cordic`.

mod common;

use common::{run, scratch};
use golden::cordic::{reference::unit_vector, Cordic, Preset};

#[test]
fn eval_cordic_answers_each_line_in_order_and_names_bad_lines() {
    let input = "{\"theta\": 0.3, \"phi\": -0.2}\n{\"theta\": 1.0, \"phi\": 0.5, \"iters\": 6}\nnot json\n{\"theta\": 0.1, \"phi\": 3.0}\n{\"theta\": -3.1, \"phi\": 1.5}\n";
    let o = run(&["eval", "cordic", "--preset", "paper"], Some(input));
    assert_eq!(o.status.code(), Some(1), "bad lines give a non-zero exit");
    let out = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<serde_json::Value> = out.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 3);
    let core = Cordic::preset(Preset::Paper);
    for (k, (t, p, it)) in [(0.3, -0.2, 10), (1.0, 0.5, 6), (-3.1, 1.5, 10)].into_iter().enumerate() {
        let raw: Vec<i64> = lines[k]["raw"].as_array().unwrap().iter().map(|v| v.as_i64().unwrap()).collect();
        let expect = core.eval(core.theta_to_raw(t).unwrap(), core.phi_to_raw(p).unwrap(), it).unwrap();
        assert_eq!(raw, expect.to_vec());
        let r = unit_vector(t, p);
        let bound = core.bound(it).radians_ulps * core.ulp();
        for (j, key) in ["x", "y", "z"].into_iter().enumerate() {
            let v = lines[k][key].as_f64().unwrap();
            assert_eq!(v, raw[j] as f64 / 512.0);
            assert!((v - r[j]).abs() <= bound, "{key}: {v} vs {}", r[j]);
        }
    }
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(err.contains("line 3"), "{err}");
    assert!(err.contains("line 4") && err.contains("phi"), "{err}");
}

#[test]
fn eval_cordic_accurate_is_within_one_ulp() {
    let mut input = String::new();
    let mut cases = Vec::new();
    for k in 0..200 {
        let t = -3.14159 + k as f64 * 0.0314;
        let p = -1.5707 + (k * 7 % 200) as f64 * 0.0157;
        input.push_str(&format!("{{\"theta\": {t}, \"phi\": {p}}}\n"));
        cases.push((t, p));
    }
    let o = run(&["eval", "cordic", "--preset", "accurate"], Some(&input));
    assert!(o.status.success());
    let ulp = 2f64.powi(-15);
    for (l, (t, p)) in String::from_utf8(o.stdout).unwrap().lines().zip(cases) {
        let v: serde_json::Value = serde_json::from_str(l).unwrap();
        let r = unit_vector(t, p);
        for (j, key) in ["x", "y", "z"].into_iter().enumerate() {
            assert!((v[key].as_f64().unwrap() - r[j]).abs() <= ulp, "{t} {p} {key}");
        }
    }
}

#[test]
fn width_only_prints_what_was_derived_and_info_reports_rom_and_bounds() {
    let o = run(&["cordic", "info", "--width", "12", "--json"], None);
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("derived iterations"), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let n = v["config"]["iterations"].as_u64().unwrap();
    let last = v["modes"].as_array().unwrap().last().unwrap();
    assert_eq!(last["iters"].as_u64().unwrap(), n);
    assert!(last["bound"]["faithful"].as_bool().unwrap());
    let o = run(&["cordic", "info", "--preset", "paper"], None);
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains("2048 entries x 6 words"), "{text}");
    let o = run(&["cordic", "info", "--width", "3"], None);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("width"));
}

#[test]
fn vectors_file_holds_hard_cases_then_seeded_random_vectors() {
    let d = scratch("vectors");
    let p1 = d.join("a.hex");
    let p2 = d.join("b.hex");
    for p in [&p1, &p2] {
        let o = run(&["vectors", "cordic", "--preset", "paper", "--count", "500", "--seed", "9", "--out", p.to_str().unwrap()], None);
        assert!(o.status.success());
    }
    assert_eq!(std::fs::read(&p1).unwrap(), std::fs::read(&p2).unwrap(), "same seed, same file");
    let core = Cordic::preset(Preset::Paper);
    let f = testbench::vectors::VectorFile::read(&p1, &testbench::vectors::cordic::SIGNED).unwrap();
    let hard = golden::cordic::cases::hard_cases(&core).len();
    assert_eq!(f.vectors.len(), hard + 500);
    assert_eq!(f.config_hash, core.config().hash());
    for v in &f.vectors {
        assert_eq!(core.emulate(v[0], v[1], v[2] as u32).to_vec(), v[3..].to_vec());
    }
    let o = run(&["vectors", "cordic", "--preset", "paper", "--count", "500", "--shard", "3/2", "--out", p1.to_str().unwrap()], None);
    assert!(!o.status.success());
}

#[test]
fn eval_interp_streams_a_span_and_report_interp_runs_on_the_teapot() {
    let o = run(
        &["eval", "interp", "--preset", "paper", "--iters", "8"],
        Some("{\"a\": [1, 0, 0], \"b\": [0, 1, 0], \"steps\": 5}\n{\"a\": [0, 0, 0], \"b\": [0, 1, 0], \"steps\": 5}\n"),
    );
    assert_eq!(o.status.code(), Some(1));
    let out = String::from_utf8(o.stdout).unwrap();
    let v: serde_json::Value = serde_json::from_str(out.lines().next().unwrap()).unwrap();
    let vecs = v["vectors"].as_array().unwrap();
    assert_eq!(vecs.len(), 5);
    let core = Cordic::preset(Preset::Paper);
    let raw0: Vec<i64> = vecs[0]["raw"].as_array().unwrap().iter().map(|x| x.as_i64().unwrap()).collect();
    assert_eq!(raw0, core.emulate(0, 0, 8).to_vec());
    // A quarter turn on the equator: the polar path is the great circle, so slerp agrees
    // within the CORDIC's error.
    for x in vecs {
        assert!(x["slerp_deviation_rad"].as_f64().unwrap() < 0.02);
    }
    assert!(String::from_utf8_lossy(&o.stderr).contains("line 2"));
    let o = run(&["report", "interp", "--preset", "accurate", "--mesh", common::root().join("../shared/data/teapot.obj").to_str().unwrap(), "--format", "json"], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(r["below_30_deg"].as_f64().unwrap() > 0.9);
    let o = run(&["report", "interp", "--preset", "paper", "--mesh", "no/such.obj"], None);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("no/such.obj"));
}
