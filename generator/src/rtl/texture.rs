//! The Verilog emitter of the texture filter: the `bilinear` unit (paper arithmetic with its
//! MAC reductions, or lerp8), the level blend, the glitch-free clock multiplexer, and the
//! `dual_bilinear` top with the DVS mode controller.

use anyhow::Result;
use golden::texture::{FilterConfig, FilterUnit, TexturePreset};
use serde_json::json;

use testbench::power::{GroupRule, PowerSpec};

use crate::rtl::cordic::Gating;
use crate::rtl::emit::{bits_for, hex_literal, render, templates, verilog_header, Emitter, GeneratedFile, GENERATOR, VERILOG_FOOTER};

const TEMPLATES: &[(&str, &str)] = &[
    ("bilinear_paper", include_str!("../../templates/texture/bilinear_paper.v.tera")),
    ("bilinear_lerp8", include_str!("../../templates/texture/bilinear_lerp8.v.tera")),
    ("bilinear_deep", include_str!("../../templates/texture/bilinear_deep.v.tera")),
    ("bilinear_lerp8_deep", include_str!("../../templates/texture/bilinear_lerp8_deep.v.tera")),
    ("blend", include_str!("../../templates/texture/blend.v.tera")),
    ("blend_deep", include_str!("../../templates/texture/blend_deep.v.tera")),
    ("mul", include_str!("../../templates/texture/mul.v.tera")),
    ("clkmux", include_str!("../../templates/texture/clkmux.v.tera")),
    ("dual", include_str!("../../templates/texture/dual.v.tera")),
    ("icg", include_str!("../../templates/cordic/icg.v.tera")),
];

/// Pipeline stages of a bilinear unit (compact pipeline).
pub const BILINEAR_LATENCY: u32 = 4;

/// How deep the filter's pipeline is.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub enum TexturePipeline {
    /// Four stages per bilinear unit and a combinational blend; the multipliers are `*`
    /// (DSP blocks on an FPGA).
    #[default]
    Compact,
    /// One carry chain per stage: every multiplier a tree of two-input adders, one level per
    /// clock (no DSP block on any path), the paper arithmetic's weights from one product, the
    /// sums and the blend pipelined. No clock gating.
    Deep,
}

golden::str_enum!(TexturePipeline { Compact = "compact", Deep = "deep" });

impl TexturePipeline {
    /// What a package's default name gets appended: `_deep` for `deep`.
    pub fn name_suffix(self) -> &'static str {
        match self {
            TexturePipeline::Compact => "",
            TexturePipeline::Deep => "_deep",
        }
    }
}

/// Clock levels of a deep-pipeline multiplier whose first operand has `rows` bits (one partial
/// product per bit, a two-input adder tree, one level per clock; a single row is registered once).
pub fn tree_levels(rows: u32) -> u32 {
    let mut n = rows.max(1);
    let mut l = 0;
    while n > 1 || l == 0 {
        n = n.div_ceil(2);
        l += 1;
    }
    l
}

/// The deep pipeline's stage numbers of a bilinear unit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DeepStages {
    /// Levels of the xf yf multiplier (F rows); lerp8: of each fraction multiplier (F rows).
    pub lw: u32,
    /// Levels of a lane's T W multiplier (B rows); lerp8: as `lw`.
    pub lp: u32,
    /// The stage of the four weights (paper arithmetic; 0 for lerp8).
    pub wf: u32,
    /// The stage of the operand registers (paper arithmetic; 0 for lerp8).
    pub op: u32,
    /// The unit's latency (its output register's stage).
    pub lat: u32,
    /// The blend's latency (operand registers, its product levels and the sum; lerp8: operand
    /// registers, b - a, the product levels, the rounded step).
    pub blend: u32,
}

