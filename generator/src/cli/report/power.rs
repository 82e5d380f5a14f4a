//! `agr report power`: energy per vector of CORDIC packages in each runtime mode, from a
//! gate-level simulation on a Liberty library (OSU 0.18 um by default) that PASSed bit-exactly;
//! the breakdown by category and by part of the design; the mode ratios beside the paper's
//! Table 3. The work is done by [`crate::measure::energy`].

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Args;
use serde_json::json;
use testbench::package::Package;
use testbench::power::CATEGORIES;

use crate::cli::plot::{draw, Panel, Series};
use crate::cli::table::{Format, Table};
use crate::measure::energy::{cascade_workloads, categories_per_vector, cordic_workloads, measure, texture_workloads, Activity, PackagePower, PAPER_TABLE_3};

/// The paper's Table 4 fit (NOTES.md): energy of one bilinear and one trilinear computation,
/// 1e-5 mW units, at the full supply; the DVS mode scales the bilinear one by (1.6 / 2.5)^2.
pub const PAPER_TABLE_4_FIT: (f64, f64) = (3.91, 8.22);
pub const DVS_FACTOR: f64 = 0.4096;

#[derive(Args, Debug)]
pub struct ReportPower {
    /// Package folders to measure, CORDIC, cascade or texture (default: the paper presets in
    /// hdl_out/: both CORDIC architectures without and with clock gating, the paper-width
    /// 2D-CORDIC cascade beside them, texture_paper and texture_paper_reduced).
    #[arg(long = "package")]
    pub packages: Vec<PathBuf>,
    /// The texture the texture units' beats sample (default: astronaut.png of agr's data folder).
    #[arg(long)]
    pub texture: Option<PathBuf>,
    /// Liberty file of the standard cells (default: the OSU 0.18 um library; scripts/test and
    /// scripts/install-osu018 install it; or $AGR_LIBERTY).
    #[arg(long)]
    pub liberty: Option<PathBuf>,
    /// Vectors (CORDIC) or beats (texture) per mode.
    #[arg(long, default_value_t = 500)]
    pub vectors: u64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Input activity: random vectors, or zero (theta = phi = 0 on every vector).
    #[arg(long, value_enum, default_value = "random")]
    pub activity: ActivityArg,
    /// Measure the workloads of a scene instead of random vectors: a folder written by `agr
    /// render SCENE --trace DIR` (each package on the trace files of its configuration, one
    /// per mode, cut to --vectors in runs of consecutive vectors).
    #[arg(long, value_name = "DIR", conflicts_with = "activity")]
    pub trace: Option<PathBuf>,
    /// Work folder (mapped netlists, simulations; reused when the sources are unchanged).
    #[arg(long, default_value = "build/report-power")]
    pub build: PathBuf,
    #[arg(long, value_enum, default_value = "md")]
    pub format: Format,
    /// Draw energy per vector against the iterations into FILE.png (or .svg).
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum ActivityArg {
    Random,
    Zero,
}

/// Is the package's core the paper's: the paper preset's CORDIC datapath (Table 3's core, any
/// architecture and range handling), or a texture unit in the paper's arithmetic (Table 4's)?
fn is_papers_core(pkg: &Package) -> bool {
    let paper_cordic = golden::cordic::CordicConfig::preset(golden::cordic::Preset::Paper).datapath_hash();
    match pkg.core.as_str() {
        "cordic" => serde_json::from_value::<golden::cordic::CordicConfig>(pkg.params.config.clone()).is_ok_and(|c| c.datapath_hash() == paper_cordic),
        "texture" => pkg.params.config.get("arith").and_then(|v| v.as_str()) == Some("paper"),
        _ => false,
    }
}

fn paper_ratio(iters: u32) -> Option<f64> {
    let full = PAPER_TABLE_3[0].1;
    PAPER_TABLE_3.iter().find(|(i, _)| *i == iters).map(|(_, e)| e / full)
}

/// The liberty of a power command: the flag, or the default library.
pub(crate) fn liberty(flag: &Option<PathBuf>) -> Result<PathBuf> {
    let liberty = match flag {
        Some(l) => l.clone(),
        None => testbench::power::default_liberty(&std::env::current_dir()?).context(
            "no liberty file: install the OSU 0.18 um cells with scripts/install-osu018 (or scripts/test), or give --liberty FILE",
        )?,
    };
    anyhow::ensure!(liberty.is_file(), "invalid parameter `liberty`: {} is not a file", liberty.display());
    Ok(liberty)
}

/// A progress line on stderr with the seconds since `t0`: rewritten in place on a terminal,
/// one line per step otherwise (logs).
pub(crate) fn stage_progress(t0: Instant) -> impl Fn(&str) {
    let tty = std::io::stderr().is_terminal();
    move |s: &str| {
        if tty {
            eprint!("\r\x1b[2K[{:>5.0} s] {s}", t0.elapsed().as_secs_f64());
        } else {
            eprintln!("[{:>5.0} s] {s}", t0.elapsed().as_secs_f64());
        }
    }
}

pub fn report(a: &ReportPower) -> Result<ExitCode> {
    let liberty = liberty(&a.liberty)?;
    let dirs: Vec<PathBuf> = if a.packages.is_empty() {
        crate::rtl::presets::POWER_PRESETS.iter().map(|n| PathBuf::from("hdl_out").join(n)).collect()
    } else {
        a.packages.clone()
    };
    let activity = match a.activity {
        ActivityArg::Random => Activity::Random,
        ActivityArg::Zero => Activity::Zero,
    };
    let tty = std::io::stderr().is_terminal();
    let t0 = Instant::now();
    let progress = stage_progress(t0);
    // Each package's result, its seconds, and whether the paper's printed figures belong
    // beside it (its core is the paper's).
    let mut results: Vec<(PackagePower, f64, bool)> = Vec::new();
    for d in &dirs {
        let pkg = Package::open(d)?;
        let t = Instant::now();
        let work = a.build.join(&pkg.name);
        let workloads = match (pkg.core.as_str(), &a.trace) {
            (_, Some(dir)) => crate::measure::trace::workloads(&pkg, dir, a.vectors, &work.join("trace"))?,
            ("texture", None) => {
                let tex = match &a.texture {
                    Some(t) => t.clone(),
                    None => crate::cli::texture::data_file(crate::cli::verify::DEFAULT_VECTOR_TEXTURE, Some("texture"))?,
                };
                texture_workloads(&pkg, &tex, a.vectors, a.seed, &work.join("vectors"))?
            }
            ("cascade", None) => cascade_workloads(&pkg, a.vectors, a.seed, activity, &work.join("vectors"))?,
            (_, None) => cordic_workloads(&pkg, a.vectors, a.seed, activity, &work.join("vectors"))?,
        };
        let r = measure(&pkg, &liberty, &work, &workloads, &progress)?;
        results.push((r, t.elapsed().as_secs_f64(), is_papers_core(&pkg)));
    }
    if tty {
        eprintln!();
    }
    match a.format {
        Format::Json => {
            let v: Vec<_> = results.iter().map(|(r, s, paper)| json!({"power": r, "seconds": s, "paper_table_3_uj": paper.then_some(PAPER_TABLE_3)})).collect();
            println!("{}", serde_json::to_string_pretty(&v)?);
        }
        f => {
            let mut modes = Table::with_csv(&[
                "package", "clock gating", "mode", "vectors", "pJ per result", "ratio", "pJ without front end and ROM", "ratio without front end and ROM", "paper ratio (printed)",
                "clock", "flop internal", "comb internal", "net switching", "leakage", "MACs performed / total", "cycles", "toggles per result",
            ], &[
                "package", "clock_gating", "mode", "iters", "dvs", "vectors", "result", "pj_per_result", "ratio", "ratio_at_dvs", "pj_without_front_end", "ratio_without_front_end", "paper_ratio",
                "clock_pj", "flop_internal_pj", "comb_internal_pj", "net_switching_pj", "leakage_pj", "macs_performed", "macs_total", "cycles", "toggles_per_result",
            ]);
            for (r, _, papers) in &results {
                // CORDIC: against the full iterations; texture: against the trilinear mode.
                let full = if r.unit == "pixel" { r.modes.iter().find(|m| !m.dvs) } else { r.full() };
                let (full, full_nf) = full.map(|m| m.per_vector()).unwrap_or((0.0, 0.0));
                for m in &r.modes {
                    let (e, nf) = m.per_vector();
                    let c = categories_per_vector(m);
                    // The paper's ratio (and, for the bilinear mode, at DVS).
                    let paper_value = match (m.iters, r.unit.as_str(), m.dvs) {
                        _ if !papers => None,
                        (Some(i), _, _) => paper_ratio(i).map(|p| (p, None)),
                        (None, "pixel", true) => Some((PAPER_TABLE_4_FIT.0 / PAPER_TABLE_4_FIT.1, Some(DVS_FACTOR * PAPER_TABLE_4_FIT.0 / PAPER_TABLE_4_FIT.1))),
                        (None, "pixel", false) => Some((1.0, None)),
                        _ => None,
                    };
                    let paper = paper_value.map(|(p, dvs)| match dvs {
                        Some(d) => format!("{p:.3} ({d:.3} at DVS)"),
                        None => format!("{p:.3}"),
                    });
                    let mut row = vec![
                        r.package.clone(),
                        r.clock_gating.clone(),
                        m.label.clone(),
                        m.run.vectors.to_string(),
                        format!("{e:.2} pJ/{}", r.unit),
                        if m.dvs { format!("{:.3} ({:.3} at DVS)", e / full, DVS_FACTOR * e / full) } else { format!("{:.3}", e / full) },
                        format!("{nf:.2}"),
                        format!("{:.3}", nf / full_nf),
                        paper.unwrap_or_else(|| "-".into()),
                    ];
                    row.extend(c.iter().map(|v| format!("{v:.3}")));
                    row.push(m.macs.map(|(t, p)| format!("{p} / {t}")).unwrap_or_else(|| "-".into()));
                    row.push(format!("{:.0}", m.run.cycles));
                    row.push(format!("{:.0}", m.run.energy.toggles as f64 / m.outputs()));
                    // CSV: plain numbers (empty where there is none), units in the header.
                    let paper_csv = paper_value.map(|(p, _)| format!("{p:.3}"));
                    let mut csv = vec![
                        r.package.clone(),
                        r.clock_gating.clone(),
                        m.label.clone(),
                        m.iters.map(|i| i.to_string()).unwrap_or_default(),
                        m.dvs.to_string(),
                        m.run.vectors.to_string(),
                        r.unit.clone(),
                        format!("{e:.2}"),
                        format!("{:.3}", e / full),
                        if m.dvs { format!("{:.3}", DVS_FACTOR * e / full) } else { String::new() },
                        format!("{nf:.2}"),
                        format!("{:.3}", nf / full_nf),
                        paper_csv.unwrap_or_default(),
                    ];
                    csv.extend(c.iter().map(|v| format!("{v:.3}")));
                    csv.push(m.macs.map(|(_, p)| p.to_string()).unwrap_or_default());
                    csv.push(m.macs.map(|(t, _)| t.to_string()).unwrap_or_default());
                    csv.push(format!("{:.0}", m.run.cycles));
                    csv.push(format!("{:.0}", m.run.energy.toggles as f64 / m.outputs()));
                    modes.push2(row, csv);
                }
            }
            // Texture reductions: a reduced unit against the unreduced one on the same beats.
            let mut red = Table::new(&["reduced package", "against", "mode", "MACs removed", "energy saved", "saved / removed", "pays (saves >= 2/3 of its MAC share)"]);
            for (r, ..) in results.iter().filter(|(r, ..)| r.unit == "pixel") {
                for (b, ..) in results.iter().filter(|(b, ..)| b.unit == "pixel" && b.package != r.package) {
                    for (m, mb) in r.modes.iter().zip(&b.modes) {
                        let (Some((t, p)), Some((tb, pb))) = (m.macs, mb.macs) else { continue };
                        if t != tb || pb != tb || p == t || m.run.vectors != mb.run.vectors {
                            continue; // not the same beats, or `b` is reduced too
                        }
                        let removed = 1.0 - p as f64 / t as f64;
                        let saved = 1.0 - m.per_vector().0 / mb.per_vector().0;
                        red.push(vec![r.package.clone(), b.package.clone(), m.label.clone(), format!("{:.1}%", 100.0 * removed), format!("{:.1}%", 100.0 * saved), format!("{:.2}", saved / removed), if saved >= 2.0 / 3.0 * removed { "yes".into() } else if saved <= 0.0 { "no: costs more than it saves (its merge and threshold logic and registers switch on every pixel)".into() } else { "no: its own logic and registers eat the saving".into() }]);
                    }
                }
            }
            let mut parts = Table::new(&["package", "part", "front end", "cells", "flip-flops and latches", "area (um^2, the library's unit)"]);
            let mut by_mode_headers = vec!["package".to_string(), "part".to_string()];
            let max_modes = results.iter().map(|(r, ..)| r.modes.len()).max().unwrap_or(0);
            for k in 0..max_modes {
                by_mode_headers.push(format!("mode {} pJ/vector", k + 1));
            }
            let mut by_mode = Table { headers: by_mode_headers, ..Default::default() };
            for (r, ..) in &results {
                for (g, name) in r.groups.iter().enumerate() {
                    let (c, ff, area) = r.cells[g];
                    if c == 0 {
                        continue;
                    }
                    parts.push(vec![r.package.clone(), name.clone(), if r.frontend[g] { "yes" } else { "no" }.into(), c.to_string(), ff.to_string(), format!("{area:.0}")]);
                    let mut row = vec![r.package.clone(), name.clone()];
                    for k in 0..max_modes {
                        row.push(r.modes.get(k).map(|m| format!("{:.2}", m.run.energy.group(g) / m.run.vectors.max(1) as f64)).unwrap_or_default());
                    }
                    by_mode.push(row);
                }
            }
            if f == Format::Csv {
                print!("{}", modes.csv());
            } else {
                let what = match &a.trace {
                    Some(d) => format!("the scene trace {} (at most {} vectors per mode)", d.display(), a.vectors),
                    None => format!("{} {} vectors per mode, seed {}", a.vectors, match a.activity { ActivityArg::Random => "random", ActivityArg::Zero => "zero (theta = phi = 0)" }, a.seed),
                };
                println!(
                    "Gate-level energy per vector ({} on {}, {what}; zero-delay Icarus runs of the package's testbench that PASSed; no clock tree, no wire loads: compare ratios)\n",
                    results.first().map(|r| r.0.liberty.as_str()).unwrap_or(""),
                    liberty.display(),
                );
                print!("{}", modes.md());
                println!("\nCategories ({}) are pJ per result. Paper ratios: Table 3 (TSMC 0.25 um, Power Compiler; it leaves out the ROM access) for the CORDIC, the Table 4 fit (bilinear / trilinear computation = 3.91 / 8.22) for the texture unit; \"at DVS\" scales the bilinear mode by (1.6 / 2.5)^2, the paper's supply change (the runs are at the library's nominal supply).\n", CATEGORIES.join(", "));
                if !red.rows.is_empty() {
                    print!("{}\n", red.md());
                }
                print!("{}", parts.md());
                println!("\nEnergy per part and mode (modes in the order of the first table):\n");
                print!("{}", by_mode.md());
                for (r, s, _) in &results {
                    println!("\n{}: mapped in {:.0} s, simulated in {:.0} s, {s:.0} s in all", r.package, r.map_seconds, r.modes.iter().map(|m| m.run.sim_seconds).sum::<f64>());
                }
            }
        }
    }
    if let Some(path) = &a.plot {
        let mut series = Vec::new();
        for (r, ..) in &results {
            let full = r.full().map(|m| m.per_vector().1).unwrap_or(1.0);
            series.push(Series { label: format!("{} (no front end/ROM)", r.package), points: r.modes.iter().filter_map(|m| m.iters.map(|i| (i as f64, m.per_vector().1 / full))).collect(), markers_only: false });
        }
        series.retain(|s| !s.points.is_empty());
        if results.iter().any(|(r, _, papers)| *papers && r.unit != "pixel") {
            series.push(Series { label: "paper Table 3".into(), points: PAPER_TABLE_3.iter().map(|(i, e)| (*i as f64, e / PAPER_TABLE_3[0].1)).collect(), markers_only: true });
        }
        draw(path, &[Panel { title: "CORDIC energy per vector against iterations".into(), x_label: "iterations".into(), y_label: "energy / energy at full iterations".into(), series, log_y: false }])?;
        eprintln!("agr: wrote {}", path.display());
    }
    Ok(ExitCode::SUCCESS)
}
