//! `agr report datasheet`: measure a package on the tools and write the figures into its
//! datasheet. The iCE40 and ECP5 resources and Fmax (`agr report synth`'s synthesis, place and
//! route, cached by source hash), and for the rotation cores the gate-level energy per vector
//! of every runtime mode on the Liberty cells (`agr report power`'s flow), each with the tool
//! versions that produced it, appended to the package's `datasheet.md` (rewritten whole, from
//! params.json's `datasheet`, so a second run replaces the first one's figures).

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use clap::Args;
use testbench::package::Package;

use crate::cli::report::synth::{synth_package, Ecp5Args};
use crate::measure::energy::{cascade_workloads, cordic_workloads, measure, Activity};

#[derive(Args, Debug)]
pub struct ReportDatasheet {
    /// Package folders (repeatable).
    #[arg(long = "package", required = true)]
    pub packages: Vec<PathBuf>,
    /// Skip the ECP5 place and route.
    #[arg(long)]
    pub no_ecp5: bool,
    /// Skip nextpnr-ice40 (the iCE40 row keeps Yosys' counts).
    #[arg(long)]
    pub no_pnr: bool,
    /// Stop nextpnr-ice40 after this many seconds (its row then says so).
    #[arg(long, default_value_t = 600)]
    pub ice40_seconds: u64,
    /// Skip the gate-level energy runs.
    #[arg(long)]
    pub no_power: bool,
    /// Random vectors of each energy run (per mode).
    #[arg(long, default_value_t = 300)]
    pub vectors: u64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[command(flatten)]
    pub ecp5: Ecp5Args,
    /// Liberty file of the energy runs (default: the OSU 0.18 um library, or $AGR_LIBERTY).
    #[arg(long)]
    pub liberty: Option<PathBuf>,
    /// Work folder of the synthesis and place and route (shared with `agr report synth`).
    #[arg(long, default_value = "build/report-synth")]
    pub build: PathBuf,
    /// Work folder of the energy runs (shared with `agr report power`).
    #[arg(long, default_value = "build/report-power")]
    pub power_build: PathBuf,
}

/// `agr report datasheet --package <dir>` with every other option at its default (what
/// `agr generate ... --measure` runs on the package it wrote).
pub fn measure_defaults(dir: &std::path::Path) -> Result<ExitCode> {
    use clap::{Args as _, FromArgMatches as _};
    let cmd = ReportDatasheet::augment_args(clap::Command::new("datasheet"));
    let m = cmd.try_get_matches_from([std::ffi::OsStr::new("datasheet"), std::ffi::OsStr::new("--package"), dir.as_os_str()])?;
    report(&ReportDatasheet::from_arg_matches(&m)?)
}

pub fn report(a: &ReportDatasheet) -> Result<ExitCode> {
    let ecp5 = crate::cli::report::synth::ecp5_unless(a.no_ecp5, &a.ecp5)?;
    let liberty = if a.no_power { None } else { Some(crate::cli::report::power::liberty(&a.liberty)?) };
    let progress = crate::cli::report::power::stage_progress(Instant::now());
    for d in &a.packages {
        let pkg = Package::open(d)?;
        let sheet: crate::rtl::datasheet::Datasheet = match pkg.params.core_fields.get("datasheet") {
            Some(v) => serde_json::from_value(v.clone()).with_context(|| format!("{}/params.json: `datasheet`", d.display()))?,
            None => bail!("invalid parameter `package`: {} has no datasheet in its params.json (generate it again with this agr)", d.display()),
        };
        progress(&format!("{}: synthesis and place and route", pkg.name));
        let pnr = (!a.no_pnr).then(|| std::time::Duration::from_secs(a.ice40_seconds));
        let synth = synth_package(&pkg, &a.build.join(&pkg.name), false, pnr, ecp5).with_context(|| pkg.name.clone())?;
        let mut s = String::new();
        let _ = writeln!(s, "\n## Measured on the tools\n\nBy `agr report datasheet` ({}).\n", env!("CARGO_PKG_VERSION"));
        let _ = writeln!(s, "| target | LUT4 | carry | FF | BRAM | DSP | Fmax (MHz) | tools |\n|---|---|---|---|---|---|---|---|");
        if pkg.is_generic() {
            let (fmax, outcome) = match &synth.pnr {
                Some(p) => (p.fmax_mhz.map(|f| format!("{f:.1}")).unwrap_or_else(|| "-".into()), format!("{}, {}", p.device, p.outcome)),
                None => ("-".into(), "not placed (--no-pnr)".into()),
            };
            let _ = writeln!(s, "| iCE40 ({outcome}) | {} | {} | {} | {} | - | {fmax} | {} |", synth.ice40_lut4, synth.ice40_carry, synth.ice40_dff, synth.ice40_bram, synth.yosys);
        } else {
            let _ = writeln!(s, "| iCE40 | - | - | - | - | - | - | not for iCE40 (--target {}) |", pkg.target());
        }
        match (&synth.ecp5, ecp5) {
            (Some(e), Some(args)) => {
                let fmax = e.fmax_mhz.map(|f| format!("{f:.1}")).unwrap_or_else(|| "-".into());
                let _ = writeln!(s, "| ECP5 {} (seed {}, behind input registers; {}) | {} | {} | {} | {} | {} | {fmax} | {}; {} |", args.ecp5_device, args.pnr_seed, e.outcome, e.lut4, e.carry, e.ff, e.bram, e.dsp, synth.yosys, e.nextpnr);
            }
            _ => {
                let _ = writeln!(s, "| ECP5 | - | - | - | - | - | - | skipped |");
            }
        }
        let energy_core = pkg.core == "cordic" || pkg.core == "cascade";
        match liberty.as_ref().filter(|_| energy_core && pkg.is_generic()) {
            Some(lib) => {
                let work = a.power_build.join(&pkg.name);
                let w = if pkg.core == "cascade" {
                    cascade_workloads(&pkg, a.vectors, a.seed, Activity::Random, &work.join("vectors"))?
                } else {
                    cordic_workloads(&pkg, a.vectors, a.seed, Activity::Random, &work.join("vectors"))?
                };
                let power = measure(&pkg, lib, &work, &w, &progress)?;
                let _ = writeln!(
                    s,
                    "\nEnergy per vector, gate level on {} ({} random vectors per mode, seed {}; Yosys mapping, Icarus Verilog on the netlist: {}):\n",
                    lib.display(),
                    a.vectors,
                    a.seed,
                    testbench::tools::tool_versions(&["yosys", "iverilog"])
                );
                let _ = writeln!(s, "| mode | energy per vector (pJ) |\n|---|---|");
                for m in &power.modes {
                    let _ = writeln!(s, "| {} | {:.1} |", m.label, m.per_vector().0);
                }
            }
            None => {
                let why = if a.no_power {
                    "skipped (--no-power)".to_string()
                } else if !energy_core {
                    format!("`agr report {}` measures this core's energy", if pkg.core == "texture" { "power --package DIR" } else { "power" })
                } else {
                    format!("none: a package of another FPGA's primitives (--target {}) has no standard-cell mapping", pkg.target())
                };
                let _ = writeln!(s, "\nEnergy per vector: {why}.");
            }
        }
        let text = crate::rtl::datasheet::markdown(&pkg.params, &sheet, Some(&s));
        let path = d.join("datasheet.md");
        testbench::files::write_atomic(&path, text.as_bytes())?;
        eprintln!();
        print!("{s}");
        eprintln!("agr: wrote {}", path.display());
    }
    Ok(ExitCode::SUCCESS)
}