impl DeepStages {
    pub fn new(cfg: &FilterConfig) -> DeepStages {
        if cfg.arith == golden::texture::Arith::Lerp8 {
            // Inputs, differences, xf times them, rounded steps, top and bottom, their
            // difference, yf times it, the rounded step, the result; the blend: operands, b - a,
            // f times it, the rounded step.
            let lf = tree_levels(cfg.frac_bits);
            return DeepStages { lw: lf, lp: lf, wf: 0, op: 0, lat: 2 * lf + 7, blend: lf + 3 };
        }
        let lw = tree_levels(cfg.frac_bits);
        let lp = tree_levels(cfg.texel_bits);
        let wf = 2 + lw;
        let op = wf + 1 + if cfg.merge_msbs > 0 { 2 } else { 0 };
        DeepStages { lw, lp, wf, op, lat: op + lp + 3, blend: 1 + tree_levels(cfg.texel_bits) + 1 }
    }
}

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
    pub interface: crate::rtl::emit::Interface,
    /// Compact (four stages a unit) or deep (one carry chain per stage).
    pub pipeline: TexturePipeline,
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
        TextureRtl { unit, name, tag_bits: DEFAULT_TAG_BITS, settle_cycles: DEFAULT_SETTLE_CYCLES, gating: Gating::None, interface: crate::rtl::emit::Interface::Ce, pipeline: TexturePipeline::Compact }
    }

    /// Check the emitter's own parameters.
    pub fn validate(&self) -> Result<()> {
        anyhow::ensure!((1..=32).contains(&self.tag_bits), "invalid parameter `tag-bits`: {} is outside 1..=32", self.tag_bits);
        anyhow::ensure!((1..=255).contains(&self.settle_cycles), "invalid parameter `settle-cycles`: {} is outside 1..=255", self.settle_cycles);
        anyhow::ensure!(
            self.gating == Gating::None || self.unit.config().arith == golden::texture::Arith::Paper,
            "invalid parameter `clock-gating`: latch gating is generated for the paper arithmetic only (this unit is lerp8)"
        );
        if self.pipeline == TexturePipeline::Deep {
            anyhow::ensure!(self.gating == Gating::None, "invalid parameter `pipeline`: the deep pipeline is generated without clock gating (give `--clock-gating none`)");
        }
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

    /// Cycles of a bilinear unit.
    pub fn bilinear_latency(&self) -> u32 {
        match self.pipeline {
            TexturePipeline::Compact => BILINEAR_LATENCY,
            TexturePipeline::Deep => DeepStages::new(self.unit.config()).lat,
        }
    }

    /// Cycles of the blend (0: combinational, in the output stage).
    pub fn blend_latency(&self) -> u32 {
        match self.pipeline {
            TexturePipeline::Compact => 0,
            TexturePipeline::Deep => DeepStages::new(self.unit.config()).blend,
        }
    }

    /// Cycles from an accepted beat to its pixels: the unit's stages, the blend's and the output
    /// stage.
    pub fn latency(&self) -> u32 {
        self.bilinear_latency() + self.blend_latency() + 1
    }

    /// Behind the AXI4-Stream wrapper: the filter itself (named `<name>_core`, its own ports)
    /// and what the wrapper needs of it.
    fn axis_core(&self) -> Option<(TextureRtl, crate::rtl::axis::AxisTexture)> {
        (self.interface == crate::rtl::emit::Interface::Axis).then(|| {
            let inner = TextureRtl { name: format!("{}_core", self.name), interface: crate::rtl::emit::Interface::Ce, ..self.clone() };
            let c = self.unit.config();
            let spec = crate::rtl::axis::AxisTexture { b: c.texel_bits, c: c.channels, f: c.frac_bits, tw: self.tag_bits, latency: self.latency() };
            (inner, spec)
        })
    }

    fn parameters(&self) -> Vec<(&'static str, String)> {
        let mut p = self.unit.config().parameters();
        p.push(("tag-bits", self.tag_bits.to_string()));
        p.push(("settle-cycles", self.settle_cycles.to_string()));
        p.push(("clock-gating", self.gating.name().to_string()));
        p.push(("pipeline", self.pipeline.name().to_string()));
        p
    }

    fn context(&self, module: &str, what: &str) -> tera::Context {
        tera::Context::from_serialize(self.template_context(module, what)).expect("a texture context serializes")
    }

    /// The typed context of one module of this package.
    fn template_context(&self, module: &str, what: &str) -> TextureContext {
        let c = self.unit.config();
        let (b, f, ch) = (c.texel_bits, c.frac_bits, c.channels);
        let unit_sum = module == "bilinear_paper" || module == "bilinear_deep";
        let pb = if unit_sum { b + 2 * f + 1 } else { b + f + 1 };
        let half = if unit_sum { 1i64 << (2 * f - 1) } else { 1i64 << (f - 1) };
        let sb = bits_for(self.settle_cycles as u64);
        let (lb, lbl) = (self.bilinear_latency(), self.blend_latency());
        let deep = lbl > 0;
        let deep_stages = deep.then(|| {
            let d = DeepStages::new(c);
            DeepContext {
                lw: d.lw,
                lp: d.lp,
                wf: d.wf,
                op: d.op,
                lat: d.lat,
                wb: 2 * f + 1,
                lf: d.lw,
                half_pw: hex_literal(1i64 << (f - 1), b + f + 1),
                one_wb: format!("{}'d1", 2 * f + 1),
            }
        });
        let mut derived = vec![
            ("weight bits", format!("{}", 2 * f + 1)),
            ("bilinear latency", format!("{lb} cycles")),
        ];
        if deep {
            derived.push(("blend latency", format!("{lbl} cycles")));
        }
        derived.extend([
            ("latency", format!("{} cycles", self.latency())),
            ("bilinear bound", format!("{:.4} texel units (no reductions)", self.unit.bilinear_bound())),
            ("trilinear bound", format!("{:.4} texel units (no reductions)", self.unit.trilinear_bound())),
        ]);
        let mname = if what.is_empty() { self.name.clone() } else { format!("{}_{what}", self.name) };
        TextureContext {
            m: self.name.clone(),
            b,
            c: ch,
            f,
            f2: 2 * f,
            n: c.merge_msbs,
            k: c.weight_threshold,
            arith: c.arith.name(),
            k_lit: hex_literal(c.weight_threshold as i64, 2 * f + 1),
            cb: ch * b,
            qw: 4 * ch * b,
            tw: self.tag_bits,
            one_f1: format!("{}'d1", f + 1),
            one_b1: format!("{}'d1", b + 1),
            half_pb: hex_literal(half, pb),
            half_lp: hex_literal(1i64 << (f - 1), b + f + 2),
            sb,
            settle: self.settle_cycles,
            settle_lit: hex_literal(self.settle_cycles as i64 - 1, sb),
            minus_one: hex_literal(-1, sb),
            latency: self.latency(),
            gated: self.gating == Gating::Latch,
            lb,
            lbl,
            sbn: lb + lbl,
            ova: if deep { "ra" } else { "va" },
            ovb: if deep { "rb" } else { "vb" },
            resa: if deep { "res_a" } else { "bil_a" },
            resb: if deep { "res_b" } else { "bil_b" },
            deep: deep_stages,
            header: verilog_header(&mname, "texture filter", &self.parameters(), &derived),
            footer: VERILOG_FOOTER,
        }
    }
}

