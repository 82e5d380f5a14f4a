//! Verification of generated packages against the golden model: a package's vectors (hard
//! cases, then seeded random or exhaustive ones) written into vector files, the package
//! simulated on Verilator and Icarus with its self-checking testbench, linted and synthesized,
//! and the outcome as a [`PackageReport`]; several packages at a time ([`run_jobs`]); the matrix
//! of `agr verify --all` ([`full_matrix`]). `agr verify` (cli/verify.rs) parses the flags and
//! prints.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use golden::cordic::{AdderStyle, Cordic, CordicParams};
use serde::{Deserialize, Serialize};
use testbench::package::Package;
use testbench::sim::{self, RunResult, Simulator, SynthReport};
use testbench::vectors::cascade as vec_cascade;
use testbench::vectors::cordic as vec_cordic;
use testbench::vectors::texture as vec_texture;
use testbench::vectors::vinterp as vec_vinterp;

use crate::cascade_rtl::CascadeRtl;
use crate::cordic_rtl::{Arch, CordicRtl, Gating, Pipelining, Resolve};
use crate::package::{package_with_testbench, write_package};
use crate::regression::{PackageError, Shard, VerifyReport};
use crate::presets::{preset_cascade_packages, preset_packages, preset_texture_packages, preset_vinterp_packages};
use crate::texture_rtl::TextureRtl;
use crate::vinterp_rtl::VinterpRtl;

/// Which vectors a verification runs.
#[derive(Clone, Copy, Debug)]
pub struct VectorPlan {
    pub count: u64,
    pub exhaustive: bool,
    pub seed: u64,
    pub shard: Option<(u64, u64)>,
}

/// Options of one verification.
#[derive(Clone, Debug)]
pub struct VerifyOptions {
    pub sims: Vec<Simulator>,
    pub build: PathBuf,
    pub lint: bool,
    pub synth: bool,
    pub nostall: bool,
    /// Vectors Icarus checks at most (None: all).
    pub icarus_max: Option<u64>,
}

/// The outcome for one package.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PackageReport {
    pub name: String,
    pub vectors: u64,
    /// `clean`, `warnings` or `skipped` (`--no-lint`).
    pub lint: String,
    pub lint_warnings: Vec<String>,
    pub synth: Option<SynthReport>,
    pub runs: Vec<RunResult>,
    /// Simulator build seconds (0 when reused), per run.
    pub build_seconds: Vec<f64>,
    /// Vectors Icarus runs (all, or the capped subset).
    pub icarus_vectors: u64,
    /// Wall time of the package's whole verification (generation, vectors, lint, synthesis,
    /// builds, runs), seconds.
    pub seconds: f64,
}

impl PackageReport {
    /// Vectors a simulator should have checked.
    pub fn expected(&self, sim: Simulator) -> u64 {
        match sim {
            Simulator::Icarus => self.icarus_vectors,
            Simulator::Verilator => self.vectors,
        }
    }

    pub fn passed(&self) -> bool {
        self.lint_warnings.is_empty() && !self.runs.is_empty() && self.runs.iter().all(|r| r.passed && r.vectors == self.expected(r.sim))
    }
}

/// One package to verify, with the vectors it runs.
#[derive(Clone, Debug)]
pub enum Job {
    Cordic(CordicRtl, VectorPlan),
    /// A 2D-CORDIC cascade (the baseline).
    Cascade(CascadeRtl, VectorPlan),
    /// A vector interpolator and the number of random spans after the hard ones.
    Vinterp(VinterpRtl, VectorPlan),
    /// A texture filter, its beats, and the texture they sample.
    Texture(TextureRtl, VectorPlan, PathBuf),
}

impl Job {
    pub fn name(&self) -> &str {
        match self {
            Job::Cordic(r, _) => &r.name,
            Job::Cascade(r, _) => &r.name,
            Job::Vinterp(r, _) => &r.name,
            Job::Texture(r, _, _) => &r.name,
        }
    }

    fn files(&self) -> Result<Vec<crate::emit::GeneratedFile>> {
        match self {
            Job::Cordic(r, _) => package_with_testbench(r),
            Job::Cascade(r, _) => package_with_testbench(r),
            Job::Vinterp(r, _) => package_with_testbench(r),
            Job::Texture(r, _, _) => package_with_testbench(r),
        }
    }

