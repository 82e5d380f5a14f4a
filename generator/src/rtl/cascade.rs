//! The Verilog emitter of the 2D-CORDIC cascade (the baseline the 3D CORDIC is compared with):
//! every module of a package, from the validated golden [`golden::cascade::Cascade`] (widths,
//! elementary angles, prescale and the canonical digits of the z scale all come from it). The
//! adders, shifters, angle steps and the finish are the 3D CORDIC's templates at the cascade's
//! widths.

use anyhow::Result;
use golden::cascade::Cascade;
use golden::cordic::Preset;
use serde::Serialize;
use serde_json::json;

use testbench::power::{GroupRule, PowerSpec};

use crate::rtl::axis::AxisCore;
use testbench::params::Params;

use crate::rtl::emit::{bits_for, fields, hex_literal, own_params, ports, templates, Arch, GeneratedFile};
use crate::rtl::interface::{name_and_streamed, Emitter};

const TEMPLATES: &[(&str, &str)] = &[
    ("add2", include_str!("../../templates/cordic/add2.v.tera")),
    ("shr", include_str!("../../templates/cordic/shr.v.tera")),
    ("angle", include_str!("../../templates/cordic/angle.v.tera")),
    ("finish", include_str!("../../templates/cordic/finish.v.tera")),
    ("iter", include_str!("../../templates/cascade/iter.v.tera")),
    ("cascade", include_str!("../../templates/cascade/cascade.v.tera")),
];

/// What the package's modules are called in reports.
const CORE: &str = "2D-CORDIC cascade";

/// A cascade package to emit.
#[derive(Clone, Debug)]
pub struct CascadeRtl {
    pub core: Cascade,
    pub name: String,
    /// The ports: the core's own (clock enable), or an AXI4-Stream wrapper around it.
    pub interface: crate::rtl::interface::Interface,
    /// The AXI4-Stream wrapper's options (with `interface` axis).
    pub axis: crate::rtl::axis::AxisOptions,
}

#[derive(Serialize, Clone)]
struct Stage {
    k: u32,
    i: u32,
    prev: u32,
    alpha: String,
    has_r: bool,
}

#[derive(Serialize, Clone)]
struct ZOp {
    what: String,
    t: String,
    left: bool,
    amount: u32,
    first: bool,
    acc_in: String,
    acc: String,
    neg: &'static str,
}

#[derive(Serialize, Clone)]
struct AzStage {
    k: u32,
    i: u32,
    prev: u32,
    alpha: String,
    has_r: bool,
    valid_in: String,
    ysrc: String,
    zops: Vec<ZOp>,
    acc_out: String,
    carry_y: bool,
}

impl CascadeRtl {
    /// A package with the core's own ports.
    pub fn new(core: Cascade, name: String) -> CascadeRtl {
        CascadeRtl { core, name, interface: Default::default(), axis: Default::default() }
    }

    /// The package name a preset gets in `hdl_out/`, or a descriptive one for other configs.
    pub fn default_name(core: &Cascade, preset: Option<Preset>) -> String {
        let c = core.config();
        match preset {
            Some(p) => format!("cordic2d_cascade_{}", p.name()),
            None => format!("cordic2d_cascade_w{}_n{}_{}", c.width, c.iterations, &c.hash()[..6]),
        }
    }

    /// Latency in cycles: N per core and the output stage.
    pub fn latency(&self) -> u32 {
        self.core.latency()
    }

    /// The core module's timing: each mode (its iterations per core) at the same latency, a
    /// vector per cycle.
    pub fn timing(&self) -> crate::rtl::emit::Timing {
        crate::rtl::emit::Timing { modes: self.core.modes().into_iter().map(|m| (m, self.latency(), 1)).collect(), formula: None }
    }

    /// Bits of the iters input, 0 for a cascade without one.
    fn iters_bits(&self) -> u32 {
        if self.core.has_iters() { self.core.iters_bits() } else { 0 }
    }

