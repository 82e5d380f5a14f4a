//! One verification job: which package, which vectors ([`VectorPlan`]), and the options
//! of the run ([`VerifyOptions`]).

use std::path::{Path, PathBuf};

use anyhow::Result;
use testbench::sim::{self, Simulator};
use testbench::vectors::cascade as vec_cascade;
use testbench::vectors::cordic as vec_cordic;
use testbench::vectors::texture as vec_texture;
use testbench::vectors::vinterp as vec_vinterp;

use crate::rtl::cascade::CascadeRtl;
use crate::rtl::cordic::CordicRtl;
use crate::rtl::package::package_with_testbench;
use crate::rtl::texture::TextureRtl;
use crate::rtl::vinterp::VinterpRtl;

/// Which vectors a verification runs.
#[derive(Clone, Copy, Debug)]
pub struct VectorPlan {
    pub count: u64,
    pub exhaustive: bool,
    pub seed: u64,
    pub shard: Option<(u64, u64)>,
}

/// Options of one verification.
#[derive(Clone, Debug)]
pub struct VerifyOptions {
    pub sims: Vec<Simulator>,
    pub build: PathBuf,
    pub lint: bool,
    pub synth: bool,
    pub nostall: bool,
    /// Vectors Icarus checks at most (None: all).
    pub icarus_max: Option<u64>,
}

/// One package to verify, with the vectors it runs.
#[derive(Clone, Debug)]
pub enum Job {
    Cordic(CordicRtl, VectorPlan),
    /// A 2D-CORDIC cascade (the baseline).
    Cascade(CascadeRtl, VectorPlan),
    /// A vector interpolator and the number of random spans after the hard ones.
    Vinterp(VinterpRtl, VectorPlan),
    /// A texture filter, its beats, and the texture they sample.
    Texture(TextureRtl, VectorPlan, PathBuf),
}

impl Job {
    pub fn name(&self) -> &str {
        match self {
            Job::Cordic(r, _) => &r.name,
            Job::Cascade(r, _) => &r.name,
            Job::Vinterp(r, _) => &r.name,
            Job::Texture(r, _, _) => &r.name,
        }
    }

    pub(super) fn files(&self) -> Result<Vec<crate::rtl::emit::GeneratedFile>> {
        match self {
            Job::Cordic(r, _) => package_with_testbench(r),
            Job::Cascade(r, _) => package_with_testbench(r),
            Job::Vinterp(r, _) => package_with_testbench(r),
            Job::Texture(r, _, _) => package_with_testbench(r),
        }
    }

