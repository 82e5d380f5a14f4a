//! `agr verify`: generate a package, write golden vectors, lint it with Verilator, synthesize
//! it with Yosys, build and run its self-checking testbench on Verilator and Icarus, and report
//! vectors checked, mismatches and vectors per second. `--all` runs the full matrix.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Args, Subcommand, ValueEnum};
use golden::cordic::{AdderStyle, Cordic, CordicParams};
use serde::Serialize;
use testbench::package::Package;
use testbench::sim::{self, RunResult, Simulator, SynthReport};
use testbench::vectors::cordic as vec_cordic;

use super::CordicArgs;
use crate::cordic_rtl::{Arch, CordicRtl, Gating, Resolve};
use crate::package::{package_with_testbench, write_package};
use crate::presets::{preset_packages, preset_vinterp_packages};
use crate::vinterp_rtl::VinterpRtl;
use testbench::vectors::texture as vec_texture;
use testbench::vectors::vinterp as vec_vinterp;
use crate::presets::preset_texture_packages;
use crate::texture_rtl::TextureRtl;

#[derive(Args, Debug)]
#[command(args_conflicts_with_subcommands = false)]
pub struct VerifyArgs {
    #[command(subcommand)]
    pub what: Option<VerifyWhat>,
    /// Run the full matrix (presets and a grid of widths, ROM depths, adder styles, both
    /// architectures; exhaustive where the input space is small).
    #[arg(long)]
    pub all: bool,
    /// Simulators to run.
    #[arg(long, value_enum, default_value = "both", global = true)]
    pub sim: SimChoice,
    /// Build folder (packages, vectors, simulator builds; reused between runs).
    #[arg(long, default_value = "build", global = true)]
    pub build: PathBuf,
    /// Skip the Yosys synthesis.
    #[arg(long, global = true)]
    pub no_synth: bool,
    /// Skip the Verilator lint.
    #[arg(long, global = true)]
    pub no_lint: bool,
    /// No clock-enable stalls or input bubbles in the testbench (for speed figures).
    #[arg(long, global = true)]
    pub nostall: bool,
    /// Icarus (an event-driven simulator, about a thousand times slower than Verilator here)
    /// checks at most this many vectors: the hard cases come first, then the random ones in
    /// order. 0 = all.
    #[arg(long, default_value_t = 20_000, global = true)]
    pub icarus_max: u64,
    /// With --all: also synthesize every grid package (Yosys takes from seconds to about ten
    /// minutes per package here, so by default --all synthesizes the presets only).
    #[arg(long)]
    pub synth_all: bool,
    /// Packages verified at the same time.
    #[arg(long, default_value_t = 2, global = true)]
    pub jobs: usize,
}

#[derive(Subcommand, Debug)]
pub enum VerifyWhat {
    /// Verify one CORDIC configuration.
    Cordic(VerifyCordic),
    /// Verify one vector interpolator (hard spans + random spans).
    Vinterp(VerifyVinterp),
    /// Verify one dual-bilinear texture filter (hard beats + beats from a real texture, in
    /// both modes with switches in mid-stream).
    Texture(VerifyTexture),
}

#[derive(Args, Debug)]
pub struct VerifyTexture {
    #[command(flatten)]
    pub unit: super::texture::TextureArgs,
    /// Beats after the hard ones.
    #[arg(long, default_value_t = 20_000)]
    pub beats: u64,
    /// The texture the beats sample (default ../shared/data/astronaut.png).
    #[arg(long)]
    pub texture: Option<PathBuf>,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Run shard K of M of the beats (K/M).
    #[arg(long, value_parser = super::vectors::parse_shard)]
    pub shard: Option<(u64, u64)>,
    /// Bits of the pixel tags.
    #[arg(long, default_value_t = crate::texture_rtl::DEFAULT_TAG_BITS)]
    pub tag_bits: u32,
    /// clk_core cycles the DVS controller waits after raising the supply.
    #[arg(long, default_value_t = crate::texture_rtl::DEFAULT_SETTLE_CYCLES)]
    pub settle_cycles: u32,
    /// none | latch (see `agr generate texture --help`).
    #[arg(long, default_value = "none")]
    pub clock_gating: Gating,
}