/// What the texture filter's templates read, per module. `<x>1` is `<x> + 1` where a literal
/// of one more bit is meant (`one_f1` is 1 at F + 1 bits).
#[derive(serde::Serialize)]
struct TextureContext {
    /// The package's (and top module's) name.
    m: String,
    /// Texel bits B, channels C, fraction bits F and 2F.
    b: u32,
    c: u32,
    f: u32,
    f2: u32,
    /// Merging MSBs N and the weight threshold k (raw), as the arithmetic.
    n: u32,
    k: u32,
    arith: &'static str,
    /// k as a weight-width literal.
    k_lit: String,
    /// Bits of a texel's channels, and of a quad's.
    cb: u32,
    qw: u32,
    /// Bits of a beat's tag.
    tw: u32,
    one_f1: String,
    one_b1: String,
    /// One half of the product's (or the lerp's) last bit, at its width: the rounding constant.
    half_pb: String,
    half_lp: String,
    /// Bits of the clock multiplexer's settle counter, its cycles, and the counter's literals.
    sb: u32,
    settle: u32,
    settle_lit: String,
    minus_one: String,
    /// Cycles from a beat to its result.
    latency: u32,
    /// Latch-based clock gating.
    gated: bool,
    /// Latencies of the bilinear units, of the blend, and of both.
    lb: u32,
    lbl: u32,
    sbn: u32,
    /// The names the blend reads: the units' registered outputs with the deep pipeline.
    ova: &'static str,
    ovb: &'static str,
    resa: &'static str,
    resb: &'static str,
    /// The deep pipeline's stages (absent for the compact one).
    #[serde(flatten)]
    deep: Option<DeepContext>,
    header: String,
    footer: &'static str,
}

