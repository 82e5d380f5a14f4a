//! `agr generate cordic`, `cordic2d-cascade`, `vinterp`, `texture` (one package each) and
//! `agr generate all` (the presets, hdl_out/).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Args;

use super::args::CordicArgs;
use crate::rtl::cordic::{CordicRtl, Gating, Resolve};
use crate::rtl::emit::Arch;
use crate::rtl::interface::Emitter;
use crate::rtl::package::{check_out_dir, package_with_testbench, write_package_forced};
use crate::rtl::presets::all_presets;

#[derive(Args, Debug)]
pub struct GenerateCordic {
    #[command(flatten)]
    pub cfg: CordicArgs,
    /// Architecture: one stage per iteration (one vector per clock) or one stage reused.
    #[arg(value_parser = super::args::named::<Arch>(), long, default_value = "pipelined")]
    pub arch: Arch,
    /// Clock gating: `latch` clocks the registers with an enable through a latch-based clock gate
    /// (ASIC targets; `none` puts a multiplexer in front of each flip-flop).
    #[arg(value_parser = super::args::named::<Gating>(), long, default_value = "none")]
    pub clock_gating: Gating,
    /// Pipelined core: `early` resolves a vector that runs fewer than N iterations in the
    /// first stage it does not run and carries the W-bit result on (default: the lower modes
    /// switch far less); `output` carries its state to the output stage (a smaller core,
    /// default name suffix `_ro`).
    #[arg(value_parser = super::args::named::<Resolve>(), long)]
    pub resolve: Option<Resolve>,
    #[command(flatten)]
    pub pipe: super::args::PipelineArgs,
    /// Ports: `ce`, the core's own (a global clock enable; in_valid / out_valid or start /
    /// busy / done), or `axis`, AXI4-Stream valid / ready with a skid buffer (the core inside
    /// as `<name>_core`; default name suffix `_axis`). The wrapper's options are under
    /// AXI4-Stream below.
    #[arg(value_parser = super::args::named::<crate::rtl::interface::Interface>(), long, default_value = "ce")]
    pub interface: crate::rtl::interface::Interface,
    #[command(flatten)]
    pub axis: super::args::AxisArgs,
    #[command(flatten)]
    pub package: PackageArgs,
}

/// The package's own options, beside the core's configuration: its name, where it goes, and
/// its timing constraints.
#[derive(Args, Debug, Clone)]
pub struct PackageArgs {
    /// Package and top-module name (default: derived from the configuration).
    #[arg(long)]
    pub name: Option<String>,
    /// Output folder: missing, empty, or a package agr wrote before (replaced).
    #[arg(long)]
    pub out: PathBuf,
    /// Replace the output folder whatever it holds.
    #[arg(long)]
    pub force: bool,
    /// The clock the package's timing constraints (`<name>.sdc`) ask for, MHz (the texture
    /// unit: clk_full; clk_half at half of it).
    #[arg(long, default_value_t = crate::rtl::package::DEFAULT_CLOCK_MHZ)]
    pub clock_mhz: f64,
    /// Once written, measure the package on the tools as `agr report datasheet --package <out>`
    /// does with its defaults (iCE40 and ECP5 resources and Fmax, the gate-level energy per
    /// mode; work folders build/report-synth and build/report-power) and write the figures
    /// into its datasheet.
    #[arg(long)]
    pub measure: bool,
    /// Write the .core as a FuseSoC generator's output: the rtl and constraints filesets in
    /// the default target only (`agr generate fusesoc` sets it).
    #[arg(long, hide = true)]
    pub fusesoc_generated: bool,
}

impl PackageArgs {
    pub fn options(&self) -> Result<crate::rtl::package::PackageOptions> {
        crate::rtl::package::check_clock_mhz(self.clock_mhz)?;
        Ok(crate::rtl::package::PackageOptions { clock_mhz: self.clock_mhz, generated_core: self.fusesoc_generated })
    }
}

