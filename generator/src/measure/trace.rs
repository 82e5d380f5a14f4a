//! Workloads from real scenes: what a rendered frame sends to the hardware units, written as
//! golden-vector files the packages' testbenches read (`agr render SCENE --trace DIR`), and
//! read back as power workloads (`agr report power --trace DIR`).
//!
//! A trace folder holds one vector file per unit configuration and mode, and `trace.json`,
//! the manifest: per file the core (`cordic`, `texture`), the configuration (and its hash, which
//! a package must match to be measured on it), the mode (the CORDIC's iterations; the texture
//! unit's filter), the vectors and results it holds, and the objects that sent them.
//!
//! CORDIC files hold one vector per span step (the angles the vector interpolator computed,
//! at the iterations the object ran); texture files one beat per trilinear pixel, or per two
//! consecutive pixels of one object in the bilinear (DVS) mode ([`golden::texture::Beat::stream`]).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use golden::cordic::{Cordic, CordicInput};
use golden::renderer::RenderedFrame;
use golden::scene::Scene;
use golden::texture::{Beat, Filter, FilterUnit};
use serde::{Deserialize, Serialize};
use testbench::package::Package;
use testbench::vectors::{cordic as vc, texture as vt, VectorFile};

use crate::measure::energy::Workload;

/// One file of a trace.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TraceEntry {
    /// `cordic` or `texture`.
    pub core: String,
    pub config_hash: String,
    /// The configuration itself (what `agr generate` needs to build a matching package).
    pub config: serde_json::Value,
    /// `N iterations`, `trilinear` or `bilinear`.
    pub mode: String,
    /// The CORDIC's iterations.
    pub iters: Option<u32>,
    /// The file, relative to the folder.
    pub file: String,
    /// Lines of the file, and the results (vectors, pixels) they give.
    pub vectors: u64,
    pub results: u64,
    pub objects: Vec<String>,
}

/// `trace.json`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    pub scene: String,
    /// Frames a..b.
    pub frames: (u32, u32),
    pub adaptive: bool,
    pub entries: Vec<TraceEntry>,
}

/// The manifest's name in a trace folder.
pub const MANIFEST: &str = "trace.json";

enum Bucket {
    Cordic(Cordic, Vec<CordicInput>),
    Texture(FilterUnit, Vec<Beat>),
}

/// A unit's mode in a trace: the CORDIC's iterations, or the texture unit's filter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Mode {
    Iters(u32),
    Filter(&'static str),
}

