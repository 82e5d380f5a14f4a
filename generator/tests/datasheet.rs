//! Every package's datasheet agrees with the package: its ports are the top's (names,
//! directions, widths as params.json and the VHDL component state them), each with a meaning;
//! its modes have params.json's latency and interval; every measured error is above 0 and
//! within its bound; the waveform's result is the golden model's at the angles it shows,
//! registered on the edge the latency says. The AXI4-Stream and iterative packages of
//! every core have one too.

mod common;

use common::{root, run, scratch};
use golden::cordic::AnglePorts;
use serde_json::Value;

fn read(path: &std::path::Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))).unwrap()
}

/// The checks of one package folder.
fn check(dir: &std::path::Path) {
    let p = read(&dir.join("params.json"));
    let name = p["name"].as_str().unwrap();
    let md = std::fs::read_to_string(dir.join("datasheet.md")).unwrap_or_else(|_| panic!("{name}: no datasheet.md"));
    let ds = &p["datasheet"];
    // The ports: every one of the top's, as params.json lists them where it does.
    let rows = ds["ports"].as_array().unwrap();
    assert!(!rows.is_empty(), "{name}");
    for r in rows {
        let (port, bits) = (r["name"].as_str().unwrap(), r["bits"].as_u64().unwrap());
        assert!(!r["meaning"].as_str().unwrap().is_empty(), "{name}: {port}");
        assert!(md.contains(&format!("| `{port}` | {} | {bits} |", r["direction"].as_str().unwrap())), "{name}: {port} not in the table");
        if let Some(ports) = p.get("ports") {
            let side = if r["direction"] == "in" { "inputs" } else { "outputs" };
            assert_eq!(ports[side][port].as_u64(), Some(bits), "{name}: {port}");
        }
    }
    if let Some(ports) = p.get("ports") {
        let n = ports["inputs"].as_object().unwrap().len() + ports["outputs"].as_object().unwrap().len();
        assert_eq!(rows.len(), n, "{name}: every port once");
    }
    // The modes: params.json's cycles, the measured error within the bound.
    for m in ds["modes"].as_array().unwrap() {
        let label = m["mode"].as_str().unwrap();
        if let Some(iters) = label.split_whitespace().next().and_then(|w| w.parse::<u32>().ok()) {
            let key = iters.to_string();
            if let Some(l) = p["latency_per_mode"].get(&key) {
                assert_eq!(&m["latency_cycles"], l, "{name} {label}");
                assert_eq!(&m["interval_cycles"], &p["cycles_per_vector_per_mode"][&key], "{name} {label}");
            }
            let (b, e) = (m["bound_ulps"].as_f64().unwrap(), m["measured_ulps"].as_f64().unwrap());
            assert!(e <= b && e > 0.0, "{name} {label}: measured {e}, bound {b}");
        } else {
            assert_eq!(m["latency_cycles"], p["latency"], "{name} {label}");
        }
    }
    // The waveform: the golden model's result at the angles it shows, on the latency's edge,
    // through the core's own ports or its AXI4-Stream wrapper.
    if let Some(w) = ds.get("waveform").and_then(|w| w.as_str()) {
        let wave = read(&dir.join(w));
        let signals = wave["signal"].as_array().unwrap().clone();
        let find = |n: &str| signals.iter().find(|s| s["name"] == n).cloned();
        let sig = |n: &str| find(n).unwrap_or_else(|| panic!("{name}: no {n}"));
        let first = |n: &str, c: char| sig(n)["wave"].as_str().unwrap().find(c);
        let lat = p["latency"].as_u64().unwrap() as usize;
        let stream = p.get("interface").is_some_and(|i| !i.is_null());
        let (input, output, data) = if stream { ("s_axis_tvalid", "m_axis_tvalid", "m_axis_tdata") } else if find("start").is_some() { ("start", "done", "x") } else { ("in_valid", "out_valid", "x") };
        assert_eq!(first(input, '1'), Some(0), "{name}");
        assert_eq!(first(output, '1'), Some(lat), "{name}");
        assert_eq!(first(data, '='), Some(lat), "{name}");
        if input == "start" {
            // Busy from the start edge until the cycle whose edge takes the next start.
            let interval = p["cycles_per_vector"].as_u64().unwrap() as usize;
            let busy = sig("busy")["wave"].as_str().unwrap().to_string();
            if interval > 1 {
                assert_eq!(busy.find('1'), Some(1), "{name}: {busy}");
                assert_eq!(busy[1..].find('0').map(|k| k + 1), Some(interval), "{name}: {busy}");
            } else {
                assert!(!busy.contains('1'), "{name}: {busy}");
            }
        }
        let label = |n: &str| sig(n)["data"][0].as_str().unwrap().split_whitespace().next().unwrap().to_string();
        let word = |n: &str| -> i64 { label(n).parse().unwrap() };
        // A stream word's fields (params.json's layout), sign-extended from their bits.
        let fields = |stream_name: &str, port: &str| -> Vec<i64> {
            let w = u128::from_str_radix(label(port).trim_start_matches("0x"), 16).unwrap();
            p["interface"][stream_name].as_array().unwrap().iter().map(|f| {
                let (lsb, bits) = (f["lsb"].as_u64().unwrap(), f["bits"].as_u64().unwrap());
                let v = ((w >> lsb) & ((1u128 << bits) - 1)) as i64;
                if f["signed"] == true && v >> (bits - 1) == 1 { v - (1i64 << bits) } else { v }
            }).collect()
        };
        let (theta, phi, iters) = if stream {
            let s = fields("s_axis_tdata", "s_axis_tdata");
            let iters = find("s_axis_tuser").map(|_| fields("s_axis_tuser", "s_axis_tuser")[0]);
            (s[0], s[1], iters)
        } else {
            (word("theta"), word("phi"), find("iters").map(|_| word("iters")))
        };
        let out = match p["core"].as_str().unwrap() {
            "cordic" => {
                let c = golden::cordic::Cordic::new(serde_json::from_value(p["config"].clone()).unwrap()).unwrap();
                assert_eq!((theta, phi), (c.theta_to_raw(0.5).unwrap(), c.phi_to_raw(0.3).unwrap()));
                c.emulate(theta, phi, iters.unwrap() as u32)
            }
            "cascade" => {
                let c = golden::cascade::Cascade::new(serde_json::from_value(p["config"].clone()).unwrap()).unwrap();
                c.emulate(theta, phi)
            }
            other => panic!("{name}: a waveform for `{other}`"),
        };
        let got = if stream { let f = fields("m_axis_tdata", "m_axis_tdata"); [f[0], f[1], f[2]] } else { [word("x"), word("y"), word("z")] };
        assert_eq!(got, out, "{name}");
    }
}