/// The reserved words of Verilog-2005 (IEEE 1364-2005, Annex B) and of SystemVerilog
/// (IEEE 1800-2017, Annex B), which Verilator reads `.v` files as: a module may not be named
/// after one.
const RESERVED: &[&str] = &[
    "always", "and", "assign", "automatic", "begin", "buf", "bufif0", "bufif1", "case", "casex", "casez", "cell", "cmos", "config",
    "deassign", "default", "defparam", "design", "disable", "edge", "else", "end", "endcase", "endconfig", "endfunction",
    "endgenerate", "endmodule", "endprimitive", "endspecify", "endtable", "endtask", "event", "for", "force", "forever", "fork",
    "function", "generate", "genvar", "highz0", "highz1", "if", "ifnone", "incdir", "include", "initial", "inout", "input",
    "instance", "integer", "join", "large", "liblist", "library", "localparam", "macromodule", "medium", "module", "nand",
    "negedge", "nmos", "nor", "noshowcancelled", "not", "notif0", "notif1", "or", "output", "parameter", "pmos", "posedge",
    "primitive", "pull0", "pull1", "pulldown", "pullup", "pulsestyle_ondetect", "pulsestyle_onevent", "rcmos", "real",
    "realtime", "reg", "release", "repeat", "rnmos", "rpmos", "rtran", "rtranif0", "rtranif1", "scalared", "showcancelled",
    "signed", "small", "specify", "specparam", "strong0", "strong1", "supply0", "supply1", "table", "task", "time", "tran",
    "tranif0", "tranif1", "tri", "tri0", "tri1", "triand", "trior", "trireg", "unsigned", "use", "uwire", "vectored", "wait",
    "wand", "weak0", "weak1", "while", "wire", "wor", "xnor", "xor",
    // SystemVerilog.
    "accept_on", "alias", "always_comb", "always_ff", "always_latch", "assert", "assume", "before", "bind", "bins", "binsof",
    "bit", "break", "byte", "chandle", "checker", "class", "clocking", "const", "constraint", "context", "continue", "cover",
    "covergroup", "coverpoint", "cross", "dist", "do", "endchecker", "endclass", "endclocking", "endgroup", "endinterface",
    "endpackage", "endprogram", "endproperty", "endsequence", "enum", "eventually", "expect", "export", "extends", "extern",
    "final", "first_match", "foreach", "forkjoin", "global", "iff", "ignore_bins", "illegal_bins", "implements", "implies",
    "import", "inside", "int", "interconnect", "interface", "intersect", "join_any", "join_none", "let", "local", "logic",
    "longint", "matches", "modport", "nettype", "new", "nexttime", "null", "package", "packed", "priority", "program",
    "property", "protected", "pure", "rand", "randc", "randcase", "randsequence", "ref", "reject_on", "restrict", "return",
    "s_always", "s_eventually", "s_nexttime", "s_until", "s_until_with", "sequence", "shortint", "shortreal", "soft", "solve",
    "static", "string", "strong", "struct", "super", "sync_accept_on", "sync_reject_on", "tagged", "this", "throughout",
    "timeprecision", "timeunit", "type", "typedef", "union", "unique", "unique0", "until", "until_with", "untyped", "var",
    "virtual", "void", "wait_order", "weak", "wildcard", "with", "within",
];

/// Is this a legal Verilog identifier that is no reserved word (so the package and module
/// names work)?
fn check_name(name: &str) -> Result<()> {
    let ok = name.chars().next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    anyhow::ensure!(ok, "invalid parameter `name`: `{name}` is not a Verilog identifier");
    anyhow::ensure!(!RESERVED.contains(&name), "invalid parameter `name`: `{name}` is a reserved word of Verilog (or SystemVerilog)");
    Ok(())
}

pub fn cordic(g: &GenerateCordic) -> Result<ExitCode> {
    let core = g.cfg.core()?;
    let name = g.package.name.clone().unwrap_or_else(|| CordicRtl::default_name(&core, g.arch, g.cfg.rot.preset.filter(|_| is_plain_preset(&g.cfg))));
    check_name(&name)?;
    let resolve = resolve_for(g.arch, g.resolve)?;
    let axis = g.axis.options(g.interface)?;
    let name = if g.package.name.is_none() { format!("{name}{}{}{}{}{}", resolve.name_suffix(), &g.pipe.pipelining().suffix(), g.clock_gating.name_suffix(), g.interface.name_suffix(), axis.name_suffix()) } else { name };
    let rtl = CordicRtl::new(core, g.arch, name).with_gating(g.clock_gating).with_resolve(resolve).with_pipelining(g.pipe.pipelining()).with_interface(g.interface).with_axis(axis);
    rtl.check()?;
    write_one(&rtl, &g.package)
}

