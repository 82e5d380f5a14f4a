//! `agr hvp calibrate SCENE --out RULES.toml`: measure the perception controller's control
//! maps on rendered frames ([`golden::calibrate`]) and write them as the rules the controller
//! loads (`agr render --adaptive --rules RULES.toml`, `agr report savings --rules`), with a
//! table, optionally a plot of each map and every measurement as JSON. And `--rules FILE`,
//! which loads such a file into a scene.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Args;
use golden::calibrate::{calibrate, cell_count, Calibration, Grid, Target};
use golden::scene::Scene;

use super::plot::{draw_maps, MapPanel};
use super::table::{given, progress, Format, Table};

/// The first line of a rules file agr writes.
const HEADER: &str = "# Rules of agr's perception controller, written by `agr hvp calibrate`";

#[derive(Args, Debug)]
pub struct Calibrate {
    /// The scene (TOML): its objects, camera, light, motion blur and energy model.
    pub scene: PathBuf,
    /// The rules file to write (TOML; `-` is standard output).
    #[arg(long, value_name = "RULES.toml")]
    pub out: PathBuf,
    /// Target: PSNR against the full-quality reference over the object's region, dB.
    #[arg(long, value_name = "DB")]
    pub min_psnr: Option<f64>,
    /// Target: SSIM against the full-quality reference over the object's region.
    #[arg(long, value_name = "S")]
    pub min_ssim: Option<f64>,
    /// Target: the visible PSNR (the error weighted by the controller's CSF at the object's
    /// speed; golden::render::visible) over the object's region, dB.
    #[arg(long, value_name = "DB")]
    pub min_visible_psnr: Option<f64>,
    /// The map's distances, world units (default: Table 1's 5, 10, 20, 40, 80).
    #[arg(long, value_delimiter = ',', value_name = "LIST")]
    pub distances: Option<Vec<f64>>,
    /// The map's screen speeds, pixels per frame (default: 0, 2.5, 5, 10, 20, 40).
    #[arg(long, value_delimiter = ',', value_name = "LIST")]
    pub speeds: Option<Vec<f64>>,
    /// Also draw each map (.png or .svg).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Also write every cell's measurements (each candidate's PSNR, SSIM and energy) as a
    /// JSON file (the same document `--format json` prints).
    #[arg(long, alias = "json", value_name = "FILE")]
    pub measurements: Option<PathBuf>,
    /// Standard output as md (the maps as tables, to read), csv (one row per cell and
    /// candidate mode) or json (every cell's measurements).
    #[arg(long, value_enum, default_value = "md")]
    pub format: Format,
    #[command(flatten)]
    pub energy: super::args::EnergyArgs,
}

/// A cell as the table prints it: mode and energy against the full-quality frame.
fn cell_text(c: &golden::calibrate::Cell) -> String {
    let m = c.mode();
    let pct = m.energy_pct().map(|p| format!(" ({p:.0}%)")).unwrap_or_default();
    format!("{}{pct}{}", m.mode, if c.met() { "" } else { " NOT MET" })
}

/// Every cell's every candidate as one table.
fn cells_csv(cal: &Calibration) -> String {
    let mut t = Table::new(&["objects", "distance", "speed_px", "mode", "picked", "psnr_db", "ssim", "visible_psnr_db", "energy", "energy_reference", "meets"]);
    for g in &cal.groups {
        for row in &g.cells {
            for c in row {
                for (k, m) in c.candidates.iter().enumerate() {
                    t.push(vec![
                        g.objects.join(" "),
                        c.distance.to_string(),
                        c.speed_px.to_string(),
                        m.mode.to_string(),
                        (k == c.chosen).to_string(),
                        m.psnr_db.to_string(),
                        m.ssim.to_string(),
                        m.visible_psnr_db.to_string(),
                        m.energy.to_string(),
                        m.energy_reference.to_string(),
                        m.meets.to_string(),
                    ]);
                }
            }
        }
    }
    t.csv()
}

fn tables(cal: &Calibration) -> String {
    let mut out = String::new();
    for g in &cal.groups {
        let mut headers = vec!["distance \\ speed (px/frame)".to_string()];
        headers.extend(cal.grid.speeds.iter().map(|s| given(*s)));
        let h: Vec<&str> = headers.iter().map(|s| s.as_str()).collect();
        let mut t = Table::new(&h);
        for (d, row) in cal.grid.distances.iter().zip(&g.cells) {
            let mut r = vec![given(*d)];
            r.extend(row.iter().map(cell_text));
            t.push(r);
        }
        out.push_str(&format!("\nObjects {} (mode picked, its energy as % of full quality):\n\n{}", g.objects.join(", "), t.md()));
    }
    out
}

fn plot(path: &Path, cal: &Calibration) -> Result<()> {
    let mut legend: Vec<String> = Vec::new();
    let panels: Vec<MapPanel> = cal
        .groups
        .iter()
        .map(|g| {
            // Columns by distance, rows by speed (Fig. 9's axes).
            let cells = (0..cal.grid.speeds.len())
                .map(|s| {
                    (0..cal.grid.distances.len())
                        .map(|d| {
                            let c = &g.cells[d][s];
                            let name = c.mode().mode.to_string();
                            let k = legend.iter().position(|l| *l == name).unwrap_or_else(|| {
                                legend.push(name.clone());
                                legend.len() - 1
                            });
                            let m = c.mode();
                            let pct = m.energy_pct().map(|p| format!("{p:.0}%")).unwrap_or_else(|| "-".into());
                            (pct, k)
                        })
                        .collect()
                })
                .collect();
            MapPanel {
                title: format!("{} ({})", g.objects.join(", "), cal.target),
                x_label: "distance (world units)".into(),
                y_label: "screen speed (pixels / frame)".into(),
                columns: cal.grid.distances.iter().map(|d| given(*d)).collect(),
                rows: cal.grid.speeds.iter().map(|s| given(*s)).collect(),
                cells,
                legend: Vec::new(),
            }
        })
        .collect();
    let panels: Vec<MapPanel> = panels.into_iter().map(|p| MapPanel { legend: legend.clone(), ..p }).collect();
    draw_maps(path, &panels)
}

