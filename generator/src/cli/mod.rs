//! The command line: argument definitions and dispatch to one small module per subcommand.

use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use golden::cordic::{AdderStyle, CordicParams, Preset, Rounding, ShiftRounding};

mod error;
mod eval;
mod fusesoc;
mod generate;
mod info;
pub mod interp;
mod plot;
pub use plot::{SHEET_LABEL_PX, SHEET_SCALE_PX};
pub mod calibrate;
mod hvp;
pub mod reference;
mod render;
mod report_accuracy;
mod report_compare;
mod report_power;
mod report_shading;
mod report_unit_energy;
mod report_rom;
pub mod report_synth;
mod report_timing;
mod table;
pub mod texture;
mod vectors;
pub mod verify;

/// The value parser of a flag whose values are a [`golden::StrEnum`]: `--help` lists the
/// names (from the type, the one place they are written) and a wrong value is refused with
/// them.
pub fn named<T: golden::StrEnum>() -> impl clap::builder::TypedValueParser<Value = T> {
    use clap::builder::TypedValueParser;
    // The names are the type's own, so every one of them parses.
    clap::builder::PossibleValuesParser::new(T::NAMES).map(|s| s.parse::<T>().unwrap_or_else(|_| unreachable!("`{s}` is one of the type's names")))
}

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
    Rom(report_rom::ReportRom),
    /// The analytic Phong / Gouraud shading power ratio against triangle size (Eq. 6-9, Fig. 5).
    ShadingPower(report_shading::ReportShadingPower),
    /// An adaptive run of a scene summarized like the paper's Tables 1 and 4.
    Savings(hvp::ReportSavings),
    /// What accuracy costs: error, cycles, golden-model time, area and teapot PSNR against
    /// iterations (or guard bits, adder, ROM depth, runtime iterations).
    Accuracy(report_accuracy::ReportAccuracy),
    /// The 3D CORDIC beside the conventional 2D-CORDIC cascade of its width: error, ECP5 area
    /// and Fmax, latency (cycles, ns), throughput and gate-level energy per vector per mode.
    Compare(report_compare::ReportCompare),
    /// Yosys (and nextpnr-ice40 when installed) results of every package in hdl_out/.
    Synth(report_synth::ReportSynth),
    /// Gate-level energy per vector of CORDIC packages in each runtime mode (Yosys onto a
    /// Liberty library, the package's testbench on the netlist, switching activity), beside
    /// the paper's Table 3.
    Power(report_power::ReportPower),
    /// Each package's timing constraints (its SDC) checked by OpenSTA on the package mapped
    /// onto a Liberty library: per clock the worst setup slack and its path, and what the
    /// constraints leave unclocked or unconstrained.
    Timing(report_timing::ReportTiming),
    /// Measure the unit energies of the adaptive renderer's energy model (the paper's
    /// pipelined CORDIC per iterations, the paper's texture units per mode and reduction)
    /// with the power flow, and write them as data (generator/data/unit_energy.json).
    UnitEnergy(report_unit_energy::ReportUnitEnergy),
}

