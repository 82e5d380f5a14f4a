//! Golden vectors of a 2D-CORDIC cascade: its hard cases, then seeded random inputs (or every
//! input with `exhaustive`), each with the golden model's expected output; no iters field.

use golden::cordic::AnglePorts;
use super::{Layout, VectorFile};
use anyhow::Result;
use golden::cascade::Cascade;
use rand::{Rng, SeedableRng};

/// The field layout of a cascade's vectors.
pub fn layout(core: &Cascade) -> Layout {
    let c = core.config();
    let (a, w) = (c.angle_bits, c.width);
    Layout { fields: vec![("theta".into(), a), ("phi".into(), a), ("x".into(), w), ("y".into(), w), ("z".into(), w)] }
}

/// Which fields are signed.
pub const SIGNED: [bool; 5] = [true; 5];

/// Number of inputs of an exhaustive sweep: every azimuth, every legal elevation.
pub fn exhaustive_count(core: &Cascade) -> u64 {
    (1u64 << core.config().angle_bits) * (2 * core.phi_max_raw() as u64 + 1)
}

/// Shard `(k, m)` (every m-th from the k-th, 1-based, counting the hard cases) of the hard
/// cases then `count` random inputs, or the exhaustive sweep, as (theta, phi).
pub fn inputs(core: &Cascade, count: u64, seed: u64, exhaustive: bool, shard: Option<(u64, u64)>) -> Result<Vec<(i64, i64)>> {
    let (hard, more, fill) = source(core, count, seed, exhaustive);
    super::sharded(hard, more, exhaustive, shard, fill)
}

/// The hard cases, how many inputs follow them, and what produces those.
fn source(core: &Cascade, count: u64, seed: u64, exhaustive: bool) -> (Vec<(i64, i64)>, u64, impl FnOnce(&mut dyn FnMut((i64, i64)))) {
    let hard: Vec<(i64, i64)> = core.hard_cases().into_iter().map(|(_, t, p)| (t, p)).collect();
    let more = if exhaustive { exhaustive_count(core) } else { count };
    let half = 1i64 << (core.config().angle_bits - 1);
    let pm = core.phi_max_raw();
    let fill = move |keep: &mut dyn FnMut((i64, i64))| {
        if exhaustive {
            for theta in -half..half {
                for phi in -pm..=pm {
                    keep((theta, phi));
                }
            }
        } else {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            for _ in 0..count {
                let theta = rng.random_range(-half..half);
                let phi = rng.random_range(-pm..=pm);
                keep((theta, phi));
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
pub fn for_each_input(core: &Cascade, count: u64, seed: u64, exhaustive: bool, shard: Option<(u64, u64)>, sink: &mut dyn FnMut((i64, i64))) {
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
        super::sharded_each(hard, shard, fill, &mut |(t, p)| {
            if failed.is_ok() {
                failed = put(&row(t, p, &core.emulate(t, p)));
            }
        });
        failed
    })?;
    Ok(n)
}

/// The vector file of given inputs, expected outputs from the golden model.
pub fn file(core: &Cascade, inputs: &[(i64, i64)], seed: u64) -> VectorFile {
    let vectors = inputs
        .iter()
        .map(|&(t, p)| row(t, p, &core.emulate(t, p)).to_vec())
        .collect();
    VectorFile { core: "cascade".into(), config_hash: core.config().hash(), seed, layout: layout(core), vectors }
}

/// [`file`]'s binary form, packed straight from the inputs and outputs.
pub fn bin(core: &Cascade, inputs: &[(i64, i64)]) -> Vec<u8> {
    let l = layout(core);
    let mut out = Vec::with_capacity((inputs.len() + 1) * l.word_bytes());
    super::count_word(&l, inputs.len(), &mut out);
    for &(t, p) in inputs {
        l.pack_bytes(&row(t, p, &core.emulate(t, p)), &mut out);
    }
    out
}

/// One vector's fields in [`layout`]'s order: the angles, then the expected output.
fn row(theta: i64, phi: i64, o: &[i64; 3]) -> [i64; 5] {
    [theta, phi, o[0], o[1], o[2]]
}
