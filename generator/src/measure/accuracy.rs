//! What accuracy costs: the sweeps of `agr report accuracy` (over N, G, the adder style, R or
//! the runtime iterations of a CORDIC configuration), each row measured for its error against
//! the f64 reference (every input when the space is small, else seeded samples and the hard
//! cases), its bound, its time (pipelined latency, iterative cycles per vector, golden-model
//! ns per vector), its area (Yosys, cached by source hash) and the PSNR of a teapot whose
//! normals come through the interpolator at that precision; and the Pareto fronts of
//! (cycles, error) and (LUTs, error). The command (cli/report_accuracy.rs) parses the flags,
//! prints and plots.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::ValueEnum;
use golden::cordic::{AdderStyle, Cordic, CordicConfig, CordicInput};
use golden::interp::{Interp, InterpConfig};
use golden::render::Frame;
use golden::renderer::{render_frame, RenderOptions};
use golden::scene::{NormalMode, Scene};
use serde::Serialize;

use crate::rtl::cordic::CordicRtl;
use crate::rtl::emit::Arch;

pub use super::error::{measure, measure_cascade, EXHAUSTIVE_MAX};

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
    /// The first synthesized architecture placed and routed on ECP5 (`--ecp5`).
    pub ecp5: Option<testbench::ecp5::Ecp5Report>,
    /// Its latency in time: its latency in cycles at the row's iterations over its Fmax.
    pub latency_ns: Option<f64>,
    pub pareto_cycles: bool,
    pub pareto_luts: bool,
    /// On the Pareto front of (latency ns, max error).
    pub pareto_ns: bool,
    /// The time of the same architecture on the Liberty cells (`--asic-timing`): the
    /// critical path OpenSTA finds (ns) and the latency at it (cycles at the row's iterations
    /// times the critical path).
    pub asic_critical_ns: Option<f64>,
    pub asic_latency_ns: Option<f64>,
    /// On the Pareto front of (ASIC latency ns, max error).
    pub pareto_asic_ns: bool,
}

impl AccuracyRow {
    /// The iCE40 LUT4 count of the row's synthesized core (pipelined, else iterative).
    pub fn ice40_lut4(&self) -> Option<f64> {
        self.synth_pipelined.as_ref().or(self.synth_iterative.as_ref()).map(|s| s.ice40_lut4 as f64)
    }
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
    if let Some(v) = values {
        let mut seen = std::collections::BTreeSet::new();
        if let Some(d) = v.iter().find(|x| !seen.insert(**x)) {
            anyhow::bail!("invalid parameter `values`: {d} is given twice");
        }
    }
    Ok(out)
}

/// A core's RTL written under `build` (once per source hash): its name, folder, source hash
/// and module files.
fn emitted(core: &Cordic, arch: Arch, build: &std::path::Path) -> Result<(String, PathBuf, String, Vec<PathBuf>)> {
    use sha2::{Digest, Sha256};
    let name = CordicRtl::default_name(core, arch, None);
    let rtl = CordicRtl::new(core.clone(), arch, name.clone());
    let files = crate::rtl::interface::Emitter::modules(&rtl)?;
    let mut h = Sha256::new();
    for f in &files {
        h.update(f.contents.as_bytes());
    }
    let stamp: String = h.finalize().iter().take(8).map(|b| format!("{b:02x}")).collect();
    let dir = build.join(&name);
    let paths: Vec<PathBuf> = files.iter().map(|f| dir.join("rtl").join(&f.path)).collect();
    let written = std::fs::read_to_string(dir.join("rtl.stamp")).is_ok_and(|s| s == stamp) && paths.iter().all(|p| p.is_file());
    if !written {
        crate::rtl::package::write_package(&dir.join("rtl"), &files)?;
        testbench::files::write_atomic(&dir.join("rtl.stamp"), stamp.as_bytes())?;
    }
    Ok((name, dir, stamp, paths))
}

/// Yosys on a core, cached under `build` by the package's source hash.
pub fn synth_cached(core: &Cordic, arch: Arch, build: &std::path::Path) -> Result<testbench::sim::SynthReport> {
    let (name, dir, stamp, paths) = emitted(core, arch, build)?;
    let cache = dir.join(format!("synth-{stamp}.json"));
    if let Ok(text) = std::fs::read_to_string(&cache) {
        if let Ok(r) = serde_json::from_str(&text) {
            return Ok(r);
        }
    }
    let r = testbench::sim::synth_files(&name, &name, &paths, &dir.join("yosys"))?;
    testbench::files::write_atomic(&cache, serde_json::to_string_pretty(&r)?.as_bytes())?;
    Ok(r)
}