/// The texture the texture-filter vectors sample when none is given.
pub const DEFAULT_VECTOR_TEXTURE: &str = "astronaut.png";

#[derive(Args, Debug)]
pub struct VerifyVinterp {
    #[command(flatten)]
    pub interp: super::interp::InterpArgs,
    /// The CORDIC behind the DDA.
    #[arg(long, value_enum, default_value = "both")]
    pub arch: ArchChoice,
    /// Random spans after the hard ones.
    #[arg(long, default_value_t = 2000)]
    pub spans: u64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Run shard K of M of the spans (K/M).
    #[arg(long, value_parser = super::vectors::parse_shard)]
    pub shard: Option<(u64, u64)>,
}

#[derive(Args, Debug)]
pub struct VerifyCordic {
    #[command(flatten)]
    pub cfg: CordicArgs,
    /// Architecture(s).
    #[arg(long, value_enum, default_value = "both")]
    pub arch: ArchChoice,
    /// none | latch (see `agr generate cordic --help`).
    #[arg(long, default_value = "none")]
    pub clock_gating: Gating,
    /// early | output: where the pipelined core resolves a vector that stops early (see `agr
    /// generate cordic --help`).
    #[arg(long)]
    pub resolve: Option<Resolve>,
    /// Random vectors after the hard cases.
    #[arg(long, default_value_t = 100_000)]
    pub count: u64,
    /// Every input instead of random ones.
    #[arg(long)]
    pub exhaustive: bool,
    /// Seed of the random vectors.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Run shard K of M of the vectors (K/M).
    #[arg(long, value_parser = super::vectors::parse_shard)]
    pub shard: Option<(u64, u64)>,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum SimChoice {
    Verilator,
    Icarus,
    Both,
}

impl SimChoice {
    pub fn sims(self) -> Vec<Simulator> {
        match self {
            SimChoice::Verilator => vec![Simulator::Verilator],
            SimChoice::Icarus => vec![Simulator::Icarus],
            SimChoice::Both => Simulator::ALL.to_vec(),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ArchChoice {
    Pipelined,
    Iterative,
    Both,
}

impl ArchChoice {
    fn archs(self) -> Vec<Arch> {
        match self {
            ArchChoice::Pipelined => vec![Arch::Pipelined],
            ArchChoice::Iterative => vec![Arch::Iterative],
            ArchChoice::Both => Arch::ALL.to_vec(),
        }
    }
}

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
#[derive(Clone, Debug, Serialize)]
pub struct PackageReport {
    pub name: String,
    pub vectors: u64,
    pub lint_warnings: Vec<String>,
    pub synth: Option<SynthReport>,
    pub runs: Vec<RunResult>,
    /// Simulator build seconds (0 when reused), per run.
    pub build_seconds: Vec<f64>,
    /// Vectors Icarus runs (all, or the capped subset).
    pub icarus_vectors: u64,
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
    /// A vector interpolator and the number of random spans after the hard ones.
    Vinterp(VinterpRtl, VectorPlan),
    /// A texture filter, its beats, and the texture they sample.
    Texture(TextureRtl, VectorPlan, PathBuf),
}

impl Job {
    pub fn name(&self) -> &str {
        match self {
            Job::Cordic(r, _) => &r.name,
            Job::Vinterp(r, _) => &r.name,
            Job::Texture(r, _, _) => &r.name,
        }
    }

    fn files(&self) -> Result<Vec<crate::emit::GeneratedFile>> {
        match self {
            Job::Cordic(r, _) => package_with_testbench(r),
            Job::Vinterp(r, _) => package_with_testbench(r),
            Job::Texture(r, _, _) => package_with_testbench(r),
        }
    }

    /// Write the vector files under `root`: every chunk (at most DEPTH vectors each), and the
    /// chunk Icarus runs when it is capped. Returns the vector count.
    fn write_vectors(&self, root: &Path, icarus_max: Option<u64>) -> Result<(u64, Vec<PathBuf>, Vec<PathBuf>, u64)> {
        match self {
            Job::Cordic(rtl, plan) => {
                let inputs = vec_cordic::shard(vec_cordic::inputs(&rtl.core, plan.count, plan.seed, plan.exhaustive)?, plan.shard);
                write_chunks(root, &inputs, sim::DEPTH, icarus_max, |v| vec_cordic::file(&rtl.core, v, plan.seed))
            }
            Job::Texture(rtl, plan, tex) => {
                let texture = golden::texture::Texture::load(tex)?;
                let beats = vec_texture::shard(vec_texture::beats(&rtl.unit, &texture, plan.count, plan.seed)?, plan.shard);
                write_chunks(root, &beats, sim::TEXTURE_DEPTH, icarus_max, |v| vec_texture::file(&rtl.unit, v, plan.seed))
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
                    let p = root.join(format!("vectors-{k}.hex"));
                    vec_vinterp::file(&rtl.interp, &spans[g], plan.seed).write(&p)?;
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
                        let p = root.join("vectors-icarus.hex");
                        let f = vec_vinterp::file(&rtl.interp, &sub, plan.seed);
                        f.write(&p)?;
                        Ok((total, chunks, vec![p], f.vectors.len() as u64))
                    }
                    _ => Ok((total, chunks.clone(), chunks, total)),
                }
            }
        }
    }
}

/// Write one vector per item, in files of at most `depth` vectors (`vectors-K.hex`), and,
/// when Icarus is capped below their number, the first `icarus_max` in `vectors-icarus.hex`.
/// Returns (vectors, the chunks, the files Icarus runs, the vectors Icarus checks).
fn write_chunks<T>(root: &Path, items: &[T], depth: usize, icarus_max: Option<u64>, file: impl Fn(&[T]) -> testbench::vectors::VectorFile) -> Result<(u64, Vec<PathBuf>, Vec<PathBuf>, u64)> {
    let mut chunks = Vec::new();
    for (k, chunk) in items.chunks(depth).enumerate() {
        let p = root.join(format!("vectors-{k}.hex"));
        file(chunk).write(&p)?;
        chunks.push(p);
    }
    let total = items.len() as u64;
    match icarus_max {
        Some(m) if m < total => {
            let p = root.join("vectors-icarus.hex");
            file(&items[..m as usize]).write(&p)?;
            Ok((total, chunks, vec![p], m))
        }
        _ => Ok((total, chunks.clone(), chunks, total)),
    }
}

/// Verify one package: write it, lint, synthesize, simulate every chunk of vectors on every
/// simulator.
pub fn verify_package(job: &Job, opts: &VerifyOptions) -> Result<PackageReport> {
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
    let mut runs = Vec::new();
    let mut build_seconds = Vec::new();
    let extra: Vec<&str> = if opts.nostall { vec!["+nostall"] } else { vec![] };
    for &s in &opts.sims {
        let built = sim::build(&pkg, s, &root).with_context(|| format!("{name}: building for {}", s.name()))?;
        build_seconds.push(built.build_seconds);
        let mut agg: Option<RunResult> = None;
        let files = if s == Simulator::Icarus { &icarus_chunks } else { &chunks };
        for c in files {
            let r = sim::run(&built, c, &extra)?;
            agg = Some(match agg {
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
        runs.extend(agg);
    }
    Ok(PackageReport { name, vectors: total, lint_warnings, synth, runs, build_seconds, icarus_vectors })
}

/// One line per simulator run, plus lint and synthesis.
pub fn print_report(r: &PackageReport) {
    let lint = if r.lint_warnings.is_empty() { "lint clean".to_string() } else { format!("lint: {} warnings", r.lint_warnings.len()) };
    let synth = match &r.synth {
        Some(s) => format!("yosys: {} cells, iCE40 {} LUT4 / {} carry / {} DFF / {} BRAM", s.generic_cells, s.ice40_lut4, s.ice40_carry, s.ice40_dff, s.ice40_bram),
        None => "yosys skipped".into(),
    };
    println!("{}: {} vectors; {lint}; {synth}", r.name, r.vectors);
    for w in r.lint_warnings.iter().take(10) {
        println!("    {w}");
    }
    for (run, b) in r.runs.iter().zip(&r.build_seconds) {
        let build = if *b > 0.0 { format!("built in {b:.1} s") } else { "build reused".into() };
        println!(
            "  {:9} {} {} vectors checked, {} mismatches, {:.0} vectors/s ({build})",
            run.sim.name(),
            if run.passed { "PASS" } else { "FAIL" },
            run.vectors,
            run.mismatches,
            run.vectors_per_second()
        );
        for m in run.messages.iter().take(10) {
            println!("    {m}");
        }
    }
}

/// The full matrix of `agr verify --all`: the presets, then a grid.
pub fn full_matrix() -> Result<Vec<(Job, bool)>> {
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
        out.push((Job::Cordic(rtl, VectorPlan { exhaustive, ..random(1_000_000) }), true));
    }
    for rtl in preset_vinterp_packages() {
        out.push((Job::Vinterp(rtl, random(2000)), true));
    }
    let tex = super::texture::data_file(DEFAULT_VECTOR_TEXTURE)?;
    for rtl in preset_texture_packages() {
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
                for arch in Arch::ALL {
                    let exhaustive = vec_cordic::exhaustive_count(&core) <= 1 << 22;
                    let name = CordicRtl::default_name(&core, arch, None);
                    out.push((Job::Cordic(CordicRtl::new(core.clone(), arch, name), VectorPlan { exhaustive, ..random(200_000) }), false));
                }
            }
        }
    }
    Ok(out)
}

/// The texture-filter grid of `verify --all`: the smallest and largest widths and some in
/// between, each in the paper arithmetic without and with both reductions, and in lerp8.
pub fn texture_grid() -> Result<Vec<TextureRtl>> {
    use golden::texture::{Arith, FilterConfig, FilterUnit};
    let mut out = Vec::new();
    for (b, c, f) in [(1u32, 1u32, 1u32), (4, 2, 3), (8, 4, 8), (12, 3, 10), (16, 1, 12)] {
        let plain = FilterConfig { arith: Arith::Paper, texel_bits: b, channels: c, frac_bits: f, weight_threshold: 0, merge_msbs: 0 };
        let reduced = FilterConfig { weight_threshold: FilterConfig::threshold_raw(0.1, f).max(1), merge_msbs: b.div_ceil(2), ..plain.clone() };
        let lerp = FilterConfig { arith: Arith::Lerp8, ..plain.clone() };
        for cfg in [plain, reduced, lerp] {
            let name = TextureRtl::default_name(&cfg, None);
            out.push(TextureRtl::new(FilterUnit::new(cfg)?, name));
        }
    }
    Ok(out)
}

fn options(a: &VerifyArgs) -> VerifyOptions {
    VerifyOptions { sims: a.sim.sims(), build: a.build.clone(), lint: !a.no_lint, synth: !a.no_synth, nostall: a.nostall, icarus_max: (a.icarus_max > 0).then_some(a.icarus_max) }
}

fn run_all(jobs: Vec<(Job, bool)>, opts: &VerifyOptions, parallel: usize, report: &Path) -> Result<ExitCode> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Mutex;
    let bar = indicatif::ProgressBar::new(jobs.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} [{elapsed_precise}] {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<PackageReport>>>> = Mutex::new((0..jobs.len()).map(|_| None).collect());
    std::thread::scope(|sc| {
        for _ in 0..parallel.max(1) {
            sc.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::SeqCst);
                let Some((job, synth)) = jobs.get(k) else { break };
                bar.set_message(job.name().to_string());
                let o = VerifyOptions { synth: opts.synth && *synth, ..opts.clone() };
                let r = verify_package(job, &o).with_context(|| job.name().to_string());
                match &r {
                    Ok(rep) => bar.suspend(|| print_report(rep)),
                    Err(e) => bar.suspend(|| println!("{}: ERROR {e:#}", job.name())),
                }
                results.lock().unwrap()[k] = Some(r);
                bar.inc(1);
            });
        }
    });
    bar.finish_and_clear();
    let mut reports = Vec::new();
    let mut failed = 0usize;
    let mut errors = 0usize;
    for r in results.into_inner().unwrap().into_iter().flatten() {
        match r {
            Ok(rep) => {
                if !rep.passed() {
                    failed += 1;
                }
                reports.push(rep);
            }
            Err(_) => {
                failed += 1;
                errors += 1;
            }
        }
    }
    testbench::files::write_atomic(report, serde_json::to_string_pretty(&reports)?.as_bytes())?;
    let total: u64 = reports.iter().flat_map(|r| r.runs.iter()).map(|r| r.vectors).sum();
    let mism: u64 = reports.iter().flat_map(|r| r.runs.iter()).map(|r| r.mismatches).sum();
    println!(
        "{} packages, {total} vectors checked over all simulators, {mism} mismatches, {failed} failed; report in {}",
        reports.len() + errors,
        report.display()
    );
    Ok(if failed == 0 { ExitCode::SUCCESS } else { ExitCode::from(1) })
}