#[test]
fn every_preset_package_has_a_datasheet_that_agrees_with_it() {
    let mut n = 0;
    for e in std::fs::read_dir(root().join("hdl_out")).unwrap() {
        let d = e.unwrap().path();
        if d.join("params.json").exists() {
            check(&d);
            n += 1;
        }
    }
    assert!(n >= 14, "{n} packages");
}

#[test]
fn axi4_stream_and_iterative_packages_of_every_core_have_their_datasheet() {
    let d = scratch("datasheet-axis");
    for (k, args) in [
        &["cordic", "--preset", "paper", "--interface", "axis"][..],
        &["cordic", "--preset", "paper", "--arch", "iterative", "--interface", "axis"],
        &["cordic2d-cascade", "--preset", "paper", "--interface", "axis"],
        &["vinterp", "--preset", "paper", "--interface", "axis"],
        &["texture", "--preset", "paper", "--interface", "axis"],
        &["cordic", "--width", "16", "--target", "ecp5"],
        &["cordic", "--preset", "paper", "--arch", "pipelined", "--interface", "axis", "--axis-flow", "non-blocking", "--aclken", "--tlast", "--tuser-bits", "3"],
        // No iters, no err: the wrapper has no TUSER at all, and params.json lists none.
        &["cordic2d-cascade", "--width", "12", "--phi-range", "unchecked", "--interface", "axis"],
    ]
    .into_iter()
    .enumerate()
    {
        let out = d.join(k.to_string());
        let mut all = vec!["generate"];
        all.extend(args);
        all.extend(["--out", out.to_str().unwrap()]);
        let o = run(&all, None);
        assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
        check(&out);
        let md = std::fs::read_to_string(out.join("datasheet.md")).unwrap();
        // A stream's payload names its fields; the pipelined cores have their picture behind
        // the wrapper too.
        if args.contains(&"axis") {
            assert!(md.contains("| `s_axis_tdata` | in |") && md.contains("the fields `"), "{args:?}");
        }
        let pipelined_rotation = (args[0] == "cordic" && !args.contains(&"iterative")) || args[0] == "cordic2d-cascade";
        assert_eq!(out.join("waveform.json").exists(), pipelined_rotation, "{args:?}");
    }
    std::fs::remove_dir_all(&d).unwrap();
}

