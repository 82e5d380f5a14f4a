//! `agr report rom`: the first-iterations ROM against its depth R, in the paper's layout
//! (2^(2R+1) entries x 6 words of W bits: Table 2) and in ours (full and packed, at the
//! internal word width), the additions and shifts per vector that remain, beside the paper's
//! printed figures, and the synthesized cost of the ROM alone when Yosys is present.

use std::process::ExitCode;

use anyhow::Result;
use clap::Args;
use golden::cordic::{Cordic, CordicConfig};
use serde_json::json;

use crate::cli::table::{kbits, progress, Format, Table};
use crate::cli::args::CordicArgs;
use crate::rtl::cordic::CordicRtl;
use crate::rtl::emit::Arch;

#[derive(Args, Debug)]
pub struct ReportRom {
    #[command(flatten)]
    pub cfg: CordicArgs,
    /// Largest ROM depth R of the sweep (at most N; default min(N, 5)).
    #[arg(long)]
    pub max_r: Option<u32>,
    /// Skip the Yosys synthesis of each ROM.
    #[arg(long)]
    pub no_synth: bool,
    /// Work folder of the synthesis.
    #[arg(long, default_value = "build/report-rom")]
    pub build: std::path::PathBuf,
    #[arg(long, value_enum, default_value = "md")]
    pub format: Format,
}

/// The paper's Table 2, as printed: R, Kb of n x 6 x 10 bits, and the "reduced computations"
/// (additions, shifts saved). Shown for comparison, labelled as the paper's.
pub const PAPER_TABLE_2: [(u32, f64, u32, u32); 4] = [(2, 1.9, 32, 20), (3, 7.7, 48, 30), (4, 30.7, 64, 40), (5, 122.9, 80, 50)];

/// One row of the sweep.
#[derive(Clone, Debug, serde::Serialize)]
pub struct RomRow {
    pub r: u32,
    pub entries: u64,
    pub address_bits: u32,
    /// Paper layout: entries x 6 words x W bits.
    pub paper_layout_bits: u64,
    /// Ours: entries x 6 words x the internal word width.
    pub word_bits: u32,
    pub full_bits: u64,
    pub packed_bits: u64,
    /// At N iterations: additions and shifts left per vector, and those the ROM saves.
    pub additions: u32,
    pub shifts: u32,
    pub additions_saved: u32,
    pub shifts_saved: u32,
    pub synth: Option<testbench::sim::SynthReport>,
}

/// The rows for R = 0..=max_r of a configuration (its other parameters unchanged).
pub fn rom_rows(base: &CordicConfig, max_r: u32) -> Result<Vec<Cordic>> {
    (0..=max_r)
        .map(|r| Ok(Cordic::new(CordicConfig { rom_iterations: r, modes: vec![base.iterations], ..base.clone() })?))
        .collect()
}

