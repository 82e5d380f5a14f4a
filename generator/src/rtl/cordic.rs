//! The Verilog emitter of the 3D CORDIC: every module of a package, from the validated golden
//! core (widths, elementary angles, ROM contents all come from [`golden::cordic::Cordic`]).

use anyhow::{Context as _, Result};
use golden::cordic::{AdderStyle, Cordic, Preset, WORD_NAMES};
use serde::Serialize;
use serde_json::json;

use testbench::power::{GroupRule, PowerSpec};

use crate::rtl::emit::{bits_for, Arch, hex_literal, render, templates, verilog_header, Emitter, GeneratedFile, GENERATOR, VERILOG_FOOTER};

/// How registers with an enable are clocked.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Gating {
    /// A multiplexer in front of each flip-flop (FPGA-friendly; the clock still reaches it).
    #[default]
    None,
    /// A latch-based clock gate per register group (`<name>_icg`), for ASIC targets whose
    /// library has no enable flip-flop: held registers get no clock at all.
    Latch,
}

golden::str_enum!(Gating { None = "none", Latch = "latch" });

/// Where the pipelined core resolves (adds the carry-save pair, rounds, saturates) the state of
/// a vector that runs fewer than N iterations.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub enum Resolve {
    /// In the first stage the vector does not run, by a finish of that stage's own; the stages
    /// after it carry the W-bit result (3W bits instead of the 6(W + G + 1)-bit state): the
    /// lower modes switch far less, for one finish per stage more area.
    #[default]
    Early,
    /// In the output stage only: every stage carries the finished state on (the smaller core).
    Output,
}

golden::str_enum!(Resolve { Early = "early", Output = "output" });

impl Resolve {
    /// What a package's default name gets appended: `_ro` for `output`, nothing for the default.
    pub fn name_suffix(self) -> &'static str {
        match self {
            Resolve::Early => "",
            Resolve::Output => "_ro",
        }
    }
}

impl Gating {
    /// What a gated package's default name gets appended (`_cg`), nothing otherwise.
    pub fn name_suffix(self) -> &'static str {
        match self {
            Gating::None => "",
            Gating::Latch => "_cg",
        }
    }
}

const TEMPLATES: &[(&str, &str)] = &[
    ("icg", include_str!("../../templates/cordic/icg.v.tera")),
    ("csa", include_str!("../../templates/cordic/csa.v.tera")),
    ("compress4", include_str!("../../templates/cordic/compress4.v.tera")),
    ("csnorm", include_str!("../../templates/cordic/csnorm.v.tera")),
    ("add4", include_str!("../../templates/cordic/add4.v.tera")),
    ("add2", include_str!("../../templates/cordic/add2.v.tera")),
    ("shr", include_str!("../../templates/cordic/shr.v.tera")),
    ("shri", include_str!("../../templates/cordic/shri.v.tera")),
    ("angle", include_str!("../../templates/cordic/angle.v.tera")),
    ("front", include_str!("../../templates/cordic/front.v.tera")),
    ("rom", include_str!("../../templates/cordic/rom.v.tera")),
    ("rom_reg", include_str!("../../templates/cordic/rom_reg.v.tera")),
    ("decision_ports", include_str!("../../templates/cordic/decision_ports.v.tera")),
    ("decision_tp", include_str!("../../templates/cordic/decision_tp.v.tera")),
    ("rotate", include_str!("../../templates/cordic/rotate.v.tera")),
    ("add4a", include_str!("../../templates/cordic/add4a.v.tera")),
    ("add4b", include_str!("../../templates/cordic/add4b.v.tera")),
    ("rota", include_str!("../../templates/cordic/rota.v.tera")),
    ("rotb", include_str!("../../templates/cordic/rotb.v.tera")),
    ("atan", include_str!("../../templates/cordic/atan.v.tera")),
    ("finish", include_str!("../../templates/cordic/finish.v.tera")),
    ("pipelined", include_str!("../../templates/cordic/pipelined.v.tera")),
    ("iterative", include_str!("../../templates/cordic/iterative.v.tera")),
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
    pub interface: crate::rtl::emit::Interface,
}

