//! `agr eval cordic`: JSON lines in, one JSON line out per input, in order.

use std::process::ExitCode;

use anyhow::Result;
use serde::Deserialize;
use serde_json::json;

use super::CordicArgs;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct In {
    theta: f64,
    phi: f64,
    iters: Option<u32>,
}

pub fn cordic(args: &CordicArgs) -> Result<ExitCode> {
    let core = args.core()?;
    super::json_lines(|line| {
        let v: In = serde_json::from_str(line)?;
        let iters = v.iters.unwrap_or(core.config().iterations);
        let t = core.theta_to_raw(v.theta)?;
        let p = core.phi_to_raw(v.phi)?;
        let raw = core.eval(t, p, iters)?;
        Ok(json!({
            "x": core.output_value(raw[0]),
            "y": core.output_value(raw[1]),
            "z": core.output_value(raw[2]),
            "raw": raw,
        }))
    })
}
