//! The wrapper of the cores with the 3D rotation's ports (the 3D CORDIC and the 2D cascade):
//! `s_axis_tdata` theta and phi, `s_axis_tuser` iters and the user sideband, `m_axis_tdata` x,
//! y, z, `m_axis_tuser` the range flag err (a core with --phi-range fold or clamp) and the user
//! sideband; with the [`AxisOptions`] TLAST, aclken and the non-blocking flow.

use anyhow::Result;
use serde_json::json;

use super::options::{AxisOptions, Flow};
use super::shared::{bytes, pad_notes, render_wrapper, XYZ_MSB_FIRST};
use crate::rtl::emit::{Arch, GeneratedFile, Timing};
use crate::rtl::interface::Stream;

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
    /// The streams' options beyond valid, ready and data.
    pub opts: AxisOptions,
}

impl AxisCore {
    /// Bits of s_axis_tuser (iters, then the user sideband) and of m_axis_tuser (err, then the
    /// user sideband).
    fn tuser_bits(&self) -> (u32, u32) {
        (self.ib + self.opts.user_bits, u32::from(self.err) + self.opts.user_bits)
    }

    /// Whether the wrapper has s_axis_tready (every one but the non-blocking pipelined).
    fn s_ready(&self) -> bool {
        !(self.opts.flow == Flow::NonBlocking && self.arch == Arch::Pipelined)
    }

    /// The pipelined core's latency, the same in every mode (the sideband's shift register is
    /// as long); the iterative core's sideband FIFO holds two vectors, as many as the core
    /// (its latency one cycle more than its interval in every mode).
    fn side_depth(&self) -> Result<u32> {
        let t = &self.timing;
        match self.arch {
            Arch::Pipelined => {
                let l = t.modes.first().map(|m| m.1).unwrap_or(0);
                anyhow::ensure!(l > 0 && t.modes.iter().all(|m| m.1 == l), "the pipelined core's latency differs between modes: no sideband shift register carries TLAST/TUSER with its data");
                Ok(l)
            }
            Arch::Iterative => {
                anyhow::ensure!(t.modes.iter().all(|m| m.1 <= m.2 + 1), "the iterative core holds more than two vectors in some mode: the sideband FIFO is too small");
                Ok(2)
            }
        }
    }
}

impl Stream for AxisCore {
    /// The streams' fields: `s_axis_tdata` holds theta then phi, `m_axis_tdata` x, y, z, each
    /// sign-extended to whole bytes; `s_axis_tuser` iters then the user bits, `m_axis_tuser`
    /// err then the user bits; and the options: `flow`, `aclken`, the handshakes a
    /// non-blocking wrapper lacks (false), TLAST.
    fn layout(&self) -> serde_json::Value {
        let c = self;
        let (ab, wb) = (bytes(c.a), bytes(c.w));
        let field = |name: &str, lsb: u32, bits: u32| json!({"name": name, "lsb": lsb, "bits": bits, "signed": true});
        let unsigned = |name: &str, lsb: u32, bits: u32| json!({"name": name, "lsb": lsb, "bits": bits, "signed": false});
        let o = &c.opts;
        let (sub, mub) = c.tuser_bits();
        let user = |lsb: u32| (o.user_bits > 0).then(|| unsigned("user", lsb, o.user_bits));
        let s_user: Vec<_> = (c.ib > 0).then(|| unsigned("iters", 0, c.ib)).into_iter().chain(user(c.ib)).collect();
        let mut layout = json!({
            "kind": "axis",
            "flow": o.flow.name(),
            "s_axis_tdata_bits": 2 * ab,
            "s_axis_tdata": [field("theta", 0, c.a), field("phi", ab, c.a)],
            "s_axis_tuser_bits": sub,
            "s_axis_tuser": s_user,
            "m_axis_tdata_bits": 3 * wb,
            "m_axis_tdata": [field("x", 0, c.w), field("y", wb, c.w), field("z", 2 * wb, c.w)],
            "skid_entries": if o.flow == Flow::Blocking { 2 } else { 0 },
            "extra_latency": o.extra_latency(),
        });
        if mub > 0 {
            let m_user: Vec<_> = c.err.then(|| unsigned("err", 0, 1)).into_iter().chain(user(u32::from(c.err))).collect();
            layout["m_axis_tuser_bits"] = json!(mub);
            layout["m_axis_tuser"] = json!(m_user);
        }
        if o.aclken {
            layout["aclken"] = json!(true);
        }
        if !c.s_ready() {
            layout["s_axis_tready"] = json!(false);
        }
        if o.flow == Flow::NonBlocking {
            layout["m_axis_tready"] = json!(false);
        }
        if o.tlast {
            layout["s_axis_tlast"] = json!("the last vector of a packet");
            layout["m_axis_tlast"] = json!("the s_axis_tlast its vector came with");
        }
        layout
    }