/// The deep pipeline's part of [`TextureContext`]: the product trees' and the blend's stages.
#[derive(serde::Serialize)]
struct DeepContext {
    lw: u32,
    lp: u32,
    wf: u32,
    op: u32,
    lat: u32,
    /// Weight bits, 2F + 1.
    wb: u32,
    lf: u32,
    half_pw: String,
    one_wb: String,
}

impl TextureRtl {
    /// The deep pipeline's multiplier modules, `<name>_mul<na>x<nb>`, one per shape: xf yf, a
    /// lane's texel times its weight, and the blend's two products.
    fn multipliers(&self, t: &tera::Tera) -> Result<Vec<GeneratedFile>> {
        let c = self.unit.config();
        let (b, f) = (c.texel_bits, c.frac_bits);
        // The shapes (rows, columns); lerp8's columns are two's complement.
        let signed = c.arith == golden::texture::Arith::Lerp8;
        let wanted: &[(u32, u32)] = if signed { &[(f, b + 1)] } else { &[(f, f), (b, 2 * f + 1), (b, f + 1), (b, f)] };
        let mut shapes: Vec<(u32, u32)> = Vec::new();
        for &shape in wanted {
            if !shapes.contains(&shape) {
                shapes.push(shape);
            }
        }
        let mut files = Vec::new();
        for (na, nb) in shapes {
            let what = format!("mul{}{na}x{nb}", if signed { "s" } else { "" });
            let base = self.template_context("mul", &what);
            // The adder tree: row k of level 0 is r<k>; each level adds pairs, an odd one passes.
            let mut nodes: Vec<String> = (0..na).map(|k| format!("r{k}")).collect();
            let mut levels = Vec::new();
            while levels.is_empty() || nodes.len() > 1 {
                let l = levels.len() + 1;
                let level: Vec<serde_json::Value> = nodes
                    .chunks(2)
                    .enumerate()
                    .map(|(i, pair)| json!({ "dst": format!("l{l}_{i}"), "a": pair[0], "b": pair.get(1).cloned().unwrap_or_default() }))
                    .collect();
                nodes = level.iter().map(|n| n["dst"].as_str().unwrap_or_default().to_string()).collect();
                levels.push(level);
            }
            debug_assert_eq!(levels.len() as u32, tree_levels(na));
            let ctx = tera::Context::from_serialize(MulContext { base, signed, mname: format!("{}_{what}", self.name), na, nb, levels, out: nodes[0].clone() })?;
            let mut text = render(t, "mul", &ctx)?;
            text.push('\n');
            files.push(GeneratedFile { path: format!("{}_{what}.v", self.name), contents: text });
        }
        Ok(files)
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
            files.extend(crate::rtl::axis::texture_wrapper(&self.name, &inner.name, &spec, &self.parameters())?);
            return Ok(files);
        }
        let t = templates(TEMPLATES)?;
        let deep = self.pipeline == TexturePipeline::Deep;
        let bil = match (self.unit.config().arith, deep) {
            (golden::texture::Arith::Paper, true) => "bilinear_deep",
            (golden::texture::Arith::Lerp8, true) => "bilinear_lerp8_deep",
            (golden::texture::Arith::Paper, false) => "bilinear_paper",
            (golden::texture::Arith::Lerp8, false) => "bilinear_lerp8",
        };
        let mut files = Vec::new();
        if deep {
            files.extend(self.multipliers(&t)?);
        }
        let blend = if deep { "blend_deep" } else { "blend" };
        let mut parts = vec![(bil, "bilinear"), (blend, "blend"), ("clkmux", "clkmux"), ("dual", "")];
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