/// The core placed and routed on an ECP5 behind input registers (`testbench::ecp5`), cached
/// under `build` by source hash, device and seed (a result that did not route is retried).
pub fn ecp5_cached(core: &Cordic, arch: Arch, build: &std::path::Path, device: &str, seed: u64) -> Result<testbench::ecp5::Ecp5Report> {
    let (name, dir, stamp, paths) = emitted(core, arch, build)?;
    let (dev, _, _) = testbench::ecp5::device(device)?;
    let cache = dir.join(format!("ecp5-{stamp}-{dev}-seed{seed}.json"));
    let cached = std::fs::read_to_string(&cache).ok().and_then(|t| serde_json::from_str::<testbench::ecp5::Ecp5Report>(&t).ok());
    if let Some(r) = cached.filter(|r| r.routed_on(dev, seed)) {
        return Ok(r);
    }
    let rules = CordicRtl::new(core.clone(), arch, name.clone()).power_spec().groups;
    let r = testbench::ecp5::place_route(&name, &name, &paths, &dir.join("ecp5"), dev, seed, &rules)?;
    testbench::files::write_atomic(&cache, serde_json::to_string_pretty(&r)?.as_bytes())?;
    Ok(r)
}

/// The critical path (ns) of a core on the Liberty cells: the whole package written under
/// `build` (its constraints included) and timed as `agr report timing` times it; the mapped
/// netlist is reused while the sources are unchanged.
pub fn asic_cached(core: &Cordic, arch: Arch, build: &std::path::Path, liberty: &std::path::Path, lib: &testbench::power::liberty::Library) -> Result<f64> {
    let (name, dir, stamp, _) = emitted(core, arch, build)?;
    let pkg_dir = dir.join("package");
    let stamp_file = dir.join("package.stamp");
    if !std::fs::read_to_string(&stamp_file).is_ok_and(|s| s == stamp) {
        let rtl = CordicRtl::new(core.clone(), arch, name.clone());
        let files = crate::rtl::package::package_with_testbench(&rtl)?;
        crate::rtl::package::write_package(&pkg_dir, &files)?;
        testbench::files::write_atomic(&stamp_file, stamp.as_bytes())?;
    }
    let pkg = testbench::package::Package::open(&pkg_dir)?;
    let sta = crate::measure::asic_time::time_package(&pkg, liberty, lib, &dir.join("asic"))?;
    sta.critical_path_ns().with_context(|| format!("{name}: OpenSTA reported no clocked path"))
}

/// Repetitions of [`ns_per_vector`]'s timed batch: the median of these is the figure.
pub const NS_REPETITIONS: usize = 7;

/// The golden model's time per vector at `iters` on the machine it runs on, one thread: the median of
/// [`NS_REPETITIONS`] timed runs of the batch kernel over the same 200,000 inputs (after one
/// warm-up run), so that a figure does not move with a single slow run.
pub fn ns_per_vector(core: &Cordic, iters: u32, seed: u64) -> Result<f64> {
    let mut inputs = testbench::vectors::cordic::inputs(core, 200_000, seed, false)?;
    for i in &mut inputs {
        i.iters = iters;
    }
    let inputs: Vec<CordicInput> = inputs;
    let mut out = Vec::with_capacity(inputs.len());
    core.emulate_batch(&inputs, &mut out);
    let mut runs: Vec<f64> = (0..NS_REPETITIONS)
        .map(|_| {
            out.clear();
            let t = Instant::now();
            core.emulate_batch(&inputs, &mut out);
            t.elapsed().as_secs_f64() * 1e9 / inputs.len() as f64
        })
        .collect();
    runs.sort_by(f64::total_cmp);
    Ok(runs[runs.len() / 2])
}

/// The report's teapot: Phong, one directional light, seen from the front-left and above,
/// filling most of the frame.
pub fn teapot_scene(mesh: &std::path::Path, width: u32, height: u32) -> Result<Scene> {
    let text = format!(
        "[camera]\nposition = [0, 4, 9]\nlook_at = [0, 1.2, 0]\nfov = 40\nviewport = [{width}, {height}]\n\n[[light]]\nkind = \"directional\"\ndirection = [0.4, 0.7, 0.6]\n\n[[object]]\nname = \"teapot\"\nmesh = {:?}\nrotation = [0, -30, 0]\n[object.material]\ncolor = [0.85, 0.55, 0.25]\nks = 0.5\nshininess = 30\n",
        mesh.display().to_string()
    );
    Ok(Scene::parse(&text, std::path::Path::new("teapot.toml"))?)
}

/// Mark the rows on the Pareto front of (cost, max error): no other row is at most as costly
/// and at most as wrong, and better in one.
pub fn pareto(points: &[(f64, f64)]) -> Vec<bool> {
    points
        .iter()
        .map(|&(c, e)| !points.iter().any(|&(c2, e2)| c2 <= c && e2 <= e && (c2 < c || e2 < e)))
        .collect()
}

