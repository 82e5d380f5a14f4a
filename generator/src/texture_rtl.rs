//! The Verilog emitter of the texture filter: the `bilinear` unit (paper arithmetic with its
//! MAC reductions, or lerp8), the level blend, the glitch-free clock multiplexer, and the
//! `dual_bilinear` top with the DVS mode controller.

use anyhow::Result;
use golden::texture::{FilterConfig, FilterUnit, TexturePreset};
use serde_json::json;

use testbench::power::{GroupRule, PowerSpec};

use crate::cordic_rtl::Gating;
use crate::emit::{bits_for, hex_literal, render, templates, verilog_header, Emitter, GeneratedFile, GENERATOR, VERILOG_FOOTER};

const TEMPLATES: &[(&str, &str)] = &[
    ("bilinear_paper", include_str!("../templates/texture/bilinear_paper.v.tera")),
    ("bilinear_lerp8", include_str!("../templates/texture/bilinear_lerp8.v.tera")),
    ("blend", include_str!("../templates/texture/blend.v.tera")),
    ("clkmux", include_str!("../templates/texture/clkmux.v.tera")),
    ("dual", include_str!("../templates/texture/dual.v.tera")),
    ("icg", include_str!("../templates/cordic/icg.v.tera")),
];

/// Pipeline stages of a bilinear unit.
pub const BILINEAR_LATENCY: u32 = 4;

/// Default tag width of the presets (pixel identifiers that travel with the pixels).
pub const DEFAULT_TAG_BITS: u32 = 16;
/// Default clk_core cycles the controller waits after raising the supply.
pub const DEFAULT_SETTLE_CYCLES: u32 = 4;

/// A dual-bilinear texture filter package.
#[derive(Clone, Debug)]
pub struct TextureRtl {
    pub unit: FilterUnit,
    pub name: String,
    /// Bits of the pixel tags.
    pub tag_bits: u32,
    /// clk_core cycles between raising the supply and returning to clk_full.
    pub settle_cycles: u32,
    /// Clock gating of the bilinear units' registers (paper arithmetic).
    pub gating: Gating,
    /// The filter's own ports, or an AXI4-Stream wrapper around them.
    pub interface: crate::axis_rtl::Interface,
}

impl TextureRtl {
    /// How the power flow splits the unit into parts (the instance names of `dual.v.tera`).
    pub fn power_spec(&self) -> PowerSpec {
        let m = &self.name;
        let g = |name: &str, prefixes: &[&str]| GroupRule { name: name.into(), prefixes: prefixes.iter().map(|p| p.to_string()).collect(), frontend: false };
        let mut keep = vec![format!("{m}_bilinear"), format!("{m}_blend"), format!("{m}_clkmux")];
        if self.gating == Gating::Latch {
            keep.push(format!("{m}_icg"));
        }
        PowerSpec {
            keep,
            groups: vec![
                g("bilinear unit a", &["u_a.", "bil_a"]),
                g("bilinear unit b", &["u_b.", "bil_b"]),
                g("level blend", &["u_blend.", "blend_y"]),
                g("clock multiplexer", &["u_mux.", "clk_core"]),
            ],
            unit: "pixel".into(),
        }
    }

    /// A package with the default tag width and settle time.
    pub fn new(unit: FilterUnit, name: String) -> TextureRtl {
        TextureRtl { unit, name, tag_bits: DEFAULT_TAG_BITS, settle_cycles: DEFAULT_SETTLE_CYCLES, gating: Gating::None, interface: crate::axis_rtl::Interface::Ce }
    }

    /// Check the emitter's own parameters.
    pub fn validate(&self) -> Result<()> {
        anyhow::ensure!((1..=32).contains(&self.tag_bits), "invalid parameter `tag-bits`: {} is outside 1..=32", self.tag_bits);
        anyhow::ensure!((1..=255).contains(&self.settle_cycles), "invalid parameter `settle-cycles`: {} is outside 1..=255", self.settle_cycles);
        anyhow::ensure!(
            self.gating == Gating::None || self.unit.config().arith == golden::texture::Arith::Paper,
            "invalid parameter `clock-gating`: latch gating is generated for the paper arithmetic only (this unit is lerp8)"
        );
        Ok(())
    }

    /// The preset's package name, or a descriptive one.
    pub fn default_name(cfg: &FilterConfig, preset: Option<TexturePreset>) -> String {
        match preset {
            Some(p) => format!("texture_{}", p.name().replace('-', "_")),
            None => format!(
                "texture_{}_b{}_c{}_f{}_k{}_n{}",
                cfg.arith.name(),
                cfg.texel_bits,
                cfg.channels,
                cfg.frac_bits,
                cfg.weight_threshold,
                cfg.merge_msbs
            ),
        }
    }

