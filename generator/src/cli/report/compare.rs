//! `agr report compare`: the paper's 3D CORDIC beside the conventional baseline, a 2D-CORDIC
//! cascade of the same width: error (bound and measured against f64), area and Fmax on ECP5
//! (behind input registers), latency in cycles and ns, throughput, and gate-level energy per
//! vector on the OSU 0.18 um cells, the critical path and latency in ns on the same cells
//! (OpenSTA, as `agr report timing` measures it), per runtime mode; then the 3D core's ratios
//! to the cascade of its width, and the Pareto fronts of error against latency (FPGA and ASIC)
//! and against energy per vector among the designs of each width (`--plot` draws them). What a
//! user needs before choosing the paper's design.
//! Synthesis and place and route are [`crate::cli::report::synth`]'s (cached by source hash
//! under its build folder), energy is [`crate::measure::energy`]'s, ASIC timing
//! [`crate::cli::report::timing`]'s.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use clap::Args;
use testbench::package::Package;

use crate::cli::report::synth::{package_timing, synth_package, Ecp5Args};
use crate::cli::table::{Format, Table};
use crate::measure::energy::{cascade_workloads, cordic_workloads, measure, package_cascade, package_core, Activity};

/// The packages compared by default: the paper and accurate pipelined cores of hdl_out/ and
/// the cascades of their widths.
pub const DEFAULT_PACKAGES: &[&str] = &["cordic_paper_pipelined", "cordic2d_cascade_paper", "cordic_accurate_pipelined", "cordic2d_cascade_accurate"];

#[derive(Args, Debug)]
pub struct ReportCompare {
    /// Package folders (CORDIC or cascade; repeatable). Default: hdl_out/ cordic_paper_pipelined,
    /// cordic2d_cascade_paper, cordic_accurate_pipelined, cordic2d_cascade_accurate.
    #[arg(long = "package")]
    pub packages: Vec<PathBuf>,
    /// Random inputs of the measured error, after the hard cases (per mode), when the input
    /// space is too large to measure whole (over 2^24 angle pairs).
    #[arg(long, default_value_t = 200_000)]
    pub samples: u64,
    /// Vectors of each gate-level energy run (per mode).
    #[arg(long, default_value_t = 500)]
    pub vectors: u64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Skip the ECP5 place and route (area and time columns stay empty).
    #[arg(long)]
    pub no_ecp5: bool,
    /// Skip the gate-level energy runs.
    #[arg(long)]
    pub no_power: bool,
    /// Skip the ASIC timing (OpenSTA on the package mapped onto the Liberty cells).
    #[arg(long)]
    pub no_asic_timing: bool,
    #[command(flatten)]
    pub ecp5: Ecp5Args,
    /// Liberty file of the energy runs (default: the OSU 0.18 um library, or $AGR_LIBERTY).
    #[arg(long)]
    pub liberty: Option<PathBuf>,
    /// Work folder of the synthesis and place and route (shared with `agr report synth`).
    #[arg(long, default_value = "build/report-synth")]
    pub build: PathBuf,
    /// Work folder of the energy runs.
    #[arg(long, default_value = "build/report-power")]
    pub power_build: PathBuf,
    /// Work folder of the ASIC timing (shared with `agr report timing`).
    #[arg(long, default_value = "build/report-timing")]
    pub timing_build: PathBuf,
    /// Draw the measured error against the latency on ECP5, the latency on the Liberty cells
    /// and the energy per vector, each design and mode a point, the Pareto front of each width
    /// a line (PNG or SVG by the extension; the file is written whole or not at all).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    #[arg(long, value_enum, default_value = "md")]
    pub format: Format,
}

/// The costs a row's error is set against, with the row's value of each.
const COSTS: [(&str, &str, fn(&Row) -> Option<f64>); 3] = [
    ("ECP5 ns", "latency on ECP5 (ns)", |r| r.latency_ns),
    ("ASIC ns", "latency on the Liberty cells (ns)", |r| r.asic.map(|t| t.asic_latency_ns)),
    ("pJ", "energy per vector (pJ)", |r| r.pj_per_vector),
];

