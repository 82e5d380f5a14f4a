//! One 640 x 480 frame of the Phong teapot with per-pixel normals from the bit-accurate CORDIC
//! vector interpolator (accurate and paper presets), and the f64-normal reference frame.
//! `cargo bench -p golden --bench render`.

use criterion::{criterion_group, criterion_main, Criterion};
use golden::renderer::{render_frame, RenderOptions};
use golden::scene::Scene;

fn teapot(preset: &str, iters: u32) -> Scene {
    let text = format!(
        "[camera]\nposition = [0, 4, 9]\nlook_at = [0, 1.2, 0]\nfov = 40\nviewport = [640, 480]\n\n[[light]]\nkind = \"directional\"\ndirection = [0.4, 0.7, 0.6]\n\n[[object]]\nname = \"teapot\"\nmesh = \"teapot.obj\"\nnormals = \"cordic\"\ncordic = {{ preset = \"{preset}\", iters = {iters} }}\n[object.material]\ncolor = [0.85, 0.55, 0.25]\nks = 0.5\nshininess = 30\n"
    );
    Scene::parse(&text, &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/bench.toml")).expect("the bench scene is valid")
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("teapot_640x480");
    g.sample_size(20);
    let acc = teapot("accurate", 18);
    g.bench_function("phong_cordic_accurate", |b| b.iter(|| render_frame(&acc, 0, &RenderOptions::default())));
    let paper = teapot("paper", 10);
    g.bench_function("phong_cordic_paper_10", |b| b.iter(|| render_frame(&paper, 0, &RenderOptions::default())));
    g.bench_function("phong_f64_reference", |b| b.iter(|| render_frame(&acc, 0, &RenderOptions { reference: true, ..Default::default() })));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