    /// Write the vector files under `root`: every chunk (at most DEPTH vectors each), and the
    /// chunk Icarus runs when it is capped. Returns the vector count.
    fn write_vectors(&self, root: &Path, icarus_max: Option<u64>) -> Result<(u64, Vec<PathBuf>, Vec<PathBuf>, u64)> {
        match self {
            Job::Cordic(rtl, plan) => {
                let (core, p) = (&rtl.core, *plan);
                vec_cordic::count(core, p.count, p.exhaustive, p.shard)?;
                let produce = |sink: &mut dyn FnMut(golden::cordic::CordicInput)| {
                    vec_cordic::for_each_input(core, p.count, p.seed, p.exhaustive, p.shard, sink);
                };
                write_chunks(root, produce, sim::DEPTH, icarus_max, |v| vec_cordic::bin(core, v))
            }
            Job::Cascade(rtl, plan) => {
                let (core, p) = (&rtl.core, *plan);
                vec_cascade::count(core, p.count, p.exhaustive, p.shard)?;
                let produce = |sink: &mut dyn FnMut((i64, i64))| vec_cascade::for_each_input(core, p.count, p.seed, p.exhaustive, p.shard, sink);
                write_chunks(root, produce, sim::DEPTH, icarus_max, |v| vec_cascade::bin(core, v))
            }
            Job::Texture(rtl, plan, tex) => {
                let texture = golden::texture::Texture::load(tex)?;
                let beats = vec_texture::shard(vec_texture::beats(&rtl.unit, &texture, plan.count, plan.seed)?, plan.shard);
                write_chunks(root, |sink| beats.into_iter().for_each(sink), sim::TEXTURE_DEPTH, icarus_max, |v| vec_texture::file(&rtl.unit, v, plan.seed).render_bin())
            }
            Job::Vinterp(rtl, plan) => {
                let mut chunks = Vec::new();
                let spans = vec_vinterp::shard_spans(vec_vinterp::spans(&rtl.interp, plan.count, plan.seed)?, plan.shard);
                // Chunks of whole spans.
                let (mut start, mut lines, mut total) = (0usize, 0u64, 0u64);
                let mut groups = Vec::new();
                for (k, (s, _)) in spans.iter().enumerate() {
                    if lines + s.steps as u64 > sim::DEPTH as u64 {
                        groups.push(start..k);
                        start = k;
                        lines = 0;
                    }
                    lines += s.steps as u64;
                    total += s.steps as u64;
                }
                groups.push(start..spans.len());
                for (k, g) in groups.into_iter().enumerate() {
                    let p = root.join(format!("vectors-{k}.bin"));
                    vec_vinterp::file(&rtl.interp, &spans[g], plan.seed).write_bin(&p)?;
                    chunks.push(p);
                }
                match icarus_max {
                    Some(m) if m < total => {
                        // Whole spans, in order, skipping any that would overflow the cap.
                        let mut n = 0u64;
                        let mut sub = Vec::new();
                        for sp in &spans {
                            if n + sp.0.steps as u64 <= m {
                                n += sp.0.steps as u64;
                                sub.push(*sp);
                            }
                        }
                        let p = root.join("vectors-icarus.bin");
                        let f = vec_vinterp::file(&rtl.interp, &sub, plan.seed);
                        f.write_bin(&p)?;
                        Ok((total, chunks, vec![p], f.vectors.len() as u64))
                    }
                    _ => Ok((total, chunks.clone(), chunks, total)),
                }
            }
        }
    }
}

/// Write one vector per item that `produce` hands out, in binary files of at most `depth`
/// vectors (`vectors-K.bin`, which the testbenches `$fread`), and, when Icarus is capped below
/// their number, the first `icarus_max` in `vectors-icarus.bin`. The items are never all in
/// memory: as many chunks as there are cores are filled, then packed and written at once, and
/// so on. Returns (vectors, the chunks, the files Icarus runs, the vectors Icarus checks).
fn write_chunks<T: Sync + Send + Clone>(
    root: &Path,
    produce: impl FnOnce(&mut dyn FnMut(T)),
    depth: usize,
    icarus_max: Option<u64>,
    bin: impl Fn(&[T]) -> Vec<u8> + Sync,
) -> Result<(u64, Vec<PathBuf>, Vec<PathBuf>, u64)> {
    use rayon::prelude::*;
    let batch = depth * rayon::current_num_threads().max(1);
    let mut pending: Vec<T> = Vec::with_capacity(batch.min(1 << 22));
    let mut first: Vec<T> = Vec::new();
    let (mut total, mut chunks, mut failed) = (0u64, Vec::new(), Ok(()));
    let flush = |pending: &mut Vec<T>, chunks: &mut Vec<PathBuf>| -> Result<()> {
        let base = chunks.len();
        let written: Vec<PathBuf> = pending
            .par_chunks(depth)
            .enumerate()
            .map(|(k, chunk)| {
                let p = root.join(format!("vectors-{}.bin", base + k));
                testbench::files::write_atomic(&p, &bin(chunk)).map(|_| p)
            })
            .collect::<Result<_>>()?;
        chunks.extend(written);
        pending.clear();
        Ok(())
    };
    produce(&mut |x: T| {
        if failed.is_err() {
            return;
        }
        if icarus_max.is_some_and(|m| total < m) {
            first.push(x.clone());
        }
        total += 1;
        pending.push(x);
        if pending.len() == batch {
            failed = flush(&mut pending, &mut chunks);
        }
    });
    failed?;
    if !pending.is_empty() || chunks.is_empty() {
        flush(&mut pending, &mut chunks)?;
    }
    match icarus_max {
        Some(m) if m < total => {
            let p = root.join("vectors-icarus.bin");
            testbench::files::write_atomic(&p, &bin(&first))?;
            Ok((total, chunks, vec![p], m))
        }
        _ => Ok((total, chunks.clone(), chunks, total)),
    }
}


