//! `agr report accuracy`: what accuracy costs. A sweep over the iterations N (or the guard
//! bits, the adder style, the ROM depth, the runtime iterations) of a CORDIC configuration; per
//! row the error against the f64 reference (max, mean, RMS in ulps, beside the bound), the time
//! (pipelined latency, iterative cycles per vector, golden-model nanoseconds per vector), the
//! area (Yosys generic cells, iCE40 LUT4 / carry / DFF), and the quality a viewer sees (PSNR of
//! a Phong-shaded teapot whose normals come through the CORDIC vector interpolator at that
//! precision, against the f64-normal render of the same rasterizer). The flags are parsed
//! and the rows printed and plotted here; the measuring is `crate::measure::accuracy`'s.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::{Args, ValueEnum};
use golden::cordic::CordicConfig;
use golden::renderer::{render_frame, RenderOptions};
use serde_json::json;

use crate::cli::plot::{draw, Panel, Series};
use crate::cli::table::{progress, Format, Table};
use crate::cli::args::{CordicArgs, RotationArgs};
use crate::measure::accuracy::{sweep, sweep_rows, teapot_scene, AccuracyRow, Sweep, SweepOptions};
use crate::rtl::emit::Arch;

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum SynthArch {
    Pipelined,
    Iterative,
    Both,
}

#[derive(Args, Debug)]
pub struct ReportAccuracy {
    /// The configuration swept (default: the paper preset).
    #[command(flatten)]
    pub cfg: CordicArgs,
    #[arg(long, value_enum, default_value = "iters")]
    pub sweep: Sweep,
    /// The values of the swept parameter (comma-separated; default: a range around the
    /// configuration's).
    #[arg(long, value_delimiter = ',')]
    pub values: Option<Vec<u32>>,
    /// Random inputs when the input space is too large for an exhaustive sweep (at least 10^6
    /// is the report's standard; fewer for quick looks).
    #[arg(long, default_value_t = 1_000_000)]
    pub samples: u64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Skip Yosys.
    #[arg(long)]
    pub no_synth: bool,
    /// Which architecture Yosys synthesizes per row.
    #[arg(long, value_enum, default_value = "pipelined")]
    pub synth_arch: SynthArch,
    /// Also place and route the synthesized architecture (the first of --synth-arch) on ECP5
    /// behind input registers, for the latency in ns and its Pareto front (1-10 minutes per
    /// row; cached by source hash, device and seed).
    #[arg(long)]
    pub ecp5: bool,
    #[command(flatten)]
    pub ecp5_args: crate::cli::report::synth::Ecp5Args,
    /// Also time each row's core (the first of --synth-arch; the pipelined one with
    /// --no-synth) on the standard cells, as `agr report timing` does: the critical path and the
    /// latency in ns, and their Pareto front (OpenSTA on Yosys' delay-driven mapping; about a
    /// minute per row, the netlist cached by source hash).
    #[arg(long)]
    pub asic_timing: bool,
    /// Liberty file of --asic-timing (default: the OSU 0.18 um library, or $AGR_LIBERTY).
    #[arg(long)]
    pub liberty: Option<PathBuf>,
    /// Skip the teapot render.
    #[arg(long)]
    pub no_render: bool,
    /// The mesh rendered (default: teapot.obj of agr's data folder).
    #[arg(long)]
    pub mesh: Option<PathBuf>,
    /// Render size.
    #[arg(long, default_value_t = 640)]
    pub render_width: u32,
    #[arg(long, default_value_t = 480)]
    pub render_height: u32,
    /// Work folder (packages, Yosys runs, cached per source hash).
    #[arg(long, default_value = "build/report-accuracy")]
    pub build: PathBuf,
    /// Draw error against cycles (and against LUTs) with the Pareto front into FILE.png / .svg.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    #[arg(long, value_enum, default_value = "md")]
    pub format: Format,
}

