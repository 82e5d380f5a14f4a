//! The command line: argument definitions and dispatch to one small module per subcommand.

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use args::CordicArgs;

pub mod args;
mod cordic_error;
mod eval;
mod fusesoc;
mod generate;
mod info;
pub mod interp;
pub mod json;
mod plot;
pub use plot::{SHEET_LABEL_PX, SHEET_SCALE_PX};
pub mod calibrate;
mod hvp;
pub mod reference;
mod render;
pub mod report;
mod table;
pub mod texture;
mod vectors;
pub mod verify;

/// agr: power-aware graphics hardware (Euh, Chittamuru, Burleson 2004), generated and proven.
#[derive(Parser, Debug)]
#[command(name = "agr", version, about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

impl Cli {
    /// The command line of every subcommand, where a value may be a negative number (so that
    /// `--clock-mhz -5` is refused for what it is, not as an unknown flag `-5`).
    pub fn checked_command() -> clap::Command {
        fn negatives(cmd: clap::Command) -> clap::Command {
            let subs: Vec<String> = cmd.get_subcommands().map(|s| s.get_name().to_string()).collect();
            subs.iter().fold(cmd.allow_negative_numbers(true), |c, n| c.mut_subcommand(n, negatives))
        }
        negatives(<Cli as clap::CommandFactory>::command())
    }

    /// Parse `args` as agr does ([`Cli::checked_command`]).
    pub fn parse_args<I, T>(args: I) -> Result<Cli, clap::Error>
    where
        I: IntoIterator<Item = T>,
        T: Into<std::ffi::OsString> + Clone,
    {
        let m = Cli::checked_command().try_get_matches_from(args)?;
        <Cli as clap::FromArgMatches>::from_arg_matches(&m)
    }
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Evaluate a golden model on JSON lines from stdin.
    Eval {
        #[command(subcommand)]
        what: EvalWhat,
    },
    /// Facts about a CORDIC configuration.
    Cordic {
        #[command(subcommand)]
        what: CordicCmd,
    },
    /// Write Verilog packages.
    Generate {
        #[command(subcommand)]
        what: GenerateWhat,
    },
    /// Write golden-vector files.
    Vectors {
        #[command(subcommand)]
        what: VectorsWhat,
    },
    /// Generate, simulate on Verilator and Icarus against golden vectors, lint and synthesize.
    Verify(verify::VerifyArgs),
    /// The perception model: contrast sensitivity and the controller's decisions.
    Hvp {
        #[command(subcommand)]
        what: hvp::HvpCmd,
    },
    /// Render a scene (TOML) through the golden renderer: PNG frames and report.json.
    Render(render::Render),
    /// Print the command reference of every command and flag in Markdown (docs/reference/cli.md).
    #[command(hide = true)]
    HelpMarkdown,
    /// Reports computed from the golden models.
    Report {
        #[command(subcommand)]
        what: ReportWhat,
    },
}

#[derive(Subcommand, Debug)]
pub enum ReportWhat {
    /// The angle between the vertex normals of a mesh's edges, and how far interpolated
    /// normals stray from spherical interpolation (the paper's Fig. 14).
    Interp(interp::ReportInterp),
    /// MAC reduction statistics of the texture filter (the paper's Figs. 19-22): MACs removed
    /// against the weight threshold k and the merged MSBs N, and the error they cost.
    Texture(texture::ReportTexture),
    /// ROM sizing against the ROM depth R: entries, bits in the paper's and our layouts, the
    /// additions and shifts left, beside the paper's Table 2, and the ROM's synthesized cost.
    Rom(report::rom::ReportRom),
    /// The analytic Phong / Gouraud shading power ratio against triangle size (Eq. 6-9, Fig. 5).
    ShadingPower(report::shading::ReportShadingPower),
    /// An adaptive run of a scene summarized like the paper's Tables 1 and 4.
    Savings(report::savings::ReportSavings),
    /// What accuracy costs: error, cycles, golden-model time, area and teapot PSNR against
    /// iterations (or guard bits, adder, ROM depth, runtime iterations).
    Accuracy(report::accuracy::ReportAccuracy),
    /// The 3D CORDIC beside the conventional 2D-CORDIC cascade of its width: error, ECP5 area
    /// and Fmax, latency (cycles, ns), throughput and gate-level energy per vector per mode.
    Compare(report::compare::ReportCompare),
    /// Measure packages on the tools (iCE40 and ECP5 resources and Fmax, the gate-level
    /// energy per mode of the rotation cores) and write the figures, with the tool versions,
    /// into each package's datasheet.md.
    Datasheet(report::datasheet::ReportDatasheet),
    /// Yosys (and nextpnr-ice40 when installed) results of every package in hdl_out/.
    Synth(report::synth::ReportSynth),
    /// Gate-level energy per vector of CORDIC packages in each runtime mode (Yosys onto a
    /// Liberty library, the package's testbench on the netlist, switching activity), beside
    /// the paper's Table 3.
    Power(report::power::ReportPower),
    /// Each package's timing constraints (its SDC) checked by OpenSTA on the package mapped
    /// onto a Liberty library: per clock the worst setup slack and its path, and what the
    /// constraints leave unclocked or unconstrained.
    Timing(report::timing::ReportTiming),
    /// Measure the unit energies of the adaptive renderer's energy model (the paper's
    /// pipelined CORDIC per iterations, the paper's texture units per mode and reduction)
    /// with the power flow, and write them as data (generator/data/unit_energy.json).
    UnitEnergy(report::unit_energy::ReportUnitEnergy),
}

