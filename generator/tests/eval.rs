//! `agr eval`: every subcommand's answers against the golden models and the f64 references,
//! in order, bad lines named in place; port words in (`*_raw`, `--raw`) and echoed out.

mod common;

use golden::cordic::AnglePorts;
use common::{root, run, scratch};
use golden::cordic::{reference::unit_vector, Cordic, Preset};

#[test]
fn eval_cordic_answers_each_line_in_order_and_names_bad_lines() {
    let input = "{\"theta\": 0.3, \"phi\": -0.2}\n{\"theta\": 1.0, \"phi\": 0.5, \"iters\": 6}\nnot json\n{\"theta\": 0.1, \"phi_raw\": 5000}\n{\"theta\": -3.1, \"phi\": 1.5}\n";
    let o = run(&["eval", "cordic", "--preset", "paper"], Some(input));
    assert_eq!(o.status.code(), Some(1), "bad lines give a non-zero exit");
    let out = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<serde_json::Value> = out.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    // One output line per input line: the bad ones are error objects in place.
    assert_eq!(lines.len(), 5);
    for (k, n) in [(2, 3), (3, 4)] {
        assert_eq!(lines[k]["line"], n, "{}", lines[k]);
        assert!(lines[k]["error"].as_str().is_some_and(|e| !e.is_empty()) && lines[k].get("raw").is_none());
    }
    assert!(lines[3]["error"].as_str().unwrap().contains("phi"));
    let lines: Vec<&serde_json::Value> = [0, 1, 4].iter().map(|&k| &lines[k]).collect();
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

/// Port words in, port words echoed: a line may give the angles as the core's port words
/// (`theta_raw`, `phi_raw`), and every answer echoes the words it used, so that the answer to
/// an angle in radians drives the RTL as it is and gives the same result back.
#[test]
fn eval_takes_and_echoes_the_port_words() {
    let core = Cordic::preset(Preset::Paper);
    for cmd in ["cordic", "cordic2d-cascade"] {
        let o = run(&["eval", cmd, "--preset", "paper"], Some("{\"theta\": 0.3, \"phi\": -0.2}\n"));
        let a: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let (t, p) = (a["theta_raw"].as_i64().unwrap(), a["phi_raw"].as_i64().unwrap());
        assert_eq!((t, p), (core.theta_to_raw(0.3).unwrap(), core.phi_to_raw(-0.2).unwrap()), "{cmd}: {a}");
        // Both paper presets have runtime modes, N = 10 when a line gives none.
        assert_eq!(a["iters"].as_u64(), Some(10), "{cmd}: {a}");
        // The echoed words, given back as words, answer the same.
        let o = run(&["eval", cmd, "--preset", "paper"], Some(&format!("{{\"theta_raw\": {t}, \"phi_raw\": {p}}}\n{{\"theta\": 0.3, \"theta_raw\": {t}, \"phi\": 0}}\n{{\"phi_raw\": 0}}\n{{\"theta_raw\": 1000000000, \"phi_raw\": 0}}\n")));
        let lines: Vec<serde_json::Value> = String::from_utf8(o.stdout).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
        assert_eq!(lines.len(), 4, "{cmd}");
        assert_eq!((lines[0]["raw"].clone(), lines[0]["theta_raw"].as_i64()), (a["raw"].clone(), Some(t)), "{cmd}");
        assert!(lines[1]["error"].as_str().unwrap().contains("give one of them"), "{cmd}: {}", lines[1]);
        assert!(lines[2]["error"].as_str().unwrap().contains("`theta`"), "{cmd}: {}", lines[2]);
        assert!(lines[3]["error"].is_string(), "{cmd}: a word out of the port's range: {}", lines[3]);
    }
}

/// 200 (theta, phi) pairs over the whole sphere, and the `agr eval` input lines that give them.
fn angle_sweep() -> (String, Vec<(f64, f64)>) {
    let mut input = String::new();
    let mut cases = Vec::new();
    for k in 0..200 {
        let t = -3.14159 + k as f64 * 0.0314;
        let p = -1.5707 + (k * 7 % 200) as f64 * 0.0157;
        input.push_str(&format!("{{\"theta\": {t}, \"phi\": {p}}}\n"));
        cases.push((t, p));
    }
    (input, cases)
}

#[test]
fn eval_cordic_accurate_is_within_one_ulp() {
    let (input, cases) = angle_sweep();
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
fn eval_cordic2d_cascade_accurate_is_within_one_ulp_and_names_bad_lines() {
    let (mut input, cases) = angle_sweep();
    // A phi word beyond the 22-bit port (a radian phi beyond pi/2 is folded, as the core does).
    input.push_str("{\"theta\": 0.1, \"phi_raw\": 99999999}\n{\"theta\": 0.1, \"phi\": 0.0, \"iters\": 6}\n");
    let o = run(&["eval", "cordic2d-cascade", "--preset", "accurate"], Some(&input));
    // Two bad lines: answered in place, exit 1.
    assert_eq!(o.status.code(), Some(1));
    let out = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 202);
    let ulp = 2f64.powi(-15);
    for (l, (t, p)) in lines.iter().zip(cases) {
        let v: serde_json::Value = serde_json::from_str(l).unwrap();
        let r = unit_vector(t, p);
        for (j, key) in ["x", "y", "z"].into_iter().enumerate() {
            assert!((v[key].as_f64().unwrap() - r[j]).abs() <= ulp, "{t} {p} {key}: {l}");
        }
    }
    assert!(lines[200].contains("\"line\":201") && lines[200].contains("`phi`"), "{}", lines[200]);
    // The accurate cascade has no runtime modes: every vector runs N, so iters = 6 is refused.
    assert!(lines[201].contains("\"line\":202") && lines[201].contains("`iters`") && lines[201].contains("no runtime modes"), "{}", lines[201]);
}

/// The paper cascade's modes through `agr eval`: each count answers as the golden model at
/// that count, and a count outside 1..=N is refused naming `iters`.
#[test]
fn eval_cordic2d_cascade_takes_the_runtime_modes() {
    let core = golden::cascade::Cascade::preset(Preset::Paper);
    let mut input = String::new();
    for m in 1..=10 {
        input.push_str(&format!("{{\"theta_raw\": 700, \"phi_raw\": -300, \"iters\": {m}}}\n"));
    }
    input.push_str("{\"theta\": 0.1, \"phi\": 0.0, \"iters\": 0}\n");
    let o = run(&["eval", "cordic2d-cascade", "--preset", "paper"], Some(&input));
    assert_eq!(o.status.code(), Some(1));
    let out = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<serde_json::Value> = out.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    for m in 1..=10u32 {
        let v = &lines[m as usize - 1];
        assert_eq!(v["iters"].as_u64(), Some(m as u64));
        assert_eq!(v["raw"], serde_json::json!(core.emulate_at(700, -300, m)), "{m}: {v}");
    }
    // Fewer iterations give another answer (the modes are not ignored).
    assert_ne!(lines[5]["raw"], lines[9]["raw"]);
    assert!(lines[10]["error"].as_str().unwrap().contains("`iters`"), "{}", lines[10]);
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
    let second: serde_json::Value = serde_json::from_str(out.lines().nth(1).unwrap()).unwrap();
    assert_eq!(second["line"], 2, "the bad span answers in its place");
    let o = run(&["report", "interp", "--preset", "accurate", "--mesh", common::root().join("data/teapot.obj").to_str().unwrap(), "--format", "json"], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(r["below_30_deg"].as_f64().unwrap() > 0.9);
    assert_eq!(r["pole_axis"], "view");
    // Per pole axis: one report each, the same edges; the markdown ends in a summary per axis.
    let teapot = common::root().join("data/teapot.obj");
    let o = run(&["report", "interp", "--preset", "paper", "--mesh", teapot.to_str().unwrap(), "--pole-axis", "view,x,y", "--format", "json"], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let all: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let all = all.as_array().unwrap();
    assert_eq!(all.iter().map(|r| r["pole_axis"].as_str().unwrap()).collect::<Vec<_>>(), ["view", "x", "y"]);
    assert!(all.iter().all(|r| r["edges"] == all[0]["edges"] && r["edges"].as_u64().unwrap() > 1000));
    let o = run(&["report", "interp", "--preset", "paper", "--mesh", teapot.to_str().unwrap(), "--pole-axis", "x,y"], None);
    let md = String::from_utf8_lossy(&o.stdout);
    assert!(md.contains("poles on the x axis") && md.contains("poles on the y axis") && md.contains("| pole axis |"), "{md}");
    let o = run(&["report", "interp", "--preset", "paper", "--mesh", teapot.to_str().unwrap(), "--pole-axis", "x,x"], None);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("`pole-axis`"));
    let o = run(&["report", "interp", "--preset", "paper", "--mesh", "no/such.obj"], None);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("no/such.obj"));
}

fn data(name: &str) -> String {
    root().join("data").join(name).display().to_string()
}

#[test]
fn eval_sampler_answers_rgba_and_names_bad_input() {
    let brick = data("brick.png");
    let input = "{\"s\": 0.3, \"t\": 0.7, \"lod\": 2.5}\n{\"s\": 0.25, \"t\": 0.5, \"ds_dx\": 0.004, \"dt_dx\": 0.0, \"ds_dy\": 0.0, \"dt_dy\": 0.004}\n{\"s\": 0.1}\n";
    let o = run(&["eval", "sampler", "--texture", &brick], Some(input));
    assert_eq!(o.status.code(), Some(1), "one bad line");
    let lines: Vec<serde_json::Value> = String::from_utf8_lossy(&o.stdout).lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    // The bad third line answers with an error object in its place.
    assert_eq!(lines.len(), 3);
    assert_eq!(lines[2]["line"], 3, "{}", lines[2]);
    let lines = &lines[..2];
    for l in lines {
        let rgba: Vec<u64> = l["rgba"].as_array().unwrap().iter().map(|v| v.as_u64().unwrap()).collect();
        assert_eq!((rgba[0], rgba[1], rgba[3]), (rgba[2], rgba[2], 255), "L8 gives r = g = b, opaque");
        let exact = l["exact"][0].as_f64().unwrap();
        assert!((rgba[0] as f64 - exact).abs() <= 3.0, "{l}");
    }
    assert_eq!(lines[0]["levels"]["filter"], "trilinear");
    assert_eq!(lines[0]["levels"]["level"], 2);
    // 0.004 of 512 texels per pixel: lod = log2(2.048).
    assert!((lines[1]["lod"].as_f64().unwrap() - 2.048f64.log2()).abs() < 1e-9);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("stdin line 3"), "{err}");
    let o = run(&["eval", "sampler", "--texture", &brick, "--arith", "lerp8", "--k", "0.1"], Some(""));
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("`arith`"));
    let o = run(&["eval", "sampler", "--texture", "/nonexistent/x.png"], Some(""));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent/x.png"));
}

