//! The Verilog emitter of the vector interpolator: the DDA top in front of the pipelined
//! CORDIC, whose modules (named `<name>_cordic*`) come from the CORDIC emitter.

use golden::cordic::AnglePorts;
use anyhow::Result;
use golden::interp::Interp;
use serde_json::json;

use crate::rtl::cordic::CordicRtl;
use crate::rtl::axis::AxisVinterp;
use testbench::params::Params;

use crate::rtl::emit::{fields, hex_literal, own_params, render, templates, verilog_header, Arch, GeneratedFile, VERILOG_FOOTER};
use crate::rtl::interface::{name_and_streamed, Emitter};

const TEMPLATES: &[(&str, &str)] = &[("vinterp", include_str!("../../templates/vinterp/vinterp.v.tera"))];

/// A vector-interpolator package.
#[derive(Clone, Debug)]
pub struct VinterpRtl {
    pub interp: Interp,
    /// The CORDIC behind the DDA.
    pub arch: Arch,
    pub name: String,
    /// The ports: the core's own, or an AXI4-Stream wrapper (the core inside as `<name>_core`).
    pub interface: crate::rtl::interface::Interface,
    /// The device the CORDIC's ROM is written for.
    pub target: crate::rtl::cordic::Target,
}

impl VinterpRtl {
    /// The CORDIC inside.
    pub fn cordic(&self) -> CordicRtl {
        let pipe = crate::rtl::cordic::Pipelining { target: self.target, ..Default::default() };
        CordicRtl::new(self.interp.cordic().clone(), self.arch, format!("{}_cordic", self.name)).with_pipelining(pipe)
    }

    /// The name of a preset's package, or a descriptive one.
    pub fn default_name(interp: &Interp, arch: Arch, preset: Option<golden::cordic::Preset>) -> String {
        let suffix = if arch == Arch::Iterative { "_iterative" } else { "" };
        match preset {
            Some(p) => format!("vinterp_{}{suffix}", p.name()),
            None => {
                let c = interp.config();
                format!("vinterp_w{}_s{}_d{}{suffix}_{}", c.cordic.width, c.step_bits, c.dda_frac_bits, &interp.config().hash()[..6])
            }
        }
    }

    /// Cycles from a step's issue to its vector: the pipelined CORDIC's latency, or the
    /// iterative one's at its most iterations (N - R + 2).
    pub fn latency(&self) -> u32 {
        self.cordic().latency()
    }

    /// The top module's timing per mode: its CORDIC's, a vector per step.
    pub fn timing(&self) -> crate::rtl::emit::Timing {
        self.cordic().timing()
    }

    /// Cycles per vector at most: 1 (pipelined) or N - R + 1 (iterative: a step is issued in
    /// the CORDIC's resolve cycle).
    pub fn cycles_per_vector(&self) -> u32 {
        match self.arch {
            Arch::Pipelined => 1,
            Arch::Iterative => self.cordic().iterative_interval(self.interp.config().cordic.iterations),
        }
    }

    fn parameters(&self) -> Vec<(&'static str, String)> {
        let c = self.interp.config();
        let mut p = c.cordic.parameters();
        p.push(("step-bits", c.step_bits.to_string()));
        p.push(("dda-frac-bits", c.dda_frac_bits.to_string()));
        p
    }
}

/// What the interpolator's template reads (the CORDIC inside has its own context). `<x>1` is
/// `<x> - 1`, the top bit index of an `<x>`-bit bus.
#[derive(serde::Serialize)]
struct VinterpContext {
    /// The package's (and top module's) name.
    m: String,
    /// Angle bits A of the CORDIC.
    a: u32,
    a1: u32,
    /// Fraction bits of the DDA's angle accumulators.
    d: u32,
    /// Bits of a span's step count.
    s: u32,
    s1: u32,
    /// Top bit of the CORDIC's runtime iteration count.
    ib1: u32,
    /// Output width W.
    w: u32,
    /// The CORDIC's ROM iterations R and iterations N.
    r: u32,
    n_iter: u32,
    /// Most steps of a span.
    max_steps: u32,
    /// Cycles from a span's start to its first vector.
    latency: u32,
    /// The CORDIC's architecture.
    arch: &'static str,
    /// One half in the accumulators' fraction, as theta's and phi's literal.
    half_t: String,
    half_p: String,
    /// The elevation limit pi/2 and its negation, at A + 1 bits and at A bits.
    pm_lit: String,
    npm_lit: String,
    pm_a: String,
    npm_a: String,
    /// The accumulators' load values: the start angles with D zero fraction bits.
    load_t: String,
    load_p: String,
    header: String,
    footer: &'static str,
}