/// `f` on every item, on `workers` threads that take the items in order; the results in the
/// items' order.
fn on_workers<T: Sync, R: Send>(items: &[T], workers: usize, f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let next = AtomicUsize::new(0);
    let out: Vec<std::sync::Mutex<Option<R>>> = items.iter().map(|_| std::sync::Mutex::new(None)).collect();
    std::thread::scope(|sc| {
        for _ in 0..workers.max(1).min(items.len()) {
            sc.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::SeqCst);
                let Some(item) = items.get(k) else { break };
                let r = f(item);
                *out[k].lock().unwrap_or_else(|e| e.into_inner()) = Some(r);
            });
        }
    });
    // Every worker runs until the items are taken, and a worker's panic ends the scope above:
    // each item has its result.
    out.into_iter().map(|m| m.into_inner().unwrap_or_else(|e| e.into_inner()).expect("every item was run")).collect()
}

/// Simulator processes that may run at once (a counting semaphore shared by the packages of
/// one `agr verify`).
#[derive(Debug)]
pub struct Slots {
    free: std::sync::Mutex<usize>,
    freed: std::sync::Condvar,
    count: usize,
}

/// A taken slot, given back when dropped.
pub struct Slot<'a>(&'a Slots);

impl Slots {
    pub fn new(count: usize) -> Slots {
        let count = count.max(1);
        Slots { free: std::sync::Mutex::new(count), freed: std::sync::Condvar::new(), count }
    }

    pub fn count(&self) -> usize {
        self.count
    }

    /// Wait for a free slot and take it.
    pub fn acquire(&self) -> Slot<'_> {
        let mut free = self.free.lock().unwrap_or_else(|e| e.into_inner());
        while *free == 0 {
            free = self.freed.wait(free).unwrap_or_else(|e| e.into_inner());
        }
        *free -= 1;
        Slot(self)
    }
}

impl Drop for Slot<'_> {
    fn drop(&mut self) {
        *self.0.free.lock().unwrap_or_else(|e| e.into_inner()) += 1;
        self.0.freed.notify_one();
    }
}

