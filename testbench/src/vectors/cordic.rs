//! Golden vectors of a CORDIC core: the hard cases, then seeded random vectors (or every
//! input with `exhaustive`), each with the golden model's expected output. `shard = (k, m)`
//! keeps every m-th vector starting at the k-th (1-based), for spreading a sweep over machines.

use golden::cordic::AnglePorts;
use super::{Layout, VectorFile};
use anyhow::Result;
use golden::cordic::{cases, Cordic, CordicInput};
use rand::{Rng, SeedableRng};

pub use super::MAX_VECTORS;

/// The field layout of a core's vectors.
pub fn layout(core: &Cordic) -> Layout {
    let c = core.config();
    let (a, i, w) = (c.angle_bits, core.iters_bits(), c.width);
    let mut fields = vec![("theta".into(), a), ("phi".into(), a), ("iters".into(), i)];
    fields.extend(super::err_field(core));
    fields.extend([("x".into(), w), ("y".into(), w), ("z".into(), w)]);
    Layout { fields }
}

/// Which fields are signed, in [`layout`]'s order (iters and err are not).
pub fn signed(core: &Cordic) -> Vec<bool> {
    layout(core).fields.iter().map(|(name, _)| name != "iters" && name != "err").collect()
}

/// Number of inputs of an exhaustive sweep: every azimuth, every elevation of the sweep
/// (every port word with range handling, the legal ones otherwise), every iters in R..=N
/// (`u64::MAX` when more than a u64 holds).
pub fn exhaustive_count(core: &Cordic) -> u64 {
    let c = core.config();
    // Saturated: the widest angles at several counts are more than a u64 holds, and every
    // vector-count limit refuses u64::MAX.
    let phis = super::phi_sweep(core).count() as u64;
    (1u64 << c.angle_bits).saturating_mul(phis).saturating_mul((c.iterations - c.rom_iterations + 1) as u64)
}

/// The inputs: hard cases then `count` random ones, or the exhaustive sweep.
pub fn inputs(core: &Cordic, count: u64, seed: u64, exhaustive: bool) -> Result<Vec<CordicInput>> {
    sharded_inputs(core, count, seed, exhaustive, None)
}

/// Shard `shard = (k, m)` of [`inputs`] (every m-th vector from the k-th, counting the hard
/// cases), built without holding the others: the same vectors as `shard(inputs(..))`, in
/// memory for the shard only. More than [`MAX_VECTORS`] in the shard is an error naming
/// `count` or `exhaustive`.
pub fn sharded_inputs(core: &Cordic, count: u64, seed: u64, exhaustive: bool, shard: Option<(u64, u64)>) -> Result<Vec<CordicInput>> {
    let (hard, more, fill) = source(core, count, seed, exhaustive);
    super::sharded(hard, more, exhaustive, shard, fill)
}

/// How many vectors [`sharded_inputs`] gives; more than [`MAX_VECTORS`] is an error naming
/// `count` or `exhaustive`.
pub fn count(core: &Cordic, count: u64, exhaustive: bool, shard: Option<(u64, u64)>) -> Result<u64> {
    let (hard, more, _) = source(core, count, 0, exhaustive);
    super::file_size(hard.len() as u64, more, exhaustive, shard)
}

/// The inputs of [`sharded_inputs`] one at a time to `sink`, none held.
pub fn for_each_input(core: &Cordic, count: u64, seed: u64, exhaustive: bool, shard: Option<(u64, u64)>, sink: &mut dyn FnMut(CordicInput)) {
    let (hard, _, fill) = source(core, count, seed, exhaustive);
    super::sharded_each(hard, shard, fill, sink);
}

