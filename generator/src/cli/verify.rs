//! `agr verify`: generate a package, write golden vectors, lint it with Verilator, synthesize
//! it with Yosys, build and run its self-checking testbench on Verilator and Icarus, and report
//! vectors checked, mismatches and vectors per second. `--all` runs the full matrix. The flags
//! are parsed here; the work is `crate::measure::verify`'s.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Result;
use clap::{Args, Subcommand, ValueEnum};
use testbench::sim::Simulator;

use super::args::CordicArgs;
use crate::rtl::cordic::{CordicRtl, Gating, Pipelining, Resolve};
use crate::rtl::emit::Arch;
use crate::rtl::texture::TextureRtl;
use crate::measure::verify::{Shard, VerifyReport};
use crate::measure::verify::{full_matrix, run_jobs, Job, VectorPlan, VerifyOptions};
use crate::rtl::vinterp::VinterpRtl;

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
    #[arg(long, value_enum, default_value = "both", global = true, help_heading = "Run options")]
    pub sim: SimChoice,
    /// Build folder (packages, vectors, simulator builds; reused between runs).
    #[arg(long, default_value = "build", global = true, help_heading = "Run options")]
    pub build: PathBuf,
    /// Skip the Yosys synthesis.
    #[arg(long, global = true, help_heading = "Run options")]
    pub no_synth: bool,
    /// Skip the Verilator lint.
    #[arg(long, global = true, help_heading = "Run options")]
    pub no_lint: bool,
    /// No clock-enable stalls or input bubbles in the testbench (for speed figures).
    #[arg(long, global = true, help_heading = "Run options")]
    pub nostall: bool,
    /// Icarus (an event-driven simulator, about a thousand times slower than Verilator here)
    /// checks at most this many vectors: the hard cases come first, then the random ones in
    /// order. 0 = all.
    #[arg(long, default_value_t = 20_000, global = true, help_heading = "Run options")]
    pub icarus_max: u64,
    /// With --all: also synthesize every grid package (Yosys takes from seconds to about ten
    /// minutes per package here, so by default --all synthesizes the presets only).
    #[arg(long)]
    pub synth_all: bool,
    /// Packages verified at the same time.
    #[arg(long, default_value_t = 2, global = true, help_heading = "Run options")]
    pub jobs: usize,
    /// With --all: run shard K of M of the matrix (K/M). The shards together run every
    /// package once; each writes its own report (build/verify-all-K-of-M.json unless
    /// --report), which `agr verify merge` combines.
    #[arg(long, value_parser = super::args::parse_shard, requires = "all")]
    pub shard: Option<(u64, u64)>,
    /// With --shard: split the matrix by the package times of this earlier report (a merged
    /// one, say) so that the shards take about the same time; without it the packages are
    /// dealt round-robin. Every shard must be given the same file.
    #[arg(long, requires = "shard")]
    pub balance: Option<PathBuf>,
    /// With --all: print the packages the run (or the shard) would verify, in the order it
    /// would start them, and stop.
    #[arg(long, requires = "all")]
    pub list: bool,
    /// Where the JSON report goes (default build/verify-all.json for --all,
    /// build/verify-report.json for one core).
    #[arg(long, global = true, help_heading = "Run options")]
    pub report: Option<PathBuf>,
    /// Also write the results as JUnit XML (one testcase per package and simulator, plus
    /// lint and yosys), for GitHub, GitLab or Jenkins.
    #[arg(long, global = true, help_heading = "Run options")]
    pub junit: Option<PathBuf>,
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
    /// Combine the reports of the shards of one `agr verify --all --shard K/M` run into one
    /// (every shard exactly once), print its summary and exit 1 when a package failed.
    Merge(VerifyMerge),
}

