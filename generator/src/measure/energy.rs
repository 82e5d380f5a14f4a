//! Gate-level energy of generated packages per quality mode: the workloads (golden-vector
//! files, one per mode), the measurement through [`testbench::power`], and the ratios beside
//! the paper's Table 3. `agr report power` prints what this computes; tests call it directly.

use golden::cordic::AnglePorts;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use golden::cordic::{Cordic, CordicConfig, CordicInput};
use rand::{Rng, SeedableRng};
use serde::Serialize;
use testbench::package::Package;
use testbench::power::{self, energy, Energy, Library, Netlist, PowerRun, PowerSpec};
use testbench::vectors::cordic as vec_cordic;

/// The paper's Table 3 (TSMC 0.25 um, Synopsys Power Compiler): energy of the CORDIC per
/// iterations, uJ over its test set.
pub const PAPER_TABLE_3: [(u32, f64); 3] = [(10, 2.24), (8, 1.21), (6, 0.5)];

/// What a workload's vectors are.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Activity {
    /// Seeded uniformly random angles.
    Random,
    /// theta = phi = 0 on every vector: the least switching a stream can have.
    Zero,
}

/// One workload: a vector file in one mode.
#[derive(Clone, Debug, Serialize)]
pub struct Workload {
    pub label: String,
    /// The runtime iterations (CORDIC), when the workload has one mode.
    pub iters: Option<u32>,
    pub path: PathBuf,
    /// Results (vectors, pixels) of the whole file: a texture unit's bilinear beat gives two.
    pub outputs: u64,
    /// The texture unit's bilinear (DVS) mode.
    pub dvs: bool,
    /// The golden model's MAC counters over the workload (texture units).
    pub macs: Option<(u64, u64)>,
}

/// The `config` of a package's params.json as the core's config type.
fn package_config<T: serde::de::DeserializeOwned>(pkg: &Package) -> Result<T> {
    serde_json::from_value(pkg.params.config.clone()).with_context(|| format!("{}/params.json: `config`", pkg.dir.display()))
}

/// The golden core of a CORDIC package, from its params.json.
pub fn package_core(pkg: &Package) -> Result<Cordic> {
    Ok(Cordic::new(package_config::<CordicConfig>(pkg)?)?)
}

/// One vector file per runtime mode of a CORDIC package: `count` vectors, all in that mode.
pub fn cordic_workloads(pkg: &Package, count: u64, seed: u64, activity: Activity, dir: &Path) -> Result<Vec<Workload>> {
    if pkg.core != "cordic" {
        bail!("{}: the power workloads are defined for CORDIC packages (this one is `{}`)", pkg.dir.display(), pkg.core);
    }
    if count == 0 {
        bail!("invalid parameter `vectors`: 0");
    }
    let core = package_core(pkg)?;
    let c = core.config();
    let half = 1i64 << (c.angle_bits - 1);
    let pm = core.phi_max_raw();
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let mut out = Vec::new();
    for &m in &c.modes {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let inputs: Vec<CordicInput> = (0..count)
            .map(|_| match activity {
                Activity::Random => CordicInput { theta: rng.random_range(-half..half), phi: rng.random_range(-pm..=pm), iters: m },
                Activity::Zero => CordicInput { theta: 0, phi: 0, iters: m },
            })
            .collect();
        let path = dir.join(format!("{}-{}-iters{m}-{count}-{seed}.hex", pkg.name, match activity { Activity::Random => "random", Activity::Zero => "zero" }));
        vec_cordic::file(&core, &inputs, seed).write(&path)?;
        out.push(Workload { label: format!("{m} iterations"), iters: Some(m), path, outputs: count, dvs: false, macs: None });
    }
    Ok(out)
}

/// The golden core of a 2D-CORDIC cascade package, from its params.json.
pub fn package_cascade(pkg: &Package) -> Result<golden::cascade::Cascade> {
    Ok(golden::cascade::Cascade::new(package_config(pkg)?)?)
}

/// One vector file per runtime mode of a cascade package (the one mode N when it has no
/// iters input): `count` vectors, all in that mode.
pub fn cascade_workloads(pkg: &Package, count: u64, seed: u64, activity: Activity, dir: &Path) -> Result<Vec<Workload>> {
    if count == 0 {
        bail!("invalid parameter `vectors`: 0");
    }
    let core = package_cascade(pkg)?;
    let c = core.config();
    let half = 1i64 << (c.angle_bits - 1);
    let pm = core.phi_max_raw();
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let mut out = Vec::new();
    for m in core.modes() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let inputs: Vec<testbench::vectors::cascade::Input> = (0..count)
            .map(|_| match activity {
                Activity::Random => (rng.random_range(-half..half), rng.random_range(-pm..=pm), m),
                Activity::Zero => (0, 0, m),
            })
            .collect();
        let act = match activity { Activity::Random => "random", Activity::Zero => "zero" };
        // A cascade without modes keeps the file name it always had.
        let path = if core.has_iters() { dir.join(format!("{}-{act}-iters{m}-{count}-{seed}.hex", pkg.name)) } else { dir.join(format!("{}-{act}-{count}-{seed}.hex", pkg.name)) };
        testbench::vectors::cascade::file(&core, &inputs, seed).write(&path)?;
        out.push(Workload { label: format!("{m} + {m} iterations"), iters: core.has_iters().then_some(m), path, outputs: count, dvs: false, macs: None });
    }
    Ok(out)
}

