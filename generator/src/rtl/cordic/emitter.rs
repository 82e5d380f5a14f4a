//! The Verilog emitter of the 3D CORDIC: every module of a package, from the validated golden
//! core (widths, elementary angles, ROM contents all come from [`golden::cordic::Cordic`]);
//! its latency, timing and the derived values its header lists.

use anyhow::{Context as _, Result};
use golden::cordic::{AdderStyle, Cordic, Preset};
use serde_json::json;

use super::bram::Dp16kdLayout;
use super::options::{Gating, Pipelining, Resolve, Target};
use crate::rtl::axis::AxisCore;
use testbench::params::Params;

use crate::rtl::emit::{bits_for, fields, own_params, ports, render, templates, verilog_header, Arch, GeneratedFile, VERILOG_FOOTER};
use crate::rtl::interface::{name_and_streamed, Emitter};

const TEMPLATES: &[(&str, &str)] = &[
    ("icg", include_str!("../../../templates/cordic/icg.v.tera")),
    ("csa", include_str!("../../../templates/cordic/csa.v.tera")),
    ("compress4", include_str!("../../../templates/cordic/compress4.v.tera")),
    ("csnorm", include_str!("../../../templates/cordic/csnorm.v.tera")),
    ("add4", include_str!("../../../templates/cordic/add4.v.tera")),
    ("add2", include_str!("../../../templates/cordic/add2.v.tera")),
    ("shr", include_str!("../../../templates/cordic/shr.v.tera")),
    ("shri", include_str!("../../../templates/cordic/shri.v.tera")),
    ("angle", include_str!("../../../templates/cordic/angle.v.tera")),
    ("front", include_str!("../../../templates/cordic/front.v.tera")),
    ("rom", include_str!("../../../templates/cordic/rom.v.tera")),
    ("rom_reg", include_str!("../../../templates/cordic/rom_reg.v.tera")),
    ("rom_dp16kd", include_str!("../../../templates/cordic/rom_dp16kd.v.tera")),
    ("dp16kd_model", include_str!("../../../templates/cordic/dp16kd_model.v.tera")),
    ("decision_ports", include_str!("../../../templates/cordic/decision_ports.v.tera")),
    ("decision_tp", include_str!("../../../templates/cordic/decision_tp.v.tera")),
    ("rotate", include_str!("../../../templates/cordic/rotate.v.tera")),
    ("add4a", include_str!("../../../templates/cordic/add4a.v.tera")),
    ("add4b", include_str!("../../../templates/cordic/add4b.v.tera")),
    ("rota", include_str!("../../../templates/cordic/rota.v.tera")),
    ("rotb", include_str!("../../../templates/cordic/rotb.v.tera")),
    ("atan", include_str!("../../../templates/cordic/atan.v.tera")),
    ("finish", include_str!("../../../templates/cordic/finish.v.tera")),
    ("pipelined", include_str!("../../../templates/cordic/pipelined.v.tera")),
    ("pipelined_stages", include_str!("../../../templates/cordic/pipelined_stages.v.tera")),
    ("front_stages", include_str!("../../../templates/cordic/front_stages.v.tera")),
    ("iterative", include_str!("../../../templates/cordic/iterative.v.tera")),
];

/// A CORDIC package to emit: the core, the architecture, the name of the package and top module.
#[derive(Clone, Debug)]
pub struct CordicRtl {
    pub core: Cordic,
    pub arch: Arch,
    pub name: String,
    pub gating: Gating,
    /// Where the pipelined core resolves a vector that stops before the last stage (the
    /// iterative core always resolves from its final-state register).
    pub resolve: Resolve,
    /// The pipelined core's extra pipeline registers (none by default).
    pub pipe: Pipelining,
    /// The ports: the core's own (clock enable), or an AXI4-Stream wrapper around it.
    pub interface: crate::rtl::interface::Interface,
    /// The AXI4-Stream wrapper's options (with `interface` axis).
    pub axis: crate::rtl::axis::AxisOptions,
}

impl CordicRtl {
    /// A package without clock gating.
    pub fn new(core: Cordic, arch: Arch, name: String) -> CordicRtl {
        CordicRtl { core, arch, name, gating: Gating::None, resolve: Resolve::default(), pipe: Pipelining::default(), interface: Default::default(), axis: Default::default() }
    }

    /// With the ports of `interface` (`axis`: the core becomes `<name>_core` inside an
    /// AXI4-Stream wrapper named `<name>`).
    pub fn with_interface(self, interface: crate::rtl::interface::Interface) -> CordicRtl {
        CordicRtl { interface, ..self }
    }

