//! The runners: build and run a package's testbench on Verilator 5 (what `--binary` builds,
//! with its runtime library compiled once: [`crate::verilator`]) or Icarus Verilog
//! (`-g2005`), lint with `verilator --lint-only -Wall`, synthesize with Yosys.
//!
//! Builds are cached per package, simulator and source hash: a second run of the same sources
//! does not rebuild.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use anyhow::{Context, Result};
use serde::Serialize;
use sha2::{Digest, Sha256};

use crate::package::Package;
pub use crate::testbenches::{depth_of, testbench_for, Testbench, DEPTH, TEXTURE_DEPTH};
use crate::tools::{require_tool, run_tool, tool_version};

/// A simulator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Simulator {
    Verilator,
    Icarus,
}

impl Simulator {
    pub const ALL: [Simulator; 2] = [Simulator::Verilator, Simulator::Icarus];
    pub fn name(self) -> &'static str {
        match self {
            Simulator::Verilator => "verilator",
            Simulator::Icarus => "icarus",
        }
    }
    fn tool(self) -> &'static str {
        match self {
            Simulator::Verilator => "verilator",
            Simulator::Icarus => "iverilog",
        }
    }
}

fn testbench(pkg: &Package) -> Result<(&'static str, Vec<(String, String)>)> {
    let t = testbench_for(&pkg.params).with_context(|| format!("package {}", pkg.dir.display()))?;
    Ok((t.source, t.defines))
}

/// A built simulation.
#[derive(Clone, Debug)]
pub struct Built {
    pub sim: Simulator,
    pub dir: PathBuf,
    /// Whether this call compiled it (false: reused).
    pub rebuilt: bool,
    pub build_seconds: f64,
}

/// Build (or reuse) the testbench of `pkg` for `sim` under `build_root`.
pub fn build(pkg: &Package, sim: Simulator, build_root: &Path) -> Result<Built> {
    require_tool(sim.tool())?;
    let (tb, defs) = testbench(pkg)?;
    let mut h = Sha256::new();
    h.update(tool_version(sim.tool()));
    for p in pkg.sim_paths() {
        h.update(std::fs::read(&p).with_context(|| format!("reading {}", p.display()))?);
    }
    h.update(tb);
    for (k, v) in &defs {
        h.update(format!("{k}={v};"));
    }
    let stamp: String = h.finalize().iter().take(8).map(|b| format!("{b:02x}")).collect();
    std::fs::create_dir_all(build_root).with_context(|| format!("creating {}", build_root.display()))?;
    let build_root = std::fs::canonicalize(build_root)?;
    let dir = build_root.join(format!("{}-{}", pkg.name, sim.name()));
    let stamp_file = dir.join("stamp");
    if std::fs::read_to_string(&stamp_file).map(|s| s == stamp).unwrap_or(false) {
        return Ok(Built { sim, dir, rebuilt: false, build_seconds: 0.0 });
    }
    crate::files::clear_build_dir(&dir)?;
    let tb_path = dir.join("tb.v");
    std::fs::write(&tb_path, tb)?;
    let t0 = Instant::now();
    match sim {
        Simulator::Verilator => {
            let mut sources = pkg.sim_paths();
            sources.push(tb_path.clone());
            crate::verilator::build(&dir, &sources, &defs)?;
        }
        Simulator::Icarus => {
            let mut c = Command::new("iverilog");
            c.args(["-g2005", "-s", "tb", "-o"]).arg(dir.join("sim.vvp"));
            for (k, v) in &defs {
                c.arg(format!("-D{k}={v}"));
            }
            c.args(pkg.sim_paths()).arg(&tb_path);
            run_tool(&mut c, "iverilog build", &dir.join("build.log"))?;
        }
    }
    let build_seconds = t0.elapsed().as_secs_f64();
    std::fs::write(&stamp_file, &stamp)?;
    Ok(Built { sim, dir, rebuilt: true, build_seconds })
}

