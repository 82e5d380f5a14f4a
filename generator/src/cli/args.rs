//! The flag groups several commands share: a core's parameters ([`CordicArgs`],
//! [`CascadeArgs`], [`PipelineArgs`]), the energy model ([`EnergyArgs`]), the rules file
//! ([`RulesArg`], [`load_rules`]), the render's frame range and memory bound, and the value
//! parser of every named option ([`named`]).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Args;
use golden::cordic::{AdderStyle, CordicParams, Preset, RotationParams, Rounding, ShiftRounding};
use golden::hvp::Rules;
use golden::scene::Scene;

/// The value parser of a flag whose values are a [`golden::StrEnum`]: `--help` lists the
/// names (from the type, the one place they are written) and a wrong value is refused with
/// them.
pub fn named<T: golden::StrEnum>() -> impl clap::builder::TypedValueParser<Value = T> {
    use clap::builder::TypedValueParser;
    // The names are the type's own, so every one of them parses.
    clap::builder::PossibleValuesParser::new(T::NAMES).map(|s| s.parse::<T>().unwrap_or_else(|_| unreachable!("`{s}` is one of the type's names")))
}

/// The CORDIC's extra pipeline registers (`agr generate cordic`, `agr verify cordic`).
#[derive(Args, Debug, Clone)]
#[command(next_help_heading = "Configuration")]
pub struct PipelineArgs {
    /// The angle recoding in front of the ROM in pipeline stages of K angle steps each (one
    /// chain of K residual adders per cycle, a registered ROM address; ceil(R / K) cycles more
    /// of latency, and of the iterative core's interval too; default name suffix `_fs<K>`).
    /// 0: all R steps in the ROM's cycle.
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
    #[command(flatten)]
    pub target: TargetArg,
}

impl PipelineArgs {
    pub fn pipelining(&self) -> crate::rtl::cordic::Pipelining {
        crate::rtl::cordic::Pipelining { front_steps: self.front_steps, rom_register: self.rom_register, iteration_stages: self.iteration_stages, control_copies: self.control_copies, target: self.target.target }
    }
}

/// The rotation cores' AXI4-Stream options (`agr generate cordic|cordic2d-cascade`, `agr verify
/// cordic|cordic2d-cascade`, with `--interface axis`).
#[derive(Args, Debug, Clone)]
#[command(next_help_heading = "AXI4-Stream")]
pub struct AxisArgs {
    /// `blocking`: m_axis_tready and a skid buffer; a result that cannot leave stops the core.
    /// `non-blocking`: no m_axis_tready and no buffer (a result is valid for one clock and the
    /// slave must take it; the latency one cycle less); the pipelined core has no
    /// s_axis_tready either (default name suffix `_nb`).
    #[arg(value_parser = super::args::named::<crate::rtl::axis::Flow>(), long, default_value = "blocking")]
    pub axis_flow: crate::rtl::axis::Flow,
    /// An `aclken` input: the wrapper and the core move, and beats transfer, only on clocks
    /// with aclken high (default name suffix `_ken`).
    #[arg(long)]
    pub aclken: bool,
    /// `s_axis_tlast` in and `m_axis_tlast` out: a vector's TLAST leaves with its result
    /// (default name suffix `_last`).
    #[arg(long)]
    pub tlast: bool,
    /// Bits of user sideband above iters in s_axis_tuser and above err in m_axis_tuser,
    /// carried with each vector to its result (default name suffix `_u<bits>`).
    #[arg(long, default_value_t = 0)]
    pub tuser_bits: u32,
}

impl AxisArgs {
    /// The options, checked against the package's interface.
    pub fn options(&self, interface: crate::rtl::interface::Interface) -> anyhow::Result<crate::rtl::axis::AxisOptions> {
        let o = crate::rtl::axis::AxisOptions { flow: self.axis_flow, aclken: self.aclken, tlast: self.tlast, user_bits: self.tuser_bits };
        o.check(interface)?;
        Ok(o)
    }
}

/// The device a ROM is written for (`agr generate cordic|vinterp`, `agr verify cordic|vinterp`).
#[derive(Args, Debug, Clone)]
#[command(next_help_heading = "Configuration")]
pub struct TargetArg {
    /// The device the ROM is written for. `generic`: a `case` ROM every flow maps. `ecp5`: the
    /// ROM as Lattice ECP5 DP16KD block RAMs with their output register on, which synthesis
    /// does not infer (two cycles more of latency than the `case` ROM, the iterative core's
    /// interval too; the package carries a behavioural model of the primitive for simulation;
    /// only the ECP5 flows map it; default name suffix `_ecp5`).
    #[arg(long, value_parser = named::<crate::rtl::cordic::Target>(), default_value = "generic")]
    pub target: crate::rtl::cordic::Target,
}