#[derive(Subcommand, Debug)]
pub enum EvalWhat {
    /// The 3D CORDIC: {"theta": rad, "phi": rad[, "iters": n]} per line in, {"x", "y", "z", "raw"} out.
    Cordic(CordicArgs),
    /// The 2D-CORDIC cascade: {"theta": rad, "phi": rad} per line in, {"x", "y", "z", "raw"} out.
    Cordic2dCascade(CascadeArgs),
    /// The vector interpolator: {"a": [x, y, z], "b": [x, y, z], "steps": n} per line in; the
    /// span and its n vectors (float, raw, deviation from slerp) out.
    Interp(interp::InterpArgs),
    /// The texture sampler: {"s", "t", "lod"} (or "ds_dx", "dt_dx", "ds_dy", "dt_dy") per line
    /// in, {"rgba": [r, g, b, a], "exact": ..., "levels": ...} out.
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

/// The configuration of a CORDIC core, as flags. Given only --width, the rest is derived for
/// a faithful (<= 1 ulp) result.
/// The pipelined CORDIC's extra pipeline registers (`agr generate cordic`, `agr verify cordic`).
#[derive(Args, Debug, Clone)]
#[command(next_help_heading = "Configuration")]
pub struct PipelineArgs {
    /// Pipelined core: the angle recoding in front of the ROM in pipeline stages of K angle
    /// steps each (one chain of K residual adders per cycle, a registered ROM address;
    /// ceil(R / K) cycles more of latency; default name suffix `_fs<K>`). 0: all R steps in
    /// the ROM's cycle.
    #[arg(long, default_value_t = 0)]
    pub front_steps: u32,
    /// Register the ROM's output (a block RAM's read register, so the ROM maps to block RAM).
    /// Pipelined core: before stage 0, so that the RAM's clock-to-output and stage 1's logic
    /// take a cycle each. Iterative core: the ROM words are read one cycle after `start`.
    /// Either way one cycle more of latency (the iterative core's interval too); default name
    /// suffix `_rr`.
    #[arg(long)]
    pub rom_register: bool,
    /// Pipelined core: pipeline stages per iteration, 1 or 2. With 2 an iteration's shifts and
    /// first adder levels take one cycle and its last adder level the next: one carry chain
    /// per cycle with the tree adder (N - R cycles more of latency; default name suffix `_is2`).
    #[arg(long, default_value_t = 1)]
    pub iteration_stages: u32,
    /// Pipelined core with --resolve output: each stage's control bits and decision signs as
    /// one register per word they steer, so that no control net drives more than one word's
    /// operands (FPGA routing: a few flip-flops more per stage, no cycle more; default name
    /// suffix `_cc`).
    #[arg(long)]
    pub control_copies: bool,
}

impl PipelineArgs {
    pub fn pipelining(&self) -> crate::cordic_rtl::Pipelining {
        crate::cordic_rtl::Pipelining { front_steps: self.front_steps, rom_register: self.rom_register, iteration_stages: self.iteration_stages, control_copies: self.control_copies }
    }
}

#[derive(Args, Debug, Clone, Default)]
#[command(next_help_heading = "Configuration")]
pub struct CordicArgs {
    /// Start from a preset; other flags override its values.
    #[arg(value_parser = named::<Preset>(), long)]
    pub preset: Option<Preset>,
    /// W: output bits (Q1.(W-1)).
    #[arg(long)]
    pub width: Option<u32>,
    /// N: iterations of the full-precision mode.
    #[arg(long)]
    pub iterations: Option<u32>,
    /// G: internal guard bits.
    #[arg(long)]
    pub guard_bits: Option<u32>,
    /// A: input angle bits (full scale pi).
    #[arg(long)]
    pub angle_bits: Option<u32>,
    /// Extra fraction bits of the angle residual path.
    #[arg(long)]
    pub angle_guard_bits: Option<u32>,
    /// R: iterations read from the first-iterations ROM.
    #[arg(long)]
    pub rom_iterations: Option<u32>,
    /// Adder style of the iterations: carry-propagate adders, a 4:2 compressor and one adder, or carry-save throughout.
    #[arg(value_parser = named::<AdderStyle>(), long)]
    pub adder: Option<AdderStyle>,
    /// Result rounding.
    #[arg(value_parser = named::<Rounding>(), long)]
    pub rounding: Option<Rounding>,
    /// Internal shift rounding.
    #[arg(value_parser = named::<ShiftRounding>(), long)]
    pub shift_rounding: Option<ShiftRounding>,
    /// Runtime iteration modes, comma-separated (each in R..=N).
    #[arg(long, value_delimiter = ',')]
    pub modes: Option<Vec<u32>>,
    /// Allow a ROM of more than 2^20 entries.
    #[arg(long)]
    pub force_large_rom: bool,
}

impl CordicArgs {
    pub fn params(&self) -> CordicParams {
        CordicParams {
            preset: self.preset,
            width: self.width,
            iterations: self.iterations,
            guard_bits: self.guard_bits,
            angle_bits: self.angle_bits,
            angle_guard_bits: self.angle_guard_bits,
            rom_iterations: self.rom_iterations,
            adder: self.adder,
            rounding: self.rounding,
            shift_rounding: self.shift_rounding,
            modes: self.modes.clone(),
            force_large_rom: self.force_large_rom,
        }
    }

