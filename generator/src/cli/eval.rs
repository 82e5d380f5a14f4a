//! `agr eval cordic` and `agr eval cordic2d-cascade`: JSON lines in, one JSON line out per
//! input, in order.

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
    super::json_lines(|v: In| {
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

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct InCascade {
    theta: f64,
    phi: f64,
}

pub fn cascade(args: &super::CascadeArgs) -> Result<ExitCode> {
    let core = args.core()?;
    super::json_lines(|v: InCascade| {
        let raw = core.eval(core.theta_to_raw(v.theta)?, core.phi_to_raw(v.phi)?)?;
        Ok(json!({
            "x": core.output_value(raw[0]),
            "y": core.output_value(raw[1]),
            "z": core.output_value(raw[2]),
            "raw": raw,
        }))
    })
}