/// The outcome of one simulation run.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct RunResult {
    pub sim: Simulator,
    pub passed: bool,
    /// Vectors the PASS line reports.
    pub vectors: u64,
    /// Mismatches the FAIL line reports (0 on a pass).
    pub mismatches: u64,
    pub seconds: f64,
    pub exit_code: Option<i32>,
    /// The MISMATCH / FAIL lines and the simulator's warnings, if any.
    pub messages: Vec<String>,
}

impl RunResult {
    pub fn vectors_per_second(&self) -> f64 {
        if self.seconds > 0.0 { self.vectors as f64 / self.seconds } else { 0.0 }
    }
}

/// Run a built testbench on a vector file. A pass needs exit code 0 and the PASS line.
pub fn run(built: &Built, vectors: &Path, extra: &[&str]) -> Result<RunResult> {
    let vectors = std::fs::canonicalize(vectors).with_context(|| format!("vector file {}", vectors.display()))?;
    let mut c = match built.sim {
        Simulator::Verilator => Command::new(built.dir.join("obj").join("sim")),
        Simulator::Icarus => {
            let mut c = Command::new("vvp");
            c.arg("-n").arg(built.dir.join("sim.vvp"));
            c
        }
    };
    // A binary vector file (VectorFile::write_bin) by its extension, else hex.
    let plusarg = if vectors.extension().is_some_and(|e| e == "bin") { "VECTORS_BIN" } else { "VECTORS" };
    c.arg(format!("+{plusarg}={}", vectors.display())).args(extra).current_dir(&built.dir);
    let t0 = Instant::now();
    let out = c.output().with_context(|| format!("running the {} simulation", built.sim.name()))?;
    let seconds = t0.elapsed().as_secs_f64();
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    let _ = std::fs::write(built.dir.join("run.log"), &text);
    let mut vectors_n = 0;
    let mut mismatches = 0;
    let mut pass_line = false;
    let mut messages = Vec::new();
    for l in text.lines() {
        if let Some(rest) = l.strip_prefix("PASS ") {
            pass_line = true;
            vectors_n = rest.split_whitespace().next().and_then(|v| v.parse().ok()).unwrap_or(0);
        } else if l.starts_with("MISMATCH") || l.starts_with("FAIL") {
            if let Some(rest) = l.strip_prefix("FAIL ") {
                mismatches = rest.split_whitespace().next().and_then(|v| v.parse().ok()).unwrap_or(0);
                if let Some(n) = rest.split(" in ").nth(1).and_then(|s| s.split_whitespace().next()).and_then(|v| v.parse().ok()) {
                    vectors_n = n;
                }
            }
            messages.push(l.to_string());
        } else if l.starts_with("WARNING") || l.starts_with("%Warning") {
            // A simulator's warning (a testbench runs without any).
            messages.push(l.to_string());
        }
    }
    // A simulator killed by a signal (an interrupt, the out-of-memory killer) before the
    // testbench said anything checked nothing: that is no test result, and it is said as what
    // it is. (A failing testbench ends in `$stop`, which Verilator turns into SIGABRT after its
    // FAIL line: that is a result.)
    {
        use std::os::unix::process::ExitStatusExt;
        if let (Some(sig), false) = (out.status.signal(), pass_line || messages.iter().any(|m| m.starts_with("FAIL") || m.starts_with("MISMATCH"))) {
            anyhow::bail!(
                "the {} simulation was killed by signal {sig} ({}) after {seconds:.1} s: nothing was checked (its output is in {})",
                built.sim.name(),
                signal_name(sig),
                built.dir.join("run.log").display()
            );
        }
    }
    let passed = out.status.success() && pass_line;
    if !passed && messages.is_empty() {
        let code = out.status.code().map(|c| format!("exit code {c}")).unwrap_or_else(|| "no exit code".into());
        messages.push(format!("no PASS line ({code}); last output: {}", text.lines().rev().take(5).collect::<Vec<_>>().join(" | ")));
    }
    Ok(RunResult { sim: built.sim, passed, vectors: vectors_n, mismatches, seconds, exit_code: out.status.code(), messages })
}

