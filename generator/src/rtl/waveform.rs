//! The WaveDrom waveform of one vector through a rotation core (the 3D CORDIC, the cascade)
//! with the golden model's values, the datasheet's picture: the pipelined core and the
//! iterative core with their own ports, and the pipelined core behind its AXI4-Stream wrapper
//! (blocking or not, with its stream options). Period k of a picture begins with edge k: the
//! input is present in period 0 and taken by edge 1; the result is there in period `latency`
//! (the package's, as its testbench checks it).

use anyhow::{Context, Result};
use serde_json::{json, Value};
use testbench::params::Params;

/// The vector the picture follows: its port words and the golden model's answer.
pub struct OneVector {
    pub theta: i64,
    pub phi: i64,
    /// The angles the words stand for, for the labels.
    pub theta_rad: f64,
    pub phi_rad: f64,
    /// The runtime iterations (none for a core without iters).
    pub iters: Option<u32>,
    /// x, y, z.
    pub out: [i64; 3],
    /// The range flag (a core with err).
    pub err: bool,
}

/// The picture of `v` through the package (`ports`: the top's port names), or `None` for a
/// package it does not draw (the interpolator, the texture filter, an iterative core behind
/// AXI4-Stream).
pub fn draw(params: &Params, v: &OneVector, ports: &[&str]) -> Result<Option<String>> {
    if !matches!(params.core.as_str(), "cordic" | "cascade") {
        return Ok(None);
    }
    let has = |p: &str| ports.contains(&p);
    let l = params.latency as usize;
    let (signal, what) = match (params.interface.as_ref(), params.arch.as_str()) {
        (None, "pipelined") if has("in_valid") => (own_ports(v, l, None, &has), format!("sampled on edge 1, its result registered on edge {l}")),
        (None, "iterative") if has("start") => {
            let interval = params.cycles.as_ref().map(|c| c.cycles_per_vector as usize).context("params.json: no cycles per vector")?;
            (own_ports(v, l, Some(interval), &has), format!("started on edge 1, the next start taken on edge {}, done on edge {l}", interval + 1))
        }
        (Some(layout), "pipelined") => (stream_ports(v, l, layout, &has)?, format!("taken on edge 1, its result offered from edge {l}")),
        _ => return Ok(None),
    };
    let wave = json!({
        "signal": signal,
        "head": {"text": format!("{}: one vector, {what} (the golden model's values)", params.name), "tick": 0},
    });
    Ok(Some(serde_json::to_string_pretty(&wave)? + "\n"))
}

/// The picture's length: a few periods after the result.
fn periods(l: usize) -> usize {
    l + 3
}

/// A one-cycle pulse in period `at`.
fn pulse(l: usize, at: usize) -> String {
    (0..periods(l)).map(|k| if k == at { '1' } else if k == at + 1 || k == 0 { '0' } else { '.' }).collect()
}

/// A value in period `at` (held to the end when `held`).
fn value(l: usize, at: usize, held: bool) -> String {
    (0..periods(l)).map(|k| if k == at { '=' } else if (k == at + 1 && !held) || k == 0 { 'x' } else { '.' }).collect()
}

/// High throughout.
fn high(l: usize) -> String {
    format!("1{}", ".".repeat(periods(l) - 1))
}

/// The core's own ports: clk, ce, in_valid (pipelined) or start and busy (iterative, whose
/// next start is taken `interval` cycles after the first), the inputs, out_valid or done, the
/// outputs (held by the iterative core until its next done).
fn own_ports(v: &OneVector, l: usize, interval: Option<usize>, has: &dyn Fn(&str) -> bool) -> Vec<Value> {
    let mut s = vec![json!({"name": "clk", "wave": format!("p{}", ".".repeat(periods(l) - 1))}), json!({"name": "ce", "wave": high(l)})];
    match interval {
        None => s.push(json!({"name": "in_valid", "wave": pulse(l, 0)})),
        Some(i) => {
            s.push(json!({"name": "start", "wave": pulse(l, 0)}));
            // Busy while the core holds the vector, low from the cycle whose edge takes the
            // next start.
            let busy: String = (0..periods(l)).map(|k| if k == 0 || k == i.max(1) { '0' } else if k == 1 && i > 1 { '1' } else { '.' }).collect();
            s.push(json!({"name": "busy", "wave": busy}));
        }
    }
    s.push(json!({"name": "theta", "wave": value(l, 0, false), "data": [format!("{} ({} rad)", v.theta, v.theta_rad)]}));
    s.push(json!({"name": "phi", "wave": value(l, 0, false), "data": [format!("{} ({} rad)", v.phi, v.phi_rad)]}));
    if let Some(n) = v.iters {
        s.push(json!({"name": "iters", "wave": value(l, 0, false), "data": [n.to_string()]}));
    }
    let held = interval.is_some();
    s.push(json!({"name": if held { "done" } else { "out_valid" }, "wave": pulse(l, l)}));
    for (k, name) in ["x", "y", "z"].into_iter().enumerate() {
        s.push(json!({"name": name, "wave": value(l, l, held), "data": [v.out[k].to_string()]}));
    }
    if has("err") {
        s.push(json!({"name": "err", "wave": value(l, l, held), "data": [u8::from(v.err).to_string()]}));
    }
    s
}