pub fn report(a: &ReportRom) -> Result<ExitCode> {
    let core0 = a.cfg.core()?;
    let base = core0.config().clone();
    let max_r = a.max_r.unwrap_or(base.iterations.min(5));
    anyhow::ensure!(max_r <= base.iterations, "invalid parameter `max-r`: {max_r} is more than the iterations N = {}", base.iterations);
    let cores = rom_rows(&base, max_r)?;
    let synth = !a.no_synth && testbench::tools::has_tool("yosys");
    let bar = progress(cores.len() as u64, "ROM sweep");
    let none = cores[0].op_counts(base.iterations);
    let mut rows = Vec::new();
    for core in &cores {
        let c = core.config();
        let rom = core.rom();
        let ops = core.op_counts(c.iterations);
        let rep = if synth {
            bar.set_message(format!("yosys, R = {}", c.rom_iterations));
            let name = format!("rom_w{}_r{}", c.width, c.rom_iterations);
            let rtl = CordicRtl::new(core.clone(), Arch::Pipelined, name.clone());
            let dir = a.build.join(&name);
            let files = rtl.rom_probe()?;
            let paths = files.iter().map(|f| dir.join(&f.path)).collect::<Vec<_>>();
            for (f, p) in files.iter().zip(&paths) {
                testbench::files::write_atomic(p, f.contents.as_bytes())?;
            }
            Some(testbench::sim::synth_files(&name, &format!("{name}_rom_reg"), &paths, &dir.join("yosys"))?)
        } else {
            None
        };
        rows.push(RomRow {
            r: c.rom_iterations,
            entries: rom.entries().len() as u64,
            address_bits: rom.address_bits(),
            paper_layout_bits: rom.entries().len() as u64 * 6 * c.width as u64,
            word_bits: rom.word_bits(),
            full_bits: rom.bits(),
            packed_bits: rom.packed().bits(),
            additions: ops.additions,
            shifts: ops.shifts,
            additions_saved: none.additions - ops.additions,
            shifts_saved: none.shifts - ops.shifts,
            synth: rep,
        });
        bar.inc(1);
    }
    bar.finish_and_clear();
    let paper = |r: u32| PAPER_TABLE_2.iter().find(|p| p.0 == r);
    match a.format {
        Format::Json => {
            let v = json!({
                "config": base,
                "iterations": base.iterations,
                "rows": rows,
                "paper_table_2_printed": PAPER_TABLE_2.iter().map(|p| json!({"r": p.0, "kbits": p.1, "additions_saved": p.2, "shifts_saved": p.3})).collect::<Vec<_>>(),
                "synthesized": synth,
            });
            println!("{}", serde_json::to_string_pretty(&v)?);
        }
        f => {
            let mut t = Table::with_csv(&[
                "R", "entries", "paper layout (W-bit words)", "paper's Table 2 (printed)", "ours: full", "ours: packed", "adds / shifts left at N",
                "saved (ours)", "saved (paper, printed)", "Yosys cells", "iCE40 LUT4 / DFF / BRAM",
            ], &[
                "r", "address_bits", "entries", "paper_layout_bits", "paper_table_2_kbits", "word_bits", "full_bits", "packed_bits", "additions", "shifts",
                "additions_saved", "shifts_saved", "paper_additions_saved", "paper_shifts_saved", "yosys_cells", "ice40_lut4", "ice40_dff", "ice40_bram",
            ]);
            for r in &rows {
                let p = paper(r.r);
                let csv = vec![
                    r.r.to_string(),
                    r.address_bits.to_string(),
                    r.entries.to_string(),
                    r.paper_layout_bits.to_string(),
                    p.map(|p| p.1.to_string()).unwrap_or_default(),
                    r.word_bits.to_string(),
                    r.full_bits.to_string(),
                    r.packed_bits.to_string(),
                    r.additions.to_string(),
                    r.shifts.to_string(),
                    r.additions_saved.to_string(),
                    r.shifts_saved.to_string(),
                    p.map(|p| p.2.to_string()).unwrap_or_default(),
                    p.map(|p| p.3.to_string()).unwrap_or_default(),
                    r.synth.as_ref().map(|s| s.generic_cells.to_string()).unwrap_or_default(),
                    r.synth.as_ref().map(|s| s.ice40_lut4.to_string()).unwrap_or_default(),
                    r.synth.as_ref().map(|s| s.ice40_dff.to_string()).unwrap_or_default(),
                    r.synth.as_ref().map(|s| s.ice40_bram.to_string()).unwrap_or_default(),
                ];
                t.push2(vec![
                    r.r.to_string(),
                    format!("2^{} = {}", r.address_bits, r.entries),
                    format!("{} bits ({})", r.paper_layout_bits, kbits(r.paper_layout_bits)),
                    p.map(|p| format!("{} Kb", p.1)).unwrap_or_else(|| "-".into()),
                    format!("{} x {} bits = {}", r.entries * 6, r.word_bits, kbits(r.full_bits)),
                    kbits(r.packed_bits),
                    format!("{}A / {}S", r.additions, r.shifts),
                    format!("{}A / {}S", r.additions_saved, r.shifts_saved),
                    p.map(|p| format!("{}A / {}S", p.2, p.3)).unwrap_or_else(|| "-".into()),
                    r.synth.as_ref().map(|s| s.generic_cells.to_string()).unwrap_or_else(|| "-".into()),
                    r.synth.as_ref().map(|s| format!("{} / {} / {}", s.ice40_lut4, s.ice40_dff, s.ice40_bram)).unwrap_or_else(|| "-".into()),
                ], csv);
            }
            if f == Format::Csv {
                print!("{}", t.csv());
            } else {
                println!(
                    "First-iterations ROM of W = {}, N = {} ({} adder); per vector at N iterations. The paper's columns are its printed figures.\n",
                    base.width,
                    base.iterations,
                    base.adder.name()
                );
                print!("{}", t.md());
                if !synth {
                    println!("\n(Yosys columns skipped: {})", if a.no_synth { "--no-synth" } else { "yosys not found" });
                } else {
                    println!("\n(Yosys: the ROM with registered address and outputs, `synth -flatten` cells and `synth_ice40`.)");
                }
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}
