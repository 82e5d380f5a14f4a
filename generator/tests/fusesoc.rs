//! FuseSoC (the PyPI package, installed by scripts/install-fusesoc) on agr's packages: a
//! user's core asks agr's generator (fusesoc/agr.core) for a CORDIC with parameters, FuseSoC
//! runs agr itself and lints the user's design with the generated RTL on Verilator; the
//! generated core's version names its configuration; a bad parameter fails the run with
//! agr's message; and a standalone package's own .core lints and simulates (`sim` target,
//! Icarus, against golden vectors) under FuseSoC.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::{root, run, scratch};

/// FuseSoC: on PATH, else in agr's tools environment.
fn fusesoc() -> PathBuf {
    let on_path = std::env::var_os("PATH").and_then(|p| std::env::split_paths(&p).map(|d| d.join("fusesoc")).find(|c| c.is_file()));
    on_path.or_else(|| Some(testbench::ecp5::venv_dir().join("bin/fusesoc")).filter(|c| c.is_file())).expect("fusesoc: run scripts/install-fusesoc (scripts/test does)")
}

/// Run FuseSoC with its caches and configuration under `dir` (nothing of the user's), agr
/// being this build's binary.
fn fusesoc_run(dir: &Path, args: &[&str]) -> Output {
    let o = Command::new(fusesoc())
        .args(args)
        .current_dir(dir)
        .env("XDG_CACHE_HOME", dir.join("cache"))
        .env("XDG_DATA_HOME", dir.join("data"))
        .env("XDG_CONFIG_HOME", dir.join("config"))
        .env("AGR", env!("CARGO_BIN_EXE_agr"))
        .output()
        .unwrap();
    eprintln!("fusesoc {}:\n{}{}", args.join(" "), String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    o
}

const TOP_V: &str = "`timescale 1ns / 1ps
`default_nettype none
module top (
    input  wire       clk,
    input  wire       rst,
    input  wire       ce,
    input  wire       in_valid,
    input  wire [7:0] theta,
    input  wire [7:0] phi,
    input  wire [2:0] iters,
    output wire       out_valid,
    output wire [5:0] x,
    output wire [5:0] y,
    output wire [5:0] z,
    output wire       err
);
    demo_cordic u_c (.clk(clk), .rst(rst), .ce(ce), .in_valid(in_valid), .theta(theta), .phi(phi), .iters(iters),
                     .out_valid(out_valid), .x(x), .y(y), .z(z), .err(err));
endmodule
`default_nettype wire
";

fn user_core(width: u32) -> String {
    format!(
        "CAPI=2:
name: user:demo:top:1.0
filesets:
  rtl:
    files: [top.v]
    file_type: verilogSource
    depend: [\"agr:agr:generators\"]
generate:
  cordic:
    generator: agr
    parameters:
      core: cordic
      width: {width}
      iterations: 6
      guard_bits: 3
      angle-bits: 8
      rom-iterations: 0
      adder: tree
      arch: pipelined
      clock-mhz: 150
      name: demo_cordic
targets:
  default:
    filesets: [rtl]
    generate: [cordic]
    toplevel: top
  lint:
    filesets: [rtl]
    generate: [cordic]
    toplevel: top
    default_tool: verilator
    tools:
      verilator:
        mode: lint-only
        verilator_options: [-Wall]
"
    )
}

#[test]
fn a_users_core_gets_its_cordic_from_agrs_generator() {
    let dir = scratch("fusesoc-gen");
    let user = dir.join("user");
    std::fs::create_dir_all(&user).unwrap();
    std::fs::write(user.join("top.v"), TOP_V).unwrap();
    std::fs::write(user.join("top.core"), user_core(6)).unwrap();
    let gens = root().join("fusesoc");
    let build = dir.join("build");
    let args = ["--cores-root", gens.to_str().unwrap(), "--cores-root", user.to_str().unwrap(), "run", "--build-root", build.to_str().unwrap(), "--target", "lint", "user:demo:top"];
    let o = fusesoc_run(&dir, &args);
    assert!(o.status.success(), "fusesoc failed");
    // Verilator linted the user's top with the generated modules; the constraints came too.
    let work = build.join("user_demo_top_1.0/lint-verilator");
    let vc = std::fs::read_to_string(work.join("user_demo_top_1.0.vc")).unwrap();
    let eda = std::fs::read_to_string(work.join("user_demo_top_1.0.eda.yml")).unwrap();
    assert!(vc.contains("top.v") && vc.contains("/demo_cordic.v") && vc.contains("/demo_cordic_rotate.v"), "{vc}");
    assert!(eda.contains("file_type: SDC") && eda.contains("demo_cordic.sdc"), "{eda}");
    // The generated core: agr's version and the configuration's hash; no testbench, no
    // targets of its own but the default; the SDC at the parameter's clock.
    let core = walk(&dir.join("cache")).into_iter().find(|p| p.file_name().is_some_and(|f| f == "demo_cordic.core")).expect("the generated core");
    let text = std::fs::read_to_string(&core).unwrap();
    let version = text.lines().find_map(|l| l.strip_prefix("name: agr:cordic:demo_cordic:")).unwrap_or_else(|| panic!("{text}"));
    let (agr_version, hash) = version.split_once(".c").unwrap();
    assert_eq!(agr_version, env!("CARGO_PKG_VERSION"));
    assert!(hash.len() == 16 && hash.chars().all(|c| c.is_ascii_hexdigit()), "{version}");
    assert!(!text.contains("tb/") && !text.contains("  sim:") && !text.contains("  lint:"), "{text}");
    let sdc = std::fs::read_to_string(core.with_file_name("demo_cordic.sdc")).unwrap();
    assert!(sdc.contains("create_clock -name clk -period 6.667 [get_ports clk]"), "{sdc}");
    // The version follows the configuration: the same flags give the same hash, another
    // width another one (agr generate writes the standalone package's core the same way).
    let same = dir.join("same");
    let o = run(&["generate", "cordic", "--width", "6", "--iterations", "6", "--guard-bits", "3", "--angle-bits", "8", "--rom-iterations", "0", "--adder", "tree", "--clock-mhz", "150", "--name", "demo_cordic", "--out", same.to_str().unwrap()], None);
    assert!(o.status.success());
    assert!(std::fs::read_to_string(same.join("demo_cordic.core")).unwrap().contains(&format!("name: agr:cordic:demo_cordic:{version}\n")));

    // A parameter agr refuses fails the run, with agr's message.
    let bad = dir.join("bad");
    std::fs::create_dir_all(&bad).unwrap();
    std::fs::write(bad.join("top.v"), TOP_V).unwrap();
    std::fs::write(bad.join("top.core"), user_core(99)).unwrap();
    let build_bad = dir.join("build-bad");
    let args = ["--cores-root", gens.to_str().unwrap(), "--cores-root", bad.to_str().unwrap(), "run", "--build-root", build_bad.to_str().unwrap(), "--target", "lint", "user:demo:top"];
    let o = fusesoc_run(&dir.join("bad"), &args);
    let err = format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert!(!o.status.success() && err.contains("width"), "{err}");
}

fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p);
            }
        }
    }
    out
}