/// The golden filter unit of a texture package, from its params.json.
pub fn package_filter(pkg: &Package) -> Result<golden::texture::FilterUnit> {
    Ok(golden::texture::FilterUnit::new(package_config(pkg)?)?)
}

/// Two vector files of a texture package: `count` trilinear beats (one pixel each) and
/// `count` bilinear beats (two pixels each, the DVS mode), from `texture` on the perspective
/// plane; with the golden model's MAC counters (total, performed) of each.
pub fn texture_workloads(pkg: &Package, texture: &Path, count: u64, seed: u64, dir: &Path) -> Result<Vec<Workload>> {
    use testbench::vectors::texture as vt;
    if count == 0 {
        bail!("invalid parameter `vectors`: 0");
    }
    let unit = package_filter(pkg)?;
    let tex = golden::texture::Texture::load(texture).with_context(|| format!("texture {}", texture.display()))?;
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let stem = texture.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_default();
    let mut out = Vec::new();
    for (bilinear, label) in [(false, "trilinear"), (true, "bilinear (DVS mode)")] {
        let beats = vt::beats_in_mode(&unit, &tex, count, seed, bilinear)?;
        let mut ctr = golden::texture::FilterCounters::default();
        for b in &beats {
            b.emulate(&unit, &mut ctr);
        }
        let path = dir.join(format!("{}-{stem}-{}-{count}-{seed}.hex", pkg.name, if bilinear { "bilinear" } else { "trilinear" }));
        vt::file(&unit, &beats, seed).write(&path)?;
        let outputs = beats.iter().map(|b| b.pixels() as u64).sum();
        out.push(Workload { label: label.into(), iters: None, path, outputs, dvs: bilinear, macs: Some((ctr.macs_total, ctr.macs_performed)) });
    }
    Ok(out)
}

/// The energy of one package over its workloads.
#[derive(Clone, Debug, Serialize)]
pub struct PackagePower {
    pub package: String,
    pub liberty: String,
    pub clock_gating: String,
    pub unit: String,
    pub groups: Vec<String>,
    pub frontend: Vec<bool>,
    /// Cells, sequential cells and area (library units) per group.
    pub cells: Vec<(u64, u64, f64)>,
    pub modes: Vec<ModePower>,
    pub map_seconds: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct ModePower {
    pub label: String,
    pub iters: Option<u32>,
    pub run: PowerRun,
    /// Results of the run (the texture unit's bilinear beats give two pixels).
    pub outputs: u64,
    /// The texture unit's bilinear (DVS) mode.
    pub dvs: bool,
    /// MACs of the golden model over the run: total, performed.
    pub macs: Option<(u64, u64)>,
}

impl ModePower {
    /// Results (vectors, pixels) of the run.
    pub fn outputs(&self) -> f64 {
        self.outputs.max(1) as f64
    }
    /// Energy per result, pJ: everything, and without the front-end groups.
    pub fn per_vector(&self) -> (f64, f64) {
        let n = self.outputs();
        (self.run.energy.total() / n, self.run.energy.without_frontend() / n)
    }
}

impl PackagePower {
    /// The mode with the most iterations (the reference of the ratios).
    pub fn full(&self) -> Option<&ModePower> {
        self.modes.iter().max_by_key(|m| m.iters.unwrap_or(0))
    }
}

/// Map the package, build its gate-level simulation, measure every workload.
pub fn measure(pkg: &Package, liberty: &Path, work: &Path, workloads: &[Workload], progress: &dyn Fn(&str)) -> Result<PackagePower> {
    let lib = Library::read(liberty)?;
    let spec = PowerSpec::of(pkg)?;
    progress(&format!("{}: mapping onto {} (Yosys)", pkg.name, lib.name));
    let mapped = power::map(pkg, liberty, &lib, work)?;
    let nl = Netlist::read(&mapped.netlist_json, &pkg.top, &lib, &spec.groups)?;
    let model = energy::Model::new(&nl, &lib, 0.1)?;
    let vvp = power::build_gate_sim(pkg, &mapped)?;
    let mut modes = Vec::new();
    for (k, w) in workloads.iter().enumerate() {
        progress(&format!("{}: gate-level run {}/{}: {}", pkg.name, k + 1, workloads.len(), w.label));
        let run = power::measure(&mapped, &vvp, &model, &nl, &w.path, &format!("run{k}"))?;
        anyhow::ensure!(run.vectors > 0, "{}: the gate-level run checked no vector", w.path.display());
        modes.push(ModePower { label: w.label.clone(), iters: w.iters, run, outputs: w.outputs, dvs: w.dvs, macs: w.macs });
    }
    Ok(PackagePower {
        package: pkg.name.clone(),
        liberty: lib.name.clone(),
        clock_gating: pkg.params.core_str("clock_gating").unwrap_or("none").to_string(),
        unit: spec.unit,
        groups: model.groups.iter().map(|g| g.0.clone()).collect(),
        frontend: model.groups.iter().map(|g| g.1).collect(),
        cells: model.cells.clone(),
        modes,
        map_seconds: mapped.seconds,
    })
}

/// The breakdown of one run per result: [clock, flop internal, comb internal, net switching,
/// leakage], pJ.
pub fn categories_per_vector(m: &ModePower) -> [f64; 5] {
    let e: &Energy = &m.run.energy;
    let n = m.outputs();
    let mut out = [0.0; 5];
    for (k, o) in out.iter_mut().enumerate() {
        *o = e.category(k) / n;
    }
    out
}