/// The pipelined core's extra pipeline registers: what trades cycles of latency for a shorter
/// clock period (every choice bit-exact with the same golden model; only the latency changes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Pipelining {
    /// The angle recoding in front of the ROM in pipeline stages of this many angle steps each
    /// (0: all R steps in the ROM's cycle): ceil(R / K) cycles more of latency, one chain of K
    /// residual adders per cycle, and a registered ROM address.
    pub front_steps: u32,
    /// Register the ROM's output before stage 0 (a block RAM's read register): one cycle
    /// more, the RAM's clock-to-output apart from stage 1's logic.
    pub rom_register: bool,
    /// Pipeline stages per iteration, 1 or 2. With 2 the shifts and the first adder levels of
    /// an iteration take one cycle and its last adder level the next (N - R cycles more).
    pub iteration_stages: u32,
    /// Each stage's control bits (valid, live; run and continue between an iteration's two
    /// halves) and decision signs as one register per word they steer, so that no control net
    /// drives more than one word's operands (FPGA routing; a few flip-flops more per stage, no
    /// cycle more).
    pub control_copies: bool,
}

impl Default for Pipelining {
    fn default() -> Pipelining {
        Pipelining { front_steps: 0, rom_register: false, iteration_stages: 1, control_copies: false }
    }
}

impl Pipelining {
    /// What a package's default name gets appended: `_fs<K>` for the front-end stages, `_rr`
    /// for the ROM read register, `_is2` for two stages per iteration, `_cc` for the control
    /// copies.
    pub fn suffix(&self) -> String {
        let fs = if self.front_steps > 0 { format!("_fs{}", self.front_steps) } else { String::new() };
        let is = if self.iteration_stages > 1 { format!("_is{}", self.iteration_stages) } else { String::new() };
        fs + if self.rom_register { "_rr" } else { "" } + &is + if self.control_copies { "_cc" } else { "" }
    }
}

#[derive(Serialize)]
struct Term {
    op: String,
    neg: &'static str,
}

#[derive(Serialize)]
struct Sum {
    word: &'static str,
    terms: Vec<Term>,
}

#[derive(Serialize)]
struct Shift {
    word: &'static str,
    suffix: &'static str,
    /// The shifter module (`shr`, or the iterative core's `shr1` / `shr2`), its amount port
    /// and what drives it.
    module: &'static str,
    amount_port: &'static str,
    amount: &'static str,
}

#[derive(Serialize)]
struct Stage {
    k: u32,
    i: u32,
    prev: u32,
    alpha: String,
    last: bool,
    next_last: bool,
    words: Vec<&'static str>,
}

impl CordicRtl {
    /// A package without clock gating.
    pub fn new(core: Cordic, arch: Arch, name: String) -> CordicRtl {
        CordicRtl { core, arch, name, gating: Gating::None, resolve: Resolve::default(), pipe: Pipelining::default(), interface: Default::default() }
    }

    /// With the ports of `interface` (`axis`: the core becomes `<name>_core` inside an
    /// AXI4-Stream wrapper named `<name>`).
    pub fn with_interface(self, interface: crate::rtl::emit::Interface) -> CordicRtl {
        CordicRtl { interface, ..self }
    }