/// A 16-bit PNG keeps its 16 bits; --texel-bits / --channels convert it, and say so.
#[test]
fn eval_sampler_honours_16_bit_textures_and_converts_on_request() {
    let dir = scratch("tex16");
    let p = dir.join("g16.png");
    let value = |i: u32, j: u32| (1000 * (4 * j + i) + 37) as u16;
    image::ImageBuffer::from_fn(4, 4, |i, j| image::Luma([value(i, j)])).save(&p).unwrap();
    let tex = p.to_str().unwrap();
    // Texel (2, 1)'s centre at lod 0 is that texel, exactly.
    let input = format!("{{\"s\": {}, \"t\": {}, \"lod\": 0}}\n", 2.5 / 4.0, 1.5 / 4.0);
    let o = run(&["eval", "sampler", "--texture", tex, "--filter", "bilinear"], Some(&input));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let l: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let v = value(2, 1) as u64;
    assert!(v > 255);
    assert_eq!(l["rgba"], serde_json::json!([v, v, v, 65535]), "{l}");
    assert!(o.stderr.is_empty(), "nothing converted: {}", String::from_utf8_lossy(&o.stderr));
    // Given a unit format, the texture is converted to it (top 8 bits; 3 channels copying the
    // gray one), with a note.
    let o = run(&["eval", "sampler", "--texture", tex, "--filter", "bilinear", "--texel-bits", "8", "--channels", "3"], Some(&input));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let l: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(l["rgba"], serde_json::json!([v >> 8, v >> 8, v >> 8, 255]), "{l}");
    assert_eq!(l["exact"].as_array().unwrap().len(), 3);
    assert!(String::from_utf8_lossy(&o.stderr).contains("converted from 1 channel(s) x 16 bits"), "{}", String::from_utf8_lossy(&o.stderr));
    let o = run(&["eval", "sampler", "--texture", tex, "--texel-bits", "17"], Some(&input));
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("texel-bits"), "{}", String::from_utf8_lossy(&o.stderr));
}