    /// Cycles from an accepted beat to its pixels: the unit's stages and the output stage.
    pub fn latency(&self) -> u32 {
        BILINEAR_LATENCY + 1
    }

    /// Behind the AXI4-Stream wrapper: the filter itself (named `<name>_core`, its own ports)
    /// and what the wrapper needs of it.
    fn axis_core(&self) -> Option<(TextureRtl, crate::axis_rtl::AxisTexture)> {
        (self.interface == crate::axis_rtl::Interface::Axis).then(|| {
            let inner = TextureRtl { name: format!("{}_core", self.name), interface: crate::axis_rtl::Interface::Ce, ..self.clone() };
            let c = self.unit.config();
            let spec = crate::axis_rtl::AxisTexture { b: c.texel_bits, c: c.channels, f: c.frac_bits, tw: self.tag_bits, latency: self.latency() };
            (inner, spec)
        })
    }

    fn parameters(&self) -> Vec<(&'static str, String)> {
        let mut p = self.unit.config().parameters();
        p.push(("tag-bits", self.tag_bits.to_string()));
        p.push(("settle-cycles", self.settle_cycles.to_string()));
        p.push(("clock-gating", self.gating.name().to_string()));
        p
    }

    fn context(&self, module: &str, what: &str) -> tera::Context {
        let c = self.unit.config();
        let (b, f, ch) = (c.texel_bits, c.frac_bits, c.channels);
        let mut ctx = tera::Context::new();
        ctx.insert("m", &self.name);
        ctx.insert("b", &b);
        ctx.insert("c", &ch);
        ctx.insert("f", &f);
        ctx.insert("f2", &(2 * f));
        ctx.insert("n", &c.merge_msbs);
        ctx.insert("k", &c.weight_threshold);
        ctx.insert("arith", c.arith.name());
        ctx.insert("k_lit", &hex_literal(c.weight_threshold as i64, 2 * f + 1));
        ctx.insert("cb", &(ch * b));
        ctx.insert("qw", &(4 * ch * b));
        ctx.insert("tw", &self.tag_bits);
        ctx.insert("one_f1", &format!("{}'d1", f + 1));
        ctx.insert("one_b1", &format!("{}'d1", b + 1));
        let pb = match module {
            "bilinear_paper" => b + 2 * f + 1,
            _ => b + f + 1,
        };
        let half = if module == "bilinear_paper" { 1i64 << (2 * f - 1) } else { 1i64 << (f - 1) };
        ctx.insert("half_pb", &hex_literal(half, pb));
        ctx.insert("half_lp", &hex_literal(1i64 << (f - 1), b + f + 2));
        let sb = bits_for(self.settle_cycles as u64);
        ctx.insert("sb", &sb);
        ctx.insert("settle", &self.settle_cycles);
        ctx.insert("settle_lit", &hex_literal(self.settle_cycles as i64 - 1, sb));
        ctx.insert("minus_one", &hex_literal(-1, sb));
        ctx.insert("latency", &self.latency());
        ctx.insert("gated", &(self.gating == Gating::Latch));
        let derived = vec![
            ("weight bits", format!("{}", 2 * f + 1)),
            ("bilinear latency", format!("{BILINEAR_LATENCY} cycles")),
            ("latency", format!("{} cycles", self.latency())),
            ("bilinear bound", format!("{:.4} texel units (no reductions)", self.unit.bilinear_bound())),
            ("trilinear bound", format!("{:.4} texel units (no reductions)", self.unit.trilinear_bound())),
        ];
        let mname = if what.is_empty() { self.name.clone() } else { format!("{}_{what}", self.name) };
        ctx.insert("header", &verilog_header(&mname, "texture filter", &self.parameters(), &derived));
        ctx.insert("footer", VERILOG_FOOTER);
        ctx
    }
}

impl Emitter for TextureRtl {
    fn name(&self) -> &str {
        &self.name
    }

    fn modules(&self) -> Result<Vec<GeneratedFile>> {
        self.validate()?;
        if let Some((inner, spec)) = self.axis_core() {
            let mut files = inner.modules()?;
            files.extend(crate::axis_rtl::texture_wrapper(&self.name, &inner.name, &spec, &self.parameters())?);
            return Ok(files);
        }
        let t = templates(TEMPLATES)?;
        let bil = match self.unit.config().arith {
            golden::texture::Arith::Paper => "bilinear_paper",
            golden::texture::Arith::Lerp8 => "bilinear_lerp8",
        };
        let mut files = Vec::new();
        let mut parts = vec![(bil, "bilinear"), ("blend", "blend"), ("clkmux", "clkmux"), ("dual", "")];
        if self.gating == Gating::Latch {
            parts.insert(0, ("icg", "icg"));
        }
        for (tpl, suffix) in parts {
            let mut text = render(&t, tpl, &self.context(tpl, suffix))?;
            text.push('\n');
            let path = if suffix.is_empty() { format!("{}.v", self.name) } else { format!("{}_{suffix}.v", self.name) };
            files.push(GeneratedFile { path, contents: text });
        }
        Ok(files)
    }