#[test]
fn a_standalone_package_lints_and_simulates_under_fusesoc() {
    let dir = scratch("fusesoc-pkg");
    let pkg = dir.join("pkg");
    let o = run(&["generate", "cordic", "--preset", "paper", "--arch", "iterative", "--out", pkg.to_str().unwrap()], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let vectors = dir.join("v.hex");
    let o = run(&["vectors", "cordic", "--preset", "paper", "--count", "200", "--out", vectors.to_str().unwrap()], None);
    assert!(o.status.success());
    let core = std::fs::read_to_string(pkg.join("cordic_paper_iterative.core")).unwrap();
    let vlnv = core.lines().find_map(|l| l.strip_prefix("name: ")).unwrap().to_string();
    let build = dir.join("build");
    let o = fusesoc_run(&dir, &["--cores-root", pkg.to_str().unwrap(), "run", "--build-root", build.to_str().unwrap(), "--target", "lint", &vlnv]);
    assert!(o.status.success(), "lint");
    let o = fusesoc_run(&dir, &["--cores-root", pkg.to_str().unwrap(), "run", "--build-root", build.to_str().unwrap(), "--target", "sim", &vlnv, &format!("--VECTORS={}", vectors.display())]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success() && out.contains("PASS"), "sim: {out}");
}
