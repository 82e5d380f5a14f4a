//! `agr report accuracy`: what accuracy costs. A sweep over the iterations N (or the guard
//! bits, the adder style, the ROM depth, the runtime iterations) of a CORDIC configuration; per
//! row the error against the f64 reference (max, mean, RMS in ulps, beside the bound), the time
//! (pipelined latency, iterative cycles per vector, golden-model nanoseconds per vector), the
//! area (Yosys generic cells, iCE40 LUT4 / carry / DFF), and the quality a viewer sees (PSNR of
//! a Phong-shaded teapot whose normals come through the CORDIC vector interpolator at that
//! precision, against the f64-normal render of the same rasterizer).

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use golden::cordic::{AdderStyle, Cordic, CordicConfig, CordicInput};
use golden::interp::{Interp, InterpConfig};
use golden::renderer::{render_frame, RenderOptions};
use golden::scene::{NormalMode, Scene};
use serde::Serialize;
use serde_json::json;

use super::plot::{draw, Panel, Series};
use super::table::{progress, Format, Table};
use super::CordicArgs;
use crate::cordic_rtl::{Arch, CordicRtl};

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Sweep {
    /// N, the iterations of the core (modes = [N]).
    Iters,
    /// G, the internal guard bits.
    GuardBits,
    /// The adder style (tree, compressor, redundant).
    Adder,
    /// R, the ROM depth.
    Rom,
    /// The runtime iterations R..=N of one core.
    RuntimeIters,
}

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
    /// Skip the teapot render.
    #[arg(long)]
    pub no_render: bool,
    /// The mesh rendered (default ../shared/data/teapot.obj).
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

/// One row of the report.
#[derive(Clone, Debug, Serialize)]
pub struct AccuracyRow {
    pub label: String,
    pub config_hash: String,
    pub width: u32,
    pub iterations: u32,
    pub guard_bits: u32,
    pub rom_iterations: u32,
    pub adder: String,
    pub iters: u32,
    pub bound_ulps: f64,
    pub max_ulps: f64,
    pub mean_ulps: f64,
    pub rms_ulps: f64,
    pub vectors: u64,
    pub exhaustive: bool,
    pub pipelined_latency: u32,
    pub iterative_cycles: u32,
    pub golden_ns_per_vector: f64,
    pub synth_pipelined: Option<testbench::sim::SynthReport>,
    pub synth_iterative: Option<testbench::sim::SynthReport>,
    pub psnr_db: Option<f64>,
    pub pareto_cycles: bool,
    pub pareto_luts: bool,
}

/// The (label, core, iters) rows of a sweep.
pub fn sweep_rows(base: &CordicConfig, sweep: Sweep, values: Option<&[u32]>) -> Result<Vec<(String, Cordic, u32)>> {
    let mk = |c: CordicConfig| -> Result<Cordic> { Ok(Cordic::new(c)?) };
    let mut out = Vec::new();
    match sweep {
        Sweep::Iters => {
            let v: Vec<u32> = values.map(<[u32]>::to_vec).unwrap_or_else(|| (base.rom_iterations.max(1) + 1..=base.iterations + 4).collect());
            for n in v {
                let core = mk(CordicConfig { iterations: n, modes: vec![n], ..base.clone() }).with_context(|| format!("N = {n}"))?;
                out.push((format!("N={n}"), core, n));
            }
        }
        Sweep::GuardBits => {
            let v: Vec<u32> = values.map(<[u32]>::to_vec).unwrap_or_else(|| (base.guard_bits.saturating_sub(2)..=base.guard_bits + 3).collect());
            for g in v {
                let core = mk(CordicConfig { guard_bits: g, modes: vec![base.iterations], ..base.clone() }).with_context(|| format!("G = {g}"))?;
                out.push((format!("G={g}"), core, base.iterations));
            }
        }
        Sweep::Adder => {
            anyhow::ensure!(values.is_none(), "invalid parameter `values`: the adder sweep takes no values");
            for &a in AdderStyle::ALL {
                out.push((a.name().to_string(), mk(CordicConfig { adder: a, modes: vec![base.iterations], ..base.clone() })?, base.iterations));
            }
        }
        Sweep::Rom => {
            let v: Vec<u32> = values.map(<[u32]>::to_vec).unwrap_or_else(|| (0..=base.iterations.min(5)).collect());
            for r in v {
                let core = mk(CordicConfig { rom_iterations: r, modes: vec![base.iterations], ..base.clone() }).with_context(|| format!("R = {r}"))?;
                out.push((format!("R={r}"), core, base.iterations));
            }
        }
        Sweep::RuntimeIters => {
            let core = mk(CordicConfig { modes: (base.rom_iterations..=base.iterations).collect(), ..base.clone() })?;
            let v: Vec<u32> = values.map(<[u32]>::to_vec).unwrap_or_else(|| (base.rom_iterations..=base.iterations).collect());
            for i in v {
                core.check_input(0, 0, i).map_err(|e| anyhow::anyhow!("invalid parameter `values`: {e}"))?;
                out.push((format!("iters={i}"), core.clone(), i));
            }
        }
    }
    anyhow::ensure!(!out.is_empty(), "invalid parameter `values`: the sweep is empty");
    Ok(out)
}