/// Mark each row with the costs on whose Pareto front (cost, measured error) it is among the
/// rows of its width that have that cost.
fn mark_pareto(rows: &mut [Row]) {
    for (name, _, cost) in COSTS {
        let widths: std::collections::BTreeSet<u32> = rows.iter().map(|r| r.width).collect();
        for w in widths {
            let idx: Vec<usize> = (0..rows.len()).filter(|&i| rows[i].width == w && cost(&rows[i]).is_some()).collect();
            let points: Vec<(f64, f64)> = idx.iter().map(|&i| (cost(&rows[i]).unwrap_or_default(), rows[i].measured_ulps)).collect();
            for (&i, on) in idx.iter().zip(crate::measure::accuracy::pareto(&points)) {
                if on {
                    rows[i].pareto.push(name);
                }
            }
        }
    }
}

/// The plot of `--plot`: a panel per cost and width, a point series per package and the
/// front as a line.
fn plot(path: &std::path::Path, rows: &[Row]) -> Result<()> {
    use crate::cli::plot::{draw, Panel, Series};
    let mut panels = Vec::new();
    let widths: std::collections::BTreeSet<u32> = rows.iter().map(|r| r.width).collect();
    for w in widths {
        for (name, label, cost) in COSTS {
            let of_w: Vec<&Row> = rows.iter().filter(|r| r.width == w && cost(r).is_some()).collect();
            if of_w.is_empty() {
                continue;
            }
            let mut series = Vec::new();
            let mut packages: Vec<&str> = of_w.iter().map(|r| r.package.as_str()).collect();
            packages.dedup();
            for p in packages {
                let points = of_w.iter().filter(|r| r.package == p).map(|r| (cost(r).unwrap_or_default(), r.measured_ulps.max(1e-3))).collect();
                series.push(Series { label: p.to_string(), points, markers_only: true });
            }
            let mut front: Vec<(f64, f64)> = of_w.iter().filter(|r| r.pareto.contains(&name)).map(|r| (cost(r).unwrap_or_default(), r.measured_ulps.max(1e-3))).collect();
            front.sort_by(|a, b| a.0.total_cmp(&b.0));
            series.push(Series { label: "Pareto front".into(), points: front, markers_only: false });
            panels.push(Panel { title: format!("W = {w}: error against {label}"), x_label: label.into(), y_label: "measured max error (ulps)".into(), series, log_y: true });
        }
    }
    anyhow::ensure!(!panels.is_empty(), "invalid parameter `plot`: no row has a latency or an energy to plot (every measurement was skipped)");
    draw(path, &panels)
}

/// One row: a package in one mode.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Row {
    pub package: String,
    pub design: String,
    /// The 2D-CORDIC cascade, the baseline the 3D rows are divided by.
    pub baseline: bool,
    pub width: u32,
    pub mode: String,
    /// Iterations of the mode (the cascade: N of each core).
    pub iters: u32,
    pub bound_ulps: f64,
    pub measured_ulps: f64,
    /// The measured error is over every input (else hard cases and seeded samples).
    pub exhaustive: bool,
    pub total_lut4: Option<u64>,
    pub ff: Option<u64>,
    pub bram: Option<u64>,
    pub dsp: Option<u64>,
    pub fmax_mhz: Option<f64>,
    pub latency_cycles: u64,
    pub cycles_per_vector: u64,
    pub latency_ns: Option<f64>,
    pub mvectors_per_second: Option<f64>,
    pub pj_per_vector: Option<f64>,
    /// The time on the Liberty cells (none when skipped).
    #[serde(flatten)]
    pub asic: Option<AsicTime>,
    /// The costs on whose Pareto front against the measured error the row is, among the rows
    /// of its width (`ECP5 ns`, `ASIC ns`, `pJ`).
    pub pareto: Vec<&'static str>,
}

/// A design's time on the Liberty cells (OpenSTA, pre-layout, inputs and outputs at
/// registers).
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct AsicTime {
    /// The clock period less the worst setup slack of the core's clock.
    pub asic_critical_ns: f64,
    pub asic_fmax_mhz: f64,
    /// The latency in cycles at the critical path.
    pub asic_latency_ns: f64,
}