    fn pipeline(&self) -> crate::emit::Pipeline {
        let st = |l: &str, w: &str| (l.to_string(), w.to_string());
        let stages = vec![
            st("in", "input registers of both bilinear units (held while in_valid is low)"),
            st("weights", "the four weights; equal-texel merging and the weight threshold; operand registers"),
            st("MACs", "the four products per channel"),
            st("sum", "the sum of the multiplying lanes, rounded half up"),
            st("blend/out", "trilinear: the level blend; the mode multiplexer; output registers"),
        ];
        let interval = "1 (2 pixels per clk_half cycle in bilinear mode)".to_string();
        if let Some((_, spec)) = self.axis_core() {
            let mut all = vec![st("in FIFO", &format!("the {}-entry asynchronous FIFO, aclk to clk_core (Gray pointers, two flip-flops)", spec.in_entries()))];
            all.extend(stages);
            all.push(st("out FIFO", &format!("the {}-entry asynchronous FIFO, clk_core to aclk, under the credit count", spec.out_entries())));
            let latency = format!("{} clk_core + the two FIFO crossings", self.latency());
            return crate::emit::Pipeline { stages: all, repeat: None, latency, interval };
        }
        crate::emit::Pipeline { stages, repeat: None, latency: self.latency().to_string(), interval }
    }

    /// clk_full at the package's clock, clk_half at half its rate (the bilinear mode's).
    fn clocks(&self) -> Vec<crate::emit::Clock> {
        use crate::emit::Clock;
        let axis = self.interface == crate::axis_rtl::Interface::Axis;
        let mux = Some(if axis { "u_core.u_mux" } else { "u_mux" });
        let mut clocks = vec![
            Clock { port: "clk_full", divide: 1, what: "the trilinear mode's clock", mux },
            Clock { port: "clk_half", divide: 2, what: "the bilinear mode's clock, at half the rate", mux },
        ];
        if axis {
            clocks.insert(0, Clock { port: "aclk", divide: 1, what: "the streams' clock", mux: None });
        }
        clocks
    }

    /// clk_core, the filter's own port (inside the AXI4-Stream wrapper).
    fn clock_outputs(&self) -> Vec<&'static str> {
        match self.interface {
            crate::axis_rtl::Interface::Ce => vec!["clk_core"],
            crate::axis_rtl::Interface::Axis => Vec::new(),
        }
    }

    fn params_json(&self) -> Result<serde_json::Value> {
        if let Some((inner, spec)) = self.axis_core() {
            let mut v = crate::axis_rtl::wrap_params(inner.params_json()?, &self.name, &inner.name, crate::axis_rtl::texture_layout(&spec));
            // The wrapper's FIFO module before its top (wrap_params put the top last); the
            // filter's clocks in, its mode and supply select out.
            if let Some(m) = v["modules"].as_array_mut() {
                let top = m.len().saturating_sub(1);
                m.insert(top, json!(format!("{}.v", crate::axis_rtl::fifo_module(&self.name))));
            }
            for clk in ["clk_full", "clk_half"] {
                v["ports"]["inputs"][clk] = json!(1);
            }
            for out in ["mode", "vdd_sel"] {
                v["ports"]["outputs"][out] = json!(1);
            }
            return Ok(v);
        }
        let c = self.unit.config();
        let modules: Vec<String> = self.modules()?.iter().map(|f| f.path.clone()).collect();
        Ok(json!({
            "generator": GENERATOR,
            "core": "texture",
            "name": self.name,
            "top": self.name,
            "arch": "dual-bilinear",
            "config": c,
            "config_hash": c.hash(),
            "tag_bits": self.tag_bits,
            "clock_gating": self.gating.name(),
            "settle_cycles": self.settle_cycles,
            "latency": self.latency(),
            "derived": {
                "weight_bits": 2 * c.frac_bits + 1,
                "quad_bits": 4 * c.channels * c.texel_bits,
                "texel_out_bits": c.channels * c.texel_bits,
                "bilinear_latency": BILINEAR_LATENCY,
                "bilinear_bound": self.unit.bilinear_bound(),
                "trilinear_bound": self.unit.trilinear_bound(),
            },
            "modules": modules,
            "power": self.power_spec(),
        }))
    }
}