    /// The core inside the AXI4-Stream wrapper, and what the wrapper needs of it.
    fn axis_core(&self) -> Option<(CordicRtl, crate::rtl::axis::AxisCore)> {
        (self.interface == crate::rtl::emit::Interface::Axis).then(|| {
            let inner = CordicRtl { name: format!("{}_core", self.name), interface: crate::rtl::emit::Interface::Ce, ..self.clone() };
            let c = self.core.config();
            let spec = crate::rtl::axis::AxisCore {
                arch: self.arch,
                a: c.angle_bits,
                ib: self.core.iters_bits(),
                w: c.width,
                interval: if self.arch == Arch::Iterative { self.iterative_exprs().1 } else { "1".into() },
                timing: self.timing(),
            };
            (inner, spec)
        })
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
        let only = "the pipelined core's option (the iterative core reads its ROM in the cycle of the start and runs every iteration through one stage)";
        if p.front_steps > 0 {
            anyhow::ensure!(self.arch == Arch::Pipelined, "invalid parameter `front-steps`: {only}");
            anyhow::ensure!(self.core.config().rom_iterations > 0, "invalid parameter `front-steps`: with R = 0 there is no angle recoding in front of the ROM to pipeline");
        }
        anyhow::ensure!(
            (1..=2).contains(&p.iteration_stages),
            "invalid parameter `iteration-stages`: {} (1 or 2 pipeline stages per iteration)",
            p.iteration_stages
        );
        anyhow::ensure!(!(p.iteration_stages > 1 && self.arch != Arch::Pipelined), "invalid parameter `iteration-stages`: {only}");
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
        let t = templates(TEMPLATES)?;
        let mut ctx = self.context();
        let module = format!("{}_rom_reg", self.name);
        ctx.insert("header", &verilog_header(&module, "3D CORDIC", &self.core.config().parameters(), &self.derived()));
        ctx.insert("footer", VERILOG_FOOTER);
        let mut text = render(&t, "rom_reg", &ctx)?;
        text.push('\n');
        Ok(vec![rom, GeneratedFile { path: format!("{module}.v"), contents: text }])
    }

    /// Pipelined latency in cycles: the front-end stages, the ROM stage, the ROM read register,
    /// N - R iterations of one or two stages each, the output stage.
    /// The iterative core's latency at its most iterations is the same number.
    pub fn latency(&self) -> u32 {
        let c = self.core.config();
        (c.iterations - c.rom_iterations) * self.pipe.iteration_stages + 2 + self.front_stages() + self.pipe.rom_register as u32
    }

    /// The iterative core's cycles from a start to its result at `iters` (clamped to R..N as
    /// the RTL does): the load (and the ROM read register's cycle), one per iteration
    /// R..iters-1, the resolve.
    pub fn iterative_latency(&self, iters: u32) -> u32 {
        self.iterative_interval(iters) + 1
    }

