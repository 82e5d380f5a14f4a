//! What the texture filter's templates read: one typed context per module
//! ([`TextureRtl::template_context`]), the deep pipeline's stages a part of their own, and the
//! multipliers' product trees.

use anyhow::Result;
use serde_json::json;

use super::emitter::{tree_levels, DeepStages, TextureRtl};
use crate::rtl::cordic::Gating;
use crate::rtl::emit::{bits_for, hex_literal, render, verilog_header, GeneratedFile, VERILOG_FOOTER};

impl TextureRtl {
    pub(super) fn context(&self, module: &str, what: &str) -> tera::Context {
        tera::Context::from_serialize(self.template_context(module, what)).expect("a texture context serializes")
    }

    /// The typed context of one module of this package.
    pub(super) fn template_context(&self, module: &str, what: &str) -> TextureContext {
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
pub(super) struct TextureContext {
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
pub(super) struct DeepContext {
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

/// What a deep-pipeline multiplier's template reads: the unit's context and the product tree.
#[derive(serde::Serialize)]
pub(super) struct MulContext {
    #[serde(flatten)]
    pub(super) base: TextureContext,
    /// lerp8's columns are two's complement.
    pub(super) signed: bool,
    /// The module's name, its rows and columns.
    pub(super) mname: String,
    pub(super) na: u32,
    pub(super) nb: u32,
    /// The adder tree, level by level: each node's destination and its two operands.
    pub(super) levels: Vec<Vec<serde_json::Value>>,
    /// The tree's root.
    pub(super) out: String,
}

impl TextureRtl {
    /// The deep pipeline's multiplier modules, `<name>_mul<na>x<nb>`, one per shape: xf yf, a
    /// lane's texel times its weight, and the blend's two products.
    pub(super) fn multipliers(&self, t: &tera::Tera) -> Result<Vec<GeneratedFile>> {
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