    /// With the AXI4-Stream wrapper's options ([`CordicRtl::check`] refuses them without
    /// `--interface axis`).
    pub fn with_axis(self, axis: crate::rtl::axis::AxisOptions) -> CordicRtl {
        CordicRtl { axis, ..self }
    }

    pub fn with_gating(self, gating: Gating) -> CordicRtl {
        CordicRtl { gating, ..self }
    }

    pub fn with_resolve(self, resolve: Resolve) -> CordicRtl {
        CordicRtl { resolve, ..self }
    }

    /// With extra pipeline registers (pipelined core only: [`CordicRtl::check`] says so).
    pub fn with_pipelining(self, pipe: Pipelining) -> CordicRtl {
        CordicRtl { pipe, ..self }
    }

    /// Pipeline stages of the front end: ceil(R / K), 0 without --front-steps.
    pub fn front_stages(&self) -> u32 {
        if self.pipe.front_steps == 0 { 0 } else { self.core.config().rom_iterations.div_ceil(self.pipe.front_steps) }
    }

    /// The choices that do not go together, as an error naming the flag.
    pub fn check(&self) -> Result<()> {
        let p = &self.pipe;
        let only = "the pipelined core's option (the iterative core runs every iteration through one stage)";
        self.axis.check(self.interface)?;
        if p.front_steps > 0 {
            anyhow::ensure!(self.core.config().rom_iterations > 0, "invalid parameter `front-steps`: with R = 0 there is no angle recoding in front of the ROM to pipeline");
        }
        anyhow::ensure!(
            (1..=2).contains(&p.iteration_stages),
            "invalid parameter `iteration-stages`: {} (1 or 2 pipeline stages per iteration)",
            p.iteration_stages
        );
        anyhow::ensure!(!(p.iteration_stages > 1 && self.arch != Arch::Pipelined), "invalid parameter `iteration-stages`: {only}");
        if p.target == Target::Ecp5 {
            anyhow::ensure!(!p.rom_register, "invalid parameter `rom-register`: --target ecp5 reads the ROM through the DP16KD's own address and output registers already");
            anyhow::ensure!(self.gating == Gating::None, "invalid parameter `target`: --target ecp5 is an FPGA target, --clock-gating latch an ASIC option (the FPGA's flip-flops have clock enables)");
            Dp16kdLayout::of(self.core.rom())?;
        }
        if p.control_copies {
            anyhow::ensure!(self.arch == Arch::Pipelined, "invalid parameter `control-copies`: {only}");
            anyhow::ensure!(self.gating == Gating::None, "invalid parameter `control-copies`: not with --clock-gating latch (a gated group has one enable, so its copies would share one clock gate)");
            anyhow::ensure!(self.resolve == Resolve::Output, "invalid parameter `control-copies`: with --resolve output only (the early resolve's finishes and result registers have their own enables)");
        }
        Ok(())
    }

    /// The package name a preset gets in `hdl_out/`, or a descriptive one for other configs.
    pub fn default_name(core: &Cordic, arch: Arch, preset: Option<Preset>) -> String {
        let c = core.config();
        match preset {
            Some(p) => format!("cordic_{}_{}", p.name(), arch.name()),
            None => format!(
                "cordic_w{}_n{}_r{}_{}_{}_{}",
                c.width,
                c.iterations,
                c.rom_iterations,
                c.adder.name(),
                arch.name(),
                &c.hash()[..6]
            ),
        }
    }

    /// The ROM module and `<name>_rom_reg`, a wrapper that registers its address and outputs
    /// as the pipelined core does: what to synthesize to measure the ROM alone.
    pub fn rom_probe(&self) -> Result<Vec<GeneratedFile>> {
        let rom_path = format!("{}_rom.v", self.name);
        let rom = self.modules()?.into_iter().find(|f| f.path == rom_path).context("the package has no ROM module")?;
        let t = templates(&[TEMPLATES, &crate::rtl::range::TEMPLATES[..]].concat())?;
        let mut ctx = self.context();
        let module = format!("{}_rom_reg", self.name);
        ctx.insert("header", &verilog_header(&module, "3D CORDIC", &self.core.config().parameters(), &self.derived()));
        ctx.insert("footer", VERILOG_FOOTER);
        let mut text = render(&t, "rom_reg", &ctx)?;
        text.push('\n');
        Ok(vec![rom, GeneratedFile { path: format!("{module}.v"), contents: text }])
    }

