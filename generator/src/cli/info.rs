//! `agr cordic info`: derived parameters, ROM size in both layouts, error bound and operation
//! counts per runtime mode.

use std::process::ExitCode;

use anyhow::Result;
use serde_json::json;

use super::args::CordicArgs;

pub fn cordic(args: &CordicArgs, format: super::table::Format) -> Result<ExitCode> {
    let core = args.core()?;
    let c = core.config();
    let rom = core.rom();
    let packed = rom.packed();
    let modes: Vec<u32> = (c.rom_iterations..=c.iterations).collect();
    if format == super::table::Format::Csv {
        // The one table: each runtime mode's bounds and operation counts.
        let mut t = super::table::Table::new(&["config_hash", "iters", "configured_mode", "bound_ulps", "radians_bound_ulps", "iterations_computed", "additions", "carry_propagate_adders", "carry_save_rows", "shifts"]);
        for &m in &modes {
            let (b, o) = (core.bound(m), core.op_counts(m));
            t.push(vec![c.hash(), m.to_string(), c.modes.contains(&m).to_string(), b.ulps.to_string(), b.radians_ulps.to_string(), o.iterations_computed.to_string(), o.additions.to_string(), o.carry_propagate_adders.to_string(), o.carry_save_rows.to_string(), o.shifts.to_string()]);
        }
        print!("{}", t.csv());
        return Ok(ExitCode::SUCCESS);
    }
    if format == super::table::Format::Json {
        let v = json!({
            "config": c,
            "config_hash": c.hash(),
            "derived": core.derived_values(),
            "rom": {
                "entries": rom.entries().len(),
                "address_bits": rom.address_bits(),
                "words": 6,
                "word_bits": rom.word_bits(),
                "bits": rom.bits(),
                "packed_bits": packed.bits(),
            },
            "modes": modes.iter().map(|&m| json!({"iters": m, "bound": core.bound(m), "ops": core.op_counts(m)})).collect::<Vec<_>>(),
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(ExitCode::SUCCESS);
    }
    println!("3D CORDIC, config {}", c.hash());
    for (k, v) in c.parameters() {
        println!("  {k:18} {v}");
    }
    println!("derived");
    println!("  {:18} {}", "frac-bits F", core.frac_bits());
    println!("  {:18} {}", "state-bits", core.state_bits());
    println!("  {:18} {}", "residual-bits", core.residual_bits());
    let f = core.frac_bits();
    let scaled = |v: i64| v as f64 / (1u64 << f) as f64;
    println!("  {:18} {} (x 2^-{f} = {:.6})", "c2 = prod K_i^2", core.c2(), scaled(core.c2() as i64));
    println!("  {:18} {} (x 2^-{f} = {:.6})", "c1 = prod K_i", core.c1(), scaled(core.c1() as i64));
    println!("rom");
    println!(
        "  full layout        {} entries x 6 words x {} bits = {} bits ({})",
        rom.entries().len(),
        rom.word_bits(),
        rom.bits(),
        super::table::kbits(rom.bits() as u64)
    );
    println!(
        "  packed layout      {} x 4 + {} x 2 words x {} bits = {} bits ({})",
        packed.xyuv.len(),
        packed.zw.len(),
        rom.word_bits(),
        packed.bits(),
        super::table::kbits(packed.bits() as u64)
    );
    println!("per vector, by runtime iters");
    println!("  {:>5} {:>12} {:>14} {:>9} {:>5} {:>5} {:>6} {:>6}", "iters", "bound (ulp)", "radians (ulp)", "computed", "adds", "CPAs", "CSAs", "shifts");
    for m in modes {
        let b = core.bound(m);
        let o = core.op_counts(m);
        let mark = if c.modes.contains(&m) { "*" } else { " " };
        println!(
            "{mark} {:>5} {:>12.3} {:>14.3} {:>9} {:>5} {:>5} {:>6} {:>6}",
            m, b.ulps, b.radians_ulps, o.iterations_computed, o.additions, o.carry_propagate_adders, o.carry_save_rows, o.shifts
        );
    }
    println!("  (* = a configured mode; the bound is against the f64 reference at the binary input angles, radians adds the input quantization)");
    Ok(ExitCode::SUCCESS)
}