#[derive(Subcommand, Debug)]
pub enum EvalWhat {
    /// The 3D CORDIC: {"theta": rad, "phi": rad[, "iters": n]} per line in (port words with
    /// --raw, or as "theta_raw", "phi_raw"), {"x", "y", "z", "raw", "theta_raw", "phi_raw", "iters"[, "err"]} out ("err": the core has range handling and phi was beyond +-pi/2).
    Cordic(eval::EvalCordic),
    /// The 2D-CORDIC cascade: {"theta": rad, "phi": rad[, "iters": n]} per line in (port words
    /// with --raw, or as "theta_raw", "phi_raw"), {"x", "y", "z", "raw", "theta_raw", "phi_raw", "iters"[, "err"]} out.
    Cordic2dCascade(eval::EvalCascade),
    /// The vector interpolator: {"a": [x, y, z], "b": [x, y, z], "steps": n} per line in (with
    /// --raw the span's port words {"theta0", "phi0", "dtheta", "dphi", "steps"}); the span's
    /// port words, "iters" and its n vectors (float, raw, deviation from slerp) out.
    Interp(interp::EvalInterp),
    /// The texture sampler: {"s", "t", "lod"} (or "ds_dx", "dt_dx", "ds_dy", "dt_dy") per line
    /// in, {"rgba": [r, g, b, a], "exact": ..., "levels": ..., "footprint": the filter unit's raw inputs} out.
    Sampler(texture::EvalSampler),
}

#[derive(Subcommand, Debug)]
pub enum CordicCmd {
    /// Derived parameters, ROM size in both layouts, error bound, operation counts.
    Info {
        #[command(flatten)]
        cfg: CordicArgs,
        #[command(flatten)]
        format: table::FormatArg,
    },
    /// Measured error against the f64 reference per runtime mode, beside the bound (every
    /// input when there are at most 2^24 angle pairs, else hard cases + seeded samples).
    Error {
        #[command(flatten)]
        cfg: CordicArgs,
        /// Random samples when the input space is too large for an exhaustive sweep.
        #[arg(long, default_value_t = 1_000_000)]
        samples: u64,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Every iters in R..=N, not only the configured modes.
        #[arg(long)]
        all_iters: bool,
        #[command(flatten)]
        format: table::FormatArg,
    },
}

#[derive(Subcommand, Debug)]
pub enum GenerateWhat {
    /// One CORDIC package.
    Cordic(generate::GenerateCordic),
    /// One 2D-CORDIC cascade package: the conventional 3D rotation by two 2D rotation
    /// CORDICs in series (pipelined), the baseline to compare the 3D CORDIC with.
    Cordic2dCascade(generate::GenerateCascade),
    /// One vector-interpolator package (DDA + pipelined CORDIC).
    Vinterp(generate::GenerateVinterp),
    /// One dual-bilinear texture filter package.
    Texture(generate::GenerateTexture),
    /// Run as a FuseSoC generator: read FuseSoC's generator input (GAPI 1.0; its parameters
    /// are this command's flags, `core: cordic|cordic2d-cascade|vinterp|texture` choosing the
    /// subcommand) and write the package into `package/` of the current folder with a
    /// generated core's .core (see fusesoc/agr.core).
    Fusesoc {
        /// The generator input file FuseSoC passes.
        input: std::path::PathBuf,
    },
    /// The preset packages (what hdl_out/ holds).
    All {
        /// Output folder.
        #[arg(long, default_value = "hdl_out")]
        out: std::path::PathBuf,
        /// Also synthesize each package with Yosys and record the result as `synth.json` in
        /// it (work files under build/generate-synth/).
        #[arg(long)]
        synth: bool,
        /// Replace a package folder under `out` whatever it holds (by default only a package
        /// agr wrote, or an empty folder, is replaced).
        #[arg(long)]
        force: bool,
    },
}

#[derive(Subcommand, Debug)]
pub enum VectorsWhat {
    /// CORDIC golden vectors: the hard cases plus seeded random ones, or every input.
    Cordic(vectors::VectorsCordic),
    /// 2D-CORDIC cascade golden vectors (no iters field).
    Cordic2dCascade(vectors::VectorsCascade),
}

