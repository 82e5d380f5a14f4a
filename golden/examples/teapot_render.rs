//! Render the teapot through the f64 reference normals and the CORDIC interpolator at the
//! paper preset, print the PSNR, and write both PNGs: `cargo run -p golden --example teapot_render -- OUT_DIR`.
use golden::cordic::{CordicConfig, Preset};
use golden::interp::{Interp, InterpConfig};
use golden::mesh::Mesh;
use golden::render::{render_phong, save_png, teapot_view, NormalSource, Shading};

fn main() {
    let out = std::path::PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "build".into()));
    std::fs::create_dir_all(&out).unwrap();
    let mesh = Mesh::load_obj(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/data/teapot.obj"))).unwrap();
    let normals: Vec<_> = mesh.vertex_normals().into_iter().map(|n| n.unwrap_or(glam::DVec3::Z)).collect();
    let (model, cam) = teapot_view(&mesh, 640, 480);
    let sh = Shading::default();
    let (reference, _) = render_phong(&mesh, &normals, model, &cam, &sh, &NormalSource::Linear);
    let interp = Interp::new(InterpConfig::for_cordic(CordicConfig::preset(Preset::Paper), 12)).unwrap();
    for iters in [6, 8, 10] {
        let t = std::time::Instant::now();
        let (f, c) = render_phong(&mesh, &normals, model, &cam, &sh, &NormalSource::Cordic { interp: Box::new(interp.clone()), iters });
        println!("iters {iters}: PSNR {:.2} dB, {} CORDIC vectors, {:.0} ms", f.psnr(&reference), c.cordic_vectors, t.elapsed().as_secs_f64() * 1e3);
        save_png(&f, &out.join(format!("teapot_cordic_{iters}.png"))).unwrap();
    }
    save_png(&reference, &out.join("teapot_reference.png")).unwrap();
}
