//! Golden vectors per second per core: the batch API (lane kernel) and the per-vector API, on
//! the `accurate` preset (W = 16, resolved tree adder) and the `paper` preset (redundant
//! carry-save adder): both batch through a lane kernel.

use golden::cordic::AnglePorts;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use golden::cordic::{Cordic, CordicInput, Preset};

fn inputs(core: &Cordic, n: usize) -> Vec<CordicInput> {
    let a = core.config().angle_bits;
    let pm = core.phi_max_raw();
    let mut s = 0x2545_f491_4f6c_dd1du64;
    (0..n)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            CordicInput {
                theta: golden::fixed::wrap(s as i64, a),
                phi: ((s >> 32) as i64).rem_euclid(2 * pm + 1) - pm,
                iters: core.config().iterations,
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let n = 1 << 16;
    let mut g = c.benchmark_group("cordic");
    g.throughput(Throughput::Elements(n as u64));
    for p in [Preset::Accurate, Preset::Paper] {
        let core = Cordic::preset(p);
        let v = inputs(&core, n);
        let mut out = Vec::with_capacity(n);
        g.bench_with_input(BenchmarkId::new("batch", p.name()), &v, |b, v| b.iter(|| core.emulate_batch(v, &mut out)));
        g.bench_with_input(BenchmarkId::new("per-vector", p.name()), &v, |b, v| {
            b.iter(|| v.iter().map(|i| core.emulate(i.theta, i.phi, i.iters)[0]).sum::<i64>())
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