/// Parse and run; errors go to stderr with a non-zero exit.
pub fn run() -> ExitCode {
    let cli = Cli::parse_args(std::env::args_os()).unwrap_or_else(|e| e.exit());
    // `println!` panics when standard output cannot be written (a full disk, a closed file):
    // that is an error of the run, reported like any other, not a crash with a backtrace.
    const STDOUT_FAILED: &str = "failed printing to stdout";
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let msg = info.payload().downcast_ref::<String>().map(String::as_str).or_else(|| info.payload().downcast_ref::<&str>().copied()).unwrap_or("");
        if !msg.starts_with(STDOUT_FAILED) {
            default_hook(info);
        }
    }));
    let r = match std::panic::catch_unwind(move || dispatch(cli.command)) {
        Ok(r) => r,
        Err(p) => {
            let msg = p.downcast_ref::<String>().cloned().or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string())).unwrap_or_default();
            if let Some(why) = msg.strip_prefix(STDOUT_FAILED) {
                Err(anyhow::anyhow!("writing standard output{why}"))
            } else {
                std::panic::resume_unwind(p)
            }
        }
    };
    match r {
        Ok(code) => code,
        Err(e) => {
            eprintln!("agr: error: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn dispatch(command: Command) -> anyhow::Result<ExitCode> {
    match command {
        Command::Eval { what: EvalWhat::Cordic(a) } => eval::cordic(&a),
        Command::Eval { what: EvalWhat::Cordic2dCascade(a) } => eval::cascade(&a),
        Command::Eval { what: EvalWhat::Interp(a) } => interp::eval(&a),
        Command::Report { what: ReportWhat::Interp(r) } => interp::report(&r),
        Command::Report { what: ReportWhat::Texture(r) } => texture::report(&r),
        Command::Report { what: ReportWhat::Rom(r) } => report::rom::report(&r),
        Command::Report { what: ReportWhat::ShadingPower(r) } => report::shading::report(&r),
        Command::Report { what: ReportWhat::Accuracy(r) } => report::accuracy::report(&r),
        Command::Report { what: ReportWhat::Synth(r) } => report::synth::report(&r),
        Command::Report { what: ReportWhat::Compare(r) } => report::compare::report(&r),
        Command::Report { what: ReportWhat::Datasheet(r) } => report::datasheet::report(&r),
        Command::Report { what: ReportWhat::Power(r) } => report::power::report(&r),
        Command::Report { what: ReportWhat::Timing(r) } => report::timing::report(&r),
        Command::Report { what: ReportWhat::UnitEnergy(r) } => report::unit_energy::report(&r),
        Command::Eval { what: EvalWhat::Sampler(a) } => texture::eval_sampler(&a),
        Command::Generate { what: GenerateWhat::Texture(g) } => measured(generate::texture(&g), &g.package),
        Command::Cordic { what: CordicCmd::Info { cfg, format } } => info::cordic(&cfg, format.get()),
        Command::Cordic { what: CordicCmd::Error { cfg, samples, seed, all_iters, format } } => cordic_error::cordic(&cfg, samples, seed, all_iters, format.get()),
        Command::Generate { what: GenerateWhat::Cordic(g) } => measured(generate::cordic(&g), &g.package),
        Command::Generate { what: GenerateWhat::Cordic2dCascade(g) } => measured(generate::cascade(&g), &g.package),
        Command::Vectors { what: VectorsWhat::Cordic2dCascade(v) } => vectors::cascade(&v),
        Command::Generate { what: GenerateWhat::All { out, synth, force } } => generate::all(&out, synth, force),
        Command::Generate { what: GenerateWhat::Vinterp(g) } => measured(generate::vinterp(&g), &g.package),
        Command::Generate { what: GenerateWhat::Fusesoc { input } } => {
            let (args, vlnv) = fusesoc::generate_args(&input)?;
            let cli = Cli::parse_args(&args).map_err(|e| anyhow::anyhow!("{} (for {vlnv}): {}", input.display(), e.render().to_string().lines().next().unwrap_or_default()))?;
            anyhow::ensure!(matches!(cli.command, Command::Generate { .. }), "{}: not a generate command", input.display());
            eprintln!("agr: FuseSoC generator for {vlnv}: {}", args[1..].join(" "));
            dispatch(cli.command)
        }
        Command::Vectors { what: VectorsWhat::Cordic(v) } => vectors::cordic(&v),
        Command::Verify(v) => verify::run(&v),
        Command::Render(r) => render::run(&r),
        Command::HelpMarkdown => {
            print!("{}", reference::markdown(&Cli::checked_command()));
            Ok(ExitCode::SUCCESS)
        }
        Command::Hvp { what } => hvp::run(&what),
        Command::Report { what: ReportWhat::Savings(r) } => report::savings::savings(&r),
    }
}

/// A package `agr generate` wrote, then measured on the tools with `--measure`.
fn measured(written: anyhow::Result<ExitCode>, package: &generate::PackageArgs) -> anyhow::Result<ExitCode> {
    let code = written?;
    if package.measure {
        return report::datasheet::measure_defaults(&package.out);
    }
    Ok(code)
}