    /// Write the vector files under `root`: every chunk (at most DEPTH vectors each), and the
    /// chunk Icarus runs when it is capped. Returns the vector count.
    pub(super) fn write_vectors(&self, root: &Path, icarus_max: Option<u64>) -> Result<(u64, Vec<PathBuf>, Vec<PathBuf>, u64)> {
        match self {
            Job::Cordic(rtl, plan) => {
                let (core, p) = (&rtl.core, *plan);
                vec_cordic::count(core, p.count, p.exhaustive, p.shard)?;
                let produce = |sink: &mut dyn FnMut(golden::cordic::CordicInput)| {
                    vec_cordic::for_each_input(core, p.count, p.seed, p.exhaustive, p.shard, sink);
                };
                write_chunks(root, produce, sim::DEPTH, icarus_max, |v| vec_cordic::bin(core, v))
            }
            Job::Cascade(rtl, plan) => {
                let (core, p) = (&rtl.core, *plan);
                vec_cascade::count(core, p.count, p.exhaustive, p.shard)?;
                let produce = |sink: &mut dyn FnMut(vec_cascade::Input)| vec_cascade::for_each_input(core, p.count, p.seed, p.exhaustive, p.shard, sink);
                write_chunks(root, produce, sim::DEPTH, icarus_max, |v| vec_cascade::bin(core, v))
            }
            Job::Texture(rtl, plan, tex) => {
                let texture = golden::texture::Texture::load(tex)?;
                let beats = vec_texture::shard(vec_texture::beats(&rtl.unit, &texture, plan.count, plan.seed)?, plan.shard);
                write_chunks(root, |sink| beats.into_iter().for_each(sink), sim::TEXTURE_DEPTH, icarus_max, |v| vec_texture::file(&rtl.unit, v, plan.seed).render_bin())
            }
            Job::Vinterp(rtl, plan) => {
                let mut chunks = Vec::new();
                let spans = vec_vinterp::shard_spans(vec_vinterp::spans(&rtl.interp, plan.count, plan.seed)?, plan.shard);
                // Chunks of whole spans.
                let (mut start, mut lines, mut total) = (0usize, 0u64, 0u64);
                let mut groups = Vec::new();
                for (k, (s, _)) in spans.iter().enumerate() {
                    if lines + s.steps as u64 > sim::DEPTH as u64 {
                        groups.push(start..k);
                        start = k;
                        lines = 0;
                    }
                    lines += s.steps as u64;
                    total += s.steps as u64;
                }
                groups.push(start..spans.len());
                for (k, g) in groups.into_iter().enumerate() {
                    let p = root.join(format!("vectors-{k}.bin"));
                    vec_vinterp::file(&rtl.interp, &spans[g], plan.seed).write_bin(&p)?;
                    chunks.push(p);
                }
                match icarus_max {
                    Some(m) if m < total => {
                        // Whole spans, in order, skipping any that would overflow the cap.
                        let mut n = 0u64;
                        let mut sub = Vec::new();
                        for sp in &spans {
                            if n + sp.0.steps as u64 <= m {
                                n += sp.0.steps as u64;
                                sub.push(*sp);
                            }
                        }
                        let p = root.join("vectors-icarus.bin");
                        let f = vec_vinterp::file(&rtl.interp, &sub, plan.seed);
                        f.write_bin(&p)?;
                        Ok((total, chunks, vec![p], f.vectors.len() as u64))
                    }
                    _ => Ok((total, chunks.clone(), chunks, total)),
                }
            }
        }
    }
}

/// Write one vector per item that `produce` hands out, in binary files of at most `depth`
/// vectors (`vectors-K.bin`, which the testbenches `$fread`), and, when Icarus is capped below
/// their number, the first `icarus_max` in `vectors-icarus.bin`. The items are never all in
/// memory: as many chunks as there are cores are filled, then packed and written at once, and
/// so on. Returns (vectors, the chunks, the files Icarus runs, the vectors Icarus checks).
fn write_chunks<T: Sync + Send + Clone>(
    root: &Path,
    produce: impl FnOnce(&mut dyn FnMut(T)),
    depth: usize,
    icarus_max: Option<u64>,
    bin: impl Fn(&[T]) -> Vec<u8> + Sync,
) -> Result<(u64, Vec<PathBuf>, Vec<PathBuf>, u64)> {
    use rayon::prelude::*;
    let batch = depth * rayon::current_num_threads().max(1);
    let mut pending: Vec<T> = Vec::with_capacity(batch.min(1 << 22));
    let mut first: Vec<T> = Vec::new();
    let (mut total, mut chunks, mut failed) = (0u64, Vec::new(), Ok(()));
    let flush = |pending: &mut Vec<T>, chunks: &mut Vec<PathBuf>| -> Result<()> {
        let base = chunks.len();
        let written: Vec<PathBuf> = pending
            .par_chunks(depth)
            .enumerate()
            .map(|(k, chunk)| {
                let p = root.join(format!("vectors-{}.bin", base + k));
                testbench::files::write_atomic(&p, &bin(chunk)).map(|_| p)
            })
            .collect::<Result<_>>()?;
        chunks.extend(written);
        pending.clear();
        Ok(())
    };
    produce(&mut |x: T| {
        if failed.is_err() {
            return;
        }
        if icarus_max.is_some_and(|m| total < m) {
            first.push(x.clone());
        }
        total += 1;
        pending.push(x);
        if pending.len() == batch {
            failed = flush(&mut pending, &mut chunks);
        }
    });
    failed?;
    if !pending.is_empty() || chunks.is_empty() {
        flush(&mut pending, &mut chunks)?;
    }
    match icarus_max {
        Some(m) if m < total => {
            let p = root.join("vectors-icarus.bin");
            testbench::files::write_atomic(&p, &bin(&first))?;
            Ok((total, chunks, vec![p], m))
        }
        _ => Ok((total, chunks.clone(), chunks, total)),
    }
}
