//! The texture filter's wrapper: the streams on `aclk`, the filter on its own clocks
//! (clk_full or clk_half, as the mode selects), an asynchronous FIFO each way.

use anyhow::Result;
use serde_json::json;

use super::shared::{byte_offsets, bytes, pad_notes, render_wrapper};
use crate::rtl::emit::{Clock, GeneratedFile, Pipeline, Timing};
use crate::rtl::interface::Stream;

const TEXTURE_TEMPLATE: &str = include_str!("../../../templates/axis/axis_texture.v.tera");
const FIFO_TEMPLATE: &str = include_str!("../../../templates/axis/afifo.v.tera");

/// What the wrapper needs of a dual bilinear texture filter (its `dual.v.tera` ports).
#[derive(Clone, Debug)]
pub struct AxisTexture {
    /// Bits of a texel channel, channels, bits of a fraction.
    pub b: u32,
    pub c: u32,
    pub f: u32,
    /// Bits of a tag.
    pub tw: u32,
    /// clk_core cycles from an accepted beat to its pixels (bounds the beats in flight).
    pub latency: u32,
    /// The filter's parameters, for the header.
    pub params: Vec<(&'static str, String)>,
}

impl AxisTexture {
    /// Bits of a quad of texels (four texels of c channels).
    fn quad_bits(&self) -> u32 {
        4 * self.c * self.b
    }

    /// The input fields (name, bits) in s_axis_tdata order, low first.
    fn inputs(&self) -> [(&'static str, u32); 7] {
        let (q, f) = (self.quad_bits(), self.f);
        [("texels_a", q), ("xf_a", f), ("yf_a", f), ("texels_b", q), ("xf_b", f), ("yf_b", f), ("lod_frac", f)]
    }

    /// Each input field's lsb, and the width of s_axis_tdata.
    fn offsets(&self) -> (Vec<u32>, u32) {
        byte_offsets(self.inputs().iter().map(|f| f.1))
    }

    /// Entries of the input FIFO (aclk to clk_core): enough to cover the pointers' two-flop
    /// crossing at one beat per cycle.
    pub fn in_entries(&self) -> u32 {
        8
    }

    /// Entries of the output FIFO: a power of two that holds the beats in flight in the filter
    /// (`latency`), the credit's view of the reads (up to three clk_core cycles late) and
    /// the output stage, so that the filter keeps one beat per cycle under a ready consumer.
    pub fn out_entries(&self) -> u32 {
        (self.latency + 8).next_power_of_two()
    }

    /// Bits of s_axis_tuser and m_axis_tuser: mode, pair (or b_valid), tag_a, tag_b.
    fn user_bits(&self) -> u32 {
        2 + 2 * self.tw
    }
}

impl Stream for AxisTexture {
    /// The texture filter's streams: `s_axis_tdata` holds texels_a, xf_a, yf_a, texels_b, xf_b,
    /// yf_b, lod_frac (each zero-extended to whole bytes), `s_axis_tuser` {tag_b, tag_a, pair,
    /// mode}; `m_axis_tdata` texel_a, texel_b, `m_axis_tuser` {tag_b, tag_a, b_valid, mode}.
    fn layout(&self) -> serde_json::Value {
        let c = self;
        let (lsbs, sb) = c.offsets();
        let cbb = bytes(c.c * c.b);
        let field = |name: &str, lsb: u32, bits: u32| json!({"name": name, "lsb": lsb, "bits": bits, "signed": false});
        let s: Vec<_> = c.inputs().iter().zip(&lsbs).map(|((n, b), &l)| field(n, l, *b)).collect();
        let user = |second: &str| json!([field("mode", 0, 1), field(second, 1, 1), field("tag_a", 2, c.tw), field("tag_b", 2 + c.tw, c.tw)]);
        json!({
            "kind": "axis",
            "clocks": {"streams": "aclk", "core": "clk_core (clk_full or clk_half, as the mode selects)"},
            "s_axis_tdata_bits": sb,
            "s_axis_tdata": s,
            "s_axis_tuser_bits": c.user_bits(),
            "s_axis_tuser": user("pair"),
            "m_axis_tdata_bits": 2 * cbb,
            "m_axis_tdata": [field("texel_a", 0, c.c * c.b), field("texel_b", cbb, c.c * c.b)],
            "m_axis_tuser_bits": c.user_bits(),
            "m_axis_tuser": user("b_valid"),
            "in_fifo_entries": c.in_entries(),
            "out_fifo_entries": c.out_entries(),
        })
    }