/// What a sweep measures besides the error: the random inputs when the input space is too
/// large for an exhaustive run, Yosys on which architectures (none: no synthesis, results
/// cached under `build` by source hash), and the teapot scene with its f64-normal reference
/// frame (None: no PSNR).
pub struct SweepOptions {
    pub samples: u64,
    pub seed: u64,
    pub synth: Vec<Arch>,
    pub build: PathBuf,
    pub render: Option<(Scene, Frame)>,
    /// Place and route the first of `synth` on ECP5: (device, seed).
    pub ecp5: Option<(String, u64)>,
    /// Time the first of `synth` (the pipelined core without synthesis) on these Liberty
    /// cells: (file, library).
    pub asic: Option<(PathBuf, testbench::power::liberty::Library)>,
}

/// Measure each (label, core, iters) row of a sweep; `bar` advances once per row. A measured
/// error above the row's bound is an error. The rows come back with their Pareto marks.
pub fn sweep(rows_in: &[(String, Cordic, u32)], opts: &SweepOptions, bar: &indicatif::ProgressBar) -> Result<Vec<AccuracyRow>> {
    let mut rows = Vec::new();
    for (label, core, iters) in rows_in {
        bar.set_message(format!("{label}: error"));
        let (st, exhaustive) = measure(core, *iters, opts.samples, opts.seed);
        let b = core.bound(*iters);
        anyhow::ensure!(st.max <= b.ulps, "{label}: measured {} ulps exceeds the bound {} ulps", st.max, b.ulps);
        let ns = ns_per_vector(core, *iters, opts.seed)?;
        let c = core.config();
        let mut sp = None;
        let mut si = None;
        for &arch in &opts.synth {
            bar.set_message(format!("{label}: yosys {}", arch.name()));
            let r = Some(synth_cached(core, arch, &opts.build)?);
            match arch {
                Arch::Pipelined => sp = r,
                Arch::Iterative => si = r,
            }
        }
        let mut ecp5 = None;
        let mut latency_ns = None;
        if let (Some((device, seed)), Some(&arch)) = (&opts.ecp5, opts.synth.first()) {
            bar.set_message(format!("{label}: ECP5 {}", arch.name()));
            let r = ecp5_cached(core, arch, &opts.build, device, *seed)?;
            let rtl = CordicRtl::new(core.clone(), arch, String::new());
            let cycles = match arch {
                Arch::Pipelined => rtl.latency(),
                Arch::Iterative => rtl.iterative_latency(*iters),
            };
            latency_ns = r.fmax_mhz.map(|f| cycles as f64 * 1e3 / f);
            ecp5 = Some(r);
        }
        let (mut asic_critical_ns, mut asic_latency_ns) = (None, None);
        if let Some((liberty, lib)) = &opts.asic {
            let arch = opts.synth.first().copied().unwrap_or(Arch::Pipelined);
            bar.set_message(format!("{label}: ASIC timing {}", arch.name()));
            let critical = asic_cached(core, arch, &opts.build, liberty, lib)?;
            let rtl = CordicRtl::new(core.clone(), arch, String::new());
            let cycles = match arch {
                Arch::Pipelined => rtl.latency(),
                Arch::Iterative => rtl.iterative_latency(*iters),
            };
            asic_critical_ns = Some(critical);
            asic_latency_ns = Some(cycles as f64 * critical);
        }
        let psnr = match &opts.render {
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
            ecp5,
            latency_ns,
            pareto_cycles: false,
            pareto_luts: false,
            pareto_ns: false,
            asic_critical_ns,
            asic_latency_ns,
            pareto_asic_ns: false,
        });
        bar.inc(1);
    }
    let cyc: Vec<(f64, f64)> = rows.iter().map(|r| (r.iterative_cycles as f64, r.max_ulps)).collect();
    for (r, p) in rows.iter_mut().zip(pareto(&cyc)) {
        r.pareto_cycles = p;
    }
    if rows.iter().all(|r| r.latency_ns.is_some()) {
        let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r.latency_ns.unwrap_or(0.0), r.max_ulps)).collect();
        for (r, p) in rows.iter_mut().zip(pareto(&pts)) {
            r.pareto_ns = p;
        }
    }
    if rows.iter().all(|r| r.asic_latency_ns.is_some()) {
        let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r.asic_latency_ns.unwrap_or(0.0), r.max_ulps)).collect();
        for (r, p) in rows.iter_mut().zip(pareto(&pts)) {
            r.pareto_asic_ns = p;
        }
    }
    if rows.iter().all(|r| r.ice40_lut4().is_some()) {
        let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r.ice40_lut4().unwrap_or(0.0), r.max_ulps)).collect();
        for (r, p) in rows.iter_mut().zip(pareto(&pts)) {
            r.pareto_luts = p;
        }
    }
    Ok(rows)
}
