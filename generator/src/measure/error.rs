//! The measured error of a core against the f64 reference, from the golden models alone (no
//! tool runs, nothing generated): every input when the input space is small, else the hard
//! cases and seeded samples. `agr cordic error`, `agr report accuracy`, `agr report compare`
//! and each package's datasheet measure with these.

use golden::cordic::AnglePorts;
use golden::cordic::reference::ErrorStats;
use golden::cordic::{Cordic, CordicInput};
use rayon::prelude::*;

/// Largest input space (per mode) measured exhaustively.
pub const EXHAUSTIVE_MAX: u64 = 1 << 24;

/// The error of `core` at `iters` against the f64 reference: over every input when the space
/// has at most [`EXHAUSTIVE_MAX`] pairs (then `true`), else over `samples` seeded inputs after
/// the hard cases.
pub fn measure(core: &Cordic, iters: u32, samples: u64, seed: u64) -> (ErrorStats, bool) {
    let c = core.config();
    let pm = core.phi_max_raw();
    let half = 1i64 << (c.angle_bits - 1);
    let exhaustive = angle_pairs(c.angle_bits) <= EXHAUSTIVE_MAX;
    // Rows of azimuths (or chunks of the sampled inputs) through the batch kernels on every
    // core; each row's statistics merged in row order, so the figures do not depend on the
    // number of threads.
    let rows: Vec<ErrorStats> = if exhaustive {
        (-half..half).into_par_iter().map(|theta| batch_stats(core, (-pm..=pm).map(|phi| CordicInput { theta, phi, iters }).collect())).collect()
    } else {
        let inputs = testbench::vectors::cordic::inputs(core, samples, seed, false).unwrap_or_default();
        inputs.par_chunks(4096).map(|chunk| batch_stats(core, chunk.iter().map(|v| CordicInput { iters, ..*v }).collect())).collect()
    };
    let mut st = ErrorStats::default();
    for r in &rows {
        st.merge(r);
    }
    (st, exhaustive)
}

/// The error statistics of `inputs`, run through [`Cordic::emulate_batch`].
fn batch_stats(core: &Cordic, inputs: Vec<CordicInput>) -> ErrorStats {
    let mut out = Vec::with_capacity(inputs.len());
    core.emulate_batch(&inputs, &mut out);
    let mut st = ErrorStats::default();
    for (v, o) in inputs.iter().zip(out) {
        st.add_result(core, v.theta, v.phi, o);
    }
    st
}

/// Legal (theta, phi) pairs of A-bit binary angles: every azimuth, every elevation in
/// [-pi/2, pi/2].
pub fn angle_pairs(angle_bits: u32) -> u64 {
    (1u64 << angle_bits) * ((1u64 << (angle_bits - 1)) + 1)
}

/// The largest error (ulps) of a 2D-CORDIC cascade in one mode (`iters` per core) against the
/// f64 reference, chosen as
/// [`measure`] chooses its inputs: every input when there are at most [`EXHAUSTIVE_MAX`]
/// pairs (then `true`), else its hard cases and `samples` seeded inputs.
pub fn measure_cascade(core: &golden::cascade::Cascade, iters: u32, samples: u64, seed: u64) -> (f64, bool) {
    let exhaustive = angle_pairs(core.config().angle_bits) <= EXHAUSTIVE_MAX;
    let mut worst = 0.0f64;
    if exhaustive {
        let half = 1i64 << (core.config().angle_bits - 1);
        let pm = core.phi_max_raw();
        // A row of elevations per azimuth, on every core; the maximum does not depend on the order.
        worst = (-half..half).into_par_iter().map(|t| (-pm..=pm).map(|p| core.error_ulps_at(t, p, iters)).fold(0.0, f64::max)).reduce(|| 0.0, f64::max);
    } else {
        // The angles of the cascade's vectors (hard cases, then the seeded ones), each at the
        // mode measured whatever iters the vector carries.
        testbench::vectors::cascade::for_each_input(core, samples, seed, false, None, &mut |(t, p, _)| worst = worst.max(core.error_ulps_at(t, p, iters)));
    }
    (worst, exhaustive)
}