    /// The texture filter's wrapper module `outer` around its top `inner`, and the
    /// asynchronous FIFO module it instantiates twice ([`fifo_module`]), FIFO first.
    fn files(&self, outer: &str, inner: &str) -> Result<Vec<GeneratedFile>> {
        let c = self;
        let params = &c.params;
        let (lsbs, sb) = c.offsets();
        let cb = c.c * c.b;
        let cbb = bytes(cb);
        let fifo = fifo_module(outer);
        let (ie, oe) = (c.in_entries(), c.out_entries());
        let used: u32 = c.inputs().iter().map(|(_, b)| b).sum();
        let mut inputs: Vec<(&str, u32, bool)> = c.inputs().iter().map(|&(n, b)| (n, b, false)).collect();
        inputs.reverse();
        let ctx = TextureWrapperContext {
            m: outer.to_string(),
            core: inner.to_string(),
            fifo: fifo.clone(),
            b: c.b,
            f: c.f,
            qw: c.quad_bits(),
            cb,
            cbb,
            tw: c.tw,
            sb,
            mb: 2 * cbb,
            ub: c.user_bits(),
            ie,
            oe,
            ia: ie.trailing_zeros(),
            oa: oe.trailing_zeros(),
            qa_l: lsbs[0],
            xa_l: lsbs[1],
            ya_l: lsbs[2],
            qb_l: lsbs[3],
            xb_l: lsbs[4],
            yb_l: lsbs[5],
            lf_l: lsbs[6],
            pad: used < sb,
            pad_note_s: pad_notes(&inputs),
            pad_note_m: pad_notes(&[("texel_b", cb, false), ("texel_a", cb, false)]),
        };
        let derived = vec![
            ("core module", inner.to_string()),
            ("s_axis_tdata bits", sb.to_string()),
            ("m_axis_tdata bits", (2 * cbb).to_string()),
            ("tuser bits", c.user_bits().to_string()),
            ("FIFO entries", format!("{ie} in, {oe} out")),
        ];
        let fifo_file = render_wrapper(("afifo", FIFO_TEMPLATE), &FifoContext { m: fifo.clone() }, &fifo, "texture filter", params, &derived)?;
        let top = render_wrapper(("axis_texture", TEXTURE_TEMPLATE), &ctx, outer, "texture filter", params, &derived)?;
        Ok(vec![fifo_file, top])
    }

    /// The latency is in clk_core cycles and two clock crossings: no cycle count.
    fn core_timing(&self) -> Option<Timing> {
        None
    }

    /// The filter's stages between the two FIFOs.
    fn pipeline(&self, core: Pipeline) -> Pipeline {
        let mut stages = vec![("in FIFO".to_string(), format!("the {}-entry asynchronous FIFO, aclk to clk_core (Gray pointers, two flip-flops)", self.in_entries()))];
        stages.extend(core.stages);
        stages.push(("out FIFO".to_string(), format!("the {}-entry asynchronous FIFO, clk_core to aclk, under the credit count", self.out_entries())));
        Pipeline { stages, repeat: None, latency: format!("{} clk_core + the two FIFO crossings", self.latency), interval: core.interval }
    }

    /// `aclk` for the streams, the filter's clocks passed through to its clock multiplexer.
    fn clocks(&self, core: Vec<Clock>) -> Vec<Clock> {
        let mut clocks = vec![Clock { port: "aclk", divide: 1, what: "the streams' clock", mux: None }];
        clocks.extend(core.into_iter().map(|c| Clock { mux: c.mux.map(|m| format!("u_core.{m}")), ..c }));
        clocks
    }

    /// The filter's clocks in, its mode and supply select out.
    fn passed_ports(&self) -> (Vec<&'static str>, Vec<&'static str>) {
        (vec!["clk_full", "clk_half"], vec!["mode", "vdd_sel"])
    }
}

/// The asynchronous FIFO module of the texture filter's wrapper `outer`.
fn fifo_module(outer: &str) -> String {
    format!("{outer}_afifo")
}

/// What the texture filter's wrapper template reads.
#[derive(serde::Serialize)]
struct TextureWrapperContext {
    m: String,
    core: String,
    /// The asynchronous FIFO module's name.
    fifo: String,
    /// Texel channel bits, fraction bits, a quad's bits, a texel's bits and bytes, tag bits.
    b: u32,
    f: u32,
    qw: u32,
    cb: u32,
    cbb: u32,
    tw: u32,
    /// Bytes of s_axis_tdata and m_axis_tdata, bits of m_axis_tuser.
    sb: u32,
    mb: u32,
    ub: u32,
    /// Input and output FIFO entries and their address bits.
    ie: u32,
    oe: u32,
    ia: u32,
    oa: u32,
    /// The lowest bit of each input field in s_axis_tdata.
    qa_l: u32,
    xa_l: u32,
    ya_l: u32,
    qb_l: u32,
    xb_l: u32,
    yb_l: u32,
    lf_l: u32,
    /// s_axis_tdata has padding bits above its fields.
    pad: bool,
    pad_note_s: String,
    pad_note_m: String,
}

/// What the asynchronous FIFO's template reads: its module name.
#[derive(serde::Serialize)]
struct FifoContext {
    m: String,
}
