//! `agr report synth`: Yosys results of every package in `hdl_out/` (or given package
//! folders): generic cells, iCE40 LUT4 / carry / DFF / BRAM, and, when `nextpnr-ice40` is
//! installed, the estimated maximum clock frequency on an iCE40 HX8K. A package's own
//! `synth.json` (from `agr generate --synth`) is used when it matches the package's sources;
//! otherwise Yosys runs, cached under the build folder by source hash.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Args;
use testbench::package::Package;
use testbench::sim::{self, PnrReport, SynthReport};

use super::table::{progress, Format, Table};

/// The largest iCE40 (HX8K): logic cells and block RAMs.
pub const HX8K_LUTS: u64 = 7680;
pub const HX8K_BRAMS: u64 = 32;

#[derive(Args, Debug)]
pub struct ReportSynth {
    /// Folder of packages.
    #[arg(long, default_value = "hdl_out")]
    pub dir: PathBuf,
    /// Package folders instead of --dir (repeatable).
    #[arg(long)]
    pub package: Vec<PathBuf>,
    /// Run Yosys even when a matching synth.json exists.
    #[arg(long)]
    pub rerun: bool,
    /// Skip nextpnr-ice40 even when it is installed.
    #[arg(long)]
    pub no_pnr: bool,
    /// Work folder.
    #[arg(long, default_value = "build/report-synth")]
    pub build: PathBuf,
    #[arg(long, value_enum, default_value = "md")]
    pub format: Format,
}

/// Synthesize a package (or reuse its synth.json or the cache) and optionally place and route.
pub fn synth_package(pkg: &Package, work: &Path, rerun: bool, pnr: bool) -> Result<SynthReport> {
    let paths = pkg.module_paths();
    let hash = sim::sources_hash(&paths)?;
    let cached = |p: &Path| -> Option<SynthReport> {
        let r: SynthReport = serde_json::from_str(&std::fs::read_to_string(p).ok()?).ok()?;
        (r.sources == hash).then_some(r)
    };
    let cache = work.join("synth.json");
    let mut rep = match (rerun, cached(&pkg.dir.join("synth.json")).or_else(|| cached(&cache))) {
        (false, Some(r)) => r,
        _ => sim::synth_files(&pkg.name, &pkg.top, &paths, &work.join("yosys"))?,
    };
    if pnr && rep.pnr.is_none() {
        rep.pnr = Some(if rep.ice40_lut4 > HX8K_LUTS || rep.ice40_bram > HX8K_BRAMS {
            PnrReport {
                device: "iCE40 HX8K CT256".into(),
                fmax_mhz: None,
                outcome: format!("does not fit: {} LUT4 (of {HX8K_LUTS}), {} BRAM (of {HX8K_BRAMS})", rep.ice40_lut4, rep.ice40_bram),
            }
        } else {
            if !work.join("yosys").join(format!("{}-ice40-netlist.json", pkg.name)).is_file() {
                rep = sim::synth_files(&pkg.name, &pkg.top, &paths, &work.join("yosys"))?;
            }
            sim::place_route(&pkg.name, &work.join("yosys"))?
        });
    }
    std::fs::create_dir_all(work)?;
    testbench::files::write_atomic(&cache, serde_json::to_string_pretty(&rep)?.as_bytes())?;
    Ok(rep)
}

fn package_dirs(a: &ReportSynth) -> Result<Vec<PathBuf>> {
    if !a.package.is_empty() {
        return Ok(a.package.clone());
    }
    let mut v: Vec<PathBuf> = std::fs::read_dir(&a.dir)
        .with_context(|| format!("reading {}", a.dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.join("params.json").is_file())
        .collect();
    v.sort();
    anyhow::ensure!(!v.is_empty(), "{}: no packages (folders with params.json)", a.dir.display());
    Ok(v)
}

pub fn report(a: &ReportSynth) -> Result<ExitCode> {
    let dirs = package_dirs(a)?;
    let pnr = !a.no_pnr && sim::has_tool("nextpnr-ice40");
    let bar = progress(dirs.len() as u64, "synthesis");
    let mut rows = Vec::new();
    for d in &dirs {
        let pkg = Package::open(d)?;
        bar.set_message(pkg.name.clone());
        let r = synth_package(&pkg, &a.build.join(&pkg.name), a.rerun, pnr).with_context(|| pkg.name.clone())?;
        rows.push((pkg, r));
        bar.inc(1);
    }
    bar.finish_and_clear();
    match a.format {
        Format::Json => {
            let v: Vec<serde_json::Value> = rows.iter().map(|(p, r)| serde_json::json!({"package": p.name, "core": p.core, "arch": p.arch, "synth": r})).collect();
            println!("{}", serde_json::to_string_pretty(&v)?);
        }
        f => {
            let mut t = Table::with_csv(&["package", "core", "generic cells", "iCE40 LUT4", "carry", "DFF", "BRAM", "fmax (nextpnr, HX8K)"], &["package", "core", "yosys_cells", "ice40_lut4", "ice40_carry", "ice40_dff", "ice40_bram", "fmax_mhz", "pnr_outcome"]);
            for (p, r) in &rows {
                let fmax = match &r.pnr {
                    Some(PnrReport { fmax_mhz: Some(f), .. }) => format!("{f:.1} MHz"),
                    Some(x) => x.outcome.clone(),
                    None if pnr => "-".into(),
                    None => "nextpnr-ice40 not run".into(),
                };
                let (fmax_csv, outcome) = match &r.pnr {
                    Some(PnrReport { fmax_mhz: Some(f), .. }) => (format!("{f:.1}"), "routed".to_string()),
                    Some(x) => (String::new(), x.outcome.clone()),
                    None => (String::new(), if pnr { String::new() } else { "not run".into() }),
                };
                let csv = vec![p.name.clone(), p.core.clone(), r.generic_cells.to_string(), r.ice40_lut4.to_string(), r.ice40_carry.to_string(), r.ice40_dff.to_string(), r.ice40_bram.to_string(), fmax_csv, outcome];
                t.push2(vec![p.name.clone(), p.core.clone(), r.generic_cells.to_string(), r.ice40_lut4.to_string(), r.ice40_carry.to_string(), r.ice40_dff.to_string(), r.ice40_bram.to_string(), fmax], csv);
            }
            if f == Format::Csv {
                print!("{}", t.csv());
            } else {
                // `yosys -V` says "Yosys 0.23 (...)": name the tool once.
                let v = rows.first().map(|r| r.1.yosys.as_str()).unwrap_or("");
                let v = v.strip_prefix("Yosys ").unwrap_or(v);
                println!("Yosys {v} (`synth -flatten`, `synth_ice40`){}\n", if pnr { "; nextpnr-ice40 on an HX8K, I/O unconstrained" } else { "" });
                print!("{}", t.md());
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}