pub fn report(a: &ReportAccuracy) -> Result<ExitCode> {
    let base_args = if a.cfg.params() == CordicArgs::default().params() { CordicArgs { rot: RotationArgs { preset: Some(golden::cordic::Preset::Paper), ..a.cfg.rot.clone() }, ..a.cfg.clone() } } else { a.cfg.clone() };
    let base = base_args.core()?.config().clone();
    let rows_in = sweep_rows(&base, a.sweep, a.values.as_deref())?;
    let synth = !a.no_synth && testbench::tools::has_tool("yosys");
    let archs: Vec<Arch> = match a.synth_arch {
        SynthArch::Pipelined => vec![Arch::Pipelined],
        SynthArch::Iterative => vec![Arch::Iterative],
        SynthArch::Both => vec![Arch::Pipelined, Arch::Iterative],
    };
    // The teapot scene and its reference render (f64 normals), once.
    let render = if a.no_render {
        None
    } else {
        let path = match &a.mesh {
            Some(p) => p.clone(),
            None => crate::cli::texture::data_file("teapot.obj", Some("mesh"))?,
        };
        let scene = teapot_scene(&path, a.render_width, a.render_height)?;
        let reference = render_frame(&scene, 0, &RenderOptions { reference: true, ..Default::default() }).frame;
        Some((scene, reference))
    };
    let bar = progress(rows_in.len() as u64, "accuracy sweep");
    anyhow::ensure!(!a.ecp5 || synth, "invalid parameter `ecp5`: it places what Yosys synthesizes (not with --no-synth)");
    if a.ecp5 {
        testbench::ecp5::device(&a.ecp5_args.ecp5_device)?;
        testbench::ecp5::require()?;
    }
    let ecp5 = a.ecp5.then(|| (a.ecp5_args.ecp5_device.clone(), a.ecp5_args.pnr_seed));
    let asic = match a.asic_timing {
        true => {
            let path = crate::cli::report::power::liberty(&a.liberty)?;
            let lib = testbench::power::liberty::Library::read(&path)?;
            Some((path, lib))
        }
        false => None,
    };
    let opts = SweepOptions { samples: a.samples, seed: a.seed, synth: if synth { archs } else { Vec::new() }, build: a.build.clone(), render, ecp5, asic };
    let rows = sweep(&rows_in, &opts, &bar)?;
    bar.finish_and_clear();
    let cyc: Vec<(f64, f64)> = rows.iter().map(|r| (r.iterative_cycles as f64, r.max_ulps)).collect();
    print!("{}", render_rows(&rows, &base, a, synth));
    if let Some(path) = &a.plot {
        let mut panels = vec![Panel {
            title: "error against cycles per vector (iterative core)".into(),
            x_label: "cycles per vector".into(),
            y_label: "error (ulps)".into(),
            series: vec![
                Series { label: "max error".into(), points: cyc.clone(), markers_only: false },
                Series { label: "mean error".into(), points: rows.iter().map(|r| (r.iterative_cycles as f64, r.mean_ulps.max(1e-3))).collect(), markers_only: false },
                Series { label: "Pareto front".into(), points: rows.iter().filter(|r| r.pareto_cycles).map(|r| (r.iterative_cycles as f64, r.max_ulps)).collect(), markers_only: true },
            ],
            log_y: true,
        }];
        if rows.iter().all(|r| r.ice40_lut4().is_some()) {
            let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r.ice40_lut4().unwrap_or(0.0), r.max_ulps)).collect();
            let mut sorted = pts.clone();
            sorted.sort_by(|x, y| x.0.total_cmp(&y.0));
            panels.push(Panel {
                title: "error against iCE40 LUT4".into(),
                x_label: "LUT4".into(),
                y_label: "error (ulps)".into(),
                series: vec![
                    Series { label: "max error".into(), points: sorted, markers_only: false },
                    Series { label: "Pareto front".into(), points: rows.iter().filter(|r| r.pareto_luts).map(|r| (r.ice40_lut4().unwrap_or(0.0), r.max_ulps)).collect(), markers_only: true },
                ],
                log_y: true,
            });
        }
        // Error against a latency in ns, when every row has it: the rows and their front.
        let latency_panel = |title: &str, ns: fn(&AccuracyRow) -> Option<f64>, front: fn(&AccuracyRow) -> bool| -> Option<Panel> {
            let mut pts: Vec<(f64, f64)> = rows.iter().map(|r| Some((ns(r)?, r.max_ulps))).collect::<Option<_>>()?;
            pts.sort_by(|x, y| x.0.total_cmp(&y.0));
            let on_front = rows.iter().filter(|r| front(r)).filter_map(|r| Some((ns(r)?, r.max_ulps))).collect();
            Some(Panel {
                title: title.into(),
                x_label: "latency (ns)".into(),
                y_label: "error (ulps)".into(),
                series: vec![Series { label: "max error".into(), points: pts, markers_only: true }, Series { label: "Pareto front".into(), points: on_front, markers_only: true }],
                log_y: true,
            })
        };
        panels.extend(latency_panel("error against latency on ECP5", |r| r.latency_ns, |r| r.pareto_ns));
        panels.extend(latency_panel("error against latency on the Liberty cells", |r| r.asic_latency_ns, |r| r.pareto_asic_ns));
        draw(path, &panels)?;
        eprintln!("agr: wrote {}", path.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn render_rows(rows: &[AccuracyRow], base: &CordicConfig, a: &ReportAccuracy, synth: bool) -> String {
    match a.format {
        Format::Json => {
            let v = json!({"base": base, "sweep": format!("{:?}", a.sweep).to_lowercase(), "rows": rows, "synthesized": synth, "rendered": !a.no_render});
            serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"
        }
        f => {
            let ns_head = format!("golden ns/vector (median of {})", crate::measure::accuracy::NS_REPETITIONS);
            let mut t = Table::with_csv(&[
                "row", "iters", "bound", "max", "mean", "RMS", "vectors", "pipelined latency", "iterative cycles", &ns_head, "cells", "LUT4 / carry / DFF", "ECP5 LUT4 / Fmax (MHz)", "latency (ns)", "ASIC critical path / latency (ns)", "teapot PSNR (dB)", "Pareto",
            ], &[
                "row", "iters", "bound_ulps", "max_ulps", "mean_ulps", "rms_ulps", "vectors", "exhaustive", "pipelined_latency_cycles", "iterative_cycles", "golden_ns_per_vector",
                "yosys_cells", "ice40_lut4", "ice40_carry", "ice40_dff", "ecp5_total_lut4", "ecp5_fmax_mhz", "latency_ns", "asic_critical_ns", "asic_latency_ns", "teapot_psnr_db", "teapot_identical", "pareto_cycles", "pareto_luts", "pareto_ns", "pareto_asic_ns",
            ]);
            for r in rows {
                let s = r.synth_pipelined.as_ref().or(r.synth_iterative.as_ref());
                let pareto: Vec<&str> = [(r.pareto_cycles, "cycles"), (r.pareto_luts, "LUTs"), (r.pareto_ns, "ns"), (r.pareto_asic_ns, "ASIC ns")].iter().filter(|p| p.0).map(|p| p.1).collect();
                let pareto = pareto.join(", ");
                let e5 = r.ecp5.as_ref();
                // The error columns, the same in both forms.
                let errors = vec![
                    r.label.clone(),
                    r.iters.to_string(),
                    format!("{:.2}", r.bound_ulps),
                    format!("{:.2}", r.max_ulps),
                    format!("{:.3}", r.mean_ulps),
                    format!("{:.3}", r.rms_ulps),
                ];
                let (latency, cycles, ns) = (r.pipelined_latency.to_string(), r.iterative_cycles.to_string(), format!("{:.0}", r.golden_ns_per_vector));
                let mut csv = errors.clone();
                csv.extend([r.vectors.to_string(), r.exhaustive.to_string(), latency.clone(), cycles.clone(), ns.clone()]);
                csv.extend([
                    s.map(|s| s.generic_cells.to_string()).unwrap_or_default(),
                    s.map(|s| s.ice40_lut4.to_string()).unwrap_or_default(),
                    s.map(|s| s.ice40_carry.to_string()).unwrap_or_default(),
                    s.map(|s| s.ice40_dff.to_string()).unwrap_or_default(),
                    e5.map(|e| e.total_lut4().to_string()).unwrap_or_default(),
                    e5.and_then(|e| e.fmax_mhz).map(|f| format!("{f:.1}")).unwrap_or_default(),
                    r.latency_ns.map(|l| format!("{l:.1}")).unwrap_or_default(),
                    r.asic_critical_ns.map(|l| format!("{l:.3}")).unwrap_or_default(),
                    r.asic_latency_ns.map(|l| format!("{l:.2}")).unwrap_or_default(),
                    r.psnr_db.filter(|p| p.is_finite()).map(|p| format!("{p:.2}")).unwrap_or_default(),
                    r.psnr_db.map(|p| (!p.is_finite()).to_string()).unwrap_or_default(),
                    r.pareto_cycles.to_string(),
                    r.pareto_luts.to_string(),
                    r.pareto_ns.to_string(),
                    r.pareto_asic_ns.to_string(),
                ]);
                let mut md = errors;
                md.extend([
                    format!("{}{}", r.vectors, if r.exhaustive { " (all)" } else { "" }),
                    latency,
                    cycles,
                    ns,
                    s.map(|s| s.generic_cells.to_string()).unwrap_or_else(|| "-".into()),
                    s.map(|s| format!("{} / {} / {}", s.ice40_lut4, s.ice40_carry, s.ice40_dff)).unwrap_or_else(|| "-".into()),
                    e5.map(|e| format!("{} / {}", e.total_lut4(), e.fmax_mhz.map(|f| format!("{f:.1}")).unwrap_or_else(|| e.outcome.clone()))).unwrap_or_else(|| "-".into()),
                    r.latency_ns.map(|l| format!("{l:.1}")).unwrap_or_else(|| "-".into()),
                    match (r.asic_critical_ns, r.asic_latency_ns) {
                        (Some(c), Some(l)) => format!("{c:.2} / {l:.1}"),
                        _ => "-".into(),
                    },
                    r.psnr_db.map(|p| if p.is_finite() { format!("{p:.2}") } else { "identical".into() }).unwrap_or_else(|| "-".into()),
                    pareto.into(),
                ]);
                t.push2(md, csv);
            }
            if f == Format::Csv {
                t.csv()
            } else {
                let arch = match a.synth_arch {
                    SynthArch::Pipelined => "pipelined",
                    SynthArch::Iterative => "iterative",
                    SynthArch::Both => "pipelined (iterative in the JSON)",
                };
                format!(
                    "Accuracy against cost, W = {}, base N = {}, G = {}, R = {}, {} adder (errors in ulps of the output against the f64 reference; area: Yosys on the {arch} core{}; PSNR: {}x{} teapot, normals through the CORDIC interpolator, against f64 normals)\n\n{}{}",
                    base.width,
                    base.iterations,
                    base.guard_bits,
                    base.rom_iterations,
                    base.adder.name(),
                    if synth { "" } else { ", skipped" },
                    a.render_width,
                    a.render_height,
                    t.md(),
                    "\nPareto: not dominated in (iterative cycles, max error), (iCE40 LUT4, max error) or, with --ecp5, (latency in ns on ECP5, max error) and, with --asic-timing, (latency in ns on the Liberty cells, max error). ECP5 LUT4 counts logic LUT4s plus two per carry cell.\n"
                )
            }
        }
    }
}
