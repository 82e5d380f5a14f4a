//! The measured unit energies of the adaptive renderer's energy model: measuring them (the
//! packages of [`crate::rtl::presets::unit_energy_packages`] through the gate-level power flow of
//! [`crate::measure::energy`]) and loading them (a file, or the committed `generator/data/unit_energy.json`
//! built into agr).

use std::path::Path;
use std::sync::Arc;

use anyhow::{Context, Result};
use golden::energy_table::{CordicEnergy, TextureEnergy, UnitEnergies};
use testbench::package::Package;

use crate::rtl::interface::Emitter;
use crate::rtl::package::{package_with_testbench, write_package};
use crate::measure::energy::{cordic_workloads, measure, texture_workloads, Activity, PackagePower};

/// The committed measurements (`agr report unit-energy --out generator/data/unit_energy.json`).
pub const COMMITTED: &str = include_str!("../../data/unit_energy.json");
/// Where they live in the source tree, for messages.
pub const COMMITTED_PATH: &str = "generator/data/unit_energy.json";

/// The measurements in `path`, or the committed ones.
pub fn load(path: Option<&Path>) -> Result<(Arc<UnitEnergies>, String)> {
    match path {
        Some(p) => {
            let text = std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
            let u = UnitEnergies::parse(&text, &p.display().to_string()).map_err(anyhow::Error::msg)?;
            Ok((Arc::new(u), p.display().to_string()))
        }
        None => {
            let u = UnitEnergies::parse(COMMITTED, COMMITTED_PATH).map_err(anyhow::Error::msg)?;
            Ok((Arc::new(u), format!("{COMMITTED_PATH} (built in)")))
        }
    }
}

/// What to measure with.
pub struct Settings<'a> {
    pub liberty: &'a Path,
    pub texture: &'a Path,
    pub vectors: u64,
    pub beats: u64,
    pub seed: u64,
    pub build: &'a Path,
    pub command: String,
}

fn package(e: &dyn Emitter, dir: &Path) -> Result<Package> {
    write_package(dir, &package_with_testbench(e)?)?;
    Package::open(dir)
}

/// Generate the unit packages into `build/packages`, measure each, and collect the figures.
/// Also returns every package's full power result (for the printed table).
pub fn measure_units(s: &Settings, progress: &dyn Fn(&str)) -> Result<(UnitEnergies, Vec<PackagePower>)> {
    anyhow::ensure!(s.vectors > 0, "invalid parameter `vectors`: 0");
    anyhow::ensure!(s.beats > 0, "invalid parameter `beats`: 0");
    let (cordic, textures) = crate::rtl::presets::unit_energy_packages();
    let mut results = Vec::new();
    let pdir = s.build.join("packages");
    let cpkg = package(&cordic, &pdir.join(&cordic.name))?;
    let work = s.build.join(&cpkg.name);
    let wl = cordic_workloads(&cpkg, s.vectors, s.seed, Activity::Random, &work.join("vectors"))?;
    let p = measure(&cpkg, s.liberty, &work, &wl, progress)?;
    let core = crate::measure::energy::package_core(&cpkg)?;
    let mut per: Vec<(u32, f64)> = p.modes.iter().map(|m| (m.iters.expect("CORDIC workloads have iterations"), m.per_vector().0)).collect();
    per.sort_by_key(|m| m.0);
    let anchor = CordicEnergy { package: cpkg.name.clone(), config_hash: core.config().hash(), iterations: core.config().iterations, per_vector_pj: per };
    results.push(p);
    let mut tex = Vec::new();
    for t in &textures {
        let pkg = package(t, &pdir.join(&t.name))?;
        let work = s.build.join(&pkg.name);
        let wl = texture_workloads(&pkg, s.texture, s.beats, s.seed, &work.join("vectors"))?;
        let p = measure(&pkg, s.liberty, &work, &wl, progress)?;
        let frac = |k: usize| p.modes[k].macs.map(|(t, d)| d as f64 / t.max(1) as f64).unwrap_or(1.0);
        tex.push(TextureEnergy {
            package: pkg.name.clone(),
            config_hash: t.unit.config().hash(),
            trilinear_pj: p.modes[0].per_vector().0,
            bilinear_pj: p.modes[1].per_vector().0,
            macs_performed_fraction: (frac(0), frac(1)),
        });
        results.push(p);
    }
    let additions = golden::hvp::EnergyModel::default().cordic_additions_per_iteration;
    let u = UnitEnergies {
        command: s.command.clone(),
        liberty: results[0].liberty.clone(),
        vectors: s.vectors,
        beats: s.beats,
        seed: s.seed,
        texture: s.texture.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default(),
        additions_per_iteration: additions,
        adder_pj: UnitEnergies::anchor(&anchor, additions),
        cordic: vec![anchor],
        textures: tex,
    };
    u.check().map_err(|e| anyhow::anyhow!("the measured unit energies do not hold together: {e}"))?;
    Ok((u, results))
}
