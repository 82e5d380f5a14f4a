//! Golden vectors of a 2D-CORDIC cascade: its hard cases, then seeded random inputs (or every
//! input with `exhaustive`), each with the golden model's expected output. A cascade with
//! runtime modes has an iters field (random inputs take iters uniformly in 1..=N, the
//! exhaustive sweep every count); one without has none and runs N.

use golden::cordic::AnglePorts;
use super::{Layout, VectorFile};
use anyhow::Result;
use golden::cascade::Cascade;
use rand::{Rng, SeedableRng};

/// One input vector: the raw angles and the iterations each core runs (N for a cascade
/// without an iters input).
pub type Input = (i64, i64, u32);

/// The field layout of a cascade's vectors.
pub fn layout(core: &Cascade) -> Layout {
    let c = core.config();
    let (a, w) = (c.angle_bits, c.width);
    let mut fields = vec![("theta".into(), a), ("phi".into(), a)];
    if core.has_iters() {
        fields.push(("iters".into(), core.iters_bits()));
    }
    fields.extend(super::err_field(core));
    fields.extend([("x".into(), w), ("y".into(), w), ("z".into(), w)]);
    Layout { fields }
}

/// Which fields are signed, in [`layout`]'s order.
pub fn signed(core: &Cascade) -> Vec<bool> {
    layout(core).fields.iter().map(|(name, _)| name != "iters" && name != "err").collect()
}

/// Number of inputs of an exhaustive sweep: every azimuth, every legal elevation (at every
/// count 1..=N for a cascade with an iters input); `u64::MAX` when that is more than a u64
/// holds (the widest angles), which every vector-count limit refuses.
pub fn exhaustive_count(core: &Cascade) -> u64 {
    let counts = if core.has_iters() { core.config().iterations as u64 } else { 1 };
    let phis = super::phi_sweep(core).count() as u64;
    (1u64 << core.config().angle_bits).saturating_mul(phis).saturating_mul(counts)
}

/// Shard `(k, m)` (every m-th from the k-th, 1-based, counting the hard cases) of the hard
/// cases then `count` random inputs, or the exhaustive sweep.
pub fn inputs(core: &Cascade, count: u64, seed: u64, exhaustive: bool, shard: Option<(u64, u64)>) -> Result<Vec<Input>> {
    let (hard, more, fill) = source(core, count, seed, exhaustive);
    super::sharded(hard, more, exhaustive, shard, fill)
}

/// The hard cases, how many inputs follow them, and what produces those.
fn source(core: &Cascade, count: u64, seed: u64, exhaustive: bool) -> (Vec<Input>, u64, impl FnOnce(&mut dyn FnMut(Input))) {
    let hard: Vec<Input> = core.hard_cases().into_iter().map(|(_, t, p, m)| (t, p, m)).collect();
    let more = if exhaustive { exhaustive_count(core) } else { count };
    let half = 1i64 << (core.config().angle_bits - 1);
    let n = core.config().iterations;
    let phis = super::phi_sweep(core);
    let core = core.clone();
    let counts = if core.has_iters() { 1..=n } else { n..=n };
    let fill = move |keep: &mut dyn FnMut(Input)| {
        if exhaustive {
            for iters in counts {
                for theta in -half..half {
                    for phi in phis.clone() {
                        keep((theta, phi, iters));
                    }
                }
            }
        } else {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            for _ in 0..count {
                let theta = rng.random_range(-half..half);
                let phi = super::random_phi(&core, &mut rng);
                // A cascade without modes draws no count: its vectors stay those it had.
                let iters = if counts.start() == counts.end() { n } else { rng.random_range(counts.clone()) };
                keep((theta, phi, iters));
            }
        }
    };
    (hard, more, fill)
}

/// How many vectors [`inputs`] gives; more than [`super::cordic::MAX_VECTORS`] is an error
/// naming `count` or `exhaustive`.
pub fn count(core: &Cascade, count: u64, exhaustive: bool, shard: Option<(u64, u64)>) -> Result<u64> {
    let (hard, more, _) = source(core, count, 0, exhaustive);
    super::file_size(hard.len() as u64, more, exhaustive, shard)
}

/// The inputs of [`inputs`] one at a time to `sink`, none held.
pub fn for_each_input(core: &Cascade, count: u64, seed: u64, exhaustive: bool, shard: Option<(u64, u64)>, sink: &mut dyn FnMut(Input)) {
    let (hard, _, fill) = source(core, count, seed, exhaustive);
    super::sharded_each(hard, shard, fill, sink);
}

/// Write the vector file of [`inputs`] to `path` as [`file`] would, streamed: memory stays
/// bounded whatever the count. Returns how many vectors it holds.
pub fn write_streamed(core: &Cascade, count: u64, seed: u64, exhaustive: bool, shard: Option<(u64, u64)>, path: &std::path::Path) -> Result<u64> {
    let (hard, more, fill) = source(core, count, seed, exhaustive);
    let n = super::file_size(hard.len() as u64, more, exhaustive, shard)?;
    let head = super::Header { core: "cascade".into(), config_hash: core.config().hash(), seed, layout: layout(core) };
    super::write_text_streamed(path, &head, n, |put| {
        let mut failed = Ok(());
        super::sharded_each(hard, shard, fill, &mut |i| {
            if failed.is_ok() {
                failed = put(&row(core, i));
            }
        });
        failed
    })?;
    Ok(n)
}

/// The vector file of given inputs, expected outputs from the golden model.
pub fn file(core: &Cascade, inputs: &[Input], seed: u64) -> VectorFile {
    let vectors = inputs.iter().map(|&i| row(core, i)).collect();
    VectorFile { core: "cascade".into(), config_hash: core.config().hash(), seed, layout: layout(core), vectors }
}

/// [`file`]'s binary form, packed straight from the inputs and outputs.
pub fn bin(core: &Cascade, inputs: &[Input]) -> Vec<u8> {
    let l = layout(core);
    let mut out = Vec::with_capacity((inputs.len() + 1) * l.word_bytes());
    super::count_word(&l, inputs.len(), &mut out);
    for &i in inputs {
        l.pack_bytes(&row(core, i), &mut out);
    }
    out
}

/// One vector's fields in [`layout`]'s order: the angles (and iters), then the golden model's
/// output.
fn row(core: &Cascade, (theta, phi, iters): Input) -> Vec<i64> {
    let o = core.emulate_at(theta, phi, iters);
    let mut v = vec![theta, phi];
    if core.has_iters() {
        v.push(iters as i64);
    }
    if core.phi_range().has_err() {
        v.push(core.range_input(theta, phi).2 as i64);
    }
    v.extend(o);
    v
}