pub fn run(a: &VerifyArgs) -> Result<ExitCode> {
    let opts = options(a);
    match (&a.what, a.all) {
        (None, true) => {
            let mut jobs = full_matrix()?;
            if a.synth_all {
                for j in &mut jobs {
                    j.1 = true;
                }
            }
            run_all(jobs, &opts, a.jobs, &a.build.join("verify-all.json"))
        }
        (Some(VerifyWhat::Cordic(v)), false) => {
            let core = v.cfg.core()?;
            let plan = VectorPlan { count: v.count, exhaustive: v.exhaustive, seed: v.seed, shard: v.shard };
            if v.arch == ArchChoice::Iterative {
                super::generate::resolve_for(Arch::Iterative, v.resolve)?;
            }
            let jobs = v
                .arch
                .archs()
                .into_iter()
                .map(|arch| {
                    let resolve = if arch == Arch::Pipelined { v.resolve.unwrap_or_default() } else { Resolve::default() };
                    let name = CordicRtl::default_name(&core, arch, None) + resolve.name_suffix() + v.clock_gating.name_suffix();
                    (Job::Cordic(CordicRtl::new(core.clone(), arch, name).with_gating(v.clock_gating).with_resolve(resolve), plan), true)
                })
                .collect();
            run_all(jobs, &opts, a.jobs, &a.build.join("verify-report.json"))
        }
        (Some(VerifyWhat::Vinterp(v)), false) => {
            let (interp, _) = v.interp.interp()?;
            let preset = v.interp.cordic.preset.filter(|_| super::generate::is_plain_preset(&v.interp.cordic));
            let plan = VectorPlan { count: v.spans, exhaustive: false, seed: v.seed, shard: v.shard };
            let jobs = v
                .arch
                .archs()
                .into_iter()
                .map(|arch| {
                    let name = VinterpRtl::default_name(&interp, arch, preset);
                    (Job::Vinterp(VinterpRtl { interp: interp.clone(), arch, name }, plan), true)
                })
                .collect();
            run_all(jobs, &opts, a.jobs, &a.build.join("verify-report.json"))
        }
        (Some(VerifyWhat::Texture(v)), false) => {
            let unit = v.unit.unit()?;
            let name = TextureRtl::default_name(unit.config(), v.unit.plain_preset());
            let name = name + v.clock_gating.name_suffix();
            let rtl = TextureRtl { unit, name, tag_bits: v.tag_bits, settle_cycles: v.settle_cycles, gating: v.clock_gating };
            rtl.validate()?;
            let tex = match &v.texture {
                Some(p) => p.clone(),
                None => super::texture::data_file(DEFAULT_VECTOR_TEXTURE)?,
            };
            let plan = VectorPlan { count: v.beats, exhaustive: false, seed: v.seed, shard: v.shard };
            run_all(vec![(Job::Texture(rtl, plan, tex), true)], &opts, a.jobs, &a.build.join("verify-report.json"))
        }
        (Some(_), true) => anyhow::bail!("give either --all or a core to verify, not both"),
        (None, false) => anyhow::bail!("give a core to verify (agr verify cordic ...) or --all"),
    }
}