    /// Resolve and validate; prints what was derived on stderr.
    pub fn core(&self) -> anyhow::Result<golden::cordic::Cordic> {
        let (cfg, derived) = self.params().resolve()?;
        for d in &derived {
            eprintln!("agr: derived {} = {} ({})", d.param, d.value, d.why);
        }
        Ok(golden::cordic::Cordic::new(cfg)?)
    }
}

/// The configuration of a 2D-CORDIC cascade, as flags. Given only --width, the rest is derived
/// for a faithful (<= 1 ulp) result, as for the 3D CORDIC.
#[derive(Args, Debug, Clone, Default)]
#[command(next_help_heading = "Configuration")]
pub struct CascadeArgs {
    /// Start from a preset: `paper` has the 3D paper preset's W, N, G, A and rounding,
    /// `accurate` is faithful at 16 bits; other flags override its values.
    #[arg(value_parser = named::<Preset>(), long)]
    pub preset: Option<Preset>,
    /// W: output bits (Q1.(W-1)).
    #[arg(long)]
    pub width: Option<u32>,
    /// N: iterations of each 2D core.
    #[arg(long)]
    pub iterations: Option<u32>,
    /// G: internal guard bits.
    #[arg(long)]
    pub guard_bits: Option<u32>,
    /// A: input angle bits (full scale pi).
    #[arg(long)]
    pub angle_bits: Option<u32>,
    /// Extra fraction bits of the angle residual path.
    #[arg(long)]
    pub angle_guard_bits: Option<u32>,
    /// Result rounding.
    #[arg(value_parser = named::<Rounding>(), long)]
    pub rounding: Option<Rounding>,
    /// Internal shift rounding.
    #[arg(value_parser = named::<ShiftRounding>(), long)]
    pub shift_rounding: Option<ShiftRounding>,
}

impl CascadeArgs {
    pub fn params(&self) -> golden::cascade::CascadeParams {
        golden::cascade::CascadeParams {
            preset: self.preset,
            width: self.width,
            iterations: self.iterations,
            guard_bits: self.guard_bits,
            angle_bits: self.angle_bits,
            angle_guard_bits: self.angle_guard_bits,
            rounding: self.rounding,
            shift_rounding: self.shift_rounding,
        }
    }

    /// Only --preset given.
    pub fn plain_preset(&self) -> Option<Preset> {
        let p = CascadeArgs { preset: self.preset, ..Default::default() };
        (self.params() == p.params()).then_some(self.preset).flatten()
    }

    /// Resolve and validate; prints what was derived on stderr.
    pub fn core(&self) -> anyhow::Result<golden::cascade::Cascade> {
        let (cfg, derived) = self.params().resolve()?;
        for d in &derived {
            eprintln!("agr: derived {} = {} ({})", d.param, d.value, d.why);
        }
        Ok(golden::cascade::Cascade::new(cfg)?)
    }
}

/// Answer JSON lines from stdin: exactly one output line per input line, in order. Each line
/// is a JSON object read into `T`; `f` turns it into its answer. A bad line (not UTF-8, blank,
/// not JSON, not an object of `T`'s fields, or refused by `f`) gets `{"line": n, "error":
/// "..."}` in its place and the same error on stderr, the lines after it are answered all the
/// same, and the exit code is 1 when any line was bad. A line may end in `\r\n`.
pub fn json_lines<T: serde::de::DeserializeOwned>(f: impl FnMut(T) -> anyhow::Result<serde_json::Value>) -> anyhow::Result<ExitCode> {
    json_lines_from(std::io::stdin().lock(), std::io::stdout().lock(), f)
}

/// Read one input line of [`json_lines`] into `T`. The message says what is wrong in the
/// terms of the input: a field by its name, a position by its column on the line.
pub fn parse_record<T: serde::de::DeserializeOwned>(bytes: &[u8]) -> anyhow::Result<T> {
    let text = std::str::from_utf8(bytes).map_err(|e| anyhow::anyhow!("not valid UTF-8 (byte {} of the line)", e.valid_up_to() + 1))?;
    anyhow::ensure!(!text.trim().is_empty(), "an empty line; expected a JSON object");
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| {
        let hint = if ["NaN", "Infinity"].iter().any(|w| text.contains(w)) { " (JSON numbers are finite: it has no NaN or Infinity)" } else { "" };
        anyhow::anyhow!("not valid JSON at column {}: {}{hint}", e.column(), json_error_text(&e))
    })?;
    anyhow::ensure!(value.is_object(), "expected a JSON object of named fields, got {}", json_kind(&value));
    serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        let inner = json_error_text(e.inner());
        if path == "." {
            anyhow::anyhow!("{inner}")
        } else {
            anyhow::anyhow!("field `{path}`: {inner}")
        }
    })
}