/// Verify one package: write it, lint, synthesize, simulate every chunk of vectors on every
/// simulator, at most `slots` simulator processes at a time.
pub fn verify_package(job: &Job, opts: &VerifyOptions, slots: &Slots) -> Result<PackageReport> {
    let name = job.name().to_string();
    let root = opts.build.join(&name);
    let pkg_dir = root.join("pkg");
    write_package(&pkg_dir, &job.files()?)?;
    let pkg = Package::open(&pkg_dir)?;
    let lint_warnings = if opts.lint { sim::lint(&pkg)? } else { Vec::new() };
    let synth = if opts.synth {
        let r = sim::synth(&pkg, &root.join("yosys"))?;
        testbench::files::write_atomic(&root.join("synth.json"), serde_json::to_string_pretty(&r)?.as_bytes())?;
        Some(r)
    } else {
        None
    };
    let (total, chunks, icarus_chunks, icarus_vectors) = job.write_vectors(&root, opts.icarus_max)?;
    let extra: Vec<&str> = if opts.nostall { vec!["+nostall"] } else { vec![] };
    let mut built = Vec::new();
    let mut build_seconds = Vec::new();
    for &s in &opts.sims {
        let b = sim::build(&pkg, s, &root).with_context(|| format!("{name}: building for {}", s.name()))?;
        build_seconds.push(b.build_seconds);
        built.push(b);
    }
    // Every (simulator, vector file) run, over as many processes as `slots` allows (shared
    // with the packages verified beside this one), so that a package of many files keeps the
    // cores busy; results are combined in order.
    let tasks: Vec<(usize, &Path)> = built
        .iter()
        .enumerate()
        .flat_map(|(i, b)| if b.sim == Simulator::Icarus { &icarus_chunks } else { &chunks }.iter().map(move |c| (i, c.as_path())))
        .collect();
    let outcomes = on_workers(&tasks, slots.count(), |&(i, file)| {
        let _slot = slots.acquire();
        sim::run(&built[i], file, &extra)
    });
    let mut runs: Vec<Option<RunResult>> = built.iter().map(|_| None).collect();
    for (&(i, _), r) in tasks.iter().zip(outcomes) {
        let r = r?;
        runs[i] = Some(match runs[i].take() {
            None => r,
            Some(mut a) => {
                a.passed &= r.passed;
                a.vectors += r.vectors;
                a.mismatches += r.mismatches;
                a.seconds += r.seconds;
                a.messages.extend(r.messages);
                a
            }
        });
    }
    let runs: Vec<RunResult> = runs.into_iter().flatten().collect();
    let lint = match (opts.lint, lint_warnings.is_empty()) {
        (false, _) => "skipped",
        (true, true) => "clean",
        (true, false) => "warnings",
    };
    Ok(PackageReport { name, vectors: total, lint: lint.into(), lint_warnings, synth, runs, build_seconds, icarus_vectors, seconds: 0.0 })
}

/// What `agr verify` prints for a package: a line with lint and synthesis, one per simulator
/// run, and the first lint warnings and simulator messages.
pub fn report_lines(r: &PackageReport) -> Vec<String> {
    let mut out = Vec::new();
    let lint = match r.lint.as_str() {
        "warnings" => format!("lint: {} warnings", r.lint_warnings.len()),
        other => format!("lint {other}"),
    };
    let synth = match &r.synth {
        Some(s) => format!("yosys: {} cells, iCE40 {} LUT4 / {} carry / {} DFF / {} BRAM", s.generic_cells, s.ice40_lut4, s.ice40_carry, s.ice40_dff, s.ice40_bram),
        None => "yosys skipped".into(),
    };
    out.push(format!("{}: {} vectors; {lint}; {synth}; {:.1} s", r.name, r.vectors, r.seconds));
    for w in r.lint_warnings.iter().take(10) {
        out.push(format!("    {w}"));
    }
    for (run, b) in r.runs.iter().zip(&r.build_seconds) {
        let build = if *b > 0.0 { format!("built in {b:.1} s") } else { "build reused".into() };
        out.push(format!(
            "  {:9} {} {} vectors checked, {} mismatches, {:.0} vectors/s ({build})",
            run.sim.name(),
            if run.passed { "PASS" } else { "FAIL" },
            run.vectors,
            run.mismatches,
            run.vectors_per_second()
        ));
        for m in run.messages.iter().take(10) {
            out.push(format!("    {m}"));
        }
    }
    out
}