/// The name of a Unix signal, for a message.
fn signal_name(sig: i32) -> &'static str {
    match sig {
        1 => "SIGHUP",
        2 => "SIGINT",
        3 => "SIGQUIT",
        4 => "SIGILL",
        6 => "SIGABRT",
        7 => "SIGBUS",
        8 => "SIGFPE",
        9 => "SIGKILL",
        11 => "SIGSEGV",
        13 => "SIGPIPE",
        15 => "SIGTERM",
        24 => "SIGXCPU",
        25 => "SIGXFSZ",
        _ => "a signal",
    }
}

/// `verilator --lint-only -Wall` over every module of the package; returns the warnings (empty
/// when clean).
pub fn lint(pkg: &Package) -> Result<Vec<String>> {
    require_tool("verilator")?;
    let out = Command::new("verilator")
        .args(["--lint-only", "-Wall", "--top-module", &pkg.top])
        .args(pkg.sim_paths())
        .output()
        .context("starting verilator --lint-only")?;
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    let mut warnings: Vec<String> = text.lines().filter(|l| l.starts_with("%Warning") || l.starts_with("%Error")).map(str::to_string).collect();
    if !out.status.success() && warnings.is_empty() {
        warnings.push(text.trim().to_string());
    }
    Ok(warnings)
}

/// Yosys results of one package.
#[derive(Clone, Debug, Default, Serialize, serde::Deserialize, PartialEq)]
pub struct SynthReport {
    pub top: String,
    /// `synth -top`: total generic cells.
    pub generic_cells: u64,
    /// `synth_ice40`: cell counts by type (SB_LUT4, SB_CARRY, SB_DFF*, ...).
    pub ice40_cells: std::collections::BTreeMap<String, u64>,
    pub ice40_lut4: u64,
    pub ice40_carry: u64,
    pub ice40_dff: u64,
    pub ice40_bram: u64,
    pub yosys: String,
    /// SHA-256 (16 hex digits) of the synthesized Verilog files, in order.
    #[serde(default)]
    pub sources: String,
    /// nextpnr-ice40 place and route, when it was run.
    #[serde(default)]
    pub pnr: Option<PnrReport>,
    /// ECP5 synthesis, place and route behind input registers ([`crate::ecp5`]), when run.
    #[serde(default)]
    pub ecp5: Option<crate::ecp5::Ecp5Report>,
}

impl SynthReport {
    /// The generic cells and the iCE40 counts in one line, as `agr verify` and `agr generate
    /// --synth` print them; a package of another FPGA's primitives has no iCE40 synthesis.
    pub fn summary(&self) -> String {
        if self.ice40_cells.is_empty() {
            format!("{} cells, iCE40 not synthesized (another FPGA's primitives)", self.generic_cells)
        } else {
            format!("{} cells, iCE40 {} LUT4 / {} carry / {} DFF / {} BRAM", self.generic_cells, self.ice40_lut4, self.ice40_carry, self.ice40_dff, self.ice40_bram)
        }
    }
}

/// The outcome of `nextpnr-ice40` on a synthesized package.
#[derive(Clone, Debug, Default, Serialize, serde::Deserialize, PartialEq)]
pub struct PnrReport {
    pub device: String,
    /// Estimated maximum frequency (the slowest clock), when it placed and routed.
    pub fmax_mhz: Option<f64>,
    /// What happened: "routed", or nextpnr's error.
    pub outcome: String,
}

/// SHA-256 (16 hex digits) of files, in order.
pub fn sources_hash(paths: &[PathBuf]) -> Result<String> {
    let mut h = Sha256::new();
    for p in paths {
        h.update(std::fs::read(p).with_context(|| format!("reading {}", p.display()))?);
    }
    Ok(h.finalize().iter().take(8).map(|b| format!("{b:02x}")).collect())
}