    /// The iterative core's cycles between starts of back-to-back vectors at `iters`: its
    /// latency less the resolve cycle, in which the next vector starts.
    pub fn iterative_interval(&self, iters: u32) -> u32 {
        let c = self.core.config();
        iters.clamp(c.rom_iterations, c.iterations) - c.rom_iterations + 1 + self.pipe.rom_register as u32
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
    fn split_iterations(&self) -> bool {
        self.pipe.iteration_stages > 1 && self.arch == Arch::Pipelined
    }

    /// Bits of the shift-amount ports (hold 2(N-1)).
    fn shift_bits(&self) -> u32 {
        bits_for(2 * (self.core.config().iterations as u64 - 1))
    }

    /// The iterative core's last iteration count j = i - R: N - 1 - R (0 when the ROM holds
    /// every iteration).
    fn iteration_count_max(&self) -> u32 {
        let c = self.core.config();
        c.iterations.saturating_sub(c.rom_iterations + 1)
    }

    fn derived(&self) -> Vec<(&'static str, String)> {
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
        let bounds: Vec<String> =
            core.config().modes.iter().map(|&m| format!("{m}: {:.3}", core.bound(m).ulps)).collect();
        d.push(("error bound (ulps)", bounds.join(", ")));
        d
    }

    fn module_names(&self) -> Vec<&'static str> {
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

    fn context(&self) -> tera::Context {
        let core = &self.core;
        let c = core.config();
        let n = core.state_bits();
        let rb = core.residual_bits();
        let rw = core.rom_word_bits();
        let r = c.rom_iterations;
        let redundant = c.adder == AdderStyle::Redundant;
        let kb = self.shift_bits();
        let ib = core.iters_bits();
        let g = c.guard_bits;
        let qb = n + 1 - g;
        let mut ctx = tera::Context::new();
        ctx.insert("m", &self.name);
        ctx.insert("n", &n);
        ctx.insert("n1", &(n - 1));
        ctx.insert("rb", &rb);
        ctx.insert("rb1", &(rb - 1));
        ctx.insert("a", &c.angle_bits);
        ctx.insert("a1", &(c.angle_bits - 1));
        ctx.insert("ab", &(2 * r + 1));
        ctx.insert("ab1", &(2 * r));
        ctx.insert("rw", &rw);
        ctx.insert("rw1", &(rw - 1));
        ctx.insert("ib", &ib);
        ctx.insert("ib1", &(ib - 1));
        ctx.insert("kb", &kb);
        ctx.insert("kb1", &(kb - 1));
        ctx.insert("w", &c.width);
        ctx.insert("g", &g);
        ctx.insert("ga", &c.angle_guard_bits);
        ctx.insert("frac", &core.frac_bits());
        ctx.insert("r", &r);
        ctx.insert("n_iter", &c.iterations);
        ctx.insert("adder", c.adder.name());
        ctx.insert("rounding", c.rounding.name());
        ctx.insert("shift_rounding", c.shift_rounding.name());
        ctx.insert("redundant", &redundant);
        ctx.insert("gated", &(self.gating == Gating::Latch));
        ctx.insert("early", &(self.resolve == Resolve::Early));
        #[derive(Serialize)]
        struct FrontStage {
            k: u32,
            lo: u32,
            hi: u32,
            last: bool,
            valid_in: String,
            steps: Vec<Step>,
        }
        let fk = self.pipe.front_steps;
        let fstages: Vec<FrontStage> = if fk == 0 || self.arch != Arch::Pipelined {
            Vec::new()
        } else {
            let p = self.front_stages();
            (1..=p)
                .map(|k| {
                    let (lo, hi) = ((k - 1) * fk, (k * fk).min(r));
                    FrontStage {
                        k,
                        lo,
                        hi,
                        last: k == p,
                        valid_in: if k == 1 { "in_valid".into() } else { format!("fe{}_valid", k - 1) },
                        steps: (lo..hi).map(|i| Step { i, alpha: hex_literal(core.alpha()[i as usize], rb) }).collect(),
                    }
                })
                .collect()
        };
        ctx.insert("fstages", &fstages);
        ctx.insert("fk", &fk);
        ctx.insert("rom_reg", &self.pipe.rom_register);
        ctx.insert("rr", &(self.pipe.rom_register as u32));
        ctx.insert("parts", &if redundant { vec!["_s", "_c"] } else { vec![""] });
        ctx.insert("words", &WORD_NAMES);
        let parts: &[&str] = if redundant { &["_s", "_c"] } else { &[""] };
        let out_ports: Vec<String> = WORD_NAMES.iter().flat_map(|w| parts.iter().map(move |p| format!("{w}{p}_next"))).collect();
        ctx.insert("out_ports", &out_ports);
        ctx.insert("all_words", &WORD_NAMES);
        ctx.insert("state_words", &WORD_NAMES);
        ctx.insert("out_words", &["x", "y", "z"]);
        ctx.insert("qb1", &(qb - 1));
        ctx.insert("sat_max", &hex_literal((1i64 << (c.width - 1)) - 1, qb));
        ctx.insert("sat_min", &hex_literal(-(1i64 << (c.width - 1)), qb));
        ctx.insert("max_hex", &format!("{:x}", (1u64 << (c.width - 1)) - 1));
        ctx.insert("min_hex", &format!("{:x}", 1u64 << (c.width - 1)));
        ctx.insert("latency", &self.latency());
        // Rotation datapath: the shifted operands and the sums, in the golden model's order.
        // The iterative core shifts by k = R + j (j counts its iterations): the constant R is
        // wiring, and a barrel shifter has only the levels of j.
        let iter_arch = self.arch == Arch::Iterative;
        let sh = |word, suffix, k: &'static str| {
            if iter_arch {
                Shift { word, suffix, module: if suffix == "1" { "shr1" } else { "shr2" }, amount_port: "j", amount: "j" }
            } else {
                Shift { word, suffix, module: "shr", amount_port: "k", amount: k }
            }
        };
        let shifts: Vec<Shift> = ["x", "y", "u", "v", "z", "w"]
            .into_iter()
            .map(|w| sh(w, "1", "k"))
            .chain(["x", "y", "u", "v"].into_iter().map(|w| sh(w, "2", "k2")))
            .collect();
        ctx.insert("iter_arch", &iter_arch);
        let j_max = self.iteration_count_max();
        let jb = bits_for(j_max as u64);
        ctx.insert("jb", &jb);
        ctx.insert("jb1", &(jb - 1));
        ctx.insert("j_max", &j_max);
        ctx.insert("shifts", &shifts);
        let t = |op: &str, neg: &'static str| Term { op: op.to_string(), neg };
        let sums = vec![
            Sum { word: "x", terms: vec![t("u1", "p_neg"), t("y1", "~t_neg"), t("v2", "~tp_neg")] },
            Sum { word: "y", terms: vec![t("v1", "p_neg"), t("x1", "t_neg"), t("u2", "tp_neg")] },
            Sum { word: "z", terms: vec![t("w1", "~p_neg")] },
            Sum { word: "u", terms: vec![t("x1", "~p_neg"), t("v1", "~t_neg"), t("y2", "tp_neg")] },
            Sum { word: "v", terms: vec![t("y1", "~p_neg"), t("u1", "t_neg"), t("x2", "~tp_neg")] },
            Sum { word: "w", terms: vec![t("z1", "p_neg")] },
        ];
        // --iteration-stages 2: the ports between the two halves of an iteration (x, y, u, v as
        // add4a's partial results, z and w finished), and the slots in which a vector that
        // does not run the stage carries its x, y, z (--resolve output).
        let split = self.split_iterations();
        let hparts: Vec<&str> = if redundant { vec!["_p0_s", "_p0_c", "_p1_s", "_p1_c"] } else { vec!["_p0", "_p1"] };
        let mut h_ports = Vec::new();
        let mut h_carry = std::collections::BTreeMap::new();
        let mut s_carry = std::collections::BTreeMap::new();
        for sum in &sums {
            let four = sum.terms.len() == 3;
            for hp in if four { &hparts } else { parts } {
                h_ports.push(format!("{}_h{hp}", sum.word));
            }
            if ["x", "y", "z"].contains(&sum.word) {
                for p in parts {
                    let slot = format!("{}_h{}{p}", sum.word, if four { "_p0" } else { "" });
                    h_carry.insert(slot.clone(), format!("{}{p}", sum.word));
                    s_carry.insert(format!("{}{p}", sum.word), slot);
                }
            }
        }
        ctx.insert("split", &split);
        ctx.insert("copies", &(self.arch == Arch::Pipelined && self.pipe.control_copies));
        // The copies' groups: one per word, `a` for the residuals and iters.
        ctx.insert("cgroups", &WORD_NAMES.iter().copied().chain(["a"]).collect::<Vec<_>>());
        ctx.insert("hparts", &hparts);
        ctx.insert("h_ports", &h_ports);
        ctx.insert("h_carry", &h_carry);
        ctx.insert("s_carry", &s_carry);
        ctx.insert("sums", &sums);
        #[derive(Serialize)]
        struct Step {
            i: u32,
            alpha: String,
        }
        let alpha = |i: u32| hex_literal(core.alpha()[i as usize], rb);
        ctx.insert("steps", &(0..r).map(|i| Step { i, alpha: alpha(i) }).collect::<Vec<_>>());
        #[derive(Serialize)]
        struct Alpha {
            i: u32,
            value: String,
        }
        ctx.insert("alphas", &(r..c.iterations).map(|i| Alpha { i, value: alpha(i) }).collect::<Vec<_>>());
        let rom: Vec<Vec<String>> =
            core.rom().entries().iter().map(|e| e.iter().map(|&v| hex_literal(v, rw)).collect()).collect();
        ctx.insert("rom", &rom);
        ctx.insert("entries", &core.rom().entries().len());
        ctx.insert("bits", &core.rom().bits());
        let rom_ext: std::collections::BTreeMap<&str, String> = WORD_NAMES
            .iter()
            .map(|&w| (w, if n == rw { format!("rom_{w}") } else { format!("{{ {{{}{{rom_{w}[{}]}}}}, rom_{w} }}", n - rw, rw - 1) }))
            .collect();
        ctx.insert("rom_ext", &rom_ext);
        let count = c.iterations - r;
        let stages: Vec<Stage> = (0..count)
            .map(|j| Stage {
                k: j + 1,
                i: r + j,
                prev: j,
                alpha: alpha(r + j),
                last: j + 1 == count,
                next_last: j + 2 == count,
                words: if j + 1 == count { vec!["x", "y", "z"] } else { WORD_NAMES.to_vec() },
            })
            .collect();
        ctx.insert("stages", &stages);
        ctx.insert("last", &count);
        ctx
    }
}