    fn pipeline(&self) -> crate::rtl::emit::Pipeline {
        let st = |l: &str, w: &str| (l.to_string(), w.to_string());
        // A multiplier's n adder levels, one stage each.
        let tree = |v: &mut Vec<(String, String)>, label: &str, what: &str, n: u32| {
            for l in 1..=n {
                v.push((format!("{label} {l}"), format!("{what}, adder level {l} of {n}")));
            }
        };
        let stages = match self.pipeline {
            TexturePipeline::Compact => vec![
                st("in", "input registers of both bilinear units (held while in_valid is low)"),
                st("weights", "the four weights; equal-texel merging and the weight threshold; operand registers"),
                st("MACs", "the four products per channel"),
                st("sum", "the sum of the multiplying lanes, rounded half up"),
                st("blend/out", "trilinear: the level blend; the mode multiplexer; output registers"),
            ],
            TexturePipeline::Deep if self.unit.config().arith == golden::texture::Arith::Lerp8 => {
                let d = DeepStages::new(self.unit.config());
                let mut v = vec![st("in", "input registers of both bilinear units (held while in_valid is low)"), st("diff", "the row differences T1 - T0, T3 - T2")];
                tree(&mut v, "xf", "xf times the differences", d.lw);
                v.push(st("round", "the rounded steps"));
                v.push(st("rows", "top and bottom"));
                v.push(st("diff y", "bottom - top"));
                tree(&mut v, "yf", "yf times it", d.lw);
                v.push(st("round y", "the rounded step"));
                v.push(st("result", "top plus the step: the bilinear result"));
                v.push(st("blend in", "trilinear: the blend's operands; bilinear: the results, delayed"));
                v.push(st("blend diff", "b - a"));
                tree(&mut v, "blend", "lod_frac times it", d.lw);
                v.push(st("blend round", "the rounded step"));
                v.push(st("out", "trilinear: a plus the step; the mode multiplexer; output registers"));
                debug_assert_eq!(v.len() as u32, self.latency());
                v
            }
            TexturePipeline::Deep => {
                let c = self.unit.config();
                let d = DeepStages::new(c);
                let mut v = vec![st("in", "input registers of both bilinear units (held while in_valid is low); 2^F - xf")];
                for l in 1..=d.lw {
                    let extra = if l == 1 { "; 2^F - xf - yf" } else { "" };
                    v.push(st(&format!("xy {l}"), &format!("xf yf, adder level {l} of {}{extra}", d.lw)));
                }
                v.push(st("weights", "the four weights from xf yf (one adder each)"));
                if c.merge_msbs > 0 {
                    v.push(st("merge 1", "equal-texel merging: the first adders of the class weights"));
                    v.push(st("merge 2", "equal-texel merging: the class weights"));
                }
                let k = if c.weight_threshold > 0 { "the weight threshold; " } else { "" };
                v.push(st("operands", &format!("{k}operand registers of the lanes that multiply")));
                tree(&mut v, "MAC", "the four products per channel", d.lp);
                v.push(st("sum 1", "the multiplying lanes summed in pairs"));
                v.push(st("sum 2", "the sum of the four lanes"));
                v.push(st("round", "the sum rounded half up: the bilinear result"));
                v.push(st("blend in", "trilinear: the blend's operands and 2^F - lod_frac; bilinear: the results, delayed"));
                tree(&mut v, "blend", "the blend's two products per channel", d.blend - 2);
                v.push(st("blend sum", "the blend's products summed"));
                v.push(st("out", "trilinear: the blend rounded half up; the mode multiplexer; output registers"));
                debug_assert_eq!(v.len() as u32, self.latency());
                v
            }
        };
        let interval = "1 (2 pixels per clk_half cycle in bilinear mode)".to_string();
        if let Some((_, spec)) = self.axis_core() {
            let mut all = vec![st("in FIFO", &format!("the {}-entry asynchronous FIFO, aclk to clk_core (Gray pointers, two flip-flops)", spec.in_entries()))];
            all.extend(stages);
            all.push(st("out FIFO", &format!("the {}-entry asynchronous FIFO, clk_core to aclk, under the credit count", spec.out_entries())));
            let latency = format!("{} clk_core + the two FIFO crossings", self.latency());
            return crate::rtl::emit::Pipeline { stages: all, repeat: None, latency, interval };
        }
        crate::rtl::emit::Pipeline { stages, repeat: None, latency: self.latency().to_string(), interval }
    }