#[derive(Args, Debug)]
pub struct GenerateCascade {
    #[command(flatten)]
    pub cfg: super::args::CascadeArgs,
    /// Ports: `ce` (the core's own) or `axis` (AXI4-Stream; see `agr generate cordic --help`).
    #[arg(value_parser = super::args::named::<crate::rtl::interface::Interface>(), long, default_value = "ce")]
    pub interface: crate::rtl::interface::Interface,
    #[command(flatten)]
    pub axis: super::args::AxisArgs,
    #[command(flatten)]
    pub package: PackageArgs,
}

pub fn cascade(g: &GenerateCascade) -> Result<ExitCode> {
    let core = g.cfg.core()?;
    let name = g.package.name.clone().unwrap_or_else(|| crate::rtl::cascade::CascadeRtl::default_name(&core, g.cfg.plain_preset()));
    check_name(&name)?;
    let axis = g.axis.options(g.interface)?;
    let name = if g.package.name.is_none() { name + g.interface.name_suffix() + &axis.name_suffix() } else { name };
    write_one(&crate::rtl::cascade::CascadeRtl { core, name, interface: g.interface, axis }, &g.package)
}

/// `--resolve` is a choice of the pipelined core only.
pub fn resolve_for(arch: Arch, resolve: Option<Resolve>) -> Result<Resolve> {
    match (arch, resolve) {
        (Arch::Iterative, Some(r)) => anyhow::bail!(
            "invalid parameter `resolve`: `{}` applies to the pipelined core only (the iterative core resolves from its final-state register)",
            r.name()
        ),
        (_, r) => Ok(r.unwrap_or_default()),
    }
}

/// Write one package into `out` (replacing what agr wrote there before, keeping the rest:
/// [`check_out_dir`]) and say so.
fn write_one(e: &dyn Emitter, package: &PackageArgs) -> Result<ExitCode> {
    let (out, force) = (package.out.as_path(), package.force);
    let opts = package.options()?;
    let files = crate::rtl::package::package_with_testbench_at(e, &opts)?;
    let kept = write_package_forced(out, &files, force).with_context(|| format!("writing package {}", out.display()))?;
    println!("wrote {} ({} files) to {}", e.name(), files.len(), out.display());
    say_kept(out, &kept);
    Ok(ExitCode::SUCCESS)
}

/// Name the entries of a package folder that agr did not write and kept.
fn say_kept(out: &Path, kept: &[String]) {
    if !kept.is_empty() {
        println!("kept {} file{} in {} that agr did not write: {}", kept.len(), if kept.len() == 1 { "" } else { "s" }, out.display(), kept.join(", "));
    }
}

/// Only --preset given: the package gets the preset's short name.
pub fn is_plain_preset(a: &CordicArgs) -> bool {
    let p = CordicArgs { rot: super::args::RotationArgs { preset: a.rot.preset, ..Default::default() }, ..Default::default() };
    a.params() == p.params()
}

/// Write every preset package under `out` (one folder each, named after the package); every
/// folder is checked before any is written. Returns each package's name and the entries of
/// its folder agr did not write and kept.
pub fn write_all(out: &Path, force: bool) -> Result<Vec<(String, Vec<String>)>> {
    let presets = all_presets();
    let packages: Vec<(std::path::PathBuf, Vec<crate::rtl::emit::GeneratedFile>)> =
        presets.iter().map(|e| Ok((out.join(e.name()), package_with_testbench(e.as_ref())?))).collect::<Result<_>>()?;
    for (dir, files) in &packages {
        check_out_dir(dir, files, force)?;
    }
    let readme = out.join("README.md");
    let index = presets_readme(&presets)?;
    if let Ok(text) = std::fs::read_to_string(&readme) {
        anyhow::ensure!(force || text.starts_with(README_HEADER), "{} exists and agr did not write it (give --force to replace it)", readme.display());
    }
    let mut names = Vec::new();
    for (dir, files) in packages {
        let kept = write_package_forced(&dir, &files, force).with_context(|| format!("writing package {}", dir.display()))?;
        names.push((dir.file_name().unwrap_or_default().to_string_lossy().to_string(), kept));
    }
    testbench::files::write_atomic(&readme, index.as_bytes())?;
    Ok(names)
}

