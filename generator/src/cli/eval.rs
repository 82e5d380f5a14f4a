//! `agr eval cordic`: JSON lines in, one JSON line out per input, in order.

use std::io::{BufRead, Write};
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
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let mut bad = 0usize;
    for (k, line) in stdin.lock().lines().enumerate() {
        let line = line?;
        if line.trim().is_empty() {
            continue;
        }
        let r = (|| -> Result<serde_json::Value> {
            let v: In = serde_json::from_str(&line)?;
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
        })();
        match r {
            Ok(v) => writeln!(out, "{v}")?,
            Err(e) => {
                bad += 1;
                out.flush()?;
                eprintln!("agr: stdin line {}: {e:#}", k + 1);
            }
        }
    }
    out.flush()?;
    Ok(if bad == 0 { ExitCode::SUCCESS } else { ExitCode::from(1) })
}