/// The full matrix of `agr verify --all`: the presets, then a grid; the texture-filter jobs
/// sample `tex`.
pub fn full_matrix(tex: &Path) -> Result<Vec<(Job, bool)>> {
    let mut out = Vec::new();
    let random = |count| VectorPlan { count, exhaustive: false, seed: 1, shard: None };
    for rtl in preset_packages() {
        let exhaustive = vec_cordic::exhaustive_count(&rtl.core) <= 1 << 26;
        if rtl.arch == Arch::Pipelined && rtl.gating == Gating::None {
            // The same preset resolved at the output stage (the smaller core).
            let ro = rtl.clone().with_resolve(Resolve::Output);
            let ro = CordicRtl { name: format!("{}{}", ro.name, Resolve::Output.name_suffix()), ..ro };
            out.push((Job::Cordic(ro, VectorPlan { exhaustive, ..random(1_000_000) }), true));
        }
        if rtl.arch == Arch::Pipelined {
            // The same preset with its angle recoding in stages of one and two steps, with two
            // steps and the ROM read register, and with two stages per iteration (every
            // register of the fastest pipeline; and alone, resolved at the output); gated: the
            // fastest pipeline.
            let variants: &[(u32, bool, u32, Resolve)] = if rtl.gating == Gating::None {
                &[(1, false, 1, Resolve::Early), (2, false, 1, Resolve::Early), (2, true, 1, Resolve::Early), (1, true, 2, Resolve::Early), (0, false, 2, Resolve::Output)]
            } else {
                &[(1, true, 2, Resolve::Early)]
            };
            for &(front_steps, rom_register, iteration_stages, resolve) in variants {
                let pipe = Pipelining { front_steps, rom_register, iteration_stages, control_copies: false };
                let v = rtl.clone().with_pipelining(pipe).with_resolve(resolve);
                let name = format!("{}{}{}", rtl.name.strip_suffix(rtl.gating.name_suffix()).unwrap_or(&rtl.name), resolve.name_suffix(), pipe.suffix()) + rtl.gating.name_suffix();
                out.push((Job::Cordic(CordicRtl { name, ..v }, VectorPlan { exhaustive, ..random(1_000_000) }), false));
            }
            if rtl.gating == Gating::None {
                // The preset's widths and iterations as an FPGA core: the tree adder (carry
                // chains), resolved at the output, every pipeline register and the control
                // copies (the fastest clock of these widths on ECP5; README, ECP5).
                let core = Cordic::new(golden::cordic::CordicConfig { adder: AdderStyle::Tree, ..rtl.core.config().clone() })?;
                let pipe = Pipelining { front_steps: 1, rom_register: true, iteration_stages: 2, control_copies: true };
                let name = format!("{}{}{}", CordicRtl::default_name(&core, rtl.arch, None), Resolve::Output.name_suffix(), pipe.suffix());
                let v = CordicRtl::new(core, rtl.arch, name).with_pipelining(pipe).with_resolve(Resolve::Output);
                out.push((Job::Cordic(v, VectorPlan { exhaustive, ..random(1_000_000) }), false));
            }
        }
        if rtl.arch == Arch::Iterative && rtl.gating == Gating::None {
            // The iterative preset with its ROM read register (the ROM in block RAM).
            let pipe = Pipelining { rom_register: true, ..Pipelining::default() };
            let name = format!("{}{}", rtl.name, pipe.suffix());
            out.push((Job::Cordic(CordicRtl { name, ..rtl.clone().with_pipelining(pipe) }, VectorPlan { exhaustive, ..random(1_000_000) }), false));
        }
        if rtl.gating == Gating::None {
            // Behind the AXI4-Stream wrapper (random valid and ready on both streams).
            let axis = crate::axis_rtl::Interface::Axis;
            let name = format!("{}{}", rtl.name, axis.name_suffix());
            out.push((Job::Cordic(CordicRtl { name, ..rtl.clone().with_interface(axis) }, random(200_000)), false));
        }
        out.push((Job::Cordic(rtl, VectorPlan { exhaustive, ..random(1_000_000) }), true));
    }
    for rtl in preset_cascade_packages() {
        let exhaustive = vec_cascade::exhaustive_count(&rtl.core) <= 1 << 26;
        let axis = crate::axis_rtl::Interface::Axis;
        let name = format!("{}{}", rtl.name, axis.name_suffix());
        out.push((Job::Cascade(CascadeRtl { name, interface: axis, ..rtl.clone() }, random(200_000)), false));
        out.push((Job::Cascade(rtl, VectorPlan { exhaustive, ..random(1_000_000) }), true));
    }
    for rtl in cascade_grid()? {
        let exhaustive = vec_cascade::exhaustive_count(&rtl.core) <= 1 << 22;
        out.push((Job::Cascade(rtl, VectorPlan { exhaustive, ..random(200_000) }), false));
    }
    for rtl in preset_vinterp_packages() {
        // Behind the AXI4-Stream wrapper (a span per input beat, m_axis_tlast on its last vector).
        let axis = crate::axis_rtl::Interface::Axis;
        let name = format!("{}{}", rtl.name, axis.name_suffix());
        out.push((Job::Vinterp(VinterpRtl { name, interface: axis, ..rtl.clone() }, random(500)), false));
        out.push((Job::Vinterp(rtl, random(2000)), true));
    }
    let tex = tex.to_path_buf();
    for rtl in preset_texture_packages() {
        // Behind the AXI4-Stream wrapper (aclk unrelated to the filter's clocks, random valid
        // and ready).
        let axis = crate::axis_rtl::Interface::Axis;
        let name = format!("{}{}", rtl.name, axis.name_suffix());
        out.push((Job::Texture(TextureRtl { name, interface: axis, ..rtl.clone() }, random(20_000), tex.clone()), false));
        let deep = crate::texture_rtl::TexturePipeline::Deep;
        let name = format!("{}{}", rtl.name, deep.name_suffix());
        out.push((Job::Texture(TextureRtl { name, pipeline: deep, ..rtl.clone() }, random(20_000), tex.clone()), false));
        out.push((Job::Texture(rtl, random(50_000), tex.clone()), true));
    }
    for rtl in texture_grid()? {
        out.push((Job::Texture(rtl, random(20_000), tex.clone()), false));
    }
    for w in [4u32, 6, 8, 10, 12, 16, 20, 24] {
        for r in [0u32, 2, 5] {
            for adder in AdderStyle::ALL.iter().copied() {
                let (cfg, _) = CordicParams { width: Some(w), rom_iterations: Some(r), adder: Some(adder), ..Default::default() }.resolve()?;
                let core = Cordic::new(cfg)?;
                for &arch in Arch::ALL {
                    let exhaustive = vec_cordic::exhaustive_count(&core) <= 1 << 22;
                    let name = CordicRtl::default_name(&core, arch, None);
                    out.push((Job::Cordic(CordicRtl::new(core.clone(), arch, name), VectorPlan { exhaustive, ..random(200_000) }), false));
                }
            }
        }
    }
    Ok(out)
}