    /// Pipelined latency in cycles: the front-end stages, the ROM stage, the ROM's read
    /// registers (--rom-register's one, or the DP16KD's output register and the one after it),
    /// N - R iterations of one or two stages each, the output stage.
    /// The iterative core's latency at its most iterations is the same number.
    pub fn latency(&self) -> u32 {
        let c = self.core.config();
        (c.iterations - c.rom_iterations) * self.pipe.iteration_stages + 2 + self.front_stages() + self.pipe.rom_cycles()
    }

    /// The iterative core's cycles from a start to its result at `iters` (clamped to R..N as
    /// the RTL does): the load (and the ROM's read registers' cycles), one per iteration
    /// R..iters-1, the resolve.
    pub fn iterative_latency(&self, iters: u32) -> u32 {
        self.iterative_interval(iters) + 1
    }

    /// The iterative core's cycles between starts of back-to-back vectors at `iters`: its
    /// latency less the resolve cycle, in which the next vector starts.
    pub fn iterative_interval(&self, iters: u32) -> u32 {
        let c = self.core.config();
        iters.clamp(c.rom_iterations, c.iterations) - c.rom_iterations + 1 + self.pipe.rom_cycles() + self.front_stages()
    }

    /// The iterative core's latency and interval as expressions of `iters` (`iters - R + k`),
    /// for the header and params.json.
    fn iterative_exprs(&self) -> (String, String) {
        let r = self.core.config().rom_iterations;
        (format!("iters - {r} + {}", self.iterative_latency(r)), format!("iters - {r} + {}", self.iterative_interval(r)))
    }

    /// The core module's timing in each runtime mode (without an interface's registers).
    pub fn timing(&self) -> crate::rtl::emit::Timing {
        let c = self.core.config();
        match self.arch {
            Arch::Pipelined => crate::rtl::emit::Timing { modes: c.modes.iter().map(|&m| (m, self.latency(), 1)).collect(), formula: None },
            Arch::Iterative => {
                let r = c.rom_iterations;
                crate::rtl::emit::Timing {
                    modes: c.modes.iter().map(|&m| (m, self.iterative_latency(m), self.iterative_interval(m))).collect(),
                    formula: Some((r, self.iterative_latency(r), self.iterative_interval(r))),
                }
            }
        }
    }

    /// Two pipeline stages per iteration (pipelined core; [`CordicRtl::check`] refuses it on
    /// the iterative one).
    pub(super) fn split_iterations(&self) -> bool {
        self.pipe.iteration_stages > 1 && self.arch == Arch::Pipelined
    }

    /// Bits of the shift-amount ports (hold 2(N-1)).
    pub(super) fn shift_bits(&self) -> u32 {
        bits_for(2 * (self.core.config().iterations as u64 - 1))
    }

    /// The iterative core's last iteration count j = i - R: N - 1 - R (0 when the ROM holds
    /// every iteration).
    pub(super) fn iteration_count_max(&self) -> u32 {
        let c = self.core.config();
        c.iterations.saturating_sub(c.rom_iterations + 1)
    }

    pub(super) fn derived(&self) -> Vec<(&'static str, String)> {
        let core = &self.core;
        let rom = core.rom();
        let mut d = vec![
            ("arch", self.arch.name().to_string()),
            ("clock-gating", self.gating.name().to_string()),
            ("config-hash", core.config().hash()),
            ("frac-bits", core.frac_bits().to_string()),
            ("state-bits", core.state_bits().to_string()),
            ("residual-bits", core.residual_bits().to_string()),
            ("iters-bits", core.iters_bits().to_string()),
            ("rom", format!("{} entries x 6 words x {} bits = {} bits", rom.entries().len(), rom.word_bits(), rom.bits())),
            ("prescale c2, c1", format!("{}, {} (x 2^-{})", core.c2(), core.c1(), core.frac_bits())),
        ];
        match self.arch {
            Arch::Pipelined => {
                d.extend(self.timing().header());
                d.push(("resolve", self.resolve.name().to_string()));
                d.push(("front-steps", self.pipe.front_steps.to_string()));
                d.push(("rom-register", self.pipe.rom_register.to_string()));
                d.push(("iteration-stages", self.pipe.iteration_stages.to_string()));
                d.push(("control-copies", self.pipe.control_copies.to_string()));
            }
            Arch::Iterative => {
                d.extend(self.timing().header());
                d.push(("rom-register", self.pipe.rom_register.to_string()));
            }
        }
        d.push(("target", self.pipe.target.name().to_string()));
        if let Some(l) = self.dp16kd() {
            d.push(("rom block RAM", format!("{} DP16KD (x{}, {} bank(s) x {} columns), output register on: the ROM's read takes {} cycles", l.blocks.len(), l.width, l.banks, l.columns, self.pipe.rom_cycles())));
        }
        let bounds: Vec<String> =
            core.config().modes.iter().map(|&m| format!("{m}: {:.3}", core.bound(m).ulps)).collect();
        d.push(("error bound (ulps)", bounds.join(", ")));
        d
    }