/// `--raw`: `theta` and `phi` (the interpolator: the span's words) are read as port words, and
/// the answer is the one the same words give as `*_raw` fields, or the radians they came from.
#[test]
fn raw_flag_reads_port_words_on_every_rotation_subcommand() {
    for cmd in ["cordic", "cordic2d-cascade"] {
        let o = run(&["eval", cmd, "--preset", "paper"], Some("{\"theta\": 0.3, \"phi\": -0.2, \"iters\": 8}\n"));
        let a: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let (t, p) = (a["theta_raw"].as_i64().unwrap(), a["phi_raw"].as_i64().unwrap());
        let input = format!("{{\"theta\": {t}, \"phi\": {p}, \"iters\": 8}}\n{{\"theta\": 0.5, \"phi\": 0}}\n{{\"theta\": 1, \"theta_raw\": 1, \"phi\": 0}}\n");
        let o = run(&["eval", cmd, "--preset", "paper", "--raw"], Some(&input));
        assert_eq!(o.status.code(), Some(1), "{cmd}");
        let lines: Vec<serde_json::Value> = String::from_utf8(o.stdout).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
        assert_eq!(lines[0]["raw"], a["raw"], "{cmd}: {}", lines[0]);
        assert_eq!((lines[0]["theta_raw"].as_i64(), lines[0]["phi_raw"].as_i64()), (Some(t), Some(p)), "{cmd}");
        assert!(lines[1]["error"].as_str().unwrap().contains("integer"), "{cmd}: {}", lines[1]);
        assert!(lines[2]["error"].as_str().unwrap().contains("give one of them"), "{cmd}: {}", lines[2]);
    }
    // The interpolator: the span its two vectors set up, given back as words, gives the same vectors.
    let o = run(&["eval", "interp", "--preset", "paper", "--iters", "8"], Some("{\"a\": [1, 0.2, 0.1], \"b\": [0.1, 1, -0.3], \"steps\": 6}\n"));
    let a: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(a["iters"].as_u64(), Some(8));
    let span = a["span"].to_string();
    let o = run(&["eval", "interp", "--preset", "paper", "--iters", "8", "--raw"], Some(&format!("{span}\n{{\"theta0\": 0, \"phi0\": 5000, \"dtheta\": 0, \"dphi\": 0, \"steps\": 2}}\n")));
    assert_eq!(o.status.code(), Some(1));
    let lines: Vec<serde_json::Value> = String::from_utf8(o.stdout).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines[0]["span"], a["span"]);
    let raws = |v: &serde_json::Value| v["vectors"].as_array().unwrap().iter().map(|x| x["raw"].clone()).collect::<Vec<_>>();
    assert_eq!(raws(&lines[0]), raws(&a));
    assert!(lines[1]["error"].as_str().unwrap().contains("`phi0`"), "{}", lines[1]);
}