pub fn run(a: &Calibrate) -> Result<ExitCode> {
    let target = Target { min_psnr_db: a.min_psnr, min_ssim: a.min_ssim, min_visible_psnr_db: a.min_visible_psnr };
    target.validate().map_err(anyhow::Error::msg)?;
    let paper = Grid::paper();
    let grid = Grid { distances: a.distances.clone().unwrap_or(paper.distances), speeds: a.speeds.clone().unwrap_or(paper.speeds) };
    grid.validate().map_err(anyhow::Error::msg)?;
    let mut scene = Scene::load(&a.scene)?;
    anyhow::ensure!(!scene.objects.is_empty(), "invalid parameter `scene`: {} has no objects to calibrate", a.scene.display());
    let loaded = a.energy.apply(&mut scene)?;
    super::args::check_memory(&scene, &a.scene, false, false, None)?;
    let mut inputs: Vec<(&str, &Path)> = vec![("scene", &a.scene)];
    if let Some(u) = &a.energy.unit_energy {
        inputs.push(("unit-energy", u));
    }
    for (flag, out) in [("out", Some(&a.out)), ("plot", a.plot.as_ref()), ("measurements", a.measurements.as_ref())] {
        if let Some(o) = out {
            testbench::files::refuse_input_as_output(flag, o, &inputs)?;
        }
    }
    // `-` is standard output: then the tables and notes go to standard error.
    let dash = |p: &Path| p.as_os_str() == "-";
    let stdout_users = [dash(&a.out), a.measurements.as_deref().is_some_and(dash), a.format != Format::Md];
    anyhow::ensure!(
        stdout_users.iter().filter(|u| **u).count() <= 1,
        "invalid parameters `out`, `measurements` and `format`: only one of them can use standard output (`-`, or a --format other than md)"
    );
    let piped = stdout_users.iter().any(|u| *u);
    let say = |s: &str| if piped { eprint!("{s}") } else { print!("{s}") };
    let bar = progress(cell_count(&scene, &grid) as u64, "calibration cells");
    let cal = calibrate(&scene, &grid, &target, &|| bar.inc(1));
    bar.finish_and_clear();
    say(&format!("Calibration of {} for {target} (each object alone, centred, moving across the view; error over its screen region):\n", a.scene.display()));
    say(&format!("Energy model: {}\n", loaded.as_deref().unwrap_or("operation counts only (--energy-model ops)")));
    say(&tables(&cal));
    let document = || -> Result<String> { Ok(serde_json::to_string_pretty(&serde_json::json!({"scene": a.scene.display().to_string(), "calibration": cal}))?) };
    match a.format {
        Format::Json => println!("{}", document()?),
        Format::Csv => print!("{}", cells_csv(&cal)),
        Format::Md => {}
    }
    if let Some(j) = &a.measurements {
        testbench::files::write_atomic(j, document()?.as_bytes())?;
        say(&format!("\nwrote {}\n", j.display()));
    }
    if let Some(p) = &a.plot {
        plot(p, &cal)?;
        say(&format!("wrote {}\n", p.display()));
    }
    let unmet = cal.unmet();
    if !unmet.is_empty() {
        let (g, r, c) = unmet[0];
        let cell = &cal.groups[g].cells[r][c];
        let best = cell.candidates.iter().max_by(|a, b| a.psnr_db.total_cmp(&b.psnr_db)).unwrap();
        anyhow::bail!(
            "no mode meets {target} in {} cell(s) (first: {} at distance {}, {} px/frame: the best, {}, gives PSNR {:.2} dB, SSIM {:.4}, visible PSNR {:.2} dB); no rules written",
            unmet.len(),
            cal.groups[g].objects.join(", "),
            given(cell.distance),
            given(cell.speed_px),
            best.mode,
            best.psnr_db,
            best.ssim,
            best.visible_psnr_db
        );
    }
    let rules = cal.rules(&scene.rules);
    let body = toml::to_string(&rules).context("writing the rules as TOML")?;
    let text = format!(
        "{HEADER} (agr {}).\n# scene: {}; target: {target}\n# distances {:?} world units, speeds {:?} pixels per frame; energy model: {}\n# Use: agr render SCENE --adaptive --rules THIS_FILE (or agr report savings SCENE --rules THIS_FILE).\n\n{body}",
        env!("CARGO_PKG_VERSION"),
        a.scene.display(),
        grid.distances,
        grid.speeds,
        if loaded.is_some() { "measured unit energies" } else { "operation counts" }
    );
    testbench::files::write_atomic(&a.out, text.as_bytes())?;
    say(&format!("wrote {} ({} map(s))\n", if dash(&a.out) { "the rules to standard output".into() } else { a.out.display().to_string() }, cal.groups.len()));
    Ok(ExitCode::SUCCESS)
}