/// The hard cases, how many inputs follow them, and what produces those.
fn source(core: &Cordic, count: u64, seed: u64, exhaustive: bool) -> (Vec<CordicInput>, u64, impl FnOnce(&mut dyn FnMut(CordicInput)) + '_) {
    let c = core.config();
    let hard: Vec<CordicInput> = cases::hard_cases(core).into_iter().map(|h| h.input).collect();
    let more = if exhaustive { exhaustive_count(core) } else { count };
    let half = 1i64 << (c.angle_bits - 1);
    let fill = move |keep: &mut dyn FnMut(CordicInput)| {
        if exhaustive {
            for iters in c.rom_iterations..=c.iterations {
                for theta in -half..half {
                    for phi in super::phi_sweep(core) {
                        keep(CordicInput { theta, phi, iters });
                    }
                }
            }
        } else {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            for _ in 0..count {
                let theta = rng.random_range(-half..half);
                let phi = super::random_phi(core, &mut rng);
                let iters = rng.random_range(c.rom_iterations..=c.iterations);
                keep(CordicInput { theta, phi, iters });
            }
        }
    };
    (hard, more, fill)
}

/// Write the vector file of [`sharded_inputs`] to `path` as [`file`] would, streamed: the
/// inputs are produced, evaluated and written a batch at a time, so memory stays bounded
/// whatever the count (at most [`MAX_VECTORS`] per file). Returns how many vectors it holds.
pub fn write_streamed(core: &Cordic, count: u64, seed: u64, exhaustive: bool, shard: Option<(u64, u64)>, path: &std::path::Path) -> Result<u64> {
    let n = self::count(core, count, exhaustive, shard)?;
    let head = super::Header { core: "cordic".into(), config_hash: core.config().hash(), seed, layout: layout(core) };
    super::write_text_streamed(path, &head, n, |put| {
        let mut batch = Vec::with_capacity(super::BATCH);
        let mut out = Vec::new();
        let mut failed = Ok(());
        let mut flush = |batch: &mut Vec<CordicInput>, put: &mut dyn FnMut(&[i64]) -> Result<()>| {
            core.emulate_batch(batch, &mut out);
            for (i, o) in batch.iter().zip(&out) {
                if failed.is_ok() {
                    failed = put(&row(core, i, o));
                }
            }
            batch.clear();
        };
        for_each_input(core, count, seed, exhaustive, shard, &mut |x| {
            batch.push(x);
            if batch.len() == super::BATCH {
                flush(&mut batch, put);
            }
        });
        flush(&mut batch, put);
        failed
    })?;
    Ok(n)
}

/// Keep shard k of m (1-based).
pub fn shard<T>(v: Vec<T>, shard: Option<(u64, u64)>) -> Vec<T> {
    match shard {
        None => v,
        Some((k, m)) => v.into_iter().enumerate().filter(|(i, _)| *i as u64 % m == k - 1).map(|(_, x)| x).collect(),
    }
}

/// The vector file of given inputs, expected outputs from the golden model.
pub fn file(core: &Cordic, inputs: &[CordicInput], seed: u64) -> VectorFile {
    let mut out = Vec::new();
    core.emulate_batch(inputs, &mut out);
    let vectors = inputs
        .iter()
        .zip(&out)
        .map(|(i, o)| row(core, i, o))
        .collect();
    VectorFile { core: "cordic".into(), config_hash: core.config().hash(), seed, layout: layout(core), vectors }
}

/// [`file`]'s binary form ([`VectorFile::render_bin`]), packed straight from the inputs
/// and the batch outputs (no per-vector rows: the exhaustive sweeps are tens of millions).
pub fn bin(core: &Cordic, inputs: &[CordicInput]) -> Vec<u8> {
    let l = layout(core);
    let mut out = Vec::with_capacity((inputs.len() + 1) * l.word_bytes());
    super::count_word(&l, inputs.len(), &mut out);
    let mut res = Vec::new();
    for part in inputs.chunks(1 << 16) {
        core.emulate_batch(part, &mut res);
        for (i, o) in part.iter().zip(&res) {
            l.pack_bytes(&row(core, i, o), &mut out);
        }
    }
    out
}

/// One vector's fields in [`layout`]'s order: the input, the range flag (for a core with range
/// handling), then the expected output.
fn row(core: &Cordic, i: &CordicInput, o: &[i64; 3]) -> Vec<i64> {
    let mut v = vec![i.theta, i.phi, i.iters as i64];
    if core.phi_range().has_err() {
        v.push(core.range_input(i.theta, i.phi).2 as i64);
    }
    v.extend(o);
    v
}