    /// The ROM's layout over DP16KD block RAMs, with `--target ecp5` (checked to fit by
    /// [`CordicRtl::check`]).
    pub fn dp16kd(&self) -> Option<Dp16kdLayout> {
        (self.pipe.target == Target::Ecp5).then(|| Dp16kdLayout::of(self.core.rom()).ok()).flatten()
    }

    pub(super) fn module_names(&self) -> Vec<&'static str> {
        let mut v = vec![];
        if self.gating == Gating::Latch {
            v.push("icg");
        }
        if self.core.config().adder != AdderStyle::Tree {
            v.extend(["csa", "compress4"]);
        }
        if self.core.config().adder == AdderStyle::Redundant {
            v.push("csnorm");
        }
        let split = self.split_iterations();
        if split {
            v.extend(["add4a", "add4b"]);
        } else {
            v.push("add4");
        }
        v.extend(["add2", "shr", "angle"]);
        if self.core.config().phi_range.has_err() {
            v.push("range");
        }
        // With --front-steps the top module holds the staged recoding itself.
        if self.front_stages() == 0 {
            v.push("front");
        }
        v.push("rom");
        v.extend(if split { &["rota", "rotb"][..] } else { &["rotate"][..] });
        if self.arch == Arch::Iterative {
            v.push("atan");
        }
        v.push("finish");
        v
    }
}

impl Emitter for CordicRtl {
    // Its name; the core inside the AXI4-Stream wrapper.
    name_and_streamed!(self, {
        let c = self.core.config();
        AxisCore {
            arch: self.arch,
            a: c.angle_bits,
            ib: self.core.iters_bits(),
            w: c.width,
            err: c.phi_range.has_err(),
            interval: if self.arch == Arch::Iterative { self.iterative_exprs().1 } else { "1".into() },
            timing: self.timing(),
            what: "3D CORDIC",
            params: c.parameters(),
            opts: self.axis,
        }
    });

    fn own_modules(&self) -> Result<Vec<GeneratedFile>> {
        let t = templates(&[TEMPLATES, &crate::rtl::range::TEMPLATES[..]].concat())?;
        let mut ctx = self.context();
        let params = self.core.config().parameters();
        let derived = self.derived();
        let mut files = Vec::new();
        let mut emit = |tpl: &str, module: String, ctx: &mut tera::Context| -> Result<()> {
            files.push(crate::rtl::emit::module_file(&t, tpl, &module, "3D CORDIC", &params, &derived, ctx)?);
            Ok(())
        };
        for m in self.module_names() {
            if m == "shr" && self.arch == Arch::Iterative {
                // Two shifters from one template: by R + j and by 2R + 2j.
                let r = self.core.config().rom_iterations;
                for (sfx, base, step) in [("1", r, 1), ("2", 2 * r, 2)] {
                    ctx.insert("sfx", sfx);
                    ctx.insert("base", &base);
                    ctx.insert("step", &step);
                    emit("shri", format!("{}_shr{sfx}", self.name), &mut ctx)?;
                }
                ctx.remove("sfx");
                continue;
            }
            if m == "rom" && self.pipe.target == Target::Ecp5 {
                ctx.insert("ram", &Dp16kdLayout::of(self.core.rom())?);
                emit("rom_dp16kd", format!("{}_rom", self.name), &mut ctx)?;
                ctx.remove("ram");
                continue;
            }
            emit(m, format!("{}_{m}", self.name), &mut ctx)?;
        }
        emit(self.arch.name(), self.name.clone(), &mut ctx)?;
        if self.pipe.target == Target::Ecp5 {
            // The primitive's model, for simulation only (under sim/, which synthesis skips).
            let names: Vec<String> = (0..super::bram::INITVALS).map(super::bram::initval_name).collect();
            ctx.insert("initvals", &names);
            let mut model = crate::rtl::emit::module_file(&t, "dp16kd_model", "DP16KD", "3D CORDIC", &params, &derived, &mut ctx)?;
            model.path = format!("{}{}", testbench::params::SIM_MODEL_DIR, model.path);
            files.insert(0, model);
        }
        Ok(files)
    }