    /// The wrapper module `outer` around the core's top `inner`; the header lists the core's
    /// parameters.
    fn files(&self, outer: &str, inner: &str) -> Result<Vec<GeneratedFile>> {
        let c = self;
        let (ab, wb) = (bytes(c.a), bytes(c.w));
        let o = &c.opts;
        let (sub, mub) = c.tuser_bits();
        let sw = o.side_bits();
        let pw = 3 * c.w + u32::from(c.err) + sw;
        let lat = if sw > 0 { c.side_depth()? } else { 0 };
        let hi = |bits: u32, lsb: u32| if bits == 1 { format!("[{lsb}]") } else { format!("[{}:{lsb}]", lsb + bits - 1) };
        let mut side_in = Vec::new();
        let mut side_note = Vec::new();
        if o.tlast {
            side_note.push("TLAST".to_string());
        }
        if o.user_bits > 0 {
            side_in.push(format!("s_axis_tuser{}", hi(o.user_bits, c.ib)));
            side_note.push(format!("the {} user bits", o.user_bits));
        }
        if o.tlast {
            side_in.push("s_axis_tlast".to_string());
        }
        let mut m_user = Vec::new();
        if o.user_bits > 0 {
            m_user.push(format!("head{}", hi(o.user_bits, pw - o.user_bits)));
        }
        if c.err {
            m_user.push(format!("head[{}]", 3 * c.w));
        }
        // One field as it is, several in braces, most significant first.
        let note = |parts: Vec<String>| if parts.len() == 1 { parts.join("") } else { format!("{{ {} }}", parts.join(", ")) };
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
            nb: o.flow == Flow::NonBlocking,
            ken: o.aclken,
            tlast: o.tlast,
            s_ready: c.s_ready(),
            sub,
            mub,
            sw,
            pw,
            lat,
            side_in: side_in.join(", "),
            side_note: side_note.join(" and "),
            s_user_note: note([(o.user_bits > 0).then(|| format!("user ({} bits)", o.user_bits)), (c.ib > 0).then(|| format!("iters ({} bits, the runtime iterations)", c.ib))].into_iter().flatten().collect()),
            m_user_note: note([(o.user_bits > 0).then(|| format!("user ({} bits)", o.user_bits)), c.err.then(|| "err (1 bit)".to_string())].into_iter().flatten().collect()),
            m_user: m_user.join(", "),
        };
        let mut derived = vec![("core module", inner.to_string()), ("s_axis_tdata bits", (2 * ab).to_string()), ("m_axis_tdata bits", (3 * wb).to_string())];
        derived.extend(c.timing.delayed(o.extra_latency()).header());
        let mut params = c.params.clone();
        params.extend(o.parameters());
        Ok(vec![render_wrapper(("axis", TEMPLATE), &ctx, outer, c.what, &params, &derived)?])
    }

    fn core_timing(&self) -> Option<Timing> {
        Some(self.timing.clone())
    }

    fn extra_latency(&self) -> u32 {
        self.opts.extra_latency()
    }

    fn pipeline(&self, core: crate::rtl::emit::Pipeline) -> crate::rtl::emit::Pipeline {
        match self.opts.flow {
            Flow::Blocking => core.behind_skid("m_axis_tvalid"),
            Flow::NonBlocking => core,
        }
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
    /// Non-blocking (no m_axis_tready, no skid buffer), an aclken input, TLAST in and out.
    nb: bool,
    ken: bool,
    tlast: bool,
    /// The wrapper has s_axis_tready.
    s_ready: bool,
    /// Bits of s_axis_tuser and m_axis_tuser, of the sideband (TLAST and user bits) and of a
    /// result with err and the sideband.
    sub: u32,
    mub: u32,
    sw: u32,
    pw: u32,
    /// Pipelined: stages of the sideband's shift register (the core's latency).
    lat: u32,
    /// The sideband's concatenation from the input stream, and what it holds.
    side_in: String,
    side_note: String,
    /// What s_axis_tuser and m_axis_tuser hold, most significant first, and m_axis_tuser's
    /// concatenation from the result.
    s_user_note: String,
    m_user_note: String,
    m_user: String,
}