    /// z-scale digits per azimuth stage: the digits spread evenly, first stages first.
    fn digits_per_stage(&self) -> usize {
        self.core.digits().len().div_ceil(self.core.config().iterations as usize)
    }

    /// Bits of the z shifter's amount port (holds the largest right shift).
    fn z_shift_bits(&self) -> u32 {
        let (f, zg) = (self.core.frac_bits(), self.core.z_guard_bits());
        let most = self.core.digits().iter().map(|d| -d.shift(f, zg)).max().unwrap_or(0).max(1);
        bits_for(most as u64)
    }

    fn has_right_shift(&self) -> bool {
        let (f, zg) = (self.core.frac_bits(), self.core.z_guard_bits());
        self.core.digits().iter().any(|d| d.shift(f, zg) < 0)
    }

    fn derived(&self) -> Vec<(&'static str, String)> {
        let c = &self.core;
        let b = c.bound();
        let digits: Vec<String> = c.digits().iter().map(|d| format!("{}2^{}", if d.neg { "-" } else { "+" }, d.exp as i64 - c.frac_bits() as i64)).collect();
        let mut d = vec![("arch", "pipelined".to_string())];
        d.extend(self.timing().header());
        d.extend([
            ("config-hash", c.config().hash()),
            ("frac-bits", c.frac_bits().to_string()),
            ("state-bits", c.state_bits().to_string()),
            ("residual-bits", c.residual_bits().to_string()),
            ("z-bits", format!("{} ({} z guard bits)", c.z_bits(), c.z_guard_bits())),
            ("prescale c0", format!("{} (x 2^-{})", c.c0(), c.frac_bits())),
            ("z scale K", format!("{} (x 2^-{}) = {}", c.z_scale(), c.frac_bits(), digits.join(" "))),
        ]);
        if c.has_iters() {
            let per: Vec<String> = c.modes().into_iter().map(|m| format!("{m}: {:.3}", c.bound_at(m).ulps)).collect();
            d.push(("error bound (ulps) per mode", per.join(", ")));
        } else {
            d.push(("error bound (ulps)", format!("{:.3}", b.ulps)));
        }
        d
    }

