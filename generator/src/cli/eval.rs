//! `agr eval cordic` and `agr eval cordic2d-cascade`: JSON lines in, one JSON line out per
//! input, in order. A line gives the angles in radians (`theta`, `phi`) or as the core's port
//! words (`theta_raw`, `phi_raw`, two's complement integers; with `--raw`, `theta` and `phi`
//! are port words too); every answer echoes the port words it used (and `iters`), so that a
//! testbench driving the RTL needs no rounding of its own.

use golden::cordic::AnglePorts;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;
use serde::Deserialize;
use serde_json::json;

use super::args::{CascadeArgs, CordicArgs};

/// `agr eval cordic`.
#[derive(Args, Debug)]
pub struct EvalCordic {
    #[command(flatten)]
    pub core: CordicArgs,
    /// Read `theta` and `phi` as the core's port words (two's complement integers, full scale
    /// pi), as `theta_raw` and `phi_raw` are.
    #[arg(long)]
    pub raw: bool,
}

/// `agr eval cordic2d-cascade`.
#[derive(Args, Debug)]
pub struct EvalCascade {
    #[command(flatten)]
    pub core: CascadeArgs,
    /// Read `theta` and `phi` as the core's port words (two's complement integers, full scale
    /// pi), as `theta_raw` and `phi_raw` are.
    #[arg(long)]
    pub raw: bool,
}

/// A number of a line that `--raw` makes a port word: an integer, exactly.
pub fn port_word(name: &str, v: f64) -> Result<i64> {
    if v.fract() != 0.0 || !v.is_finite() || v.abs() > 2f64.powi(62) {
        anyhow::bail!("field `{name}`: with --raw it is a port word, an integer (got {v})");
    }
    Ok(v as i64)
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct In {
    theta: Option<f64>,
    phi: Option<f64>,
    theta_raw: Option<i64>,
    phi_raw: Option<i64>,
    iters: Option<u32>,
}

/// One angle of a line: in radians or as its port word, exactly one of the two.
fn angle(name: &str, radians: Option<f64>, raw: Option<i64>, to_raw: impl Fn(f64) -> Result<i64, golden::InputError>) -> Result<i64> {
    match (radians, raw) {
        (Some(r), None) => Ok(to_raw(r)?),
        (None, Some(w)) => Ok(w),
        (Some(_), Some(_)) => anyhow::bail!("fields `{name}` and `{name}_raw`: give one of them (radians, or the port word)"),
        (None, None) => anyhow::bail!("missing field `{name}` (radians) or `{name}_raw` (the port word)"),
    }
}

/// The (theta, phi) port words of a line: radians converted by the core's own rounding, or
/// port words as given (`*_raw`, or every angle with `--raw`).
fn angles(core: &impl AnglePorts, raw: bool, theta: Option<f64>, phi: Option<f64>, theta_raw: Option<i64>, phi_raw: Option<i64>) -> Result<(i64, i64)> {
    if raw {
        let words = |name: &str, v: Option<f64>, w: Option<i64>| -> Result<i64> {
            match (v, w) {
                (Some(_), Some(_)) => anyhow::bail!("fields `{name}` and `{name}_raw`: give one of them"),
                (Some(v), None) => port_word(name, v),
                (None, Some(w)) => Ok(w),
                (None, None) => anyhow::bail!("missing field `{name}` (with --raw, the port word)"),
            }
        };
        return Ok((words("theta", theta, theta_raw)?, words("phi", phi, phi_raw)?));
    }
    Ok((angle("theta", theta, theta_raw, |r| core.theta_to_raw(r))?, angle("phi", phi, phi_raw, |r| core.phi_to_raw(r))?))
}

pub fn cordic(args: &EvalCordic) -> Result<ExitCode> {
    let core = args.core.core()?;
    super::json::json_lines(|v: In| {
        let iters = v.iters.unwrap_or(core.config().iterations);
        let (t, p) = angles(&core, args.raw, v.theta, v.phi, v.theta_raw, v.phi_raw)?;
        let raw = core.eval(t, p, iters)?;
        let mut out = rotation_record(&core, raw, t, p);
        out["iters"] = json!(iters);
        Ok(out)
    })
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct InCascade {
    theta: Option<f64>,
    phi: Option<f64>,
    theta_raw: Option<i64>,
    phi_raw: Option<i64>,
    iters: Option<u32>,
}

pub fn cascade(args: &EvalCascade) -> Result<ExitCode> {
    let core = args.core.core()?;
    super::json::json_lines(|v: InCascade| {
        let (t, p) = angles(&core, args.raw, v.theta, v.phi, v.theta_raw, v.phi_raw)?;
        let iters = v.iters.unwrap_or(core.config().iterations);
        let raw = core.eval(t, p, iters)?;
        let mut out = rotation_record(&core, raw, t, p);
        out["iters"] = json!(iters);
        Ok(out)
    })
}

/// The output record of a 3D rotation: x, y, z as values, the raw outputs, the raw angles the
/// core took, and for a core with range handling its `err` output (phi was beyond +-pi/2).
fn rotation_record(core: &impl AnglePorts, raw: [i64; 3], theta_raw: i64, phi_raw: i64) -> serde_json::Value {
    let mut out = json!({
        "x": core.output_value(raw[0]),
        "y": core.output_value(raw[1]),
        "z": core.output_value(raw[2]),
        "raw": raw,
        "theta_raw": theta_raw,
        "phi_raw": phi_raw,
    });
    if core.phi_range().has_err() {
        out["err"] = json!(core.range_input(theta_raw, phi_raw).2);
    }
    out
}
