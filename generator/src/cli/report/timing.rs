//! `agr report timing`: each package's timing constraints (its `<name>.sdc`) checked by a tool
//! that reads SDC: OpenSTA on the package mapped onto a Liberty library (OSU 0.18 um by
//! default) with Yosys' delay-driven ABC mapping for the fastest clock; per clock (and the
//! asynchronous resets' recovery checks) the worst setup slack and its path, and what
//! `check_setup` found (unclocked registers, unconstrained endpoints, loops). The work is
//! `testbench::sta`'s and `testbench::power::map_for`'s.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Args;
use testbench::package::Package;
use testbench::power::liberty::Library;

use crate::cli::table::{Format, Table};

#[derive(Args, Debug)]
pub struct ReportTiming {
    /// Folder of packages.
    #[arg(long, default_value = "hdl_out")]
    pub dir: PathBuf,
    /// Package folders instead of --dir (repeatable).
    #[arg(long = "package")]
    pub packages: Vec<PathBuf>,
    /// Liberty file of the standard cells (default: the OSU 0.18 um library; scripts/test and
    /// scripts/install-osu018 install it; or $AGR_LIBERTY).
    #[arg(long)]
    pub liberty: Option<PathBuf>,
    /// Work folder (mapped netlists, OpenSTA scripts and logs; netlists reused when the
    /// sources are unchanged).
    #[arg(long, default_value = "build/report-timing")]
    pub build: PathBuf,
    /// Exit 1 unless every package meets its constraints with nothing unconstrained.
    #[arg(long)]
    pub require_met: bool,
    #[arg(long, value_enum, default_value = "md")]
    pub format: Format,
}

pub use crate::measure::asic_time::time_package;

pub fn report(r: &ReportTiming) -> Result<ExitCode> {
    let liberty = crate::cli::report::power::liberty(&r.liberty)?;
    let lib = Library::read(&liberty)?;
    let pkgs = crate::cli::report::synth::package_dirs(&r.dir, &r.packages)?.iter().map(|p| Package::open(p)).collect::<Result<Vec<_>>>()?;
    let bar = crate::cli::table::progress(pkgs.len() as u64, "packages");
    let mut rows = Vec::new();
    for p in &pkgs {
        bar.set_message(p.name.clone());
        let t = time_package(p, &liberty, &lib, &r.build).with_context(|| format!("timing {}", p.name))?;
        rows.push((p, t));
        bar.inc(1);
    }
    bar.finish_and_clear();
    match r.format {
        Format::Json => {
            let v: Vec<_> = rows.iter().map(|(p, t)| serde_json::json!({"package": p.name, "timing": t, "worst_slack_ns": t.worst_slack_ns(), "met": t.met()})).collect();
            println!("{}", serde_json::to_string_pretty(&v)?);
        }
        f => {
            let mut t = Table::with_csv(
                &["package", "path group", "period (ns)", "worst setup slack (ns)", "met", "worst path", "findings"],
                &["package", "group", "period_ns", "slack_ns", "met", "arrival_ns", "required_ns", "from", "to", "from_cell", "to_cell", "problems", "multi_clock_registers"],
            );
            for (p, s) in &rows {
                let findings = if s.problems.is_empty() { "none".to_string() } else { s.problems.join("; ") };
                let findings = if s.multi_clock_registers > 0 { format!("{findings} ({} registers reached by both clocks, through the clock multiplexer)", s.multi_clock_registers) } else { findings };
                let findings = if s.constant_endpoints.is_empty() { findings } else { format!("{findings} ({} register inputs tied to a constant, untimed)", s.constant_endpoints.len()) };
                for g in &s.groups {
                    let group = match g.group.as_str() {
                        "**async_default**" => "asynchronous reset (recovery)".to_string(),
                        "**clock_gating_default**" => "clock gating check".to_string(),
                        other => other.to_string(),
                    };
                    t.push2(
                        vec![
                            p.name.clone(),
                            group,
                            g.period_ns.map(|x| format!("{x:.3}")).unwrap_or_else(|| "-".into()),
                            format!("{:.3}", g.slack_ns),
                            if g.slack_ns >= 0.0 { "yes".into() } else { "no".into() },
                            format!("{} -> {} ({:.3} ns)", g.from, g.to, g.arrival_ns),
                            findings.clone(),
                        ],
                        vec![
                            p.name.clone(),
                            g.group.clone(),
                            g.period_ns.map(|x| format!("{x}")).unwrap_or_default(),
                            format!("{}", g.slack_ns),
                            (g.slack_ns >= 0.0).to_string(),
                            format!("{}", g.arrival_ns),
                            format!("{}", g.required_ns),
                            g.from.clone(),
                            g.to.clone(),
                            g.from_cell.clone().unwrap_or_default(),
                            g.to_cell.clone().unwrap_or_default(),
                            s.problems.len().to_string(),
                            s.multi_clock_registers.to_string(),
                        ],
                    );
                }
            }
            if f == Format::Csv {
                print!("{}", t.csv());
            } else {
                let first = &rows[0].1;
                println!(
                    "{} on {} with each package's own constraints (<name>.sdc, at the `--clock-mhz` it was generated for); Yosys `abc -D` (delay-driven mapping for the fastest clock); ideal clocks, no wire loads (pre-layout); a path's ends are named by the RTL register each flip-flop holds:\n",
                    first.tool, first.liberty
                );
                print!("{}", t.md());
            }
        }
    }
    let all_met = rows.iter().all(|(_, t)| t.met());
    Ok(if r.require_met && !all_met { ExitCode::from(1) } else { ExitCode::SUCCESS })
}
