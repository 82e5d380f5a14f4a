//! `agr verify`: generate a package, write golden vectors, lint it with Verilator, synthesize
//! it with Yosys, build and run its self-checking testbench on Verilator and Icarus, and report
//! vectors checked, mismatches and vectors per second. `--all` runs the full matrix. The flags
//! are parsed here; the work is `crate::verify`'s.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Result;
use clap::{Args, Subcommand, ValueEnum};
use testbench::sim::Simulator;

use super::CordicArgs;
use crate::cordic_rtl::{Arch, CordicRtl, Gating, Pipelining, Resolve};
use crate::texture_rtl::TextureRtl;
use crate::verify::{full_matrix, run_jobs, Job, VectorPlan, VerifyOptions};
use crate::vinterp_rtl::VinterpRtl;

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
    /// Verify one 2D-CORDIC cascade (the baseline).
    Cordic2dCascade(VerifyCascade),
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
    #[command(flatten)]
    pub pipe: super::PipelineArgs,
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

#[derive(Args, Debug)]
pub struct VerifyCascade {
    #[command(flatten)]
    pub cfg: super::CascadeArgs,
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

fn options(a: &VerifyArgs) -> VerifyOptions {
    VerifyOptions { sims: a.sim.sims(), build: a.build.clone(), lint: !a.no_lint, synth: !a.no_synth, nostall: a.nostall, icarus_max: (a.icarus_max > 0).then_some(a.icarus_max) }
}

/// Run `jobs` and print what they found; exit 1 when a package failed.
fn run_all(jobs: Vec<(Job, bool)>, opts: &VerifyOptions, parallel: usize, report: &Path) -> Result<ExitCode> {
    let s = run_jobs(jobs, opts, parallel, report, &|l| println!("{l}"))?;
    println!(
        "{} package{}, {} vectors checked over all simulators, {} mismatches, {} failed; report in {}",
        s.packages,
        if s.packages == 1 { "" } else { "s" },
        s.vectors,
        s.mismatches,
        s.failed,
        report.display()
    );
    if s.packages > 1 && !s.slowest.is_empty() {
        let list: Vec<String> = s.slowest.iter().map(|(n, t)| format!("{n} {t:.1} s")).collect();
        println!("slowest: {}", list.join(", "));
    }
    Ok(if s.failed == 0 { ExitCode::SUCCESS } else { ExitCode::from(1) })
}

pub fn run(a: &VerifyArgs) -> Result<ExitCode> {
    let opts = options(a);
    match (&a.what, a.all) {
        (None, true) => {
            let mut jobs = full_matrix(&super::texture::data_file(DEFAULT_VECTOR_TEXTURE)?)?;
            if a.synth_all {
                for j in &mut jobs {
                    j.1 = true;
                }
            }
            // Longest first, by the times of the last run's report (whose place this takes).
            let report = a.build.join("verify-all.json");
            crate::verify::longest_first(&mut jobs, &crate::verify::previous_times(&report));
            run_all(jobs, &opts, a.jobs, &report)
        }
        (Some(VerifyWhat::Cordic(v)), false) => {
            let core = v.cfg.core()?;
            let plan = VectorPlan { count: v.count, exhaustive: v.exhaustive, seed: v.seed, shard: v.shard };
            if v.arch == ArchChoice::Iterative {
                super::generate::resolve_for(Arch::Iterative, v.resolve)?;
                CordicRtl::new(core.clone(), Arch::Iterative, String::new()).with_pipelining(v.pipe.pipelining()).check()?;
            }
            let jobs = v
                .arch
                .archs()
                .into_iter()
                .map(|arch| {
                    let resolve = if arch == Arch::Pipelined { v.resolve.unwrap_or_default() } else { Resolve::default() };
                    // --arch both: the front-end stages and the stages per iteration apply to
                    // the pipelined core, the ROM read register to both.
                    let pipe = if arch == Arch::Pipelined { v.pipe.pipelining() } else { Pipelining { rom_register: v.pipe.rom_register, ..Pipelining::default() } };
                    let name = CordicRtl::default_name(&core, arch, None) + resolve.name_suffix() + &pipe.suffix() + v.clock_gating.name_suffix();
                    (Job::Cordic(CordicRtl::new(core.clone(), arch, name).with_gating(v.clock_gating).with_resolve(resolve).with_pipelining(pipe), plan), true)
                })
                .collect();
            run_all(jobs, &opts, a.jobs, &a.build.join("verify-report.json"))
        }
        (Some(VerifyWhat::Cordic2dCascade(v)), false) => {
            let core = v.cfg.core()?;
            let name = crate::cascade_rtl::CascadeRtl::default_name(&core, v.cfg.plain_preset());
            let plan = VectorPlan { count: v.count, exhaustive: v.exhaustive, seed: v.seed, shard: v.shard };
            run_all(vec![(Job::Cascade(crate::cascade_rtl::CascadeRtl { core, name }, plan), true)], &opts, a.jobs, &a.build.join("verify-report.json"))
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