/// Yosys on a core, cached under `build` by the package's source hash.
fn synth_cached(core: &Cordic, arch: Arch, build: &std::path::Path) -> Result<testbench::sim::SynthReport> {
    use sha2::{Digest, Sha256};
    let name = CordicRtl::default_name(core, arch, None);
    let rtl = CordicRtl::new(core.clone(), arch, name.clone());
    let files = crate::emit::Emitter::modules(&rtl)?;
    let mut h = Sha256::new();
    for f in &files {
        h.update(f.contents.as_bytes());
    }
    let stamp: String = h.finalize().iter().take(8).map(|b| format!("{b:02x}")).collect();
    let dir = build.join(&name);
    let cache = dir.join(format!("synth-{stamp}.json"));
    if let Ok(text) = std::fs::read_to_string(&cache) {
        if let Ok(r) = serde_json::from_str(&text) {
            return Ok(r);
        }
    }
    crate::package::write_package(&dir.join("rtl"), &files)?;
    let paths: Vec<PathBuf> = files.iter().map(|f| dir.join("rtl").join(&f.path)).collect();
    let r = testbench::sim::synth_files(&name, &name, &paths, &dir.join("yosys"))?;
    testbench::files::write_atomic(&cache, serde_json::to_string_pretty(&r)?.as_bytes())?;
    Ok(r)
}

fn ns_per_vector(core: &Cordic, iters: u32, seed: u64) -> Result<f64> {
    let mut inputs = testbench::vectors::cordic::inputs(core, 200_000, seed, false)?;
    for i in &mut inputs {
        i.iters = iters;
    }
    let inputs: Vec<CordicInput> = inputs;
    let mut out = Vec::with_capacity(inputs.len());
    core.emulate_batch(&inputs[..1000.min(inputs.len())], &mut out);
    out.clear();
    let t = Instant::now();
    core.emulate_batch(&inputs, &mut out);
    Ok(t.elapsed().as_secs_f64() * 1e9 / inputs.len() as f64)
}

/// The report's teapot: Phong, one directional light, seen from the front-left and above,
/// filling most of the frame.
fn teapot_scene(mesh: &std::path::Path, width: u32, height: u32) -> Result<Scene> {
    let text = format!(
        "[camera]\nposition = [0, 4, 9]\nlook_at = [0, 1.2, 0]\nfov = 40\nviewport = [{width}, {height}]\n\n[[light]]\nkind = \"directional\"\ndirection = [0.4, 0.7, 0.6]\n\n[[object]]\nname = \"teapot\"\nmesh = {:?}\nrotation = [0, -30, 0]\n[object.material]\ncolor = [0.85, 0.55, 0.25]\nks = 0.5\nshininess = 30\n",
        mesh.display().to_string()
    );
    Ok(Scene::parse(&text, std::path::Path::new("teapot.toml"))?)
}