/// Collects the traces of rendered frames.
#[derive(Default)]
pub struct Recorder {
    /// (core, config hash, mode) -> the unit, its work, the objects.
    buckets: BTreeMap<(&'static str, String, Mode), (Bucket, Vec<String>)>,
}

impl Recorder {
    /// The bucket of `key` (made by `new` the first time), with `object` among its senders.
    fn bucket(&mut self, key: (&'static str, String, Mode), object: &str, new: impl FnOnce() -> Bucket) -> &mut Bucket {
        let e = self.buckets.entry(key).or_insert_with(|| (new(), Vec::new()));
        if !e.1.iter().any(|n| n == object) {
            e.1.push(object.to_string());
        }
        &mut e.0
    }

    /// Add one frame rendered with tracing. `scene` holds the objects' units (for the
    /// adaptive renderer the scene as loaded: the controller changes modes, not units); the
    /// modes are the frame's (the iterations each CORDIC input carries, the filter each
    /// object ran).
    pub fn add(&mut self, scene: &Scene, frame: &RenderedFrame) -> Result<()> {
        anyhow::ensure!(frame.traces.len() == scene.objects.len(), "the frame was rendered without tracing");
        for ((o, rep), tr) in scene.objects.iter().zip(&frame.objects).zip(&frame.traces) {
            if !tr.cordic.is_empty() {
                let (interp, _) = o.cordic.as_ref().context("a CORDIC trace from an object without a CORDIC")?;
                let core = interp.cordic();
                let hash = core.config().hash();
                for run in tr.cordic.chunk_by(|a, b| a.iters == b.iters) {
                    if let Bucket::Cordic(_, v) = self.bucket(("cordic", hash.clone(), Mode::Iters(run[0].iters)), &o.name, || Bucket::Cordic(core.clone(), Vec::new())) {
                        v.extend_from_slice(run);
                    }
                }
            }
            if !tr.texture.is_empty() {
                let (_, sampler) = o.material.texture.as_ref().context("a texture trace from an object without a texture")?;
                let filter = rep.filter.unwrap_or(sampler.filter);
                let key = ("texture", sampler.unit.config().hash(), Mode::Filter(filter.name()));
                if let Bucket::Texture(_, v) = self.bucket(key, &o.name, || Bucket::Texture(sampler.unit.clone(), Vec::new())) {
                    v.extend(Beat::stream(&tr.texture, filter));
                }
            }
        }
        Ok(())
    }

    /// Write the vector files and the manifest into `dir` (created if missing; files of the
    /// same names are replaced, nothing else is touched). Returns the manifest.
    pub fn write(&self, dir: &Path, scene: &str, frames: (u32, u32), adaptive: bool) -> Result<Manifest> {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        let mut entries = Vec::new();
        for ((core, hash, mode), (bucket, objects)) in &self.buckets {
            let (label, iters) = match *mode {
                Mode::Iters(i) => (format!("{i} iterations"), Some(i)),
                Mode::Filter(f) => (f.to_string(), None),
            };
            let (file, vf, results, config) = match bucket {
                Bucket::Cordic(c, inputs) => (format!("cordic-{hash}-iters{}.hex", inputs[0].iters), vc::file(c, inputs, 0), inputs.len() as u64, serde_json::to_value(c.config())?),
                Bucket::Texture(u, beats) => {
                    let px = beats.iter().map(|b| b.pixels() as u64).sum();
                    (format!("texture-{hash}-{label}.hex"), vt::file(u, beats, 0), px, serde_json::to_value(u.config())?)
                }
            };
            vf.write(&dir.join(&file))?;
            entries.push(TraceEntry { core: core.to_string(), config_hash: hash.clone(), config, mode: label, iters, file, vectors: vf.vectors.len() as u64, results, objects: objects.clone() });
        }
        let m = Manifest { scene: scene.to_string(), frames, adaptive, entries };
        testbench::files::write_atomic(&dir.join(MANIFEST), (serde_json::to_string_pretty(&m)? + "\n").as_bytes())?;
        Ok(m)
    }
}

/// Read a trace folder's manifest.
pub fn read_manifest(dir: &Path) -> Result<Manifest> {
    let p = dir.join(MANIFEST);
    let text = std::fs::read_to_string(&p).with_context(|| format!("reading {} (a folder written by `agr render --trace`)", p.display()))?;
    serde_json::from_str(&text).map_err(|e| anyhow::anyhow!("{}:{}:{}: {e}", p.display(), e.line(), e.column()))
}

/// Consecutive vectors kept together when a trace is cut down to a budget: the units'
/// switching depends on what follows what.
pub const RUN: usize = 50;

/// Which lines of `n` to keep for a budget of `max`: all, or runs of [`RUN`] consecutive lines
/// at evenly spaced starts.
pub fn keep(n: usize, max: usize) -> Vec<std::ops::Range<usize>> {
    if n <= max {
        return vec![0..n];
    }
    let run = RUN.min(max);
    let runs = max / run;
    (0..runs)
        .map(|k| {
            let start = if runs == 1 { 0 } else { k * (n - run) / (runs - 1) };
            start..start + run
        })
        .collect()
}

/// One workload per mode of `pkg`'s configuration in the trace folder `dir`, each cut to at
/// most `max` vectors ([`keep`]) and written into `work`.
pub fn workloads(pkg: &Package, dir: &Path, max: u64, work: &Path) -> Result<Vec<Workload>> {
    anyhow::ensure!(max > 0, "invalid parameter `vectors`: 0");
    let m = read_manifest(dir)?;
    // The texture unit decodes its lines back into beats (pixels and MAC counts).
    let (hash, cordic, unit): (String, Option<Cordic>, Option<FilterUnit>) = match pkg.core.as_str() {
        "cordic" => {
            let core = crate::measure::energy::package_core(pkg)?;
            (core.config().datapath_hash(), Some(core), None)
        }
        "texture" => {
            let u = crate::measure::energy::package_filter(pkg)?;
            (u.config().hash(), None, Some(u))
        }
        other => bail!("{}: the power workloads are defined for CORDIC and texture packages (this one is `{other}`)", pkg.dir.display()),
    };
    // A scene's CORDIC inputs come from the interpolator, whose CORDIC has no range handling
    // (the DDA keeps phi within +-pi/2): they are inputs of the package's core whatever its
    // --phi-range, so a CORDIC trace matches on the datapath's hash and its vectors are
    // evaluated again by the package's core.
    let same = |e: &TraceEntry| -> bool {
        match &cordic {
            Some(_) => serde_json::from_value::<golden::cordic::CordicConfig>(e.config.clone()).is_ok_and(|c| c.datapath_hash() == hash),
            None => e.config_hash == hash,
        }
    };
    let mine: Vec<&TraceEntry> = m.entries.iter().filter(|e| e.core == pkg.core && same(e)).collect();
    if mine.is_empty() {
        let have: Vec<String> = m.entries.iter().map(|e| format!("{} {} ({})", e.core, e.config_hash, e.mode)).collect();
        bail!("{}: no trace of package {} ({} configuration {hash}); it holds: {}", dir.display(), pkg.name, pkg.core, if have.is_empty() { "nothing".into() } else { have.join(", ") });
    }
    std::fs::create_dir_all(work).with_context(|| format!("creating {}", work.display()))?;
    let mut out = Vec::new();
    for e in mine {
        let path: PathBuf = dir.join(&e.file);
        let vf = match &cordic {
            Some(core) => {
                // The trace's own layout, then the inputs through the package's core.
                let traced = Cordic::new(serde_json::from_value(e.config.clone())?)?;
                let vf = VectorFile::read(&path, &vc::signed(&traced))?;
                if vf.config_hash != e.config_hash || vf.core != pkg.core {
                    bail!("{}: holds {} configuration {}, the manifest says {} {}", path.display(), vf.core, vf.config_hash, pkg.core, e.config_hash);
                }
                let inputs: Vec<CordicInput> = vf.vectors.iter().map(|v| CordicInput { theta: v[0], phi: v[1], iters: v[2] as u32 }).collect();
                vc::file(core, &inputs, vf.seed)
            }
            None => {
                let vf = VectorFile::read(&path, &vt::SIGNED)?;
                if vf.config_hash != hash || vf.core != pkg.core {
                    bail!("{}: holds {} configuration {}, the manifest says {} {hash}", path.display(), vf.core, vf.config_hash, pkg.core);
                }
                vf
            }
        };
        let ranges = keep(vf.vectors.len(), max as usize);
        let vectors: Vec<Vec<i64>> = ranges.iter().flat_map(|r| vf.vectors[r.clone()].iter().cloned()).collect();
        let kept = vectors.len() as u64;
        let sub = VectorFile { vectors, ..vf.clone() };
        let label = if kept < vf.vectors.len() as u64 {
            format!("{} (trace: {kept} of {} in runs of {})", e.mode, vf.vectors.len(), RUN.min(max as usize))
        } else {
            format!("{} (trace: {kept})", e.mode)
        };
        let (outputs, macs, dvs) = if let Some(unit) = &unit {
            let mut ctr = golden::texture::FilterCounters::default();
            let mut px = 0;
            for (k, row) in sub.vectors.iter().enumerate() {
                let b = vt::beat_of_row(unit, row).with_context(|| format!("{}: vector {} is not a beat of this unit", path.display(), k + 1))?;
                px += b.pixels() as u64;
                b.emulate(unit, &mut ctr);
            }
            (px, Some((ctr.macs_total, ctr.macs_performed)), e.mode == Filter::Bilinear.name())
        } else {
            (kept, None, false)
        };
        let p = work.join(format!("{}-{}", pkg.name, e.file));
        sub.write(&p)?;
        out.push(Workload { label, iters: e.iters, path: p, outputs, dvs, macs });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_trace_is_cut_into_evenly_spread_runs() {
        assert_eq!(keep(10, 20), vec![0..10]);
        let r = keep(1000, 200);
        assert_eq!(r.len(), 4);
        assert_eq!(r[0], 0..50);
        assert_eq!(r[3], 950..1000, "the last run ends at the end");
        assert!(r.windows(2).all(|w| w[0].end <= w[1].start));
        assert_eq!(keep(1000, 30), vec![0..30]);
    }
}
