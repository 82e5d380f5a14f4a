//! The wrapper of the cores with the 3D rotation's ports (the 3D CORDIC and the 2D cascade):
//! `s_axis_tdata` theta and phi, `s_axis_tuser` iters, `m_axis_tdata` x, y, z, `m_axis_tuser`
//! the range flag err (a core with --phi-range fold or clamp).

use anyhow::Result;
use serde_json::json;

use super::shared::{bytes, pad_notes, render_wrapper, XYZ_MSB_FIRST};
use crate::rtl::emit::{Arch, GeneratedFile, Timing};
use crate::rtl::interface::{Stream, EXTRA_LATENCY};

const TEMPLATE: &str = include_str!("../../../templates/axis/axis.v.tera");

/// What the wrapper needs of a core with the 3D rotation's ports (theta, phi, [iters] in; x,
/// y, z out).
#[derive(Clone, Debug)]
pub struct AxisCore {
    /// pipelined (in_valid / out_valid) or iterative (start / busy / done).
    pub arch: Arch,
    /// Angle bits.
    pub a: u32,
    /// Bits of iters (0: the core has no iters port).
    pub ib: u32,
    /// Output bits.
    pub w: u32,
    /// The core has the range flag `err`, which the wrapper carries in m_axis_tuser.
    pub err: bool,
    /// The core's cycles per vector (iterative), for the header.
    pub interval: String,
    /// The core's timing in each mode; the wrapper's is one cycle more (its skid register).
    pub timing: Timing,
    /// The core's name and parameters, for the wrapper's header.
    pub what: &'static str,
    pub params: Vec<(&'static str, String)>,
}

impl Stream for AxisCore {
    /// The streams' fields: `s_axis_tdata` holds theta then phi, `m_axis_tdata` x, y, z, each
    /// sign-extended to whole bytes; `s_axis_tuser` holds iters.
    fn layout(&self) -> serde_json::Value {
        let c = self;
        let (ab, wb) = (bytes(c.a), bytes(c.w));
        let field = |name: &str, lsb: u32, bits: u32| json!({"name": name, "lsb": lsb, "bits": bits, "signed": true});
        let mut layout = json!({
            "kind": "axis",
            "s_axis_tdata_bits": 2 * ab,
            "s_axis_tdata": [field("theta", 0, c.a), field("phi", ab, c.a)],
            "s_axis_tuser_bits": c.ib,
            "s_axis_tuser": if c.ib > 0 { json!([{"name": "iters", "lsb": 0, "bits": c.ib, "signed": false}]) } else { json!([]) },
            "m_axis_tdata_bits": 3 * wb,
            "m_axis_tdata": [field("x", 0, c.w), field("y", wb, c.w), field("z", 2 * wb, c.w)],
            "skid_entries": 2,
            "extra_latency": EXTRA_LATENCY,
        });
        if c.err {
            layout["m_axis_tuser_bits"] = json!(1);
            layout["m_axis_tuser"] = json!([{"name": "err", "lsb": 0, "bits": 1, "signed": false}]);
        }
        layout
    }

    /// The wrapper module `outer` around the core's top `inner`; the header lists the core's
    /// parameters.
    fn files(&self, outer: &str, inner: &str) -> Result<Vec<GeneratedFile>> {
        let c = self;
        let (ab, wb) = (bytes(c.a), bytes(c.w));
        let ctx = CoreWrapperContext {
            m: outer.to_string(),
            core: inner.to_string(),
            arch: c.arch.name(),
            a: c.a,
            ab,
            ib: c.ib,
            w: c.w,
            wb,
            err: c.err,
            sb: 2 * ab,
            mb: 3 * wb,
            interval: c.interval.clone(),
            pad_note_s: pad_notes(&[("phi", c.a, true), ("theta", c.a, true)]),
            pad_note_m: pad_notes(&XYZ_MSB_FIRST.map(|f| (f, c.w, true))),
        };
        let mut derived = vec![("core module", inner.to_string()), ("s_axis_tdata bits", (2 * ab).to_string()), ("m_axis_tdata bits", (3 * wb).to_string())];
        derived.extend(c.timing.delayed(EXTRA_LATENCY).header());
        Ok(vec![render_wrapper(("axis", TEMPLATE), &ctx, outer, c.what, &c.params, &derived)?])
    }

    fn core_timing(&self) -> Option<Timing> {
        Some(self.timing.clone())
    }
}

/// What the CORDIC's and the cascade's wrapper template reads. Widths in bits, `..b` in bytes.
#[derive(serde::Serialize)]
struct CoreWrapperContext {
    /// The wrapper's (the package's top) name and the core's inside it.
    m: String,
    core: String,
    arch: &'static str,
    /// Angle bits A and their bytes.
    a: u32,
    ab: u32,
    /// Bits of the runtime iteration count (TUSER).
    ib: u32,
    /// Output width W and its bytes.
    w: u32,
    wb: u32,
    /// The core's err output, carried in m_axis_tuser.
    err: bool,
    /// Bytes of s_axis_tdata and m_axis_tdata.
    sb: u32,
    mb: u32,
    /// Cycles between inputs, as the header states it.
    interval: String,
    /// How the streams' fields are padded to whole bytes.
    pad_note_s: String,
    pad_note_m: String,
}