/// A stream's fields (params.json's layout) packed as its TDATA word: each value at its lsb,
/// sign-extended to whole bytes.
fn pack(fields: &Value, values: &[i64]) -> Result<u128> {
    let fields = fields.as_array().context("params.json: a stream without fields")?;
    let mut word = 0u128;
    for (f, &v) in fields.iter().zip(values) {
        let (lsb, bits) = (f["lsb"].as_u64().context("a field's lsb")?, f["bits"].as_u64().context("a field's bits")?);
        let width = bits.div_ceil(8) * 8;
        word |= ((v as i128 as u128) & ((1u128 << width) - 1)) << lsb;
    }
    Ok(word)
}

/// The AXI4-Stream wrapper's ports with nothing stalled: the beat offered in period 0 and
/// taken by edge 1, its result offered in period `l` and taken by edge l + 1 (the slave ready
/// throughout), TUSER and TLAST with their beats.
fn stream_ports(v: &OneVector, l: usize, layout: &Value, has: &dyn Fn(&str) -> bool) -> Result<Vec<Value>> {
    let mut s = vec![json!({"name": "aclk", "wave": format!("p{}", ".".repeat(periods(l) - 1))})];
    if has("aclken") {
        s.push(json!({"name": "aclken", "wave": high(l)}));
    }
    s.push(json!({"name": "aresetn", "wave": high(l)}));
    s.push(json!({"name": "s_axis_tvalid", "wave": pulse(l, 0)}));
    if has("s_axis_tready") {
        s.push(json!({"name": "s_axis_tready", "wave": high(l)}));
    }
    let tdata = pack(&layout["s_axis_tdata"], &[v.theta, v.phi])?;
    s.push(json!({"name": "s_axis_tdata", "wave": value(l, 0, false), "data": [format!("{tdata:#x} (theta {}, phi {})", v.theta, v.phi)]}));
    if has("s_axis_tuser") {
        // iters at its lsb, the user bits 0.
        let iters = v.iters.unwrap_or(0);
        s.push(json!({"name": "s_axis_tuser", "wave": value(l, 0, false), "data": [format!("{iters:#x}")]}));
    }
    if has("s_axis_tlast") {
        s.push(json!({"name": "s_axis_tlast", "wave": pulse(l, 0)}));
    }
    s.push(json!({"name": "m_axis_tvalid", "wave": pulse(l, l)}));
    if has("m_axis_tready") {
        s.push(json!({"name": "m_axis_tready", "wave": high(l)}));
    }
    let mdata = pack(&layout["m_axis_tdata"], &v.out)?;
    s.push(json!({"name": "m_axis_tdata", "wave": value(l, l, false), "data": [format!("{mdata:#x} (x {}, y {}, z {})", v.out[0], v.out[1], v.out[2])]}));
    if has("m_axis_tuser") {
        // err at its lsb (where the core has it), the user bits as they came in.
        let has_err = layout["m_axis_tuser"].as_array().is_some_and(|f| f.iter().any(|f| f["name"] == "err"));
        s.push(json!({"name": "m_axis_tuser", "wave": value(l, l, false), "data": [format!("{:#x}", u8::from(v.err && has_err))]}));
    }
    if has("m_axis_tlast") {
        s.push(json!({"name": "m_axis_tlast", "wave": pulse(l, l)}));
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pulse_and_a_value_sit_in_their_period() {
        assert_eq!(pulse(4, 0), "10.....");
        assert_eq!(pulse(4, 4), "0...10.");
        assert_eq!(value(4, 4, false), "x...=x.");
        assert_eq!(value(4, 4, true), "x...=..");
    }

    #[test]
    fn fields_pack_sign_extended_to_whole_bytes() {
        let fields = json!([{"name": "theta", "lsb": 0, "bits": 12}, {"name": "phi", "lsb": 16, "bits": 12}]);
        assert_eq!(pack(&fields, &[-1, 1]).unwrap(), 0x0001_ffff);
        assert_eq!(pack(&fields, &[0x123, -2]).unwrap(), 0xfffe_0123);
    }
}