/// G, A and the angle residual's guard bits: the widths inside a core, as the 3D CORDIC and
/// the cascade both take them.
#[derive(Args, Debug, Clone, Default)]
#[command(next_help_heading = "Configuration")]
pub struct InnerWidths {
    /// G: internal guard bits.
    #[arg(long)]
    pub guard_bits: Option<u32>,
    /// A: input angle bits (full scale pi).
    #[arg(long)]
    pub angle_bits: Option<u32>,
    /// Extra fraction bits of the angle residual path.
    #[arg(long)]
    pub angle_guard_bits: Option<u32>,
}

/// The roundings of a core's result and of its internal shifts.
#[derive(Args, Debug, Clone, Default)]
#[command(next_help_heading = "Configuration")]
pub struct RoundingArgs {
    /// Result rounding.
    #[arg(value_parser = named::<Rounding>(), long)]
    pub rounding: Option<Rounding>,
    /// Internal shift rounding.
    #[arg(value_parser = named::<ShiftRounding>(), long)]
    pub shift_rounding: Option<ShiftRounding>,
}

/// What the 3D CORDIC's and the 2D cascade's configurations share, as flags: a preset, W, N,
/// the inner widths and the rounding.
#[derive(Args, Debug, Clone, Default)]
#[command(next_help_heading = "Configuration")]
pub struct RotationArgs {
    /// Start from a preset; other flags override its values. For the cascade, `paper` has the
    /// 3D paper preset's W, N, G, A and rounding, and `accurate` is faithful at 16 bits.
    #[arg(value_parser = named::<Preset>(), long)]
    pub preset: Option<Preset>,
    /// W: output bits (Q1.(W-1)).
    #[arg(long)]
    pub width: Option<u32>,
    /// N: iterations (the 3D CORDIC's full-precision mode; each 2D core's in the cascade).
    #[arg(long)]
    pub iterations: Option<u32>,
    #[command(flatten)]
    pub inner: InnerWidths,
    #[command(flatten)]
    pub round: RoundingArgs,
    /// What the core does with an elevation beyond +-pi/2 (a raw phi beyond +-2^(A-2)):
    /// `fold` over the pole to the same point of the sphere (theta + pi, +-pi - phi), so the
    /// result is right for any input; `clamp` to the nearer pole; both raise the `err` output
    /// beside that result. `unchecked`: no logic and no `err` port, the result for such an
    /// input is unspecified. Default: fold (the interpolator's CORDIC is always unchecked).
    #[arg(value_parser = named::<golden::cordic::PhiRange>(), long)]
    pub phi_range: Option<golden::cordic::PhiRange>,
}

impl RotationArgs {
    /// The parameters every rotation core takes, as given.
    pub fn params(&self) -> RotationParams {
        RotationParams {
            preset: self.preset,
            width: self.width,
            iterations: self.iterations,
            guard_bits: self.inner.guard_bits,
            angle_bits: self.inner.angle_bits,
            angle_guard_bits: self.inner.angle_guard_bits,
            rounding: self.round.rounding,
            shift_rounding: self.round.shift_rounding,
            phi_range: self.phi_range,
        }
    }
}

/// The configuration of a CORDIC core, as flags. Given only --width, the rest is derived for
/// a faithful (<= 1 ulp) result.
#[derive(Args, Debug, Clone, Default)]
#[command(next_help_heading = "Configuration")]
pub struct CordicArgs {
    #[command(flatten)]
    pub rot: RotationArgs,
    /// R: iterations read from the first-iterations ROM.
    #[arg(long)]
    pub rom_iterations: Option<u32>,
    /// Adder style of the iterations: carry-propagate adders, a 4:2 compressor and one adder, or carry-save throughout.
    #[arg(value_parser = named::<AdderStyle>(), long)]
    pub adder: Option<AdderStyle>,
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
            rotation: self.rot.params(),
            rom_iterations: self.rom_iterations,
            adder: self.adder,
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
    #[command(flatten)]
    pub rot: RotationArgs,
    /// Runtime iteration modes, comma-separated (each in 1..=N): the core gets an iters input
    /// and both 2D cores run that many iterations. Default: the preset's (paper: those of the
    /// 3D paper preset), none without a preset.
    #[arg(long, value_delimiter = ',')]
    pub modes: Option<Vec<u32>>,
}

impl CascadeArgs {
    pub fn params(&self) -> golden::cascade::CascadeParams {
        golden::cascade::CascadeParams { rotation: self.rot.params(), modes: self.modes.clone() }
    }