impl Emitter for VinterpRtl {
    /// The DDA issues a step each cycle the CORDIC takes one; the CORDIC's pipeline follows.
    fn own_pipeline(&self) -> crate::rtl::emit::Pipeline {
        let mut p = self.cordic().pipeline();
        if let Some(first) = p.stages.first_mut() {
            first.1 = format!("the DDA issues the step's theta and phi; {}", first.1);
        }
        p
    }

    // Its name; the interpolator inside the AXI4-Stream wrapper.
    name_and_streamed!(self, {
        let it = &self.interp;
        let c = it.config();
        AxisVinterp {
            arch: self.arch,
            a: c.cordic.angle_bits,
            dtheta_bits: it.dtheta_bits(),
            dphi_bits: it.dphi_bits(),
            s: c.step_bits,
            ib: it.cordic().iters_bits(),
            w: c.cordic.width,
            latency: self.latency(),
            timing: self.timing(),
            params: self.parameters(),
        }
    });

    fn own_modules(&self) -> Result<Vec<GeneratedFile>> {
        let mut files = self.cordic().modules()?;
        let it = &self.interp;
        let core = it.cordic();
        let c = it.config();
        let (a, d) = (c.cordic.angle_bits, c.dda_frac_bits);
        let pm = core.phi_max_raw();
        let t = templates(TEMPLATES)?;
        let half = (1i64 << d) >> 1;
        let zeros = if d > 0 { format!(", {d}'d0") } else { String::new() };
        let derived = vec![
            ("increment bits", format!("dtheta {}, dphi {}", it.dtheta_bits(), it.dphi_bits())),
            ("latency", format!("{} cycles", self.latency())),
            ("polar bound", format!("{:.3e} rad", it.polar_bound())),
        ];
        let context = VinterpContext {
            m: self.name.clone(),
            a,
            a1: a - 1,
            d,
            s: c.step_bits,
            s1: c.step_bits - 1,
            ib1: core.iters_bits() - 1,
            w: c.cordic.width,
            r: c.cordic.rom_iterations,
            n_iter: c.cordic.iterations,
            max_steps: it.max_steps(),
            latency: self.latency(),
            arch: self.arch.name(),
            half_t: hex_literal(half, a + d),
            half_p: hex_literal(half, a + d + 1),
            pm_lit: hex_literal(pm, a + 1),
            npm_lit: hex_literal(-pm, a + 1),
            pm_a: hex_literal(pm, a),
            npm_a: hex_literal(-pm, a),
            load_t: format!("{{ theta0{zeros} }}"),
            load_p: format!("{{ phi0[{}], phi0{zeros} }}", a - 1),
            header: verilog_header(&self.name, "vector interpolator", &self.parameters(), &derived),
            footer: VERILOG_FOOTER,
        };
        let ctx = tera::Context::from_serialize(&context)?;
        let mut text = render(&t, "vinterp", &ctx)?;
        text.push('\n');
        files.push(GeneratedFile { path: format!("{}.v", self.name), contents: text });
        Ok(files)
    }

    fn own_params(&self) -> Result<Params> {
        let it = &self.interp;
        let c = it.config();
        let mut cordic = serde_json::to_value(self.cordic().params()?)?;
        if let Some(o) = cordic.as_object_mut() {
            o.remove("modules");
        }
        let derived = json!({
            "iters_bits": it.cordic().iters_bits(),
            "dtheta_bits": it.dtheta_bits(),
            "dphi_bits": it.dphi_bits(),
            "max_steps": it.max_steps(),
            "polar_bound_rad": it.polar_bound(),
        });
        let mut p = own_params("vinterp", &self.name, self.arch.name(), c, derived, &self.modules()?)?;
        (p.latency, p.cycles) = { let (l, cy) = self.timing().cycles(); (l, Some(cy)) };
        p.core_fields = fields(json!({ "cordic": cordic }));
        Ok(p)
    }
}
