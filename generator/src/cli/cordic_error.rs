//! `agr cordic error`: the measured error against the f64 reference, per runtime mode, beside
//! the computed bound: every input when the input space is small, else seeded samples plus
//! the hard cases.

use std::process::ExitCode;

use anyhow::Result;
use serde_json::json;

use super::table::{Format, Table};
use super::args::CordicArgs;
use crate::measure::accuracy::measure;

pub fn cordic(args: &CordicArgs, samples: u64, seed: u64, all_iters: bool, format: Format) -> Result<ExitCode> {
    let core = args.core()?;
    let c = core.config();
    let modes: Vec<u32> = if all_iters { (c.rom_iterations..=c.iterations).collect() } else { c.modes.clone() };
    let mut rows = Vec::new();
    for &m in &modes {
        let (st, exhaustive) = measure(&core, m, samples, seed);
        let b = core.bound(m);
        rows.push(json!({
            "iters": m, "bound_ulps": b.ulps, "max_ulps": st.max, "mean_ulps": st.mean(), "rms_ulps": st.rms(),
            "max_norm_deviation_ulps": st.max_norm_dev, "vectors": st.count, "exhaustive": exhaustive,
        }));
        if st.max > b.ulps {
            anyhow::bail!("iters {m}: measured {} ulps exceeds the bound {} ulps", st.max, b.ulps);
        }
    }
    let f = |r: &serde_json::Value, k: &str| r[k].as_f64().unwrap_or(f64::NAN);
    match format {
        Format::Json => println!("{}", serde_json::to_string_pretty(&json!({"config": c, "modes": rows}))?),
        Format::Csv => {
            let mut t = Table::new(&["iters", "bound_ulps", "max_ulps", "mean_ulps", "rms_ulps", "max_norm_deviation_ulps", "vectors", "exhaustive"]);
            for r in &rows {
                t.push(vec![r["iters"].to_string(), f(r, "bound_ulps").to_string(), f(r, "max_ulps").to_string(), f(r, "mean_ulps").to_string(), f(r, "rms_ulps").to_string(), f(r, "max_norm_deviation_ulps").to_string(), r["vectors"].to_string(), r["exhaustive"].to_string()]);
            }
            print!("{}", t.csv());
        }
        Format::Md => {
            println!("error against the f64 reference (ulps of the {}-bit output), config {}", c.width, c.hash());
            let mut t = Table::new(&["iters", "bound", "max", "mean", "RMS", "max norm deviation", "vectors"]);
            for r in &rows {
                t.push(vec![
                    r["iters"].to_string(),
                    format!("{:.2}", f(r, "bound_ulps")),
                    format!("{:.2}", f(r, "max_ulps")),
                    format!("{:.3}", f(r, "mean_ulps")),
                    format!("{:.3}", f(r, "rms_ulps")),
                    format!("{:.2}", f(r, "max_norm_deviation_ulps")),
                    format!("{}{}", r["vectors"], if r["exhaustive"].as_bool().unwrap_or(false) { " (all inputs)" } else { " (hard cases + random)" }),
                ]);
            }
            print!("{}", t.md());
        }
    }
    Ok(ExitCode::SUCCESS)
}