    /// Only --preset given.
    pub fn plain_preset(&self) -> Option<Preset> {
        let preset = self.rot.preset;
        let p = CascadeArgs { rot: RotationArgs { preset, ..Default::default() }, modes: None };
        (self.params() == p.params()).then_some(preset).flatten()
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

/// Which unit energies the adaptive renderer's energy model takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum EnergySource {
    /// The measured unit energies (generator/data/unit_energy.json, or --unit-energy FILE)
    /// for the CORDIC and texture configurations they hold, operation counts for the rest.
    Measured,
    /// Operation counts only (adder 1, multiplier 1.5, divider 4 and the scene's [energy]).
    Ops,
}

/// The energy-model options of `agr report savings` and `agr render --adaptive`.
#[derive(Args, Debug, Clone)]
pub struct EnergyArgs {
    #[arg(long, value_enum, default_value = "measured")]
    pub energy_model: EnergySource,
    /// A unit-energy file written by `agr report unit-energy` (default: the committed one
    /// built into agr).
    #[arg(long, value_name = "FILE")]
    pub unit_energy: Option<PathBuf>,
}

impl EnergyArgs {
    /// Load the measurements into the scene's model; returns what was loaded, for reports.
    pub fn apply(&self, scene: &mut Scene) -> Result<Option<String>> {
        if self.energy_model == EnergySource::Ops {
            anyhow::ensure!(self.unit_energy.is_none(), "invalid parameter `unit-energy`: given with --energy-model ops");
            return Ok(None);
        }
        let (u, from) = crate::measure::unit_energy::load(self.unit_energy.as_deref())?;
        let text = format!("{from}: {} on {}, {} vectors per CORDIC mode and {} beats per texture mode; 1 adder unit = {:.3} pJ (the {} vector at full iterations costs N x {} additions)", u.command, u.liberty, u.vectors, u.beats, u.adder_pj, u.cordic[0].package, u.additions_per_iteration);
        scene.energy.measured = Some(u);
        Ok(Some(text))
    }
}

/// Which source each unit's energy came from, over some frames: (unit, source) -> objects.
#[derive(Default, Debug)]
pub struct SourcesUsed(pub std::collections::BTreeMap<(String, String), Vec<String>>);

impl SourcesUsed {
    /// Record the sources of one object's adaptive work.
    pub fn add(&mut self, scene: &Scene, k: usize, rep: &golden::renderer::ObjectReport) {
        let o = &scene.objects[k];
        let w = golden::adaptive::work(rep, o);
        let mut put = |unit: &str, src: String| {
            let v = self.0.entry((unit.to_string(), src)).or_default();
            if !v.contains(&o.name) {
                v.push(o.name.clone());
            }
        };
        if w.cordic_vectors > 0 {
            put("CORDIC normals", scene.energy.cordic_source(&w).to_string());
        }
        if w.texture_config.is_some() {
            put("texture filter", scene.energy.texture_source(&w).to_string());
        }
    }