/// Mark the rows on the Pareto front of (cost, max error): no other row is at most as costly
/// and at most as wrong, and better in one.
fn pareto(points: &[(f64, f64)]) -> Vec<bool> {
    points
        .iter()
        .map(|&(c, e)| !points.iter().any(|&(c2, e2)| c2 <= c && e2 <= e && (c2 < c || e2 < e)))
        .collect()
}

pub fn report(a: &ReportAccuracy) -> Result<ExitCode> {
    let base_args = if a.cfg.params() == CordicArgs::default().params() { CordicArgs { preset: Some(golden::cordic::Preset::Paper), ..a.cfg.clone() } } else { a.cfg.clone() };
    let base = base_args.core()?.config().clone();
    let rows_in = sweep_rows(&base, a.sweep, a.values.as_deref())?;
    let synth = !a.no_synth && testbench::sim::has_tool("yosys");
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
            None => super::texture::data_file("teapot.obj")?,
        };
        let scene = teapot_scene(&path, a.render_width, a.render_height)?;
        let reference = render_frame(&scene, 0, &RenderOptions { reference: true, ..Default::default() }).frame;
        Some((scene, reference))
    };
    let bar = progress(rows_in.len() as u64, "accuracy sweep");
    let mut rows = Vec::new();
    for (label, core, iters) in &rows_in {
        bar.set_message(format!("{label}: error"));
        let (st, exhaustive) = super::error::measure(core, *iters, a.samples, a.seed);
        let b = core.bound(*iters);
        anyhow::ensure!(st.max <= b.ulps, "{label}: measured {} ulps exceeds the bound {} ulps", st.max, b.ulps);
        let ns = ns_per_vector(core, *iters, a.seed)?;
        let c = core.config();
        let mut sp = None;
        let mut si = None;
        if synth {
            for &arch in &archs {
                bar.set_message(format!("{label}: yosys {}", arch.name()));
                let r = Some(synth_cached(core, arch, &a.build)?);
                match arch {
                    Arch::Pipelined => sp = r,
                    Arch::Iterative => si = r,
                }
            }
        }
        let psnr = match &render {
            Some((scene, reference)) => {
                bar.set_message(format!("{label}: render"));
                let mut scene = scene.clone();
                let interp = Interp::new(InterpConfig::for_cordic(c.clone(), 12))?;
                scene.objects[0].normals = NormalMode::Cordic;
                scene.objects[0].cordic = Some((std::sync::Arc::new(interp), *iters));
                Some(render_frame(&scene, 0, &RenderOptions::default()).frame.psnr(reference))
            }
            None => None,
        };
        let rtl = CordicRtl::new(core.clone(), Arch::Pipelined, String::new());
        rows.push(AccuracyRow {
            label: label.clone(),
            config_hash: c.hash(),
            width: c.width,
            iterations: c.iterations,
            guard_bits: c.guard_bits,
            rom_iterations: c.rom_iterations,
            adder: c.adder.name().to_string(),
            iters: *iters,
            bound_ulps: b.ulps,
            max_ulps: st.max,
            mean_ulps: st.mean(),
            rms_ulps: st.rms(),
            vectors: st.count,
            exhaustive,
            pipelined_latency: rtl.latency(),
            iterative_cycles: rtl.iterative_interval(*iters),
            golden_ns_per_vector: ns,
            synth_pipelined: sp,
            synth_iterative: si,
            psnr_db: psnr,
            pareto_cycles: false,
            pareto_luts: false,
        });
        bar.inc(1);
    }
    bar.finish_and_clear();
    let cyc: Vec<(f64, f64)> = rows.iter().map(|r| (r.iterative_cycles as f64, r.max_ulps)).collect();
    for (r, p) in rows.iter_mut().zip(pareto(&cyc)) {
        r.pareto_cycles = p;
    }
    let lut = |r: &AccuracyRow| r.synth_pipelined.as_ref().or(r.synth_iterative.as_ref()).map(|s| s.ice40_lut4 as f64);
    if rows.iter().all(|r| lut(r).is_some()) {
        let pts: Vec<(f64, f64)> = rows.iter().map(|r| (lut(r).unwrap_or(0.0), r.max_ulps)).collect();
        for (r, p) in rows.iter_mut().zip(pareto(&pts)) {
            r.pareto_luts = p;
        }
    }
    print!("{}", render_rows(&rows, &base, a, synth));
    if let Some(path) = &a.plot {
        let mut panels = vec![Panel {
            title: "error against cycles per vector (iterative core)".into(),
            x_label: "cycles per vector".into(),
            y_label: "max error (ulps)".into(),
            series: vec![
                Series { label: "max error".into(), points: cyc.clone(), markers_only: false },
                Series { label: "mean error".into(), points: rows.iter().map(|r| (r.iterative_cycles as f64, r.mean_ulps.max(1e-3))).collect(), markers_only: false },
                Series { label: "Pareto front".into(), points: rows.iter().filter(|r| r.pareto_cycles).map(|r| (r.iterative_cycles as f64, r.max_ulps)).collect(), markers_only: true },
            ],
            log_y: true,
        }];
        if rows.iter().all(|r| lut(r).is_some()) {
            let pts: Vec<(f64, f64)> = rows.iter().map(|r| (lut(r).unwrap_or(0.0), r.max_ulps)).collect();
            let mut sorted = pts.clone();
            sorted.sort_by(|x, y| x.0.total_cmp(&y.0));
            panels.push(Panel {
                title: "error against iCE40 LUT4".into(),
                x_label: "LUT4".into(),
                y_label: "max error (ulps)".into(),
                series: vec![
                    Series { label: "max error".into(), points: sorted, markers_only: false },
                    Series { label: "Pareto front".into(), points: rows.iter().filter(|r| r.pareto_luts).map(|r| (lut(r).unwrap_or(0.0), r.max_ulps)).collect(), markers_only: true },
                ],
                log_y: true,
            });
        }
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
            let mut t = Table::new(&[
                "row", "iters", "bound", "max", "mean", "RMS", "vectors", "pipelined latency", "iterative cycles", "golden ns/vector", "cells", "LUT4 / carry / DFF", "teapot PSNR (dB)", "Pareto",
            ]);
            for r in rows {
                let s = r.synth_pipelined.as_ref().or(r.synth_iterative.as_ref());
                let pareto = match (r.pareto_cycles, r.pareto_luts) {
                    (true, true) => "cycles, LUTs",
                    (true, false) => "cycles",
                    (false, true) => "LUTs",
                    _ => "",
                };
                t.push(vec![
                    r.label.clone(),
                    r.iters.to_string(),
                    format!("{:.2}", r.bound_ulps),
                    format!("{:.2}", r.max_ulps),
                    format!("{:.3}", r.mean_ulps),
                    format!("{:.3}", r.rms_ulps),
                    format!("{}{}", r.vectors, if r.exhaustive { " (all)" } else { "" }),
                    r.pipelined_latency.to_string(),
                    r.iterative_cycles.to_string(),
                    format!("{:.0}", r.golden_ns_per_vector),
                    s.map(|s| s.generic_cells.to_string()).unwrap_or_else(|| "-".into()),
                    s.map(|s| format!("{} / {} / {}", s.ice40_lut4, s.ice40_carry, s.ice40_dff)).unwrap_or_else(|| "-".into()),
                    r.psnr_db.map(|p| if p.is_finite() { format!("{p:.2}") } else { "identical".into() }).unwrap_or_else(|| "-".into()),
                    pareto.into(),
                ]);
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
                    "\nPareto: not dominated in (iterative cycles, max error) or (LUT4, max error).\n"
                )
            }
        }
    }
}
