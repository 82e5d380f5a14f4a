//! The vector interpolator's wrapper: a span per input beat (`s_axis_tdata` theta0, phi0,
//! dtheta, dphi, steps; `s_axis_tuser` iters), a vector per output beat with `m_axis_tlast` on
//! a span's last.

use anyhow::Result;
use serde_json::json;

use super::shared::{byte_offsets, bytes, pad_notes, render_wrapper, XYZ_MSB_FIRST};
use crate::rtl::emit::{Arch, GeneratedFile, Pipeline, Timing};
use crate::rtl::interface::{Stream, EXTRA_LATENCY};

const VINTERP_TEMPLATE: &str = include_str!("../../../templates/axis/axis_vinterp.v.tera");

/// What the wrapper needs of a vector interpolator (start, theta0, phi0, dtheta, dphi, steps,
/// iters in; busy, out_valid, x, y, z out).
#[derive(Clone, Debug)]
pub struct AxisVinterp {
    /// The CORDIC's architecture (pipelined or iterative), for the header.
    pub arch: Arch,
    /// Angle bits.
    pub a: u32,
    /// Bits of the increments.
    pub dtheta_bits: u32,
    pub dphi_bits: u32,
    /// Bits of the step count.
    pub s: u32,
    /// Bits of iters.
    pub ib: u32,
    /// Output bits.
    pub w: u32,
    /// Cycles from a step's issue to its vector (bounds the spans in flight).
    pub latency: u32,
    /// The interpolator's timing in each mode, and its parameters (for the header).
    pub timing: Timing,
    pub params: Vec<(&'static str, String)>,
}

impl AxisVinterp {
    /// The input fields (name, bits, signed) in s_axis_tdata order, low first.
    fn inputs(&self) -> [(&'static str, u32, bool); 5] {
        [("theta0", self.a, true), ("phi0", self.a, true), ("dtheta", self.dtheta_bits, true), ("dphi", self.dphi_bits, true), ("steps", self.s, false)]
    }

    /// Each input field's lsb, and the width of s_axis_tdata.
    fn offsets(&self) -> (Vec<u32>, u32) {
        byte_offsets(self.inputs().iter().map(|f| f.1))
    }

    /// Entries of the step-count FIFO: a power of two above the spans that can be in flight
    /// (one per step in the core, at most `latency`, and the one being issued).
    pub fn fifo_entries(&self) -> u32 {
        (self.latency + 2).next_power_of_two()
    }
}

impl Stream for AxisVinterp {
    /// The vector interpolator's streams: `s_axis_tdata` holds theta0, phi0, dtheta, dphi,
    /// steps (each in whole bytes), `s_axis_tuser` iters, `m_axis_tdata` x, y, z,
    /// `m_axis_tlast` the last vector of a span.
    fn layout(&self) -> serde_json::Value {
        let c = self;
        let (lsbs, sb) = c.offsets();
        let wb = bytes(c.w);
        let field = |name: &str, lsb: u32, bits: u32, signed: bool| json!({"name": name, "lsb": lsb, "bits": bits, "signed": signed});
        let s: Vec<_> = c.inputs().iter().zip(&lsbs).map(|((n, b, sg), &l)| field(n, l, *b, *sg)).collect();
        json!({
            "kind": "axis",
            "s_axis_tdata_bits": sb,
            "s_axis_tdata": s,
            "s_axis_tuser_bits": c.ib,
            "s_axis_tuser": [{"name": "iters", "lsb": 0, "bits": c.ib, "signed": false}],
            "m_axis_tdata_bits": 3 * wb,
            "m_axis_tdata": [field("x", 0, c.w, true), field("y", wb, c.w, true), field("z", 2 * wb, c.w, true)],
            "m_axis_tlast": "the last vector of its span",
            "span_fifo_entries": c.fifo_entries(),
            "skid_entries": 2,
            "extra_latency": EXTRA_LATENCY,
        })
    }

    /// The interpolator's wrapper module `outer` around its top `inner`.
    fn files(&self, outer: &str, inner: &str) -> Result<Vec<GeneratedFile>> {
        let c = self;
        let (lsbs, sb) = c.offsets();
        let wb = bytes(c.w);
        let qd = c.fifo_entries();
        let mut inputs = c.inputs();
        inputs.reverse();
        let ctx = VinterpWrapperContext {
            m: outer.to_string(),
            core: inner.to_string(),
            arch: c.arch.name(),
            a: c.a,
            dtb: c.dtheta_bits,
            dpb: c.dphi_bits,
            s: c.s,
            ib: c.ib,
            w: c.w,
            wb,
            sb,
            mb: 3 * wb,
            qd,
            qb: qd.trailing_zeros(),
            th_lsb: lsbs[0],
            ph_lsb: lsbs[1],
            dt_lsb: lsbs[2],
            dp_lsb: lsbs[3],
            st_lsb: lsbs[4],
            pad_note_s: pad_notes(&inputs),
            pad_note_m: pad_notes(&XYZ_MSB_FIRST.map(|f| (f, c.w, true))),
        };
        let derived = vec![("core module", inner.to_string()), ("s_axis_tdata bits", sb.to_string()), ("m_axis_tdata bits", (3 * wb).to_string()), ("span FIFO entries", qd.to_string())];
        Ok(vec![render_wrapper(("axis_vinterp", VINTERP_TEMPLATE), &ctx, outer, "vector interpolator", &c.params, &derived)?])
    }

    fn core_timing(&self) -> Option<Timing> {
        Some(self.timing.clone())
    }

    fn pipeline(&self, core: Pipeline) -> Pipeline {
        core.behind_skid("m_axis_tvalid, m_axis_tlast")
    }
}

/// What the interpolator's wrapper template reads.
#[derive(serde::Serialize)]
struct VinterpWrapperContext {
    m: String,
    core: String,
    arch: &'static str,
    /// Angle bits, the increments' bits, the step count's bits, the iteration count's bits.
    a: u32,
    dtb: u32,
    dpb: u32,
    s: u32,
    ib: u32,
    /// Output width and its bytes; the bytes of s_axis_tdata and m_axis_tdata.
    w: u32,
    wb: u32,
    sb: u32,
    mb: u32,
    /// Span FIFO entries and their address bits.
    qd: u32,
    qb: u32,
    /// The lowest bit of each input field in s_axis_tdata.
    th_lsb: u32,
    ph_lsb: u32,
    dt_lsb: u32,
    dp_lsb: u32,
    st_lsb: u32,
    pad_note_s: String,
    pad_note_m: String,
}
