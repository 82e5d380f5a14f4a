//! The AXI4-Stream interface of a package (`--interface axis`): a wrapper module around the
//! core (`templates/axis/axis.v.tera`) with valid/ready on both streams and a two-entry skid
//! buffer, so that a pipelined core keeps one vector per clock under backpressure. The core
//! keeps its own modules under the name `<name>_core`; the wrapper is the package's top,
//! `<name>`. The field layout of the streams is [`layout`], written into `params.json`
//! (`interface`) for the testbench and the user.

use anyhow::Result;
use serde_json::json;

use crate::rtl::emit::{render, Arch, templates, verilog_header, GeneratedFile, VERILOG_FOOTER};

const TEMPLATE: &str = include_str!("../../templates/axis/axis.v.tera");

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
    /// The core's cycles per vector (iterative), for the header.
    pub interval: String,
    /// The core's timing in each mode; the wrapper's is one cycle more (its skid register).
    pub timing: crate::rtl::emit::Timing,
}

/// The cycles of latency the AXI4-Stream wrapper adds to its core (the skid buffer's output
/// register).
pub const EXTRA_LATENCY: u32 = 1;

/// Bits rounded up to whole bytes.
pub fn bytes(bits: u32) -> u32 {
    bits.div_ceil(8) * 8
}

/// The lsb of each of a stream's fields (their widths in order, low first), each starting at a
/// whole byte, and the width of the stream.
fn byte_offsets(widths: impl Iterator<Item = u32>) -> (Vec<u32>, u32) {
    let mut at = 0;
    let lsbs = widths
        .map(|bits| {
            let lsb = at;
            at += bytes(bits);
            lsb
        })
        .collect();
    (lsbs, at)
}

/// The streams' fields: `s_axis_tdata` holds theta then phi, `m_axis_tdata` x, y, z, each
/// sign-extended to whole bytes; `s_axis_tuser` holds iters.
pub fn layout(c: &AxisCore) -> serde_json::Value {
    let (ab, wb) = (bytes(c.a), bytes(c.w));
    let field = |name: &str, lsb: u32, bits: u32| json!({"name": name, "lsb": lsb, "bits": bits, "signed": true});
    json!({
        "kind": "axis",
        "s_axis_tdata_bits": 2 * ab,
        "s_axis_tdata": [field("theta", 0, c.a), field("phi", ab, c.a)],
        "s_axis_tuser_bits": c.ib,
        "s_axis_tuser": if c.ib > 0 { json!([{"name": "iters", "lsb": 0, "bits": c.ib, "signed": false}]) } else { json!([]) },
        "m_axis_tdata_bits": 3 * wb,
        "m_axis_tdata": [field("x", 0, c.w), field("y", wb, c.w), field("z", 2 * wb, c.w)],
        "skid_entries": 2,
        "extra_latency": EXTRA_LATENCY,
    })
}

/// The wrapper module `outer` around the core's top `inner`; `params` are the core's, listed in
/// the header.
pub fn wrapper(outer: &str, inner: &str, c: &AxisCore, what: &str, params: &[(&str, String)]) -> Result<GeneratedFile> {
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
        sb: 2 * ab,
        mb: 3 * wb,
        interval: c.interval.clone(),
        pad_note_s: pad_notes(&[("phi", c.a, true), ("theta", c.a, true)]),
        pad_note_m: pad_notes(&XYZ_MSB_FIRST.map(|f| (f, c.w, true))),
    };
    let mut derived = vec![("core module", inner.to_string()), ("s_axis_tdata bits", (2 * ab).to_string()), ("m_axis_tdata bits", (3 * wb).to_string())];
    derived.extend(c.timing.delayed(EXTRA_LATENCY).header());
    render_wrapper(("axis", TEMPLATE), &ctx, outer, what, params, &derived)
}

/// The output fields, most significant first.
const XYZ_MSB_FIRST: [&str; 3] = ["z", "y", "x"];

/// The header's note on how stream fields (name, bits, signed), most significant first, are
/// padded to whole bytes.
fn pad_notes(fields: &[(&str, u32, bool)]) -> String {
    let note = |&(f, bits, signed): &(&str, u32, bool)| {
        let to = bytes(bits);
        if to > bits { format!("{f} ({bits} bits, {}-extended to {to})", if signed { "sign" } else { "zero" }) } else { format!("{f} ({bits} bits)") }
    };
    fields.iter().map(note).collect::<Vec<_>>().join(", ")
}