impl CordicRtl {
    /// How the power flow splits this core into parts: the modules kept apart through mapping
    /// and the name rules of each group (the names the templates give).
    pub fn power_spec(&self) -> PowerSpec {
        let m = &self.name;
        let g = |name: String, prefixes: &[&str], frontend: bool| GroupRule { name, prefixes: prefixes.iter().map(|p| p.to_string()).collect(), frontend };
        let mut keep = vec![format!("{m}_rom"), format!("{m}_finish")];
        if self.front_stages() == 0 {
            keep.push(format!("{m}_front"));
        }
        if self.gating == Gating::Latch {
            keep.push(format!("{m}_icg"));
        }
        if self.arch == Arch::Iterative {
            // The iterative core's datapath modules take no constant inputs: keeping them apart
            // through mapping costs nothing and names every one of their cells.
            keep.extend(["rotate", "angle", "atan"].iter().map(|x| format!("{m}_{x}")));
        }
        let mut front: Vec<String> = ["u_front.", "coarse", "fe0_", "u_fe_", "v_in", "a_in", "rt_in", "rp_in", "it_in"].iter().map(|s| s.to_string()).collect();
        for k in 1..=self.front_stages() {
            front.extend([format!("fe{k}_"), format!("fr{k}_"), format!("efe{k}"), format!("u_cg_fe{k}."), format!("gclk_fe{k}")]);
        }
        let front: Vec<&str> = front.iter().map(String::as_str).collect();
        let mut groups = vec![g("front end".into(), &front, true)];
        let c = self.core.config();
        match self.arch {
            Arch::Pipelined => {
                groups.push(g(
                    "ROM and stage 0".into(),
                    &["u_rom.", "rom_", "romr_", "rq_", "erq", "u_cgrq.", "gclkrq", "v_s0", "it_s0", "rt_s0", "rp_s0", "s0_", "e0", "e0a", "u_cg0.", "u_cg0a.", "gclk0", "gclk0a"],
                    true,
                ));
                for k in 1..=(c.iterations - c.rom_iterations) {
                    let ps: Vec<String> = ["u_rot_", "u_rota_", "u_rotb_", "u_at_", "u_ap_", "u_cg_v", "u_cg_a", "u_cg_hd", "u_cg_ha", "u_cg_hr"]
                        .iter()
                        .map(|p| format!("{p}{k}."))
                        .chain(["s", "o", "n", "h", "pa"].iter().map(|p| format!("{p}{k}_")))
                        .chain(["fi", "q"].iter().map(|p| format!("{p}{k}_")))
                        .chain(["u_fx_", "u_cg_r"].iter().map(|p| format!("{p}{k}{}", if *p == "u_fx_" { "_" } else { "." })))
                        .chain(
                            [
                                "run_", "cont_", "ev_", "ea_", "ex_", "er_", "fin_", "t_neg_", "p_neg_", "rt_next_", "rp_next_", "gclk_v", "gclk_a", "gclk_r",
                                "ehd_", "ehr_", "evb_", "eab_", "exb_", "erb_", "gclk_hd", "gclk_ha", "gclk_hr",
                            ]
                                .iter()
                                .map(|p| format!("{p}{k}")),
                        )
                        .collect();
                    let ps: Vec<&str> = ps.iter().map(String::as_str).collect();
                    groups.push(g(format!("stage {k} (iteration {})", c.rom_iterations + k - 1), &ps, false));
                }
                groups.push(g("finish and output".into(), &["u_fin_", "q_", "f_", "x", "y", "z", "out_valid", "eo", "u_cg_o.", "gclk_o"], false));
            }
            Arch::Iterative => {
                groups.push(g("ROM".into(), &["u_rom.", "rom_", "romr_", "rq_", "pend", "take", "erq", "u_cgrq.", "gclkrq", "l_start", "l_iters", "l_rt", "l_rp"], true));
                groups.push(g(
                    "iteration stage".into(),
                    &["u_rot.", "u_at.", "u_ap.", "u_atan.", "s_", "n_", "i", "j", "it", "rt", "rp", "alpha", "t_neg", "p_neg", "rt_next", "rp_next", "last", "has_iter", "running", "u_cg_s.", "gclk_s", "es"],
                    false,
                ));
                groups.push(g("final state, finish and output".into(), &["u_fin_", "f_", "fin", "ef", "u_cg_f.", "gclk_f", "q_", "x", "y", "z", "done", "eo", "u_cg_o.", "gclk_o"], false));
            }
        }
        PowerSpec { keep, groups, unit: "vector".into() }
    }
}