    /// The context every module of the package starts from.
    fn context(&self) -> CascadeContext {
        let core = &self.core;
        let c = core.config();
        let n = core.state_bits();
        let rb = core.residual_bits();
        let nz = core.z_bits();
        let zg = core.z_guard_bits();
        let g = c.guard_bits;
        let kb = bits_for((c.iterations - 1).max(1) as u64);
        let alpha = |i: u32| hex_literal(core.alpha()[i as usize], rb);
        let nn = c.iterations;
        let elev: Vec<Stage> = (2..=nn).map(|k| Stage { k, i: k - 1, prev: k - 1, alpha: alpha(k - 1), has_r: k < nn }).collect();
        // The z terms, spread over the azimuth stages.
        let (f, per) = (core.frac_bits(), self.digits_per_stage());
        let digits = core.digits();
        let mut azim = Vec::new();
        let mut acc_prev = String::new();
        for k in 1..=nn {
            let lo = ((k - 1) as usize * per).min(digits.len());
            let hi = (k as usize * per).min(digits.len());
            let ysrc = if k == 1 { format!("e{nn}_y") } else { format!("z{}_y", k - 1) };
            let mut zops = Vec::new();
            for (j, d) in digits.iter().enumerate().take(hi).skip(lo) {
                let s = d.shift(f, zg);
                let acc = format!("zacc{j}");
                zops.push(ZOp {
                    what: format!("{}2^{}", if d.neg { "-" } else { "+" }, d.exp as i64 - f as i64),
                    t: format!("zt{j}"),
                    left: s >= 0,
                    amount: s.unsigned_abs() as u32,
                    first: j == 0,
                    acc_in: acc_prev.clone(),
                    acc: acc.clone(),
                    neg: if d.neg { "1'b1" } else { "1'b0" },
                });
                acc_prev = acc;
            }
            let acc_out = if zops.is_empty() { format!("z{}_acc", k - 1) } else { acc_prev.clone() };
            // Later stages read the accumulator from this stage's register.
            acc_prev = format!("z{k}_acc");
            azim.push(AzStage {
                k,
                i: k - 1,
                prev: k - 1,
                alpha: alpha(k - 1),
                has_r: k < nn,
                valid_in: if k == 1 { format!("e{nn}_valid") } else { format!("a{}_valid", k - 1) },
                ysrc,
                zops,
                acc_out,
                carry_y: hi < digits.len(),
            });
        }
        let ib = core.iters_bits();
        CascadeContext {
            range: crate::rtl::range::RangeContext::of(c.phi_range),
            modes: core.has_iters(),
            carry_n: core.has_iters() && nn > 1,
            ib,
            ib1: ib - 1,
            m: self.name.clone(),
            n,
            n1: n - 1,
            nz,
            nz1: nz - 1,
            zg,
            rb,
            rb1: rb - 1,
            a: c.angle_bits,
            a1: c.angle_bits - 1,
            w: c.width,
            g,
            ga: c.angle_guard_bits,
            frac: core.frac_bits(),
            n_iter: c.iterations,
            kb,
            kb1: kb - 1,
            kbz: self.z_shift_bits(),
            adder: "tree",
            add2_what: "of the 2D iterations",
            redundant: false,
            rounding: c.rounding.name(),
            shift_rounding: c.shift_rounding.name(),
            latency: self.latency(),
            c0: core.c0(),
            c0_hex: hex_literal(core.c0(), n),
            neg_c0_hex: hex_literal(-core.c0(), n),
            m_scale: core.z_scale(),
            digits: core.digits().to_vec(),
            alpha0: alpha(0),
            elev,
            azim,
            sfx: None,
            finish: None,
        }
    }

    /// The finish template's variables at a word width `bits` dropping `drop` bits.
    fn finish_ctx(&self, ctx: &mut CascadeContext, bits: u32, drop: u32) {
        let w = self.core.config().width;
        let qb = bits + 1 - drop;
        ctx.n = bits;
        ctx.n1 = bits - 1;
        ctx.g = drop;
        ctx.frac = self.core.frac_bits() + bits - self.core.state_bits();
        ctx.finish = Some(FinishContext {
            qb1: qb - 1,
            sat_max: hex_literal((1i64 << (w - 1)) - 1, qb),
            sat_min: hex_literal(-(1i64 << (w - 1)), qb),
            max_hex: format!("{:x}", (1u64 << (w - 1)) - 1),
            min_hex: format!("{:x}", 1u64 << (w - 1)),
        });
    }

    /// How the power flow splits the cascade: the elevation core, the azimuth core, the z
    /// scaling and the output stage.
    pub fn power_spec(&self) -> PowerSpec {
        let n = self.core.config().iterations;
        let g = |name: &str, prefixes: Vec<String>| GroupRule { name: name.into(), prefixes, frontend: false };
        let per_stage = |core: &str, fixed: &[&str]| -> Vec<String> {
            let mut v: Vec<String> = fixed.iter().map(|p| p.to_string()).collect();
            for k in 1..=n {
                v.extend([format!("{core}{k}_"), format!("u_{core}{k}."), format!("u_{core}{k}"), format!("x_{core}{k}"), format!("y_{core}{k}"), format!("r_{core}{k}")]);
            }
            v
        };
        let mut z: Vec<String> = vec!["zy_".into()];
        for j in 0..self.core.digits().len() {
            z.extend([format!("zt{j}"), format!("u_zt{j}."), format!("zacc{j}"), format!("u_zacc{j}.")]);
        }
        for k in 1..=n {
            z.push(format!("z{k}_"));
        }
        PowerSpec {
            keep: vec![format!("{}_finish", self.name), format!("{}_finish_z", self.name), format!("{}_iter", self.name)],
            groups: vec![
                g("elevation core", per_stage("e", &["phi_r", "d_e1"])),
                g("azimuth core", per_stage("a", &["coarse", "th_r", "d_a1", "neg_y_a1"])),
                g("z scaling", z),
                g("finish and output", ["u_fin_", "f_", "x", "y", "z", "out_valid"].iter().map(|p| p.to_string()).collect()),
            ],
            unit: "vector".into(),
        }
    }
}