    pub fn lines(&self) -> Vec<String> {
        self.0.iter().map(|((unit, src), objs)| format!("{unit}: {src} for {}", objs.join(", "))).collect()
    }
}

/// `--rules FILE` of `agr render --adaptive` and `agr report savings`.
#[derive(Args, Debug, Clone)]
pub struct RulesArg {
    /// The controller's rules from a file (`agr hvp calibrate` writes one) instead of the
    /// scene's [hvp] table.
    #[arg(long, value_name = "RULES.toml")]
    pub rules: Option<PathBuf>,
}

impl RulesArg {
    /// Load the rules into the scene; an error names the file, the line and the key.
    pub fn apply(&self, scene: &mut Scene) -> Result<()> {
        if let Some(p) = &self.rules {
            scene.rules = load_rules(p, scene)?;
        }
        Ok(())
    }
}

/// Read a rules file: TOML of [`Rules`], validated, its maps naming objects of `scene`.
pub fn load_rules(path: &Path, scene: &Scene) -> Result<Rules> {
    let text = std::fs::read_to_string(path).with_context(|| format!("invalid parameter `rules`: reading {}", path.display()))?;
    let de = toml::Deserializer::new(&text);
    let rules: Rules = serde_path_to_error::deserialize(de).map_err(|e| {
        let key = e.path().to_string();
        let inner = e.into_inner();
        let line = inner.span().map(|s| format!(":{}", text[..s.start.min(text.len())].matches('\n').count() + 1)).unwrap_or_default();
        anyhow::anyhow!("{}{line}: `{key}`: {}", path.display(), inner.message().trim())
    })?;
    rules.validate().map_err(|e| anyhow::anyhow!("{}: `{}`: {}", path.display(), e.param, e.message))?;
    for (k, m) in rules.maps.iter().enumerate() {
        if let Some(n) = m.objects.iter().find(|n| !scene.objects.iter().any(|o| &o.name == *n)) {
            anyhow::bail!("{}: map {k} is for object `{n}`, which {} does not have", path.display(), scene.file.display());
        }
    }
    Ok(rules)
}

/// A byte count: digits with an optional fraction and a K, M, G or T suffix (powers of 1024;
/// `B` and `iB` accepted after it).
pub(crate) fn parse_size(s: &str) -> Result<u64, String> {
    let t = s.trim();
    let body = t.trim_end_matches("iB").trim_end_matches('B');
    let (num, mult) = match body.chars().last() {
        Some(c @ ('K' | 'k' | 'M' | 'm' | 'G' | 'g' | 'T' | 't')) => (&body[..body.len() - 1], 1u64 << (10 * (1 + "KMGT".find(c.to_ascii_uppercase()).unwrap()))),
        _ => (body, 1),
    };
    let v: f64 = num.trim().parse().map_err(|_| format!("`{s}` is not a size (bytes, or a number with K, M, G or T)"))?;
    if !(v.is_finite() && v > 0.0) || v * mult as f64 >= u64::MAX as f64 {
        return Err(format!("`{s}` is not a positive size"));
    }
    Ok((v * mult as f64) as u64)
}

/// The memory the system says is available (`MemAvailable` of /proc/meminfo), if it says.
fn available_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Refuse a render whose pixel buffers exceed `max` (default: the available memory), with an
/// error naming the scene's `camera.viewport` and the flag.
pub(crate) fn check_memory(scene: &Scene, path: &std::path::Path, sheet: bool, adaptive: bool, max: Option<u64>) -> Result<()> {
    let (limit, what) = match max {
        Some(m) => (m, "--max-memory"),
        None => match available_memory() {
            Some(m) => (m, "the memory available (--max-memory to set it)"),
            None => return Ok(()),
        },
    };
    let spread = if adaptive && scene.rules.spread_lights && scene.lights.len() >= 2 { scene.lights.len() as u32 } else { 0 };
    let m = golden::render::memory::RenderMemory { moving: scene.objects.iter().any(|o| scene.in_motion(o)), spread_lights: spread, sheet };
    let (w, h) = (scene.camera.width, scene.camera.height);
    let need = m.bytes(w, h);
    let gb = |b: u64| b as f64 / (1u64 << 30) as f64;
    anyhow::ensure!(
        need <= limit,
        "invalid parameter `camera.viewport` in {}: {w} x {h} pixels need about {:.2} GiB ({} bytes per pixel{}{}{}), more than {what}, {:.2} GiB",
        path.display(), gb(need), m.bytes_per_pixel(),
        if m.moving { ", motion blur" } else { "" }, if sheet { ", sheet" } else { "" }, if spread > 0 { format!(", {spread} spread lights") } else { String::new() },
        gb(limit)
    );
    Ok(())
}

pub(crate) fn parse_range(s: &str) -> Result<(u32, u32), String> {
    let (a, b) = s.split_once("..").ok_or_else(|| format!("`{s}` is not a range a..b"))?;
    let a: u32 = a.parse().map_err(|_| format!("`{a}` is not a frame number"))?;
    let b: u32 = b.parse().map_err(|_| format!("`{b}` is not a frame number"))?;
    if b <= a {
        return Err(format!("`{s}` is empty"));
    }
    Ok((a, b))
}

/// Random vectors after the hard cases when `--count` is not given, for `agr vectors` and
/// `agr verify` alike.
pub const DEFAULT_COUNT: u64 = 100_000;

/// Which vectors a run takes: the hard cases, then seeded random ones or every input; all of
/// them or one shard.
#[derive(Args, Debug, Clone)]
#[command(next_help_heading = "Vectors")]
pub struct VectorArgs {
    /// Random vectors after the hard cases.
    #[arg(long, default_value_t = DEFAULT_COUNT)]
    pub count: u64,
    /// Every input (every angle pair, with every iters in R..=N where the core has runtime
    /// modes) instead of random ones.
    #[arg(long)]
    pub exhaustive: bool,
    /// Seed of the random vectors.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Keep shard K of M of the vectors (K/M, 1-based).
    #[arg(long, value_parser = parse_shard)]
    pub shard: Option<(u64, u64)>,
}

/// Parse `K/M` with 1 <= K <= M.
pub fn parse_shard(s: &str) -> Result<(u64, u64), String> {
    let (k, m) = s.split_once('/').ok_or_else(|| format!("`{s}` is not K/M"))?;
    let k: u64 = k.parse().map_err(|_| format!("`{s}`: K is not a number"))?;
    let m: u64 = m.parse().map_err(|_| format!("`{s}`: M is not a number"))?;
    if k == 0 || m == 0 || k > m {
        return Err(format!("`{s}`: need 1 <= K <= M"));
    }
    Ok((k, m))
}

impl VectorArgs {
    /// The vectors of a verify run.
    pub fn plan(&self) -> crate::measure::verify::VectorPlan {
        crate::measure::verify::VectorPlan { count: self.count, exhaustive: self.exhaustive, seed: self.seed, shard: self.shard }
    }
}