/// The sampler's answer echoes the filter unit's raw inputs (`footprint`: the level, the
/// quads' texels and fractions, the raw LOD fraction), and those inputs through the unit give
/// the answer's texel: the words a testbench drives into the filter RTL.
#[test]
fn eval_sampler_echoes_the_filter_units_raw_inputs() {
    use golden::texture::{FilterConfig, FilterCounters, FilterUnit, Quad};
    let brick = data("brick.png");
    let o = run(&["eval", "sampler", "--texture", &brick], Some("{\"s\": 0.3, \"t\": 0.4, \"lod\": 1.2}\n{\"s\": 0.7, \"t\": 0.1, \"lod\": 0.0}\n"));
    assert!(o.status.success());
    // The unit `agr eval sampler` builds for the texture: the default (paper) filter at its
    // format (brick.png is 8-bit gray).
    let unit = FilterUnit::new(FilterConfig { channels: 1, texel_bits: 8, ..golden::texture::TextureParams::default().resolve().unwrap() }).unwrap();
    let quad = |q: &serde_json::Value| -> Quad {
        let mut t = [[0u16; 4]; 4];
        for (i, texel) in q["texels"].as_array().unwrap().iter().enumerate() {
            for (c, v) in texel.as_array().unwrap().iter().enumerate() {
                t[i][c] = v.as_u64().unwrap() as u16;
            }
        }
        Quad { texels: t, xf: q["xf"].as_u64().unwrap() as u32, yf: q["yf"].as_u64().unwrap() as u32 }
    };
    let mut filters = Vec::new();
    for l in String::from_utf8_lossy(&o.stdout).lines() {
        let v: serde_json::Value = serde_json::from_str(l).unwrap();
        let fp = &v["footprint"];
        let mut ctr = FilterCounters::default();
        let texel = match fp["filter"].as_str().unwrap() {
            "trilinear" => unit.trilinear(&quad(&fp["a"]), &quad(&fp["b"]), fp["frac"].as_u64().unwrap() as u32, &mut ctr),
            "bilinear" => unit.bilinear(&quad(&fp["quad"]), &mut ctr),
            other => panic!("{other}"),
        };
        assert_eq!(texel[0] as u64, v["rgba"][0].as_u64().unwrap(), "{v}");
        assert_eq!(fp["level"], v["levels"]["level"], "{v}");
        filters.push(fp["filter"].as_str().unwrap().to_string());
    }
    assert_eq!(filters, ["trilinear", "bilinear"]);
}
