//! `agr cordic error`: the measured error against the f64 reference, per runtime mode, beside
//! the computed bound: every input when the input space is small, else seeded samples plus
//! the hard cases.

use std::process::ExitCode;

use anyhow::Result;
use serde_json::json;

use super::CordicArgs;
use crate::accuracy::measure;

pub fn cordic(args: &CordicArgs, samples: u64, seed: u64, all_iters: bool, as_json: bool) -> Result<ExitCode> {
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
    if as_json {
        println!("{}", serde_json::to_string_pretty(&json!({"config": c, "modes": rows}))?);
    } else {
        println!("error against the f64 reference (ulps of the {}-bit output), config {}", c.width, c.hash());
        println!("| iters | bound | max | mean | RMS | max norm deviation | vectors |");
        println!("|---|---|---|---|---|---|---|");
        for r in &rows {
            println!(
                "| {} | {:.2} | {:.2} | {:.3} | {:.3} | {:.2} | {}{} |",
                r["iters"], r["bound_ulps"].as_f64().unwrap(), r["max_ulps"].as_f64().unwrap(), r["mean_ulps"].as_f64().unwrap(),
                r["rms_ulps"].as_f64().unwrap(), r["max_norm_deviation_ulps"].as_f64().unwrap(), r["vectors"],
                if r["exhaustive"].as_bool().unwrap() { " (all inputs)" } else { " (hard cases + random)" }
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
