//! The Verilog emitter of the 3D CORDIC: every module of a package, from the validated golden
//! core (widths, elementary angles, ROM contents all come from [`golden::cordic::Cordic`]).

use anyhow::{Context as _, Result};
use golden::cordic::{AdderStyle, Cordic, Preset, WORD_NAMES};
use serde::Serialize;
use serde_json::json;

use testbench::power::{GroupRule, PowerSpec};

use crate::emit::{bits_for, hex_literal, render, templates, verilog_header, Emitter, GeneratedFile, GENERATOR, VERILOG_FOOTER};

/// The two architectures.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Arch {
    /// One stage per iteration after the ROM, one vector per clock.
    Pipelined,
    /// One stage reused, start/busy/done.
    Iterative,
}

impl Arch {
    pub const ALL: [Arch; 2] = [Arch::Pipelined, Arch::Iterative];
    pub fn name(self) -> &'static str {
        match self {
            Arch::Pipelined => "pipelined",
            Arch::Iterative => "iterative",
        }
    }
}

impl std::str::FromStr for Arch {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "pipelined" => Ok(Arch::Pipelined),
            "iterative" => Ok(Arch::Iterative),
            _ => Err(format!("`{s}` is not one of: pipelined, iterative")),
        }
    }
}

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
    ("icg", include_str!("../templates/cordic/icg.v.tera")),
    ("csa", include_str!("../templates/cordic/csa.v.tera")),
    ("compress4", include_str!("../templates/cordic/compress4.v.tera")),
    ("csnorm", include_str!("../templates/cordic/csnorm.v.tera")),
    ("add4", include_str!("../templates/cordic/add4.v.tera")),
    ("add2", include_str!("../templates/cordic/add2.v.tera")),
    ("shr", include_str!("../templates/cordic/shr.v.tera")),
    ("angle", include_str!("../templates/cordic/angle.v.tera")),
    ("front", include_str!("../templates/cordic/front.v.tera")),
    ("rom", include_str!("../templates/cordic/rom.v.tera")),
    ("rom_reg", include_str!("../templates/cordic/rom_reg.v.tera")),
    ("rotate", include_str!("../templates/cordic/rotate.v.tera")),
    ("atan", include_str!("../templates/cordic/atan.v.tera")),
    ("finish", include_str!("../templates/cordic/finish.v.tera")),
    ("pipelined", include_str!("../templates/cordic/pipelined.v.tera")),
    ("iterative", include_str!("../templates/cordic/iterative.v.tera")),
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
    /// The pipelined core's angle recoding in pipeline stages of this many angle steps each
    /// (0: all R steps in the ROM's cycle, the default): ceil(R / K) cycles more of latency,
    /// one chain of K residual adders per cycle, and a registered ROM address.
    pub front_steps: u32,
    /// The pipelined core registers the ROM's output before stage 0 (a block RAM's read
    /// register): one cycle more, the RAM's clock-to-output apart from stage 1's logic.
    pub rom_register: bool,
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
        CordicRtl { core, arch, name, gating: Gating::None, resolve: Resolve::default(), front_steps: 0, rom_register: false }
    }

    pub fn with_gating(self, gating: Gating) -> CordicRtl {
        CordicRtl { gating, ..self }
    }

    pub fn with_resolve(self, resolve: Resolve) -> CordicRtl {
        CordicRtl { resolve, ..self }
    }

    /// With the front end in stages of `front_steps` angle steps (pipelined core only:
    /// [`CordicRtl::check`] says so).
    pub fn with_front_steps(self, front_steps: u32) -> CordicRtl {
        CordicRtl { front_steps, ..self }
    }

    /// With the ROM read register (pipelined core only).
    pub fn with_rom_register(self, rom_register: bool) -> CordicRtl {
        CordicRtl { rom_register, ..self }
    }

    /// Pipeline stages of the front end: ceil(R / K), 0 without --front-steps.
    pub fn front_stages(&self) -> u32 {
        if self.front_steps == 0 { 0 } else { self.core.config().rom_iterations.div_ceil(self.front_steps) }
    }

    /// The choices that do not go together, as an error naming the flag.
    pub fn check(&self) -> Result<()> {
        anyhow::ensure!(
            !(self.rom_register && self.arch != Arch::Pipelined),
            "invalid parameter `rom-register`: the pipelined core's option (the iterative core reads its ROM in the cycle of the start)"
        );
        if self.front_steps > 0 {
            anyhow::ensure!(
                self.arch == Arch::Pipelined,
                "invalid parameter `front-steps`: the pipelined core's option (the iterative core reads its ROM in the cycle of the start)"
            );
            anyhow::ensure!(self.core.config().rom_iterations > 0, "invalid parameter `front-steps`: with R = 0 there is no angle recoding in front of the ROM to pipeline");
        }
        Ok(())
    }

    /// What a package's default name gets appended for the front-end stages (`_fs<K>`) and
    /// the ROM read register (`_rr`).
    pub fn front_suffix(front_steps: u32, rom_register: bool) -> String {
        let fs = if front_steps > 0 { format!("_fs{front_steps}") } else { String::new() };
        fs + if rom_register { "_rr" } else { "" }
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

    /// Pipelined latency in cycles: the ROM stage, N - R iteration stages, the output stage.
    /// The iterative core's latency at its most iterations is the same number.
    pub fn latency(&self) -> u32 {
        let c = self.core.config();
        c.iterations - c.rom_iterations + 2 + self.front_stages() + self.rom_register as u32
    }

    /// The iterative core's cycles from a start to its result at `iters` (clamped to R..N as
    /// the RTL does): the load, one per iteration R..iters-1, the resolve.
    pub fn iterative_latency(&self, iters: u32) -> u32 {
        self.iterative_interval(iters) + 1
    }

    /// The iterative core's cycles between starts of back-to-back vectors at `iters`: its
    /// latency less the resolve cycle, in which the next vector loads.
    pub fn iterative_interval(&self, iters: u32) -> u32 {
        let c = self.core.config();
        iters.clamp(c.rom_iterations, c.iterations) - c.rom_iterations + 1
    }

    /// Bits of the shift-amount ports (hold 2(N-1)).
    fn shift_bits(&self) -> u32 {
        bits_for(2 * (self.core.config().iterations as u64 - 1))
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
                d.push(("latency", format!("{} cycles", self.latency())));
                d.push(("resolve", self.resolve.name().to_string()));
                d.push(("front-steps", self.front_steps.to_string()));
                d.push(("rom-register", self.rom_register.to_string()));
            }
            Arch::Iterative => {
                let r = core.config().rom_iterations;
                d.push(("latency", format!("iters - {r} + 2 cycles")));
                d.push(("cycles per vector", format!("iters - {r} + 1")));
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
        v.extend(["add4", "add2", "shr", "angle"]);
        // With --front-steps the top module holds the staged recoding itself.
        if self.front_stages() == 0 {
            v.push("front");
        }
        v.extend(["rom", "rotate"]);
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
        let fk = self.front_steps;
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
        ctx.insert("rom_reg", &(self.rom_register && self.arch == Arch::Pipelined));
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
        let shifts: Vec<Shift> = ["x", "y", "u", "v", "z", "w"]
            .into_iter()
            .map(|w| Shift { word: w, suffix: "1", amount: "k" })
            .chain(["x", "y", "u", "v"].into_iter().map(|w| Shift { word: w, suffix: "2", amount: "k2" }))
            .collect();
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
        ctx.insert("k_of_i", &if kb == ib { "i".to_string() } else { format!("{{ {}'d0, i }}", kb - ib) });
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
                    let ps: Vec<String> = ["u_rot_", "u_at_", "u_ap_", "u_cg_v", "u_cg_a"]
                        .iter()
                        .map(|p| format!("{p}{k}."))
                        .chain(["s", "o", "n"].iter().map(|p| format!("{p}{k}_")))
                        .chain(["fi", "q"].iter().map(|p| format!("{p}{k}_")))
                        .chain(["u_fx_", "u_cg_r"].iter().map(|p| format!("{p}{k}{}", if *p == "u_fx_" { "_" } else { "." })))
                        .chain(
                            ["run_", "cont_", "ev_", "ea_", "ex_", "er_", "fin_", "t_neg_", "p_neg_", "rt_next_", "rp_next_", "gclk_v", "gclk_a", "gclk_r"]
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
                groups.push(g("ROM".into(), &["u_rom.", "rom_"], true));
                groups.push(g(
                    "iteration stage".into(),
                    &["u_rot.", "u_at.", "u_ap.", "u_atan.", "s_", "n_", "i", "it", "rt", "rp", "alpha", "t_neg", "p_neg", "rt_next", "rp_next", "last", "has_iter", "running", "u_cg_s.", "gclk_s", "es"],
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
        let t = templates(TEMPLATES)?;
        let mut ctx = self.context();
        let params = self.core.config().parameters();
        let derived = self.derived();
        let mut files = Vec::new();
        let mut emit = |tpl: &str, module: String, ctx: &mut tera::Context| -> Result<()> {
            files.push(crate::emit::module_file(&t, tpl, &module, "3D CORDIC", &params, &derived, ctx)?);
            Ok(())
        };
        for m in self.module_names() {
            emit(m, format!("{}_{m}", self.name), &mut ctx)?;
        }
        emit(self.arch.name(), self.name.clone(), &mut ctx)?;
        Ok(files)
    }

    fn params_json(&self) -> Result<serde_json::Value> {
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
        Ok(json!({
            "generator": GENERATOR,
            "core": "cordic",
            "name": self.name,
            "top": self.name,
            "arch": self.arch.name(),
            "clock_gating": self.gating.name(),
            "resolve": if self.arch == Arch::Pipelined { Some(self.resolve.name()) } else { None },
            "front_steps": self.front_steps,
            "rom_register": self.rom_register,
            "config": c,
            "config_hash": c.hash(),
            "derived": derived,
            "ports": ports,
            "latency": match self.arch {
                Arch::Pipelined => json!(self.latency()),
                Arch::Iterative => json!(format!("iters - {} + 2", c.rom_iterations)),
            },
            "cycles_per_vector": match self.arch {
                Arch::Pipelined => "1".to_string(),
                Arch::Iterative => format!("iters - {} + 1", c.rom_iterations),
            },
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
        }))
    }
}