/// Place and route the iCE40 netlist of [`synth_files`] (`<work>/<name>-ice40-netlist.json`)
/// on an HX8K (CT256) with nextpnr-ice40, I/O unconstrained, and read the estimated maximum
/// frequency. A design that does not fit reports nextpnr's error as its outcome; one that
/// fits so tightly that routing has not finished after `limit` is stopped, and its outcome
/// says so with the logic cells it used (no frequency).
pub fn place_route(name: &str, work: &Path, limit: std::time::Duration) -> Result<PnrReport> {
    require_tool("nextpnr-ice40")?;
    let netlist = work.join(format!("{name}-ice40-netlist.json"));
    anyhow::ensure!(netlist.is_file(), "{}: no iCE40 netlist (synthesize first)", netlist.display());
    let log = work.join(format!("{name}-nextpnr.log"));
    let output = work.join(format!("{name}-nextpnr.out"));
    let out_file = std::fs::File::create(&output).with_context(|| format!("creating {}", output.display()))?;
    let mut child = Command::new("nextpnr-ice40")
        .args(["--hx8k", "--package", "ct256", "--pcf-allow-unconstrained", "--timing-allow-fail", "--freq", "1", "--json"])
        .arg(&netlist)
        .arg("--log")
        .arg(&log)
        .stdout(out_file.try_clone()?)
        .stderr(out_file)
        .spawn()
        .context("starting nextpnr-ice40")?;
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().context("waiting for nextpnr-ice40")? {
            break Some(status);
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(std::time::Duration::from_millis(200));
    };
    let text = std::fs::read_to_string(&output).unwrap_or_default();
    let device = "iCE40 HX8K CT256".to_string();
    let Some(status) = status else {
        // "Info: 	         ICESTORM_LC:  7295/ 7680    94%"
        let used = text.lines().find(|l| l.contains("ICESTORM_LC:")).map(|l| l.split("ICESTORM_LC:").nth(1).unwrap_or("").split_whitespace().collect::<Vec<_>>().join(" ")).unwrap_or_default();
        let outcome = format!("routing not finished in {} s (logic cells {used}); stopped", limit.as_secs());
        return Ok(PnrReport { device, fmax_mhz: None, outcome });
    };
    let mut fmax: Option<f64> = None;
    for l in text.lines() {
        // "Info: Max frequency for clock 'clk$SB_IO_IN_$glb_clk': 123.45 MHz (PASS at 1.00 MHz)"
        if let Some(rest) = l.split("Max frequency for clock").nth(1) {
            if let Some(v) = rest.split("': ").nth(1).and_then(|r| r.split_whitespace().next()).and_then(|v| v.parse::<f64>().ok()) {
                fmax = Some(fmax.map_or(v, |f: f64| f.min(v)));
            }
        }
    }
    let outcome = if status.success() {
        "routed".to_string()
    } else {
        text.lines().filter(|l| l.contains("ERROR")).last().unwrap_or("nextpnr failed").trim().to_string()
    };
    Ok(PnrReport { device, fmax_mhz: if status.success() { fmax } else { None }, outcome })
}

/// Synthesize with Yosys: `synth -top` then `check -assert` (no latches outside the clock
/// gate `*_icg` of a `--clock-gating latch` package, no undriven or multiply driven nets), generic cell count; then `synth_ice40` cell counts.
///
/// A package with vendor primitives (`--target ecp5`) is synthesized generically with the
/// primitives as black boxes (their models read with `read_verilog -lib`), and not for iCE40.
pub fn synth(pkg: &Package, work: &Path) -> Result<SynthReport> {
    if pkg.is_generic() {
        synth_files(&pkg.name, &pkg.top, &pkg.module_paths(), work)
    } else {
        let models: Vec<PathBuf> = pkg.params.sim_models.iter().map(|m| pkg.dir.join(m)).collect();
        synth_generic_only(&pkg.name, &pkg.top, &pkg.module_paths(), &models, work)
    }
}