/// The cascade grid of `verify --all`: faithful cascades from the smallest width to 28 bits,
/// both shift roundings, the widest (32 bits, not faithful), and one- and two-iteration corners.
pub fn cascade_grid() -> Result<Vec<CascadeRtl>> {
    use golden::cascade::{Cascade, CascadeParams};
    use golden::cordic::ShiftRounding;
    let mut out = Vec::new();
    let mut push = |p: CascadeParams| -> Result<()> {
        let (cfg, _) = p.resolve()?;
        let core = Cascade::new(cfg)?;
        let name = CascadeRtl::default_name(&core, None);
        out.push(CascadeRtl::new(core, name));
        Ok(())
    };
    for w in [4u32, 8, 12, 16, 24, 28] {
        for sr in [ShiftRounding::Truncate, ShiftRounding::HalfUp] {
            push(CascadeParams { width: Some(w), shift_rounding: Some(sr), ..Default::default() })?;
        }
    }
    // The widest: no faithful cascade exists at 32 bits (it would need more angle bits).
    push(CascadeParams { width: Some(32), iterations: Some(33), guard_bits: Some(6), angle_bits: Some(32), ..Default::default() })?;
    push(CascadeParams { width: Some(6), iterations: Some(1), guard_bits: Some(0), angle_bits: Some(6), ..Default::default() })?;
    push(CascadeParams { width: Some(8), iterations: Some(2), guard_bits: Some(1), angle_bits: Some(8), angle_guard_bits: Some(0), ..Default::default() })?;
    Ok(out)
}

/// The texture-filter grid of `verify --all`: the smallest and largest widths and some in
/// between, each in the paper arithmetic without and with both reductions, and in lerp8, each
/// with the compact and the deep pipeline.
pub fn texture_grid() -> Result<Vec<TextureRtl>> {
    use golden::texture::{Arith, FilterConfig, FilterUnit};
    let mut out = Vec::new();
    for (b, c, f) in [(1u32, 1u32, 1u32), (4, 2, 3), (8, 4, 8), (12, 3, 10), (16, 1, 12)] {
        let plain = FilterConfig { arith: Arith::Paper, texel_bits: b, channels: c, frac_bits: f, weight_threshold: 0, merge_msbs: 0 };
        let reduced = FilterConfig { weight_threshold: FilterConfig::threshold_raw(0.1, f).max(1), merge_msbs: b.div_ceil(2), ..plain.clone() };
        let lerp = FilterConfig { arith: Arith::Lerp8, ..plain.clone() };
        for cfg in [plain, reduced, lerp] {
            let name = TextureRtl::default_name(&cfg, None);
            let rtl = TextureRtl::new(FilterUnit::new(cfg)?, name);
            let deep = crate::texture_rtl::TexturePipeline::Deep;
            out.push(TextureRtl { name: format!("{}{}", rtl.name, deep.name_suffix()), pipeline: deep, ..rtl.clone() });
            out.push(rtl);
        }
    }
    Ok(out)
}

/// The lock file of a build folder: one `agr verify` at a time uses it (two runs sharing the
/// simulator builds broke each other's links).
pub const BUILD_LOCK: &str = ".agr-verify.lock";

