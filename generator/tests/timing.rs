//! Timing constraints: every package carries an SDC file at the clock `--clock-mhz` names (the
//! texture unit: two clocks, the forwarded clk_core as generated clocks, the clocks in
//! asynchronous groups), listed in the FuseSoC core, and `agr report timing` reads it with
//! OpenSTA on the package mapped onto the OSU 0.18 um cells: the constraints cover the design
//! (no unclocked register, no unconstrained endpoint), the slack is the required time less the
//! arrival, and a clock too fast for the logic fails `--require-met`.

mod common;

use std::path::Path;

use common::{run, scratch};

fn generate(args: &[&str], out: &Path) {
    let mut all = vec!["generate"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--out", out.to_str().unwrap(), "--force"]);
    let o = run(&all, None);
    assert!(o.status.success(), "agr {}: {}", all.join(" "), String::from_utf8_lossy(&o.stderr));
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn constraints_cover_the_design_and_the_slack_follows_the_clock() {
    let dir = scratch("timing");
    let w6 = ["cordic", "--width", "6", "--iterations", "6", "--guard-bits", "3", "--angle-bits", "8", "--rom-iterations", "0", "--adder", "tree", "--arch", "pipelined"];
    let (slow, fast, tex) = (dir.join("slow"), dir.join("fast"), dir.join("tex"));
    generate(&[&w6[..], &["--name", "t6_slow"]].concat(), &slow);
    generate(&[&w6[..], &["--name", "t6_fast", "--clock-mhz", "2000"]].concat(), &fast);
    generate(&["texture", "--texel-bits", "4", "--channels", "2", "--frac-bits", "3", "--name", "t_tex", "--clock-mhz", "125"], &tex);

    // The files: clocks at the periods the flag gives, named in params.json and the .core.
    let sdc = read(&slow.join("t6_slow.sdc"));
    assert!(sdc.contains("create_clock -name clk -period 10.000 [get_ports clk]") && sdc.contains("#   clock-mhz = 100"), "{sdc}");
    assert!(sdc.contains("set_input_delay 0.000 -clock clk [get_ports {rst ce in_valid theta phi iters}]"), "{sdc}");
    assert!(read(&fast.join("t6_fast.sdc")).contains("-period 0.500 [get_ports clk]"));
    let tsdc = read(&tex.join("t_tex.sdc"));
    for want in [
        "create_clock -name clk_full -period 8.000 [get_ports clk_full]",
        "create_clock -name clk_half -period 16.000 [get_ports clk_half]",
        "create_generated_clock -name clk_core_full -source [get_ports clk_full] -master_clock clk_full -divide_by 1 -add [get_ports clk_core]",
        "set_clock_groups -asynchronous -group {clk_full clk_core_full} -group {clk_half clk_core_half}",
        "set_false_path -to [get_ports {clk_core}]",
    ] {
        assert!(tsdc.contains(want), "{want} not in\n{tsdc}");
    }
    let core = read(&tex.join("t_tex.core"));
    assert!(core.contains("      - t_tex.sdc\n    file_type: SDC") && core.contains("filesets: [rtl, constraints]"), "{core}");
    let params: serde_json::Value = serde_json::from_str(&read(&tex.join("params.json"))).unwrap();
    assert_eq!(params["timing"]["sdc"], "t_tex.sdc");
    assert_eq!((params["timing"]["clock_mhz"]["clk_full"].as_f64(), params["timing"]["clock_mhz"]["clk_half"].as_f64()), (Some(125.0), Some(62.5)));

    // OpenSTA.
    let build = dir.join("build");
    let report = |pkgs: &[&Path], extra: &[&str]| {
        let mut args = vec!["report", "timing", "--build", build.to_str().unwrap()];
        for p in pkgs {
            args.extend_from_slice(&["--package", p.to_str().unwrap()]);
        }
        args.extend_from_slice(extra);
        run(&args, None)
    };
    let o = report(&[&slow, &fast, &tex], &["--format", "json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let by = |name: &str| v.as_array().unwrap().iter().find(|r| r["package"] == name).unwrap_or_else(|| panic!("{name} in {v}")).clone();
    let (s, f, t) = (by("t6_slow"), by("t6_fast"), by("t_tex"));
    for r in [&s, &f, &t] {
        assert_eq!(r["timing"]["problems"].as_array().unwrap().len(), 0, "the constraints leave something unconstrained: {r}");
        for g in r["timing"]["groups"].as_array().unwrap() {
            let (slack, req, arr) = (g["slack_ns"].as_f64().unwrap(), g["required_ns"].as_f64().unwrap(), g["arrival_ns"].as_f64().unwrap());
            assert!((slack - (req - arr)).abs() < 0.0015, "{g}");
            // Each end is a port or an RTL register, never a name Yosys made up; where the
            // report renamed a flip-flop, its cell name is kept beside it.
            for (end, cell) in [("from", "from_cell"), ("to", "to_cell")] {
                let name = g[end].as_str().unwrap();
                assert!(!name.starts_with('$'), "{end} is a cell name: {g}");
                if let Some(c) = g[cell].as_str() {
                    assert!(c.starts_with('$') && c != name, "{g}");
                }
            }
        }
    }
    let clk = |r: &serde_json::Value, name: &str| r["timing"]["groups"].as_array().unwrap().iter().find(|g| g["group"] == name).unwrap_or_else(|| panic!("{name} in {r}")).clone();
    assert_eq!(clk(&s, "clk")["period_ns"].as_f64(), Some(10.0));
    assert!(s["met"].as_bool().unwrap() && clk(&s, "clk")["slack_ns"].as_f64().unwrap() > 0.0, "{s}");
    // A W = 6 stage takes more than 0.5 ns in 0.18 um.
    assert!(!f["met"].as_bool().unwrap() && clk(&f, "clk")["slack_ns"].as_f64().unwrap() < 0.0, "{f}");
    assert_eq!((clk(&t, "clk_full")["period_ns"].as_f64(), clk(&t, "clk_half")["period_ns"].as_f64()), (Some(8.0), Some(16.0)));
    assert!(t["timing"]["multi_clock_registers"].as_u64().unwrap() > 0, "the core's registers see both clocks through the multiplexer: {t}");

    // --require-met: the fast clock fails it, the others pass; the table names the groups.
    assert_eq!(report(&[&fast], &["--require-met"]).status.code(), Some(1));
    let o = report(&[&slow, &tex], &["--require-met"]);
    let md = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success() && md.contains("| t_tex | clk_half | 16.000 |") && md.contains("OpenSTA"), "{md}");

    // A clock that cannot be is refused, naming the flag, and writes nothing.
    let bad = dir.join("bad");
    let mut args = vec!["generate"];
    args.extend_from_slice(&w6);
    args.extend_from_slice(&["--clock-mhz", "0", "--out", bad.to_str().unwrap()]);
    let o = run(&args, None);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("`clock-mhz`") && !bad.exists(), "{}", String::from_utf8_lossy(&o.stderr));
}