/// The first line of the index `agr generate all` writes beside the packages.
const README_HEADER: &str = "# The preset packages";

/// The index of the preset packages: each one's core, architecture, parameters, interface and
/// latency, from the same params.json the package holds.
fn presets_readme(presets: &[Box<dyn crate::rtl::interface::Emitter>]) -> Result<String> {
    let mut t = format!(
        "{README_HEADER}\n\nGenerated by agr {}: `agr generate all --out hdl_out` writes every package below and this\nindex (do not edit; a test checks that the folder equals what that command writes). Each\npackage's files, params.json fields and vector format: docs/package-format.md.\n\n| package | core | architecture | parameters | interface | latency (cycles) |\n|---|---|---|---|---|---|\n",
        env!("CARGO_PKG_VERSION")
    );
    for e in presets {
        let p = serde_json::to_value(e.params()?)?;
        let text = |v: &serde_json::Value| v.as_str().map(str::to_string).unwrap_or_else(|| v.to_string());
        // The configuration's values, a nested one (the interpolator's CORDIC) after its own,
        // then the options that differ from the default.
        let flat = |c: &serde_json::Value, prefix: &str| -> Vec<String> { c.as_object().into_iter().flatten().filter(|(_, v)| !v.is_object()).map(|(k, v)| format!("{prefix}{k} {}", text(v).replace('"', ""))).collect() };
        let mut params = flat(&p["config"], "");
        for (k, v) in p["config"].as_object().into_iter().flatten().filter(|(_, v)| v.is_object()) {
            params.extend(flat(v, &format!("{k}.")));
        }
        for k in ["clock_gating", "resolve", "rom_register", "front_steps", "iteration_stages", "control_copies", "pipeline"] {
            if let Some(v) = p.get(k).filter(|v| !v.is_null() && !matches!(v.as_str(), Some("none") | Some("early") | Some("compact")) && **v != serde_json::json!(false) && **v != serde_json::json!(0) && **v != serde_json::json!(1)) {
                params.push(format!("{k} {}", text(v)));
            }
        }
        let interface = p.get("interface").and_then(|i| i.get("kind").or(Some(i))).map(text).unwrap_or_else(|| "ce".into());
        let latency = p["latency_per_mode"].as_object().filter(|m| m.len() > 1).map(|m| m.iter().map(|(k, v)| format!("{k}: {v}")).collect::<Vec<_>>().join(", ")).unwrap_or_else(|| text(&p["latency"]));
        t.push_str(&format!("| [{n}]({n}/) | {} | {} | {} | {interface} | {latency} |\n", text(&p["core"]), text(&p["arch"]), params.join(", "), n = e.name()));
    }
    Ok(t)
}

pub fn all(out: &Path, synth: bool, force: bool) -> Result<ExitCode> {
    for (n, kept) in write_all(out, force)? {
        println!("wrote {}", out.join(&n).display());
        say_kept(&out.join(&n), &kept);
        if synth {
            let pkg = testbench::package::Package::open(&out.join(&n))?;
            let r = super::report::synth::synth_package(&pkg, &Path::new("build").join("generate-synth").join(&n), true, None, None)?;
            testbench::files::write_atomic(&out.join(&n).join("synth.json"), serde_json::to_string_pretty(&r)?.as_bytes())?;
            println!("  yosys: {}", r.summary());
        }
    }
    Ok(ExitCode::SUCCESS)
}

#[derive(Args, Debug)]
pub struct GenerateVinterp {
    #[command(flatten)]
    pub interp: super::interp::InterpArgs,
    /// The architecture of the CORDIC behind the DDA.
    #[arg(value_parser = super::args::named::<Arch>(), long, default_value = "pipelined")]
    pub arch: Arch,
    /// Ports: `ce`, the interpolator's own (start / busy, out_valid), or `axis`: AXI4-Stream,
    /// a span per input beat, a vector per output beat with m_axis_tlast on a span's last,
    /// a skid buffer (the interpolator inside as `<name>_core`; default name suffix `_axis`).
    #[arg(value_parser = super::args::named::<crate::rtl::interface::Interface>(), long, default_value = "ce")]
    pub interface: crate::rtl::interface::Interface,
    #[command(flatten)]
    pub target: super::args::TargetArg,
    #[command(flatten)]
    pub package: PackageArgs,
}