/// `agr report datasheet`: the figures it writes into a package's datasheet are those
/// `agr report synth` gives for the package, an energy row per runtime mode follows, a second
/// run replaces the first one's section, and a package without a datasheet is refused naming
/// the parameter.
#[test]
fn report_datasheet_writes_the_measured_figures_into_the_package() {
    let d = scratch("datasheet-measured");
    let pkg = d.join("pkg");
    let o = run(&["generate", "cordic", "--width", "5", "--iterations", "4", "--rom-iterations", "1", "--guard-bits", "2", "--angle-bits", "6", "--modes", "2,4", "--out", pkg.to_str().unwrap()], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (build, power) = (d.join("synth"), d.join("power"));
    let args = ["report", "datasheet", "--package", pkg.to_str().unwrap(), "--no-ecp5", "--no-pnr", "--vectors", "40", "--build", build.to_str().unwrap(), "--power-build", power.to_str().unwrap()];
    for _ in 0..2 {
        let o = run(&args, None);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let md = std::fs::read_to_string(pkg.join("datasheet.md")).unwrap();
    assert_eq!(md.matches("## Measured on the tools").count(), 1, "{md}");
    let o = run(&["report", "synth", "--package", pkg.to_str().unwrap(), "--no-ecp5", "--no-pnr", "--build", build.to_str().unwrap(), "--format", "json"], None);
    let s: Value = serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&o.stdout)));
    let r = if s.is_array() { s[0].clone() } else { s["rows"][0].clone() };
    let lut = r["ice40_lut4"].as_u64().or_else(|| r["synth"]["ice40_lut4"].as_u64()).unwrap_or_else(|| panic!("{s}"));
    let row = md.lines().find(|l| l.starts_with("| iCE40")).unwrap();
    assert_eq!(row.split('|').nth(2).unwrap().trim(), lut.to_string(), "{row} against {r}");
    for m in [4, 2] {
        let line = md.lines().find(|l| l.starts_with(&format!("| {m} iterations | ")) && l.split('|').count() == 4).unwrap_or_else(|| panic!("no energy row of mode {m}: {md}"));
        let pj: f64 = line.split('|').nth(2).unwrap().trim().parse().unwrap();
        assert!(pj > 0.0, "{line}");
    }
    // A params.json without a datasheet (a package of an older agr) is refused.
    let p = pkg.join("params.json");
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
    v.as_object_mut().unwrap().remove("datasheet");
    std::fs::write(&p, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    let o = run(&args, None);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("`package`"), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn generate_measure_writes_the_figures_of_every_tool_into_the_new_package() {
    // `generate --measure` is `report datasheet` with its defaults: iCE40 and ECP5 routed,
    // the energy of every mode; its work folders under the folder it runs in.
    let d = scratch("datasheet-generate-measure");
    let o = common::agr()
        .current_dir(&d)
        .args(["generate", "cordic", "--width", "5", "--iterations", "4", "--rom-iterations", "1", "--guard-bits", "2", "--angle-bits", "6", "--modes", "2,4", "--out", "pkg", "--measure"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(d.join("pkg").join("datasheet.md")).unwrap();
    assert_eq!(md.matches("## Measured on the tools").count(), 1, "{md}");
    for target in ["| iCE40 (", "| ECP5 "] {
        let row = md.lines().find(|l| l.starts_with(target)).unwrap_or_else(|| panic!("no {target} row: {md}"));
        let fmax: f64 = row.split('|').nth(7).unwrap().trim().parse().unwrap_or_else(|e| panic!("{e}: {row}"));
        assert!(fmax > 0.0, "{row}");
        assert!(row.contains("Yosys"), "{row}");
    }
    for m in [4, 2] {
        assert!(md.lines().any(|l| l.starts_with(&format!("| {m} iterations | ")) && l.split('|').count() == 4), "no energy row of mode {m}: {md}");
    }
    assert!(d.join("build").join("report-synth").is_dir() && d.join("build").join("report-power").is_dir());
}