pub fn report(a: &ReportCompare) -> Result<ExitCode> {
    let dirs: Vec<PathBuf> = if a.packages.is_empty() { DEFAULT_PACKAGES.iter().map(|n| PathBuf::from("hdl_out").join(n)).collect() } else { a.packages.clone() };
    let ecp5 = crate::cli::report::synth::ecp5_unless(a.no_ecp5, &a.ecp5)?;
    if let Some(p) = &a.plot {
        let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
        anyhow::ensure!(ext == "png" || ext == "svg", "invalid parameter `plot`: {} must end in .png or .svg", p.display());
    }
    // The Liberty file of the energy runs and of the ASIC timing, found once.
    let cells = if a.no_power && a.no_asic_timing { None } else { Some(crate::cli::report::power::liberty(&a.liberty)?) };
    let liberty = cells.clone().filter(|_| !a.no_power);
    let timing_lib = match cells.filter(|_| !a.no_asic_timing) {
        Some(path) => {
            let lib = testbench::power::liberty::Library::read(&path)?;
            Some((path, lib))
        }
        None => None,
    };
    let progress = crate::cli::report::power::stage_progress(Instant::now());
    let mut rows = Vec::new();
    for d in &dirs {
        let pkg = Package::open(d)?;
        if pkg.core != "cordic" && pkg.core != "cascade" {
            bail!("invalid parameter `package`: {} is a `{}` package; compare takes CORDIC and cascade packages", d.display(), pkg.core);
        }
        progress(&format!("{}: synthesis{}", pkg.name, if ecp5.is_some() { " and ECP5 place and route" } else { "" }));
        let synth = synth_package(&pkg, &a.build.join(&pkg.name), false, None, ecp5).with_context(|| pkg.name.clone())?;
        let (lat, per_full) = package_timing(&pkg)?;
        let work = a.power_build.join(&pkg.name);
        // A package written for an FPGA's primitives (`--target ecp5`) has no standard-cell
        // mapping: its rows leave energy and ASIC time out (the same core generated with
        // --target generic has them).
        let cells_map = pkg.is_generic();
        let power = match liberty.as_ref().filter(|_| cells_map) {
            Some(lib) => {
                let w = if pkg.core == "cascade" {
                    cascade_workloads(&pkg, a.vectors, a.seed, Activity::Random, &work.join("vectors"))?
                } else {
                    cordic_workloads(&pkg, a.vectors, a.seed, Activity::Random, &work.join("vectors"))?
                };
                Some(measure(&pkg, lib, &work, &w, &progress)?)
            }
            None => None,
        };
        let asic_critical = match timing_lib.as_ref().filter(|_| cells_map) {
            Some((path, lib)) => {
                progress(&format!("{}: ASIC timing (OpenSTA)", pkg.name));
                let sta = crate::cli::report::timing::time_package(&pkg, path, lib, &a.timing_build).with_context(|| format!("timing {}", pkg.name))?;
                Some(sta.critical_path_ns().with_context(|| format!("{}: OpenSTA reported no clocked path", pkg.name))?)
            }
            None => None,
        };
        // A cached ECP5 result is not shown when the run skips ECP5 (the header says skipped).
        let e = if ecp5.is_some() { synth.ecp5.as_ref() } else { None };
        let fmax = e.and_then(|e| e.fmax_mhz);
        // (mode label, iterations, bound, (measured, over every input), cycles per vector, pJ per vector)
        let mut modes: Vec<(String, u32, f64, (f64, bool), u64, Option<f64>)> = Vec::new();
        let design;
        let width;
        if pkg.core == "cascade" {
            let core = package_cascade(&pkg)?;
            let c = core.config();
            design = "2D-CORDIC cascade".to_string();
            width = c.width;
            progress(&format!("{}: error against f64", pkg.name));
            for m in core.modes().into_iter().rev() {
                // A cascade without an iters input has the one workload, of N.
                let pj = power.as_ref().and_then(|p| p.modes.iter().find(|x| x.iters.is_none_or(|i| i == m))).map(|x| x.per_vector().0);
                modes.push((format!("{m} + {m} iterations"), m, core.bound_at(m).ulps, crate::measure::accuracy::measure_cascade(&core, m, a.samples, a.seed), per_full, pj));
            }
        } else {
            let core = package_core(&pkg)?;
            let c = core.config();
            let arch = pkg.params.arch.as_str();
            design = format!("3D CORDIC, {arch}, {}, R = {}", c.adder, c.rom_iterations);
            width = c.width;
            progress(&format!("{}: error against f64", pkg.name));
            for &m in c.modes.iter().rev() {
                let pj = power.as_ref().and_then(|p| p.modes.iter().find(|x| x.iters == Some(m))).map(|x| x.per_vector().0);
                // An iterative core takes fewer cycles per vector in a lower mode.
                let per = if arch == "iterative" { (m - c.rom_iterations + 1) as u64 } else { per_full };
                let (st, all) = crate::measure::accuracy::measure(&core, m, a.samples, a.seed);
                modes.push((format!("{m} iterations"), m, core.bound(m).ulps, (st.max, all), per, pj));
            }
        }
        for (mode, iters, bound, (measured, exhaustive), per, pj) in modes {
            rows.push(Row {
                package: pkg.name.clone(),
                design: design.clone(),
                baseline: pkg.core == "cascade",
                width,
                mode,
                iters,
                bound_ulps: bound,
                measured_ulps: measured,
                exhaustive,
                total_lut4: e.map(|e| e.total_lut4()),
                ff: e.map(|e| e.ff),
                bram: e.map(|e| e.bram),
                dsp: e.map(|e| e.dsp),
                fmax_mhz: fmax,
                latency_cycles: lat,
                cycles_per_vector: per,
                latency_ns: fmax.map(|f| lat as f64 * 1e3 / f),
                mvectors_per_second: fmax.map(|f| f / per as f64),
                pj_per_vector: pj,
                asic: asic_critical.map(|c| AsicTime { asic_critical_ns: c, asic_fmax_mhz: 1e3 / c, asic_latency_ns: lat as f64 * c }),
                pareto: Vec::new(),
            });
        }
    }
    eprintln!();
    mark_pareto(&mut rows);
    if let Some(path) = &a.plot {
        plot(path, &rows)?;
        eprintln!("agr: wrote {}", path.display());
    }
    // The 3D rows against the cascade of their width in the same mode (iterations), else at
    // its full iterations.
    let ratio = |x: Option<f64>, y: Option<f64>| -> Option<f64> { Some(x? / y?).filter(|r| r.is_finite()) };
    let mut ratios = Vec::new();
    for r in rows.iter().filter(|r| !r.baseline) {
        let same_mode = rows.iter().find(|b| b.baseline && b.width == r.width && b.iters == r.iters);
        if let Some(b) = same_mode.or_else(|| rows.iter().find(|b| b.baseline && b.width == r.width)) {
            ratios.push((
                r.clone(),
                format!("{} ({})", b.package, b.mode),
                ratio(r.total_lut4.map(|v| v as f64), b.total_lut4.map(|v| v as f64)),
                ratio(r.latency_ns, b.latency_ns),
                ratio(r.mvectors_per_second, b.mvectors_per_second),
                ratio(r.pj_per_vector, b.pj_per_vector),
                ratio(r.asic.map(|t| t.asic_latency_ns), b.asic.map(|t| t.asic_latency_ns)),
            ));
        }
    }
    let f2 = |v: Option<f64>, d: usize| v.map(|v| format!("{v:.d$}")).unwrap_or_else(|| "-".into());
    let u = |v: Option<u64>| v.map(|v| v.to_string()).unwrap_or_else(|| "-".into());
    match a.format {
        Format::Json => {
            let v: Vec<serde_json::Value> = ratios
                .iter()
                .map(|(r, b, l, t, th, e, at)| serde_json::json!({"package": r.package, "mode": r.mode, "baseline": b, "lut4": l, "latency_ns": t, "throughput": th, "energy": e, "asic_latency_ns": at}))
                .collect();
            println!("{}", serde_json::to_string_pretty(&serde_json::json!({"rows": rows, "ratios_to_baseline": v}))?);
        }
        f => {
            let md_head = ["package", "design", "W", "mode", "error bound (ulps)", "measured max (ulps)", "LUT4 (logic + 2 x carry)", "FF", "BRAM", "DSP", "Fmax (MHz)", "latency (cycles / ns)", "throughput (M vectors/s)", "energy (pJ/vector)", "ASIC critical path / latency (ns)", "Pareto"];
            let csv_head = ["package", "design", "width", "mode", "iters", "bound_ulps", "measured_ulps", "measured_over_all_inputs", "ecp5_total_lut4", "ecp5_ff", "ecp5_bram", "ecp5_dsp", "ecp5_fmax_mhz", "latency_cycles", "cycles_per_vector", "latency_ns", "mvectors_per_second", "pj_per_vector", "asic_critical_ns", "asic_fmax_mhz", "asic_latency_ns", "pareto"];
            let mut t = Table::with_csv(&md_head, &csv_head);
            for r in &rows {
                let opt = |v: Option<f64>, d: usize| v.map(|v| format!("{v:.d$}")).unwrap_or_default();
                let ou = |v: Option<u64>| v.map(|v| v.to_string()).unwrap_or_default();
                t.push2(
                    vec![
                        r.package.clone(),
                        r.design.clone(),
                        r.width.to_string(),
                        r.mode.clone(),
                        format!("{:.3}", r.bound_ulps),
                        format!("{:.3}{}", r.measured_ulps, if r.exhaustive { " (all inputs)" } else { "" }),
                        u(r.total_lut4),
                        u(r.ff),
                        u(r.bram),
                        u(r.dsp),
                        f2(r.fmax_mhz, 1),
                        format!("{} / {}", r.latency_cycles, f2(r.latency_ns, 1)),
                        f2(r.mvectors_per_second, 1),
                        f2(r.pj_per_vector, 1),
                        format!("{} / {}", f2(r.asic.map(|t| t.asic_critical_ns), 2), f2(r.asic.map(|t| t.asic_latency_ns), 1)),
                        r.pareto.join(", "),
                    ],
                    vec![
                        r.package.clone(),
                        r.design.clone(),
                        r.width.to_string(),
                        r.mode.clone(),
                        r.iters.to_string(),
                        format!("{:.4}", r.bound_ulps),
                        format!("{:.4}", r.measured_ulps),
                        r.exhaustive.to_string(),
                        ou(r.total_lut4),
                        ou(r.ff),
                        ou(r.bram),
                        ou(r.dsp),
                        opt(r.fmax_mhz, 1),
                        r.latency_cycles.to_string(),
                        r.cycles_per_vector.to_string(),
                        opt(r.latency_ns, 2),
                        opt(r.mvectors_per_second, 3),
                        opt(r.pj_per_vector, 2),
                        opt(r.asic.map(|t| t.asic_critical_ns), 3),
                        opt(r.asic.map(|t| t.asic_fmax_mhz), 1),
                        opt(r.asic.map(|t| t.asic_latency_ns), 2),
                        r.pareto.join(" "),
                    ],
                );
            }
            if f == Format::Csv {
                print!("{}", t.csv());
                return Ok(ExitCode::SUCCESS);
            }
            println!(
                "The 3D CORDIC beside a 2D-CORDIC cascade of the same width. Error: against the f64 unit vector at the binary input angles, over every input where there are at most 2^24 angle pairs, else the hard cases and {} seeded random inputs. Area and time: ECP5{} (`agr report synth`). Energy: gate-level, {} random vectors per mode{}. ASIC time: {}.\n",
                a.samples,
                if ecp5.is_none() { " skipped".to_string() } else { format!(" {} (seed {}), behind input registers", a.ecp5.ecp5_device, a.ecp5.pnr_seed) },
                a.vectors,
                liberty.as_ref().map(|l| format!(" on {}", l.display())).unwrap_or_else(|| " (skipped)".into()),
                timing_lib.as_ref().map(|(l, _)| format!("OpenSTA on {} (Yosys `abc -D` for each package's clock; ideal clocks, no wire loads: pre-layout), inputs and outputs at registers", l.display())).unwrap_or_else(|| "skipped".into())
            );
            print!("{}", t.md());
            println!("\nPareto: the costs on whose front against the measured error a row is, among the rows of its width (no other is at most as costly and as wrong, and better in one): latency on ECP5 (`ECP5 ns`), on the Liberty cells (`ASIC ns`), energy per vector (`pJ`).");
            if !ratios.is_empty() {
                let mut rt = Table::new(&["3D package", "mode", "baseline (mode)", "LUT4", "latency (ns)", "throughput", "energy per vector", "ASIC latency (ns)"]);
                for (r, b, l, lat, th, e, at) in &ratios {
                    rt.push(vec![r.package.clone(), r.mode.clone(), b.clone(), f2(*l, 2), f2(*lat, 2), f2(*th, 2), f2(*e, 2), f2(*at, 2)]);
                }
                println!("\nThe 3D CORDIC as a multiple of the cascade of its width, in the same mode where the cascade has it (else at its N): below 1 is better for LUT4, latency, energy and ASIC latency, above 1 for throughput.\n");
                print!("{}", rt.md());
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}