pub fn vinterp(g: &GenerateVinterp) -> Result<ExitCode> {
    let (interp, _) = g.interp.interp()?;
    let preset = g.interp.cordic.rot.preset.filter(|_| is_plain_preset(&g.interp.cordic) && g.interp.step_bits == crate::rtl::presets::VINTERP_PRESET_STEP_BITS && g.interp.dda_frac_bits.is_none());
    let name = g.package.name.clone().unwrap_or_else(|| crate::rtl::vinterp::VinterpRtl::default_name(&interp, g.arch, preset) + g.target.target.name_suffix() + g.interface.name_suffix());
    check_name(&name)?;
    let rtl = crate::rtl::vinterp::VinterpRtl { interp, arch: g.arch, name, interface: g.interface, target: g.target.target };
    rtl.cordic().check()?;
    write_one(&rtl, &g.package)
}

#[derive(Args, Debug)]
pub struct GenerateTexture {
    #[command(flatten)]
    pub unit: super::texture::TextureArgs,
    /// Bits of the pixel tags that travel with the pixels.
    #[arg(long, default_value_t = crate::rtl::texture::DEFAULT_TAG_BITS)]
    pub tag_bits: u32,
    /// clk_core cycles the DVS controller waits after raising the supply.
    #[arg(long, default_value_t = crate::rtl::texture::DEFAULT_SETTLE_CYCLES)]
    pub settle_cycles: u32,
    /// Clock gating: `latch` clocks the bilinear units' registers through latch-based clock gates, so
    /// that a skipped or merged-away MAC's registers get no clock (ASIC targets; paper
    /// arithmetic).
    #[arg(value_parser = super::args::named::<Gating>(), long, default_value = "none")]
    pub clock_gating: Gating,
    /// Pipeline: `compact`, four stages a bilinear unit with `*` multipliers (DSP blocks on an
    /// FPGA) and a combinational blend, or `deep`, one carry chain per stage: each multiplier a
    /// tree of two-input adders one level per clock, the paper arithmetic's weights from one
    /// product, the sums and the blend pipelined (more LUTs and cycles, a faster clock; no clock
    /// gating; default name suffix `_deep`).
    #[arg(value_parser = super::args::named::<crate::rtl::texture::TexturePipeline>(), long, default_value = "compact")]
    pub pipeline: crate::rtl::texture::TexturePipeline,
    /// Ports: `ce`, the filter's own (in_valid / in_ready, mode_req, out_valid_a/b, clk_core
    /// out), or `axis`: AXI4-Stream on aclk, a filter beat per input beat (mode, pair and tags
    /// in s_axis_tuser), its pixels per output beat, an asynchronous FIFO each way to the
    /// filter's clk_core (the filter inside as `<name>_core`; default name suffix `_axis`).
    #[arg(value_parser = super::args::named::<crate::rtl::interface::Interface>(), long, default_value = "ce")]
    pub interface: crate::rtl::interface::Interface,
    #[command(flatten)]
    pub package: PackageArgs,
}

pub fn texture(g: &GenerateTexture) -> Result<ExitCode> {
    let unit = g.unit.unit()?;
    let name = g.package.name.clone().unwrap_or_else(|| crate::rtl::texture::TextureRtl::default_name(unit.config(), g.unit.plain_preset()));
    check_name(&name)?;
    let name = if g.package.name.is_none() { format!("{name}{}{}{}", g.pipeline.name_suffix(), g.clock_gating.name_suffix(), g.interface.name_suffix()) } else { name };
    let rtl = crate::rtl::texture::TextureRtl { unit, name, tag_bits: g.tag_bits, settle_cycles: g.settle_cycles, gating: g.clock_gating, interface: g.interface, pipeline: g.pipeline };
    rtl.validate()?;
    write_one(&rtl, &g.package)
}