impl Emitter for CordicRtl {
    fn name(&self) -> &str {
        &self.name
    }

    fn modules(&self) -> Result<Vec<GeneratedFile>> {
        if let Some((inner, spec)) = self.axis_core() {
            let mut files = inner.modules()?;
            files.push(crate::rtl::axis::wrapper(&self.name, &inner.name, &spec, "3D CORDIC", &self.core.config().parameters())?);
            return Ok(files);
        }
        let t = templates(TEMPLATES)?;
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
            emit(m, format!("{}_{m}", self.name), &mut ctx)?;
        }
        emit(self.arch.name(), self.name.clone(), &mut ctx)?;
        Ok(files)
    }

    fn pipeline(&self) -> crate::rtl::emit::Pipeline {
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
        if self.pipe.rom_register {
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
        let p = crate::rtl::emit::Pipeline { stages, repeat, latency, interval };
        if self.interface == crate::rtl::emit::Interface::Axis {
            return p.behind_skid("m_axis_tvalid");
        }
        p
    }

    fn clocks(&self) -> Vec<crate::rtl::emit::Clock> {
        self.interface.clocks()
    }

    fn params_json(&self) -> Result<serde_json::Value> {
        if let Some((inner, spec)) = self.axis_core() {
            return Ok(crate::rtl::axis::wrap_params(inner.params_json()?, &self.name, &inner.name, crate::rtl::axis::layout(&spec), Some(&spec.timing)));
        }
        let core = &self.core;
        let c = core.config();
        let rom = core.rom();
        let bounds: Vec<_> = (c.rom_iterations..=c.iterations).map(|m| core.bound(m)).collect();
        let ports = match self.arch {
            Arch::Pipelined => json!({
                "inputs": {"clk": 1, "rst": 1, "ce": 1, "in_valid": 1, "theta": c.angle_bits, "phi": c.angle_bits, "iters": core.iters_bits()},
                "outputs": {"out_valid": 1, "x": c.width, "y": c.width, "z": c.width},
            }),
            Arch::Iterative => json!({
                "inputs": {"clk": 1, "rst": 1, "ce": 1, "start": 1, "theta": c.angle_bits, "phi": c.angle_bits, "iters": core.iters_bits()},
                "outputs": {"busy": 1, "done": 1, "x": c.width, "y": c.width, "z": c.width},
            }),
        };
        let mut derived = serde_json::to_value(core.derived_values())?;
        derived["shift_bits"] = json!(self.shift_bits());
        let mut v = json!({
            "generator": GENERATOR,
            "core": "cordic",
            "name": self.name,
            "top": self.name,
            "arch": self.arch.name(),
            "clock_gating": self.gating.name(),
            "resolve": if self.arch == Arch::Pipelined { Some(self.resolve.name()) } else { None },
            "front_steps": self.pipe.front_steps,
            "rom_register": self.pipe.rom_register,
            "iteration_stages": self.pipe.iteration_stages,
            "control_copies": self.pipe.control_copies,
            "config": c,
            "config_hash": c.hash(),
            "derived": derived,
            "ports": ports,
            "rom": {
                "entries": rom.entries().len(),
                "words": 6,
                "word_bits": rom.word_bits(),
                "bits": rom.bits(),
                "packed_bits": rom.packed().bits(),
            },
            "error_bound": bounds,
            "modules": self.modules()?.iter().map(|f| f.path.clone()).collect::<Vec<_>>(),
            "power": self.power_spec(),
        });
        if let Some(o) = v.as_object_mut() {
            o.extend(self.timing().json());
        }
        Ok(v)
    }
}
