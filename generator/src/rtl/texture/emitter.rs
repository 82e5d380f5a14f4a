//! The Verilog emitter of the texture filter: the `bilinear` unit (paper arithmetic with its
//! MAC reductions, or lerp8), the level blend, the glitch-free clock multiplexer, and the
//! `dual_bilinear` top with the DVS mode controller.

use anyhow::Result;
use golden::texture::{FilterConfig, FilterUnit, TexturePreset};
use serde_json::json;

use testbench::power::{GroupRule, PowerSpec};

use crate::rtl::cordic::Gating;
use crate::rtl::axis::AxisTexture;
use testbench::params::Params;

use crate::rtl::emit::{fields, own_params, render, templates, GeneratedFile};
use crate::rtl::interface::{name_and_streamed, Emitter};

const TEMPLATES: &[(&str, &str)] = &[
    ("bilinear_paper", include_str!("../../../templates/texture/bilinear_paper.v.tera")),
    ("bilinear_lerp8", include_str!("../../../templates/texture/bilinear_lerp8.v.tera")),
    ("bilinear_deep", include_str!("../../../templates/texture/bilinear_deep.v.tera")),
    ("bilinear_lerp8_deep", include_str!("../../../templates/texture/bilinear_lerp8_deep.v.tera")),
    ("blend", include_str!("../../../templates/texture/blend.v.tera")),
    ("blend_deep", include_str!("../../../templates/texture/blend_deep.v.tera")),
    ("mul", include_str!("../../../templates/texture/mul.v.tera")),
    ("clkmux", include_str!("../../../templates/texture/clkmux.v.tera")),
    ("dual", include_str!("../../../templates/texture/dual.v.tera")),
    ("icg", include_str!("../../../templates/cordic/icg.v.tera")),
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
    pub interface: crate::rtl::interface::Interface,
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
        TextureRtl { unit, name, tag_bits: DEFAULT_TAG_BITS, settle_cycles: DEFAULT_SETTLE_CYCLES, gating: Gating::None, interface: crate::rtl::interface::Interface::Ce, pipeline: TexturePipeline::Compact }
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

    pub(super) fn parameters(&self) -> Vec<(&'static str, String)> {
        let mut p = self.unit.config().parameters();
        p.push(("tag-bits", self.tag_bits.to_string()));
        p.push(("settle-cycles", self.settle_cycles.to_string()));
        p.push(("clock-gating", self.gating.name().to_string()));
        p.push(("pipeline", self.pipeline.name().to_string()));
        p
    }

}


impl Emitter for TextureRtl {
    // Its name; the filter inside the AXI4-Stream wrapper.
    name_and_streamed!(self, {
        let c = self.unit.config();
        AxisTexture { b: c.texel_bits, c: c.channels, f: c.frac_bits, tw: self.tag_bits, latency: self.latency(), params: self.parameters() }
    });

    fn own_modules(&self) -> Result<Vec<GeneratedFile>> {
        self.validate()?;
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

    fn own_pipeline(&self) -> crate::rtl::emit::Pipeline {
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
        crate::rtl::emit::Pipeline { stages, repeat: None, latency: self.latency().to_string(), interval }
    }

    /// clk_full at the package's clock, clk_half at half its rate (the bilinear mode's).
    fn own_clocks(&self) -> Vec<crate::rtl::emit::Clock> {
        use crate::rtl::emit::Clock;
        let mux = Some("u_mux".to_string());
        vec![
            Clock { port: "clk_full", divide: 1, what: "the trilinear mode's clock", mux: mux.clone() },
            Clock { port: "clk_half", divide: 2, what: "the bilinear mode's clock, at half the rate", mux },
        ]
    }

    /// clk_core, the filter's own port (inside the AXI4-Stream wrapper).
    fn own_clock_outputs(&self) -> Vec<&'static str> {
        vec!["clk_core"]
    }

    fn own_params(&self) -> Result<Params> {
        let c = self.unit.config();
        let derived = json!({
            "weight_bits": 2 * c.frac_bits + 1,
            "quad_bits": 4 * c.channels * c.texel_bits,
            "texel_out_bits": c.channels * c.texel_bits,
            "bilinear_latency": self.bilinear_latency(),
            "blend_latency": self.blend_latency(),
            "bilinear_bound": self.unit.bilinear_bound(),
            "trilinear_bound": self.unit.trilinear_bound(),
        });
        let mut p = own_params("texture", &self.name, "dual-bilinear", c, derived, &self.modules()?)?;
        p.latency = self.latency();
        p.power = Some(self.power_spec());
        p.core_fields = fields(json!({
            "config_hash": c.hash(),
            "tag_bits": self.tag_bits,
            "clock_gating": self.gating.name(),
            "settle_cycles": self.settle_cycles,
            "pipeline": self.pipeline.name(),
        }));
        Ok(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rtl::interface::Emitter;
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