/// What the cascade's templates read; a module's own widths replace the package's (the z
/// word's shifter and adder, the two finishes). `<x>1` is `<x> - 1`.
#[derive(Serialize, Clone)]
struct CascadeContext {
    /// The elevation range handling.
    #[serde(flatten)]
    range: crate::rtl::range::RangeContext,
    /// The core has an iters input; its stages carry it (it has more than one iteration per
    /// core); the input's bits.
    modes: bool,
    carry_n: bool,
    ib: u32,
    ib1: u32,
    /// The package's (and top module's) name.
    m: String,
    /// Bits of a state word (of the module's word: the z word's for the `_z` modules).
    n: u32,
    n1: u32,
    /// Bits of the z word and its guard bits.
    nz: u32,
    nz1: u32,
    zg: u32,
    /// Bits of an angle residual.
    rb: u32,
    rb1: u32,
    /// Angle bits A, output width W, guard bits G (the bits a finish drops), angle guard bits.
    a: u32,
    a1: u32,
    w: u32,
    g: u32,
    ga: u32,
    /// Fraction bits of the module's word.
    frac: u32,
    /// Iterations N of each core.
    n_iter: u32,
    /// Bits of a shift amount (of the z word's shifter: `kbz`).
    kb: u32,
    kb1: u32,
    kbz: u32,
    adder: &'static str,
    /// What the two-input adder module adds, for its header.
    add2_what: &'static str,
    redundant: bool,
    rounding: &'static str,
    shift_rounding: &'static str,
    /// Cycles from input to result.
    latency: u32,
    /// The elevation core's start value c0 = 2^F / K^2, as a number and as literals.
    c0: i64,
    c0_hex: String,
    neg_c0_hex: String,
    /// The z scale M = round(K 2^F) and its canonical signed digits.
    m_scale: i64,
    digits: Vec<golden::cascade::Digit>,
    /// The first elementary angle.
    alpha0: String,
    /// The elevation core's stages after the first, and the azimuth core's with the z terms.
    elev: Vec<Stage>,
    azim: Vec<AzStage>,
    /// `_z` for the z word's modules.
    #[serde(skip_serializing_if = "Option::is_none")]
    sfx: Option<&'static str>,
    /// A finish module's rounding and saturation.
    #[serde(flatten)]
    finish: Option<FinishContext>,
}

/// A finish's part of [`CascadeContext`]: the resolved word's top bit and the saturation bounds.
#[derive(Serialize, Clone)]
struct FinishContext {
    qb1: u32,
    sat_max: String,
    sat_min: String,
    max_hex: String,
    min_hex: String,
}

impl Emitter for CascadeRtl {
    // Its name; the core inside the AXI4-Stream wrapper.
    name_and_streamed!(self, {
        let c = self.core.config();
        AxisCore { arch: Arch::Pipelined, a: c.angle_bits, ib: self.iters_bits(), w: c.width, err: c.phi_range.has_err(), interval: "1".into(), timing: self.timing(), what: CORE, params: c.parameters(), opts: self.axis }
    });

