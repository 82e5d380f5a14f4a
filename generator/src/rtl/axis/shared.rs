//! What the wrappers share: the streams' fields in whole bytes, the header's note on their
//! padding, a wrapper module from its template.

use anyhow::Result;

use crate::rtl::emit::{render, templates, verilog_header, GeneratedFile, VERILOG_FOOTER};

/// Bits rounded up to whole bytes.
pub(super) fn bytes(bits: u32) -> u32 {
    bits.div_ceil(8) * 8
}

/// The lsb of each of a stream's fields (their widths in order, low first), each starting at a
/// whole byte, and the width of the stream.
pub(super) fn byte_offsets(widths: impl Iterator<Item = u32>) -> (Vec<u32>, u32) {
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

/// The output fields, most significant first.
pub(super) const XYZ_MSB_FIRST: [&str; 3] = ["z", "y", "x"];

/// The header's note on how stream fields (name, bits, signed), most significant first, are
/// padded to whole bytes.
pub(super) fn pad_notes(fields: &[(&str, u32, bool)]) -> String {
    let note = |&(f, bits, signed): &(&str, u32, bool)| {
        let to = bytes(bits);
        if to > bits {
            format!("{f} ({bits} bits, {}-extended to {to})", if signed { "sign" } else { "zero" })
        } else {
            format!("{f} ({bits} bits)")
        }
    };
    fields.iter().map(note).collect::<Vec<_>>().join(", ")
}

/// A wrapper module from its template and context: the header lists the core's `params` and
/// the interface, and `derived`.
pub(super) fn render_wrapper(template: (&str, &str), context: &impl serde::Serialize, outer: &str, what: &str, params: &[(&str, String)], derived: &[(&str, String)]) -> Result<GeneratedFile> {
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