/// Take the build folder's lock for the rest of the run (released when the file is dropped),
/// waiting, and saying so, while another run holds it.
pub fn lock_build(build: &Path) -> Result<std::fs::File> {
    std::fs::create_dir_all(build).with_context(|| format!("creating {}", build.display()))?;
    let path = build.join(BUILD_LOCK);
    let f = std::fs::OpenOptions::new().create(true).truncate(false).write(true).open(&path).with_context(|| format!("opening {}", path.display()))?;
    match f.try_lock() {
        Ok(()) => {}
        Err(std::fs::TryLockError::WouldBlock) => {
            eprintln!("agr: waiting for another agr verify using {}", build.display());
            f.lock().with_context(|| format!("locking {}", path.display()))?;
        }
        Err(std::fs::TryLockError::Error(e)) => return Err(e).with_context(|| format!("locking {}", path.display())),
    }
    Ok(f)
}

/// Verify `jobs`, `parallel` at a time (each `(job, synthesize)`), with a progress bar; `line`
/// gets each package's report lines as it finishes (or its error). The report holds the
/// packages in the order of `jobs` and the packages that could not be run, with `matrix` the
/// names of the whole matrix `jobs` is (a shard of) and `shard` which shard.
pub fn run_jobs(jobs: Vec<(Job, bool)>, opts: &VerifyOptions, parallel: usize, matrix: Vec<String>, shard: Option<Shard>, line: &(dyn Fn(&str) + Sync)) -> Result<VerifyReport> {
    let _lock = lock_build(&opts.build)?;
    let bar = crate::progress::bar(jobs.len() as u64, 40, "");
    let slots = Slots::new(parallel);
    let results = on_workers(&jobs, parallel, |(job, synth)| {
        bar.set_message(job.name().to_string());
        let o = VerifyOptions { synth: opts.synth && *synth, ..opts.clone() };
        let t = std::time::Instant::now();
        let r = verify_package(job, &o, &slots).with_context(|| job.name().to_string()).map(|mut rep| {
            rep.seconds = t.elapsed().as_secs_f64();
            rep
        });
        match &r {
            Ok(rep) => bar.suspend(|| report_lines(rep).iter().for_each(|l| line(l))),
            Err(e) => bar.suspend(|| line(&format!("{}: ERROR {e:#}", job.name()))),
        }
        bar.inc(1);
        r
    });
    bar.finish_and_clear();
    let mut packages = Vec::new();
    let mut errors = Vec::new();
    for ((job, _), r) in jobs.iter().zip(results) {
        match r {
            Ok(rep) => packages.push(rep),
            Err(e) => errors.push(PackageError { name: job.name().to_string(), error: format!("{e:#}") }),
        }
    }
    Ok(VerifyReport::new(matrix, shard, packages, errors))
}

/// The packages' wall seconds in an earlier report of `agr verify` (name -> seconds); empty
/// when the file is missing or not such a report (a first run). Reads the reports of earlier
/// agr versions too (a bare list of packages).
pub fn previous_times(report: &Path) -> std::collections::HashMap<String, f64> {
    let Ok(text) = std::fs::read_to_string(report) else { return Default::default() };
    let v = match serde_json::from_str::<serde_json::Value>(&text) {
        Ok(serde_json::Value::Object(mut o)) => o.remove("packages").unwrap_or_default(),
        Ok(v) => v,
        Err(_) => return Default::default(),
    };
    let serde_json::Value::Array(v) = v else { return Default::default() };
    v.iter().filter_map(|r| Some((r.get("name")?.as_str()?.to_string(), r.get("seconds")?.as_f64()?))).collect()
}