    /// clk_full at the package's clock, clk_half at half its rate (the bilinear mode's).
    fn clocks(&self) -> Vec<crate::rtl::emit::Clock> {
        use crate::rtl::emit::Clock;
        let axis = self.interface == crate::rtl::emit::Interface::Axis;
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
            crate::rtl::emit::Interface::Ce => vec!["clk_core"],
            crate::rtl::emit::Interface::Axis => Vec::new(),
        }
    }

    fn params_json(&self) -> Result<serde_json::Value> {
        if let Some((inner, spec)) = self.axis_core() {
            let mut v = crate::rtl::axis::wrap_params(inner.params_json()?, &self.name, &inner.name, crate::rtl::axis::texture_layout(&spec), None);
            // The wrapper's FIFO module before its top (wrap_params put the top last); the
            // filter's clocks in, its mode and supply select out.
            if let Some(m) = v["modules"].as_array_mut() {
                let top = m.len().saturating_sub(1);
                m.insert(top, json!(format!("{}.v", crate::rtl::axis::fifo_module(&self.name))));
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
            "pipeline": self.pipeline.name(),
            "latency": self.latency(),
            "derived": {
                "weight_bits": 2 * c.frac_bits + 1,
                "quad_bits": 4 * c.channels * c.texel_bits,
                "texel_out_bits": c.channels * c.texel_bits,
                "bilinear_latency": self.bilinear_latency(),
                "blend_latency": self.blend_latency(),
                "bilinear_bound": self.unit.bilinear_bound(),
                "trilinear_bound": self.unit.trilinear_bound(),
            },
            "modules": modules,
            "power": self.power_spec(),
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rtl::emit::Emitter;
    use golden::texture::Arith;

    /// A tree of two-input adders over n rows has ceil(log2 n) levels; a single row is
    /// registered once.
    #[test]
    fn tree_levels_are_the_ceiling_of_log2() {
        assert_eq!(tree_levels(1), 1);
        for n in 2..=64u32 {
            assert_eq!(tree_levels(n), (n as f64).log2().ceil() as u32, "{n} rows");
        }
    }

    /// Every deep package's stage list has one entry per cycle of its latency, and each
    /// multiplier module has as many registered levels as its first operand needs.
    #[test]
    fn deep_stages_match_the_latency_and_the_multipliers() {
        let paper = [(1u32, 1u32, 0u32), (1, 1, 1), (4, 3, 2), (8, 8, 0), (8, 8, 4), (16, 12, 16)].map(|(b, f, n)| (Arith::Paper, b, f, n));
        let lerp8 = [(1u32, 1u32), (6, 5), (8, 8), (16, 12)].map(|(b, f)| (Arith::Lerp8, b, f, 0));
        for (arith, b, f, n) in paper.into_iter().chain(lerp8) {
            let cfg = FilterConfig { arith, texel_bits: b, channels: 2, frac_bits: f, weight_threshold: 0, merge_msbs: n };
            let mut rtl = TextureRtl::new(FilterUnit::new(cfg.clone()).unwrap(), "t".into());
            rtl.pipeline = TexturePipeline::Deep;
            assert_eq!(rtl.pipeline().stages.len() as u32, rtl.latency(), "b {b} f {f} n {n}");
            let d = DeepStages::new(&cfg);
            assert_eq!(rtl.latency(), d.lat + d.blend + 1);
            for file in rtl.modules().unwrap().iter().filter(|m| m.path.starts_with("t_mul")) {
                let na: u32 = file.path["t_mul".len()..].trim_start_matches('s').split('x').next().unwrap().parse().unwrap();
                let levels = file.contents.lines().filter(|l| l.trim_start().starts_with("// Level ")).count() as u32;
                assert_eq!(levels, tree_levels(na), "{}", file.path);
            }
        }
    }
}

/// What a deep-pipeline multiplier's template reads: the unit's context and the product tree.
#[derive(serde::Serialize)]
struct MulContext {
    #[serde(flatten)]
    base: TextureContext,
    /// lerp8's columns are two's complement.
    signed: bool,
    /// The module's name, its rows and columns.
    mname: String,
    na: u32,
    nb: u32,
    /// The adder tree, level by level: each node's destination and its two operands.
    levels: Vec<Vec<serde_json::Value>>,
    /// The tree's root.
    out: String,
}