    fn own_modules(&self) -> Result<Vec<GeneratedFile>> {
        let t = templates(&[TEMPLATES, &crate::rtl::range::TEMPLATES[..]].concat())?;
        let params = self.core.config().parameters();
        let derived = self.derived();
        let base = self.context();
        let mut files = Vec::new();
        let mut emit = |tpl: &str, module: String, ctx: &CascadeContext| -> Result<()> {
            let mut ctx = tera::Context::from_serialize(ctx)?;
            files.push(crate::rtl::emit::module_file(&t, tpl, &module, CORE, &params, &derived, &mut ctx)?);
            Ok(())
        };
        let m = &self.name;
        let (n, nz) = (self.core.state_bits(), self.core.z_bits());
        for (tpl, sfx) in [("shr", ""), ("add2", ""), ("angle", ""), ("iter", "")] {
            emit(tpl, format!("{m}_{tpl}{sfx}"), &base)?;
        }
        if self.core.config().phi_range.has_err() {
            emit("range", format!("{m}_range"), &base)?;
        }
        // The z word's shifter and adder: the same templates at its width.
        let mut zctx = base.clone();
        zctx.sfx = Some("_z");
        zctx.n = nz;
        zctx.n1 = nz - 1;
        zctx.add2_what = "of the z scaling (shift-add by the digits of K)";
        if self.has_right_shift() {
            let kbz = self.z_shift_bits();
            zctx.kb = kbz;
            zctx.kb1 = kbz - 1;
            emit("shr", format!("{m}_shr_z"), &zctx)?;
        }
        if self.core.digits().len() > 1 {
            emit("add2", format!("{m}_add2_z"), &zctx)?;
        }
        let mut fctx = base.clone();
        self.finish_ctx(&mut fctx, n, self.core.config().guard_bits);
        emit("finish", format!("{m}_finish"), &fctx)?;
        let mut fz = base.clone();
        fz.sfx = Some("_z");
        self.finish_ctx(&mut fz, nz, self.core.config().guard_bits + self.core.z_guard_bits());
        emit("finish", format!("{m}_finish_z"), &fz)?;
        emit("cascade", m.clone(), &base)?;
        Ok(files)
    }

    fn own_pipeline(&self) -> crate::rtl::emit::Pipeline {
        let n = self.core.config().iterations;
        let mut stages = vec![("in".to_string(), "the input edge: coarse rotation of the azimuth, (c0, 0) into the elevation core".to_string())];
        for i in 0..n {
            stages.push((format!("el {i}"), format!("elevation core, iteration {i}")));
        }
        for i in 0..n {
            stages.push((format!("az {i}"), format!("azimuth core, iteration {i}; z scaled by K digit by digit beside it")));
        }
        if self.latency() as usize > stages.len() {
            stages.push(("out".into(), "resolve, round, saturate".into()));
        }
        crate::rtl::emit::Pipeline { stages, repeat: None, latency: self.latency().to_string(), interval: "1".into() }
    }

    fn own_params(&self) -> Result<Params> {
        let core = &self.core;
        let c = core.config();
        let (a, w) = (c.angle_bits, c.width);
        let mut p = own_params("cascade", &self.name, "pipelined", c, serde_json::to_value(core.derived_values())?, &self.modules()?)?;
        let mut inputs = vec![("clk", 1), ("rst", 1), ("ce", 1), ("in_valid", 1), ("theta", a), ("phi", a)];
        if core.has_iters() {
            inputs.push(("iters", core.iters_bits()));
        }
        let mut outputs = vec![("out_valid", 1), ("x", w), ("y", w), ("z", w)];
        outputs.extend(crate::rtl::range::err_port(c.phi_range));
        p.ports = Some(ports(&inputs, &outputs));
        (p.latency, p.cycles) = { let (l, cy) = self.timing().cycles(); (l, Some(cy)) };
        p.power = Some(self.power_spec());
        let bounds: Vec<_> = core.modes().into_iter().map(|m| core.bound_at(m)).collect();
        p.core_fields = fields(json!({"config_hash": c.hash(), "error_bound": bounds}));
        Ok(p)
    }
}