/// A wrapper module from its template and context: the header lists the core's `params` and
/// the interface, and `derived`.
fn render_wrapper(template: (&str, &str), context: &impl serde::Serialize, outer: &str, what: &str, params: &[(&str, String)], derived: &[(&str, String)]) -> Result<GeneratedFile> {
    let mut ctx = tera::Context::from_serialize(context)?;
    let mut p: Vec<(&str, String)> = params.to_vec();
    p.push(("interface", "axis".into()));
    ctx.insert("header", &verilog_header(outer, what, &p, derived));
    ctx.insert("footer", VERILOG_FOOTER);
    let t = templates(&[template])?;
    let mut text = render(&t, template.0, &ctx)?;
    text.push('\n');
    Ok(GeneratedFile { path: format!("{outer}.v"), contents: text })
}

/// The package's params.json with the wrapper as its top: the core's, renamed, its ports the
/// streams', the wrapper's module last, the interface's layout, the power groups under the
/// core's instance.
pub fn wrap_params(mut v: serde_json::Value, outer: &str, inner: &str, layout: serde_json::Value, timing: Option<&crate::rtl::emit::Timing>) -> serde_json::Value {
    // The wrapper's latency: the core's and its skid register, in every mode.
    if let (Some(t), Some(o)) = (timing, v.as_object_mut()) {
        o.extend(t.delayed(EXTRA_LATENCY).json());
    }
    v["name"] = json!(outer);
    v["top"] = json!(outer);
    v["core_top"] = json!(inner);
    v["interface"] = layout;
    let l = &v["interface"];
    let mut ports = json!({
        "inputs": {"aclk": 1, "aresetn": 1, "s_axis_tvalid": 1, "s_axis_tdata": l["s_axis_tdata_bits"], "s_axis_tuser": l["s_axis_tuser_bits"], "m_axis_tready": 1},
        "outputs": {"s_axis_tready": 1, "m_axis_tvalid": 1, "m_axis_tdata": l["m_axis_tdata_bits"]},
    });
    if l.get("m_axis_tlast").is_some() {
        ports["outputs"]["m_axis_tlast"] = json!(1);
    }
    if let Some(b) = l.get("m_axis_tuser_bits") {
        ports["outputs"]["m_axis_tuser"] = b.clone();
    }
    v["ports"] = ports;
    if let Some(m) = v["modules"].as_array_mut() {
        m.push(json!(format!("{outer}.v")));
    }
    if let Some(groups) = v.pointer_mut("/power/groups").and_then(|g| g.as_array_mut()) {
        for g in groups {
            if let Some(ps) = g.get_mut("prefixes").and_then(|p| p.as_array_mut()) {
                for p in ps {
                    if let Some(s) = p.as_str() {
                        *p = json!(format!("u_core.{s}"));
                    }
                }
            }
        }
    }
    v
}

const VINTERP_TEMPLATE: &str = include_str!("../../templates/axis/axis_vinterp.v.tera");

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

/// The vector interpolator's streams: `s_axis_tdata` holds theta0, phi0, dtheta, dphi, steps
/// (each in whole bytes), `s_axis_tuser` iters, `m_axis_tdata` x, y, z, `m_axis_tlast` the
/// last vector of a span.
pub fn vinterp_layout(c: &AxisVinterp) -> serde_json::Value {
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
        "extra_latency": 1,
    })
}

/// The interpolator's wrapper module `outer` around its top `inner`.
pub fn vinterp_wrapper(outer: &str, inner: &str, c: &AxisVinterp, params: &[(&str, String)]) -> Result<GeneratedFile> {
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
    render_wrapper(("axis_vinterp", VINTERP_TEMPLATE), &ctx, outer, "vector interpolator", params, &derived)
}

const TEXTURE_TEMPLATE: &str = include_str!("../../templates/axis/axis_texture.v.tera");
const FIFO_TEMPLATE: &str = include_str!("../../templates/axis/afifo.v.tera");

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

/// The texture filter's streams: `s_axis_tdata` holds texels_a, xf_a, yf_a, texels_b, xf_b,
/// yf_b, lod_frac (each zero-extended to whole bytes), `s_axis_tuser` {tag_b, tag_a, pair,
/// mode}; `m_axis_tdata` texel_a, texel_b, `m_axis_tuser` {tag_b, tag_a, b_valid, mode}.
pub fn texture_layout(c: &AxisTexture) -> serde_json::Value {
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

/// The asynchronous FIFO module of the texture filter's wrapper `outer`.
pub fn fifo_module(outer: &str) -> String {
    format!("{outer}_afifo")
}

/// The texture filter's wrapper module `outer` around its top `inner`, and the asynchronous
/// FIFO module it instantiates twice ([`fifo_module`]), FIFO first.
pub fn texture_wrapper(outer: &str, inner: &str, c: &AxisTexture, params: &[(&str, String)]) -> Result<Vec<GeneratedFile>> {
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
    /// Bytes of s_axis_tdata and m_axis_tdata.
    sb: u32,
    mb: u32,
    /// Cycles between inputs, as the header states it.
    interval: String,
    /// How the streams' fields are padded to whole bytes.
    pad_note_s: String,
    pad_note_m: String,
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