/// serde_json's message without its position (which [`parse_record`] gives as a column).
fn json_error_text(e: &serde_json::Error) -> String {
    let t = e.to_string();
    match t.rfind(" at line ") {
        Some(k) => t[..k].to_string(),
        None => t,
    }
}

/// What kind of JSON value `v` is, for a message.
fn json_kind(v: &serde_json::Value) -> &'static str {
    match v {
        serde_json::Value::Null => "null",
        serde_json::Value::Bool(_) => "a boolean",
        serde_json::Value::Number(_) => "a number",
        serde_json::Value::String(_) => "a string",
        serde_json::Value::Array(_) => "an array",
        serde_json::Value::Object(_) => "an object",
    }
}

/// [`json_lines`] from `input` to `output`.
pub fn json_lines_from<T: serde::de::DeserializeOwned>(
    mut input: impl std::io::BufRead,
    output: impl std::io::Write,
    mut f: impl FnMut(T) -> anyhow::Result<serde_json::Value>,
) -> anyhow::Result<ExitCode> {
    use std::io::Write;
    use anyhow::Context;
    let mut out = std::io::BufWriter::new(output);
    let mut bad = 0usize;
    let mut buf = Vec::new();
    for k in 1usize.. {
        buf.clear();
        if input.read_until(b'\n', &mut buf).context("reading standard input")? == 0 {
            break;
        }
        let line = buf.strip_suffix(b"\n").unwrap_or(&buf);
        let line = line.strip_suffix(b"\r").unwrap_or(line);
        match parse_record::<T>(line).and_then(&mut f) {
            Ok(v) => writeln!(out, "{v}").context("writing standard output")?,
            Err(e) => {
                bad += 1;
                writeln!(out, "{}", serde_json::json!({"line": k, "error": format!("{e:#}")})).context("writing standard output")?;
                out.flush().context("writing standard output")?;
                eprintln!("agr: stdin line {k}: {e:#}");
            }
        }
    }
    out.flush().context("writing standard output")?;
    Ok(if bad == 0 { ExitCode::SUCCESS } else { ExitCode::from(1) })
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
        Command::Report { what: ReportWhat::Rom(r) } => report_rom::report(&r),
        Command::Report { what: ReportWhat::ShadingPower(r) } => report_shading::report(&r),
        Command::Report { what: ReportWhat::Accuracy(r) } => report_accuracy::report(&r),
        Command::Report { what: ReportWhat::Synth(r) } => report_synth::report(&r),
        Command::Report { what: ReportWhat::Compare(r) } => report_compare::report(&r),
        Command::Report { what: ReportWhat::Power(r) } => report_power::report(&r),
        Command::Report { what: ReportWhat::Timing(r) } => report_timing::report(&r),
        Command::Report { what: ReportWhat::UnitEnergy(r) } => report_unit_energy::report(&r),
        Command::Eval { what: EvalWhat::Sampler(a) } => texture::eval_sampler(&a),
        Command::Generate { what: GenerateWhat::Texture(g) } => generate::texture(&g),
        Command::Cordic { what: CordicCmd::Info { cfg, format } } => info::cordic(&cfg, format.get()),
        Command::Cordic { what: CordicCmd::Error { cfg, samples, seed, all_iters, format } } => error::cordic(&cfg, samples, seed, all_iters, format.get()),
        Command::Generate { what: GenerateWhat::Cordic(g) } => generate::cordic(&g),
        Command::Generate { what: GenerateWhat::Cordic2dCascade(g) } => generate::cascade(&g),
        Command::Vectors { what: VectorsWhat::Cordic2dCascade(v) } => vectors::cascade(&v),
        Command::Generate { what: GenerateWhat::All { out, synth, force } } => generate::all(&out, synth, force),
        Command::Generate { what: GenerateWhat::Vinterp(g) } => generate::vinterp(&g),
        Command::Generate { what: GenerateWhat::Fusesoc { input } } => fusesoc::run(&input),
        Command::Vectors { what: VectorsWhat::Cordic(v) } => vectors::cordic(&v),
        Command::Verify(v) => verify::run(&v),
        Command::Render(r) => render::run(&r),
        Command::HelpMarkdown => {
            print!("{}", reference::markdown(&Cli::checked_command()));
            Ok(ExitCode::SUCCESS)
        }
        Command::Hvp { what } => hvp::run(&what),
        Command::Report { what: ReportWhat::Savings(r) } => hvp::savings(&r),
    }
}