/// Longest first (the packages an earlier run timed, by its times; those it did not, first of
/// all, in their order), so that the last package to finish is a short one and the workers
/// stay busy to the end.
pub fn longest_first(jobs: &mut [(Job, bool)], previous: &std::collections::HashMap<String, f64>) {
    jobs.sort_by(|a, b| {
        let t = |j: &Job| previous.get(j.name()).copied().unwrap_or(f64::INFINITY);
        t(&b.0).total_cmp(&t(&a.0))
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every item runs once, its result in the item's place, whichever worker finished first.
    #[test]
    fn workers_give_each_result_in_its_items_place() {
        let runs = std::sync::atomic::AtomicUsize::new(0);
        let items: Vec<u64> = (0..40).collect();
        let out = on_workers(&items, 3, |&k| {
            runs.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
            std::thread::sleep(std::time::Duration::from_millis((k * 7) % 5));
            k * k
        });
        assert_eq!(out, items.iter().map(|k| k * k).collect::<Vec<_>>());
        assert_eq!(runs.into_inner(), 40);
        assert!(on_workers(&[] as &[u64], 2, |&k| k).is_empty());
    }

    /// A third simulator run waits while two slots of two are taken, and goes once one is
    /// given back.
    #[test]
    fn slots_hold_back_a_run_until_one_is_free() {
        let slots = Slots::new(2);
        let a = slots.acquire();
        let b = slots.acquire();
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::scope(|sc| {
            sc.spawn(|| {
                let _c = slots.acquire();
                tx.send(()).unwrap();
            });
            std::thread::sleep(std::time::Duration::from_millis(50));
            assert!(rx.try_recv().is_err(), "a third run started with both slots taken");
            drop(a);
            rx.recv().unwrap();
        });
        drop(b);
        assert_eq!(*slots.free.lock().unwrap(), 2, "every slot given back");
        assert_eq!(Slots::new(0).count(), 1, "at least one process");
    }

    #[test]
    fn jobs_run_longest_first_by_the_previous_times_unknown_ones_first() {
        let mut jobs = full_matrix(Path::new("astronaut.png")).unwrap();
        let names: Vec<String> = jobs.iter().map(|(j, _)| j.name().to_string()).collect();
        // The first three timed 1, 30 and 5 s; the rest unknown.
        let prev: std::collections::HashMap<String, f64> = [(names[0].clone(), 1.0), (names[1].clone(), 30.0), (names[2].clone(), 5.0)].into_iter().collect();
        longest_first(&mut jobs, &prev);
        let got: Vec<&str> = jobs.iter().map(|(j, _)| j.name()).collect();
        let n = got.len();
        assert_eq!(&got[n - 3..], &[names[1].as_str(), names[2].as_str(), names[0].as_str()]);
        assert_eq!(got[..n - 3].iter().map(|s| s.to_string()).collect::<Vec<_>>(), names[3..].to_vec(), "unknown ones first, in their order");
        let dir = std::env::temp_dir().join(format!("agr-prev-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("r.json");
        std::fs::write(&f, r#"[{"name": "a", "seconds": 2.5}, {"name": "b"}]"#).unwrap();
        assert_eq!(previous_times(&f).into_iter().collect::<Vec<_>>(), vec![("a".to_string(), 2.5)]);
        std::fs::write(&f, r#"{"packages": [{"name": "c", "seconds": 1.5}]}"#).unwrap();
        assert_eq!(previous_times(&f).into_iter().collect::<Vec<_>>(), vec![("c".to_string(), 1.5)]);
        std::fs::write(&f, "not json").unwrap();
        assert!(previous_times(&f).is_empty() && previous_times(&dir.join("missing.json")).is_empty());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// The matrix of `verify --all` builds: every package has its own name (they share the
    /// build folder), every CORDIC choice is legal, and it holds the baselines and the staged
    /// front ends beside the presets.
    #[test]
    fn the_full_matrix_builds_with_unique_names() {
        let jobs = full_matrix(Path::new("astronaut.png")).unwrap();
        let mut names: Vec<&str> = jobs.iter().map(|(j, _)| j.name()).collect();
        let n = names.len();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), n, "two packages of the matrix share a name");
        for (j, _) in &jobs {
            if let Job::Cordic(r, _) = j {
                r.check().unwrap();
            }
        }
        for want in ["cordic2d_cascade_paper", "cordic2d_cascade_accurate", "cordic_paper_pipelined_fs1", "cordic_paper_pipelined_fs2", "cordic_accurate_pipelined_fs2", "cordic_paper_pipelined_fs2_rr", "cordic_paper_pipelined_fs1_rr_is2", "cordic_accurate_pipelined_ro_is2", "cordic_paper_pipelined_fs1_rr_is2_cg", "cordic_paper_iterative_rr", "cordic_paper_pipelined_axis", "cordic_accurate_iterative_redundant_axis", "cordic2d_cascade_paper_axis"] {
            assert!(names.contains(&want), "{want} is not in the matrix");
        }
        let cascades = jobs.iter().filter(|(j, _)| matches!(j, Job::Cascade(..))).count();
        assert_eq!(cascades, 2 * 2 + cascade_grid().unwrap().len());
        // The widest and the narrowest cascade, and a one-iteration one.
        let widths: Vec<u32> = cascade_grid().unwrap().iter().map(|c| c.core.config().width).collect();
        assert!(widths.contains(&4) && widths.contains(&32));
        assert!(cascade_grid().unwrap().iter().any(|c| c.core.config().iterations == 1));
    }
}