#[derive(Args, Debug)]
pub struct VerifyMerge {
    /// The shards' JSON reports.
    #[arg(required = true)]
    pub reports: Vec<PathBuf>,
    /// Write the merged JSON report here.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(Args, Debug)]
pub struct VerifyTexture {
    #[command(flatten)]
    pub unit: super::texture::TextureArgs,
    /// Beats after the hard ones.
    #[arg(long, help_heading = "Vectors", default_value_t = 20_000)]
    pub beats: u64,
    /// The texture the beats sample (default: astronaut.png of agr's data folder).
    #[arg(long, help_heading = "Vectors")]
    pub texture: Option<PathBuf>,
    /// Seed of the random beats or spans.
    #[arg(long, default_value_t = 1, help_heading = "Vectors")]
    pub seed: u64,
    /// Run shard K of M of the beats (K/M).
    #[arg(long, help_heading = "Vectors", value_parser = super::args::parse_shard)]
    pub shard: Option<(u64, u64)>,
    /// Bits of the pixel tags.
    #[arg(long, help_heading = "Configuration", default_value_t = crate::rtl::texture::DEFAULT_TAG_BITS)]
    pub tag_bits: u32,
    /// clk_core cycles the DVS controller waits after raising the supply.
    #[arg(long, help_heading = "Configuration", default_value_t = crate::rtl::texture::DEFAULT_SETTLE_CYCLES)]
    pub settle_cycles: u32,
    /// Clock gating (see `agr generate texture --help`).
    #[arg(value_parser = super::args::named::<Gating>(), long, default_value = "none", help_heading = "Configuration")]
    pub clock_gating: Gating,
    /// Pipeline: compact | deep (see `agr generate texture --help`).
    #[arg(value_parser = super::args::named::<crate::rtl::texture::TexturePipeline>(), long, default_value = "compact", help_heading = "Configuration")]
    pub pipeline: crate::rtl::texture::TexturePipeline,
    /// Ports: ce | axis (see `agr generate texture --help`).
    #[arg(value_parser = super::args::named::<crate::rtl::interface::Interface>(), long, default_value = "ce", help_heading = "Configuration")]
    pub interface: crate::rtl::interface::Interface,
}

/// The texture the texture-filter vectors sample when none is given.
pub const DEFAULT_VECTOR_TEXTURE: &str = "astronaut.png";

#[derive(Args, Debug)]
pub struct VerifyVinterp {
    #[command(flatten)]
    pub interp: super::interp::InterpArgs,
    /// The CORDIC behind the DDA.
    #[arg(long, value_enum, default_value = "both", help_heading = "Configuration")]
    pub arch: ArchChoice,
    /// Ports: ce | axis (see `agr generate vinterp --help`).
    #[arg(value_parser = super::args::named::<crate::rtl::interface::Interface>(), long, default_value = "ce", help_heading = "Configuration")]
    pub interface: crate::rtl::interface::Interface,
    #[command(flatten)]
    pub target: super::args::TargetArg,
    /// Random spans after the hard ones.
    #[arg(long, help_heading = "Vectors", default_value_t = 2000)]
    pub spans: u64,
    /// Seed of the random beats or spans.
    #[arg(long, default_value_t = 1, help_heading = "Vectors")]
    pub seed: u64,
    /// Run shard K of M of the spans (K/M).
    #[arg(long, help_heading = "Vectors", value_parser = super::args::parse_shard)]
    pub shard: Option<(u64, u64)>,
}

#[derive(Args, Debug)]
pub struct VerifyCordic {
    #[command(flatten)]
    pub cfg: CordicArgs,
    /// Architecture(s).
    #[arg(long, value_enum, default_value = "both", help_heading = "Configuration")]
    pub arch: ArchChoice,
    /// Clock gating (see `agr generate cordic --help`).
    #[arg(value_parser = super::args::named::<Gating>(), long, default_value = "none", help_heading = "Configuration")]
    pub clock_gating: Gating,
    /// Where the pipelined core resolves a vector that stops early (see `agr
    /// generate cordic --help`).
    #[arg(value_parser = super::args::named::<Resolve>(), long, help_heading = "Configuration")]
    pub resolve: Option<Resolve>,
    #[command(flatten)]
    pub pipe: super::args::PipelineArgs,
    /// Ports: ce | axis (see `agr generate cordic --help`).
    #[arg(value_parser = super::args::named::<crate::rtl::interface::Interface>(), long, default_value = "ce", help_heading = "Configuration")]
    pub interface: crate::rtl::interface::Interface,
    #[command(flatten)]
    pub axis: super::args::AxisArgs,
    #[command(flatten)]
    pub vectors: super::args::VectorArgs,
}

#[derive(Args, Debug)]
pub struct VerifyCascade {
    #[command(flatten)]
    pub cfg: super::args::CascadeArgs,
    /// Ports: ce | axis (see `agr generate cordic --help`).
    #[arg(value_parser = super::args::named::<crate::rtl::interface::Interface>(), long, default_value = "ce", help_heading = "Configuration")]
    pub interface: crate::rtl::interface::Interface,
    #[command(flatten)]
    pub axis: super::args::AxisArgs,
    #[command(flatten)]
    pub vectors: super::args::VectorArgs,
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

/// Print a report's summary, write it (JSON to `json`, JUnit XML to `junit`) and say how it
/// went: exit 1 when a package failed.
fn finish(r: &VerifyReport, json: Option<&Path>, junit: Option<&Path>) -> Result<ExitCode> {
    // A report file already there (an earlier run's, or that of a run into the same build
    // folder that finished while this one waited or ran) is replaced, and the summary says so.
    let replaced: Vec<bool> = [json, junit].into_iter().flatten().map(|p| p.as_os_str() != "-" && p.exists()).collect();
    if let Some(p) = json {
        testbench::files::write_atomic(p, serde_json::to_string_pretty(r)?.as_bytes())?;
    }
    if let Some(p) = junit {
        testbench::files::write_atomic(p, crate::measure::verify::junit_xml(r).as_bytes())?;
    }
    // A report on standard output (`-`) keeps it to itself: the summary goes to standard error.
    let piped = [json, junit].into_iter().flatten().any(|p| p.as_os_str() == "-");
    let say = |s: String| if piped { eprintln!("{s}") } else { println!("{s}") };
    let s = r.summary();
    let shard = r.shard.map(|s| format!(" (shard {}/{} of a {}-package matrix)", s.index, s.count, r.matrix.len())).unwrap_or_default();
    let written: Vec<String> = [json, junit]
        .into_iter()
        .flatten()
        .zip(&replaced)
        .map(|(p, &old)| if p.as_os_str() == "-" { "standard output".into() } else if old { format!("{} (replacing the report that was there)", p.display()) } else { p.display().to_string() })
        .collect();
    say(format!(
        "{} package{}{shard}, {} vectors checked over all simulators, {} mismatches, {} failed{}",
        s.packages,
        if s.packages == 1 { "" } else { "s" },
        s.vectors,
        s.mismatches,
        s.failed,
        if written.is_empty() { String::new() } else { format!("; report in {}", written.join(" and ")) }
    ));
    if s.packages > 1 && !s.slowest.is_empty() {
        let list: Vec<String> = s.slowest.iter().map(|(n, t)| format!("{n} {t:.1} s")).collect();
        say(format!("slowest: {}", list.join(", ")));
    }
    Ok(if s.failed == 0 { ExitCode::SUCCESS } else { ExitCode::from(1) })
}

/// Run `jobs` (the whole matrix, or `shard` of `matrix`) and print what they found.
fn run_all(jobs: Vec<(Job, bool)>, a: &VerifyArgs, matrix: Vec<String>, shard: Option<Shard>, default_report: PathBuf) -> Result<ExitCode> {
    let json = a.report.as_deref().unwrap_or(&default_report);
    let piped = [Some(json), a.junit.as_deref()].into_iter().flatten().any(|p| p.as_os_str() == "-");
    anyhow::ensure!(!(json.as_os_str() == "-" && a.junit.as_deref().is_some_and(|p| p.as_os_str() == "-")), "invalid parameters `report` and `junit`: only one of them can be standard output (-)");
    let r = run_jobs(jobs, &options(a), a.jobs, matrix, shard, &|l| if piped { eprintln!("{l}") } else { println!("{l}") })?;
    finish(&r, Some(json), a.junit.as_deref())
}

/// Every job's name, in order.
fn names(jobs: &[(Job, bool)]) -> Vec<String> {
    jobs.iter().map(|(j, _)| j.name().to_string()).collect()
}

pub fn run(a: &VerifyArgs) -> Result<ExitCode> {
    let one = |jobs: Vec<(Job, bool)>| {
        let matrix = names(&jobs);
        run_all(jobs, a, matrix, None, a.build.join("verify-report.json"))
    };
    match (&a.what, a.all) {
        (None, true) => {
            // The texture is read when its jobs run: listing them needs no data folder.
            let tex = match super::texture::data_file(DEFAULT_VECTOR_TEXTURE, None) {
                Err(_) if a.list => PathBuf::from(DEFAULT_VECTOR_TEXTURE),
                t => t?,
            };
            let mut jobs = full_matrix(&tex)?;
            if a.synth_all {
                for j in &mut jobs {
                    j.1 = true;
                }
            }
            let matrix = names(&jobs);
            let shard = a.shard.map(|(index, count)| Shard { index, count });
            if let Some(s) = shard {
                let times = match &a.balance {
                    Some(p) => {
                        let t = VerifyReport::read(p)?.times();
                        anyhow::ensure!(!t.is_empty(), "{}: the report holds no package times to balance the shards by", p.display());
                        Some(t)
                    }
                    None => None,
                };
                let keep = crate::measure::verify::select_shard(&matrix, s, times.as_ref());
                jobs = keep.into_iter().map(|i| jobs[i].clone()).collect();
            }
            let report = match shard {
                Some(s) => a.build.join(format!("verify-all-{}-of-{}.json", s.index, s.count)),
                None => a.build.join("verify-all.json"),
            };
            // Longest first, by the times of the last run's report (whose place this takes).
            crate::measure::verify::longest_first(&mut jobs, &crate::measure::verify::previous_times(a.report.as_deref().unwrap_or(&report)));
            if a.list {
                names(&jobs).iter().for_each(|n| println!("{n}"));
                return Ok(ExitCode::SUCCESS);
            }
            run_all(jobs, a, matrix, shard, report)
        }
        (Some(VerifyWhat::Merge(m)), false) => {
            let reports = m.reports.iter().map(|p| Ok((p.clone(), VerifyReport::read(p)?))).collect::<Result<Vec<_>>>()?;
            let merged = crate::measure::verify::merge(&reports)?;
            finish(&merged, m.out.as_deref(), a.junit.as_deref())
        }
        (Some(VerifyWhat::Cordic(v)), false) => {
            let core = v.cfg.core()?;
            let plan = v.vectors.plan();
            if v.arch == ArchChoice::Iterative {
                super::generate::resolve_for(Arch::Iterative, v.resolve)?;
                CordicRtl::new(core.clone(), Arch::Iterative, String::new()).with_pipelining(v.pipe.pipelining()).check()?;
            }
            let axis = v.axis.options(v.interface)?;
            let jobs = v
                .arch
                .archs()
                .into_iter()
                .map(|arch| {
                    let resolve = if arch == Arch::Pipelined { v.resolve.unwrap_or_default() } else { Resolve::default() };
                    // --arch both: the stages per iteration and the control copies apply to
                    // the pipelined core, the front stages, the ROM read register and the target to both.
                    let all = v.pipe.pipelining();
                    let pipe = if arch == Arch::Pipelined { all } else { Pipelining { front_steps: all.front_steps, rom_register: all.rom_register, target: all.target, ..Pipelining::default() } };
                    let name = CordicRtl::default_name(&core, arch, None) + resolve.name_suffix() + &pipe.suffix() + v.clock_gating.name_suffix() + v.interface.name_suffix() + &axis.name_suffix();
                    let rtl = CordicRtl::new(core.clone(), arch, name).with_gating(v.clock_gating).with_resolve(resolve).with_pipelining(pipe).with_interface(v.interface).with_axis(axis);
                    rtl.check()?;
                    Ok((Job::Cordic(rtl, plan), true))
                })
                .collect::<Result<Vec<_>>>()?;
            one(jobs)
        }
        (Some(VerifyWhat::Cordic2dCascade(v)), false) => {
            let core = v.cfg.core()?;
            let name = crate::rtl::cascade::CascadeRtl::default_name(&core, v.cfg.plain_preset());
            let plan = v.vectors.plan();
            let axis = v.axis.options(v.interface)?;
            one(vec![(Job::Cascade(crate::rtl::cascade::CascadeRtl { core, name: name + v.interface.name_suffix() + &axis.name_suffix(), interface: v.interface, axis }, plan), true)])
        }
        (Some(VerifyWhat::Vinterp(v)), false) => {
            let (interp, _) = v.interp.interp()?;
            let preset = v.interp.cordic.rot.preset.filter(|_| super::generate::is_plain_preset(&v.interp.cordic));
            let plan = VectorPlan { count: v.spans, exhaustive: false, seed: v.seed, shard: v.shard };
            let jobs = v
                .arch
                .archs()
                .into_iter()
                .map(|arch| {
                    let name = VinterpRtl::default_name(&interp, arch, preset) + v.target.target.name_suffix() + v.interface.name_suffix();
                    let rtl = VinterpRtl { interp: interp.clone(), arch, name, interface: v.interface, target: v.target.target };
                    rtl.cordic().check()?;
                    Ok((Job::Vinterp(rtl, plan), true))
                })
                .collect::<Result<Vec<_>>>()?;
            one(jobs)
        }
        (Some(VerifyWhat::Texture(v)), false) => {
            let unit = v.unit.unit()?;
            let name = TextureRtl::default_name(unit.config(), v.unit.plain_preset());
            let name = name + v.pipeline.name_suffix() + v.clock_gating.name_suffix() + v.interface.name_suffix();
            let rtl = TextureRtl { unit, name, tag_bits: v.tag_bits, settle_cycles: v.settle_cycles, gating: v.clock_gating, interface: v.interface, pipeline: v.pipeline };
            rtl.validate()?;
            let tex = match &v.texture {
                Some(p) => p.clone(),
                None => super::texture::data_file(DEFAULT_VECTOR_TEXTURE, Some("texture"))?,
            };
            let plan = VectorPlan { count: v.beats, exhaustive: false, seed: v.seed, shard: v.shard };
            one(vec![(Job::Texture(rtl, plan, tex), true)])
        }
        (Some(_), true) => anyhow::bail!("give either --all or a core to verify, not both"),
        (None, false) => anyhow::bail!("give a core to verify (agr verify cordic ...) or --all"),
    }
}
