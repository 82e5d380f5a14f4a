//! `agr report unit-energy --out FILE`: measure the unit energies the adaptive renderer's
//! energy model uses (the work is [`crate::measure::unit_energy::measure_units`]), write them as JSON,
//! and print what was measured.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Result;
use clap::Args;

use crate::cli::table::Table;
use crate::measure::unit_energy::{measure_units, Settings};

#[derive(Args, Debug)]
pub struct ReportUnitEnergy {
    /// The file to write (the committed one is generator/data/unit_energy.json).
    #[arg(long)]
    pub out: PathBuf,
    /// Random vectors per CORDIC mode.
    #[arg(long, default_value_t = 200)]
    pub vectors: u64,
    /// Texture beats per mode.
    #[arg(long, default_value_t = 100)]
    pub beats: u64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The texture the beats sample (default: astronaut.png of agr's data folder).
    #[arg(long)]
    pub texture: Option<PathBuf>,
    /// Liberty file (default: the OSU 0.18 um cells, or $AGR_LIBERTY).
    #[arg(long)]
    pub liberty: Option<PathBuf>,
    /// Work folder (the unit packages, mapped netlists, simulations).
    #[arg(long, default_value = "build/unit-energy")]
    pub build: PathBuf,
}

pub fn report(a: &ReportUnitEnergy) -> Result<ExitCode> {
    let liberty = crate::cli::report::power::liberty(&a.liberty)?;
    let texture = match &a.texture {
        Some(t) => t.clone(),
        None => crate::cli::texture::data_file(crate::cli::verify::DEFAULT_VECTOR_TEXTURE, Some("texture"))?,
    };
    let mut command = format!("agr report unit-energy --vectors {} --beats {} --seed {}", a.vectors, a.beats, a.seed);
    if a.texture.is_some() {
        command.push_str(&format!(" --texture {}", texture.display()));
    }
    let tty = std::io::stderr().is_terminal();
    let t0 = Instant::now();
    let progress = crate::cli::report::power::stage_progress(t0);
    let settings = Settings { liberty: &liberty, texture: &texture, vectors: a.vectors, beats: a.beats, seed: a.seed, build: &a.build, command };
    let (u, _) = measure_units(&settings, &progress)?;
    if tty {
        eprintln!();
    }
    testbench::files::write_atomic(&a.out, (serde_json::to_string_pretty(&u)? + "\n").as_bytes())?;
    let mut t = Table::new(&["unit", "mode", "pJ", "adder units", "ratio to full quality"]);
    for c in &u.cordic {
        let full = c.per_vector_pj.last().map(|m| m.1).unwrap_or(f64::NAN);
        for (i, e) in &c.per_vector_pj {
            t.push(vec![c.package.clone(), format!("{i} iterations, per vector"), format!("{e:.1}"), format!("{:.1}", e / u.adder_pj), format!("{:.3}", e / full)]);
        }
    }
    let dvs = golden::hvp::EnergyModel::default().dvs_factor;
    for x in &u.textures {
        t.push(vec![x.package.clone(), "trilinear, per pixel".into(), format!("{:.1}", x.trilinear_pj), format!("{:.1}", x.trilinear_pj / u.adder_pj), "1.000".into()]);
        t.push(vec![
            x.package.clone(),
            format!("bilinear, per pixel (x {dvs:.4} at DVS)"),
            format!("{:.1}", x.bilinear_pj),
            format!("{:.1}", x.bilinear_pj / u.adder_pj),
            format!("{:.3} ({:.3} at DVS)", x.bilinear_pj / x.trilinear_pj, dvs * x.bilinear_pj / x.trilinear_pj),
        ]);
    }
    // With `--out -` the file is standard output: the table goes to standard error.
    let piped = a.out.as_os_str() == "-";
    let say = |s: &str| if piped { eprint!("{s}") } else { print!("{s}") };
    say(&format!("Unit energies on {} ({} vectors per CORDIC mode, {} beats per texture mode, seed {}); one adder unit = {:.3} pJ (the {} vector at full iterations / (N x {} additions))\n\n", u.liberty, u.vectors, u.beats, u.seed, u.adder_pj, u.cordic[0].package, u.additions_per_iteration));
    say(&t.md());
    eprintln!("agr: wrote {} in {:.0} s", a.out.display(), t0.elapsed().as_secs_f64());
    Ok(ExitCode::SUCCESS)
}