    fn own_pipeline(&self) -> crate::rtl::emit::Pipeline {
        let c = self.core.config();
        let (r, n) = (c.rom_iterations, c.iterations);
        let st = |l: String, w: String| (l, w);
        let mut stages = Vec::new();
        let k = self.pipe.front_steps;
        for f in 0..self.front_stages() {
            let (a, b) = (f * k, ((f + 1) * k).min(r));
            stages.push(st(format!("rec {a}-{}", b - 1), format!("angle recoding, steps {a}..{}: one chain of residual adders, registered", b - 1)));
        }
        stages.push(st("ROM".into(), format!("the input edge: the ROM address from the recoded angles, the entry of the first {r} iterations")));
        if self.pipe.target == Target::Ecp5 {
            stages.push(st("RAM out".into(), "the DP16KD block RAM's output register".into()));
            stages.push(st("ROM reg".into(), "the ROM words, registered after the block RAM".into()));
        } else if self.pipe.rom_register {
            stages.push(st("ROM reg".into(), "the ROM's read register (block RAM)".into()));
        }
        let interval;
        let mut repeat = None;
        match self.arch {
            Arch::Pipelined => {
                for i in r..n {
                    if self.split_iterations() {
                        stages.push(st(format!("it {i}a"), format!("iteration {i}: shifts and the first adder levels")));
                        stages.push(st(format!("it {i}b"), format!("iteration {i}: the last adder level")));
                    } else {
                        stages.push(st(format!("it {i}"), format!("iteration {i}: shifts, the 3D rotation's additions, the angle residuals")));
                    }
                }
                stages.push(st("out".into(), "the output stage: resolve, round, saturate".into()));
                interval = "1".to_string();
            }
            Arch::Iterative => {
                repeat = Some((stages.len(), format!("iters - {r}")));
                stages.push(st(format!("it {r}.."), "the iteration stage, reused: barrel shifters, additions, residuals; one iteration per cycle".into()));
                stages.push(st("out".into(), "resolve, round, saturate (the next vector starts here)".into()));
                interval = self.iterative_exprs().1;
            }
        }
        let latency = match self.arch {
            Arch::Pipelined => self.latency().to_string(),
            Arch::Iterative => self.iterative_exprs().0,
        };
        crate::rtl::emit::Pipeline { stages, repeat, latency, interval }
    }

    fn own_params(&self) -> Result<Params> {
        let core = &self.core;
        let c = core.config();
        let rom = core.rom();
        let bounds: Vec<_> = (c.rom_iterations..=c.iterations).map(|m| core.bound(m)).collect();
        let (a, w, ib) = (c.angle_bits, c.width, core.iters_bits());
        let ports = match self.arch {
            Arch::Pipelined => ports(&[("clk", 1), ("rst", 1), ("ce", 1), ("in_valid", 1), ("theta", a), ("phi", a), ("iters", ib)], &[&[("out_valid", 1), ("x", w), ("y", w), ("z", w)][..], crate::rtl::range::err_port(c.phi_range).as_slice()].concat()),
            Arch::Iterative => ports(&[("clk", 1), ("rst", 1), ("ce", 1), ("start", 1), ("theta", a), ("phi", a), ("iters", ib)], &[&[("busy", 1), ("done", 1), ("x", w), ("y", w), ("z", w)][..], crate::rtl::range::err_port(c.phi_range).as_slice()].concat()),
        };
        let mut derived = serde_json::to_value(core.derived_values())?;
        derived["shift_bits"] = json!(self.shift_bits());
        let mut p = own_params("cordic", &self.name, self.arch.name(), c, derived, &self.modules()?)?;
        p.ports = Some(ports);
        (p.latency, p.cycles) = { let (l, cy) = self.timing().cycles(); (l, Some(cy)) };
        p.power = Some(self.power_spec());
        p.core_fields = fields(json!({
            "clock_gating": self.gating.name(),
            "resolve": if self.arch == Arch::Pipelined { Some(self.resolve.name()) } else { None },
            "front_steps": self.pipe.front_steps,
            "rom_register": self.pipe.rom_register,
            "target": self.pipe.target.name(),
            "rom_cycles": self.pipe.rom_cycles(),
            "iteration_stages": self.pipe.iteration_stages,
            "control_copies": self.pipe.control_copies,
            "config_hash": c.hash(),
            "rom": {
                "entries": rom.entries().len(),
                "words": 6,
                "word_bits": rom.word_bits(),
                "bits": rom.bits(),
                "packed_bits": rom.packed().bits(),
            },
            "error_bound": bounds,
        }));
        Ok(p)
    }
}