/// [`synth`] on a list of Verilog files with a given top module (e.g. one module of a package
/// inside a wrapper); `name` names the work files.
pub fn synth_files(name: &str, top: &str, paths: &[PathBuf], work: &Path) -> Result<SynthReport> {
    synth_with(name, top, paths, &[], true, work)
}

/// The generic synthesis of [`synth_files`] alone, the modules of `black_boxes` (models of
/// vendor primitives) kept as black boxes; the iCE40 counts are 0.
pub fn synth_generic_only(name: &str, top: &str, paths: &[PathBuf], black_boxes: &[PathBuf], work: &Path) -> Result<SynthReport> {
    synth_with(name, top, paths, black_boxes, false, work)
}

fn synth_with(name: &str, top: &str, paths: &[PathBuf], black_boxes: &[PathBuf], ice40: bool, work: &Path) -> Result<SynthReport> {
    require_tool("yosys")?;
    std::fs::create_dir_all(work)?;
    let files: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
    let generic_json = work.join(format!("{name}-generic.json"));
    let ice_json = work.join(format!("{name}-ice40.json"));
    let netlist = work.join(format!("{name}-ice40-netlist.json"));
    let lib: String = black_boxes.iter().map(|p| format!("read_verilog -lib {}\n", p.display())).collect();
    let mut script = format!(
        "{lib}read_verilog {files}\nsynth -flatten -top {top}\ncheck -assert\nselect -assert-none t:$dlatch t:$_DLATCH_* %u *_icg %d\ntee -q -o {g} stat -json\n",
        files = files.join(" "),
        g = generic_json.display(),
    );
    if ice40 {
        script.push_str(&format!("design -reset\nread_verilog {files}\nsynth_ice40 -top {top} -json {n}\ntee -q -o {i} stat -json\n", files = files.join(" "), i = ice_json.display(), n = netlist.display()));
    }
    let script_path = work.join(format!("{name}.ys"));
    std::fs::write(&script_path, script)?;
    let mut c = Command::new("yosys");
    c.arg("-q").arg("-s").arg(&script_path);
    run_tool(&mut c, "yosys", &work.join(format!("{name}-yosys.log")))?;
    let cells = |p: &Path| -> Result<(u64, std::collections::BTreeMap<String, u64>)> {
        let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(p)?).with_context(|| format!("{}", p.display()))?;
        let d = v.get("design").with_context(|| format!("{}: no design", p.display()))?;
        let total = d.get("num_cells").and_then(|x| x.as_u64()).unwrap_or(0);
        let mut by = std::collections::BTreeMap::new();
        if let Some(m) = d.get("num_cells_by_type").and_then(|x| x.as_object()) {
            for (k, n) in m {
                by.insert(k.clone(), n.as_u64().unwrap_or(0));
            }
        }
        Ok((total, by))
    };
    let (generic, _) = cells(&generic_json)?;
    let ice = if ice40 { cells(&ice_json)?.1 } else { Default::default() };
    let sum = |pred: &dyn Fn(&str) -> bool| ice.iter().filter(|(k, _)| pred(k)).map(|(_, v)| *v).sum::<u64>();
    Ok(SynthReport {
        top: top.to_string(),
        generic_cells: generic,
        ice40_lut4: sum(&|k| k == "SB_LUT4"),
        ice40_carry: sum(&|k| k == "SB_CARRY"),
        ice40_dff: sum(&|k| k.starts_with("SB_DFF")),
        ice40_bram: sum(&|k| k.starts_with("SB_RAM")),
        ice40_cells: ice,
        yosys: tool_version("yosys"),
        sources: sources_hash(paths)?,
        pnr: None,
        ecp5: None,
    })
}
