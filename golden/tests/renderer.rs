//! The golden renderer on cases with known answers: a flat quad's exact colour, a sphere's
//! Lambert shading against the analytic value, no double hits on a tessellated plane,
//! determinism across thread counts, and the CORDIC normals' PSNR at the accurate preset.

use std::path::{Path, PathBuf};

use golden::renderer::{render_frame, RenderOptions};
use golden::scene::Scene;

fn data() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../data")
}

fn scene(text: &str) -> Scene {
    Scene::parse(text, &data().join("test.toml")).unwrap_or_else(|e| panic!("{e}"))
}

const CAM: &str = "[camera]\nposition = [0, 0, 6]\nlook_at = [0, 0, 0]\nfov = 30\nviewport = [160, 120]\n\n[[light]]\nkind = \"directional\"\ndirection = [0, 0, 1]\n";

#[test]
fn a_flat_quad_has_its_exact_colour_and_no_pixel_twice() {
    let s = scene(&format!(
        "{CAM}\n[[object]]\nname = \"quad\"\nshape = \"plane\"\nsegments = 7\nrotation = [90, 0, 0]\nshading = \"flat\"\n[object.material]\ncolor = [0.6, 0.3, 0.9]\nka = 0.2\nkd = 0.5\nks = 0.25\nshininess = 8\n"
    ));
    let r = render_frame(&s, 0, &RenderOptions::default());
    // N = L = V = H = z: I = ka c + kd c + ks.
    let want: Vec<u8> = [0.6f64, 0.3, 0.9].iter().map(|c| ((0.2 * c + 0.5 * c + 0.25f64).min(1.0) * 255.0).round() as u8).collect();
    let lit: Vec<&[u8; 3]> = r.frame.rgb.iter().filter(|p| **p != [0, 0, 0]).collect();
    assert!(lit.len() > 3000);
    assert!(lit.iter().all(|p| p.to_vec() == want), "{:?}", lit.iter().find(|p| p.to_vec() != want));
    let c = &r.objects[0].counters;
    assert_eq!(c.fragments, c.pixels_shaded, "98 triangles, no pixel covered twice");
    assert_eq!(c.pixels_shaded, lit.len() as u64);
    assert_eq!(c.triangles, 98);
}

#[test]
fn a_sphere_is_lambertian_where_the_analytic_normal_says() {
    let s = scene(&format!(
        "{CAM}\n[[object]]\nname = \"ball\"\nshape = \"sphere\"\nsegments = 96\n[object.material]\ncolor = [1, 1, 1]\nka = 0\nkd = 1\nks = 0\n"
    ));
    let r = render_frame(&s, 0, &RenderOptions::default());
    let (w, h) = (160.0, 120.0);
    let tan = (15f64).to_radians().tan();
    let (mut n, mut sum, mut worst) = (0, 0.0, 0.0f64);
    for y in 0..120 {
        for x in 0..160 {
            // The ray through the pixel centre from (0, 0, 6), against the unit sphere.
            let d = glam::DVec3::new((2.0 * (x as f64 + 0.5) / w - 1.0) * tan * w / h, (1.0 - 2.0 * (y as f64 + 0.5) / h) * tan, -1.0).normalize();
            let o = glam::DVec3::new(0.0, 0.0, 6.0);
            let b = o.dot(d);
            let disc = b * b - (o.length_squared() - 1.0);
            if disc < 0.05 {
                continue; // off the ball or at its silhouette
            }
            let p = o + d * (-b - disc.sqrt());
            let want = p.normalize().z.max(0.0) * 255.0;
            let got = r.frame.rgb[y * 160 + x][0] as f64;
            worst = worst.max((got - want).abs());
            sum += (got - want).abs();
            n += 1;
        }
    }
    assert!(n > 2000);
    assert!(sum / n as f64 <= 1.0, "mean {}", sum / n as f64);
    assert!(worst <= 6.0, "worst {worst}");
}

#[test]
fn renders_are_deterministic_across_thread_counts() {
    let s = Scene::load(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/cube_textured_moving.toml"))).unwrap();
    let a = render_frame(&s, 1, &RenderOptions::default());
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let b = pool.install(|| render_frame(&s, 1, &RenderOptions::default()));
    assert_eq!(a.frame, b.frame);
    assert_eq!(a.objects.iter().map(|o| &o.counters).collect::<Vec<_>>(), b.objects.iter().map(|o| &o.counters).collect::<Vec<_>>());
    assert_eq!(a.subframes, 8);
    assert!(a.objects.iter().all(|o| o.counters.texture_samples > 0 && o.counters.subframes == 8));
    let bil = &a.objects[0].counters.filter;
    let tri = &a.objects[1].counters.filter;
    assert!(bil.bilinear_samples > 0 && bil.trilinear_samples == 0);
    assert!(tri.trilinear_samples > 0);
}

/// The stated figure: the accurate CORDIC (16-bit, 18 iterations) renders the teapot at no
/// less than 55 dB PSNR against the f64-normal render of the same scene; the paper preset at
/// 6, 8 and 10 iterations comes closer with every step and never passes the accurate one.
#[test]
fn cordic_normals_approach_the_f64_render() {
    let mk = |preset: &str, iters: u32| {
        scene(&format!(
            "[camera]\nposition = [0, 4, 9]\nlook_at = [0, 1.2, 0]\nfov = 40\nviewport = [320, 240]\n\n[[light]]\nkind = \"directional\"\ndirection = [0.4, 0.7, 0.6]\n\n[[object]]\nname = \"teapot\"\nmesh = \"teapot.obj\"\nnormals = \"cordic\"\ncordic = {{ preset = \"{preset}\", iters = {iters} }}\n[object.material]\ncolor = [0.85, 0.55, 0.25]\nks = 0.5\nshininess = 30\n"
        ))
    };
    let s = mk("accurate", 18);
    let reference = render_frame(&s, 0, &RenderOptions { reference: true, ..Default::default() }).frame;
    let acc = render_frame(&s, 0, &RenderOptions::default());
    assert!(acc.objects[0].counters.cordic_vectors > 10_000);
    let p_acc = acc.frame.psnr(&reference);
    assert!(p_acc >= 55.0, "accurate: {p_acc} dB");
    let psnr = |iters| render_frame(&mk("paper", iters), 0, &RenderOptions::default()).frame.psnr(&reference);
    let (p6, p8, p10) = (psnr(6), psnr(8), psnr(10));
    assert!(p6 < p8 && p8 < p10 && p10 <= p_acc, "{p6} {p8} {p10} {p_acc}");
}

#[test]
fn the_trace_is_what_the_units_were_given() {
    // A CORDIC-normal Phong ball at 4 of 8 iterations and a textured ball filtered
    // bilinearly, beside an untraced Gouraud one.
    let tex = data().join("brick.png");
    let s = scene(&format!(
        "{CAM}\n[[object]]\nname = \"cordic\"\nshape = \"sphere\"\nposition = [-1.2, 0, 0]\nnormals = \"cordic\"\ncordic = {{ width = 6, iters = 4 }}\n[object.material]\nks = 0.5\n\
         [[object]]\nname = \"textured\"\nshape = \"sphere\"\nposition = [1.2, 0, 0]\nshading = \"gouraud\"\n[object.material]\ntexture = \"{}\"\nfilter = \"bilinear\"\n\
         [[object]]\nname = \"plain\"\nshape = \"sphere\"\nposition = [0, 1.2, 0]\nshading = \"gouraud\"\n",
        tex.display()
    ));
    let plain = render_frame(&s, 0, &RenderOptions::default());
    assert!(plain.traces.is_empty(), "no trace unless asked");
    let r = render_frame(&s, 0, &RenderOptions { trace: true, ..Default::default() });
    assert_eq!(r.frame, plain.frame, "tracing changes nothing drawn");
    let (c, t, p) = (&r.traces[0], &r.traces[1], &r.traces[2]);
    // One CORDIC input per span step the interpolator ran, all at the object's iterations.
    assert_eq!(c.cordic.len() as u64, r.objects[0].counters.cordic_vectors);
    assert!(c.cordic.len() > 500 && c.cordic.iter().all(|i| i.iters == 4));
    assert!(c.texture.is_empty() && p.cordic.is_empty() && p.texture.is_empty());
    // One footprint per shaded textured pixel; in pairs in the bilinear mode.
    assert_eq!(t.texture.len() as u64, r.objects[1].counters.texture_samples);
    let beats = golden::texture::Beat::stream(&t.texture, golden::texture::Filter::Bilinear);
    assert_eq!(beats.len(), t.texture.len().div_ceil(2));
    assert_eq!(beats.iter().map(|b| b.pixels()).sum::<usize>(), t.texture.len());
    let tri = golden::texture::Beat::stream(&t.texture, golden::texture::Filter::Trilinear);
    assert_eq!(tri.len(), t.texture.len());
    // The same trace with any thread count (bands are appended in order).
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let r1 = one.install(|| render_frame(&s, 0, &RenderOptions { trace: true, ..Default::default() }));
    assert_eq!(r1.traces, r.traces);
}

/// A 16-bit texture renders at its own depth: the brick texture widened to 16 bits (v 257,
/// exactly the same colours) renders within rounding of the 8-bit one.
#[test]
fn a_16_bit_texture_renders_like_its_8_bit_original() {
    let dir = std::env::temp_dir().join(format!("agr-tex16-scene-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let src = image::open(data().join("brick.png")).unwrap().to_rgb8();
    let wide = image::ImageBuffer::from_fn(src.width(), src.height(), |x, y| image::Rgb(src.get_pixel(x, y).0.map(|v| v as u16 * 257)));
    wide.save(dir.join("brick16.png")).unwrap();
    std::fs::copy(data().join("brick.png"), dir.join("brick8.png")).unwrap();
    let mk = |tex: &str| {
        let text = format!("{CAM}\n[[object]]\nname = \"c\"\nshape = \"cube\"\nrotation = [20, 35, 0]\nshading = \"gouraud\"\n[object.material]\nka = 0.3\nkd = 0.8\ntexture = \"{tex}\"\nfilter = \"trilinear\"\nuv_scale = [4, 4]\n");
        Scene::parse(&text, &dir.join("s.toml")).unwrap_or_else(|e| panic!("{e}"))
    };
    let (s8, s16) = (mk("brick8.png"), mk("brick16.png"));
    let (r8, r16) = (render_frame(&s8, 0, &RenderOptions::default()), render_frame(&s16, 0, &RenderOptions::default()));
    let c16 = s16.objects[0].material.texture.as_ref().unwrap().1.unit.config().clone();
    assert_eq!(c16.texel_bits, 16, "the unit takes the file's 16 bits");
    let p = r16.frame.psnr(&r8.frame);
    assert!(p > 45.0, "PSNR {p} dB");
    std::fs::remove_dir_all(dir).unwrap();
}

/// OpenGL-style Gouraud (`gouraud_specular = "vertex"`) on one triangle against an independent
/// evaluation: each vertex's ambient + diffuse intensity and Blinn specular computed here from
/// the scene's numbers, interpolated with screen-space barycentric weights of the pixel centre
/// (the triangle faces the camera, so screen-linear is barycentric), the material colour
/// applied to the first and the second added. The default (`"none"`) has no specular at all.
#[test]
fn vertex_specular_gouraud_equals_an_independent_per_vertex_evaluation() {
    use glam::DVec3;
    let dir = std::env::temp_dir().join(format!("agr-gl-gouraud-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let pos = [DVec3::new(-1.2, -0.9, 0.0), DVec3::new(1.3, -0.7, 0.0), DVec3::new(0.1, 1.1, 0.0)];
    let nrm = [DVec3::new(-0.5, -0.3, 1.0).normalize(), DVec3::new(0.6, -0.2, 1.0).normalize(), DVec3::new(0.1, 0.7, 1.0).normalize()];
    let mut obj = String::new();
    for p in pos {
        obj += &format!("v {:.17} {:.17} {:.17}\n", p.x, p.y, p.z);
    }
    for n in nrm {
        obj += &format!("vn {:.17} {:.17} {:.17}\n", n.x, n.y, n.z);
    }
    obj += "f 1//1 2//2 3//3\n";
    std::fs::write(dir.join("tri.obj"), obj).unwrap();
    let (color, ka, kd, ks, s) = (DVec3::new(0.6, 0.5, 0.4), 0.1, 0.6, 0.5, 8.0);
    let ld = DVec3::new(0.3, 0.2, 1.0);
    let mk = |spec: &str| {
        let text = format!(
            "[camera]\nposition = [0, 0, 6]\nlook_at = [0, 0, 0]\nfov = 30\nviewport = [160, 120]\n\n[[light]]\nkind = \"directional\"\ndirection = [{}, {}, {}]\n\n[[object]]\nname = \"tri\"\nmesh = \"tri.obj\"\nshading = \"gouraud\"\n{spec}[object.material]\ncolor = [{}, {}, {}]\nka = {ka}\nkd = {kd}\nks = {ks}\nshininess = {s}\n",
            ld.x, ld.y, ld.z, color.x, color.y, color.z
        );
        let scene = Scene::parse(&text, &dir.join("s.toml")).unwrap_or_else(|e| panic!("{e}"));
        render_frame(&scene, 0, &RenderOptions::default())
    };
    let (gl, paper, default) = (mk("gouraud_specular = \"vertex\"\n"), mk("gouraud_specular = \"none\"\n"), mk(""));
    assert_eq!(paper.linear, default.linear, "none is the default");
    // Per vertex, independently: camera space is world shifted by -6 in z; V from the object's
    // centre to the eye is +z; H = (L + V) / |L + V|; ambient intensity 1.
    let l = ld.normalize();
    let h = (l + DVec3::Z).normalize();
    let diffuse: Vec<f64> = nrm.iter().map(|n| ka + kd * n.dot(l).max(0.0)).collect();
    let specular: Vec<f64> = nrm.iter().map(|n| if n.dot(l) > 0.0 { ks * n.dot(h).max(0.0).powf(s) } else { 0.0 }).collect();
    let tan = 15f64.to_radians().tan();
    let screen: Vec<[f64; 2]> = pos.iter().map(|p| [(p.x / 6.0 / (tan * 160.0 / 120.0) + 1.0) * 80.0, (1.0 - p.y / 6.0 / tan) * 60.0]).collect();
    let area = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
    let whole = area(screen[0], screen[1], screen[2]);
    let (mut inside, mut worst_gl, mut worst_paper, mut max_spec) = (0, 0.0f64, 0.0f64, 0.0f64);
    for y in 0..120 {
        for x in 0..160 {
            let q = [x as f64 + 0.5, y as f64 + 0.5];
            let b = [area(q, screen[1], screen[2]) / whole, area(screen[0], q, screen[2]) / whole, area(screen[0], screen[1], q) / whole];
            if b.iter().any(|&w| w < 0.02) {
                continue; // outside, or near an edge where the fill rule decides
            }
            inside += 1;
            let d: f64 = (0..3).map(|k| b[k] * diffuse[k]).sum();
            let sp: f64 = (0..3).map(|k| b[k] * specular[k]).sum();
            let i = y * 160 + x;
            worst_gl = worst_gl.max((gl.linear[i] - (color * d + DVec3::splat(sp))).abs().max_element());
            worst_paper = worst_paper.max((paper.linear[i] - color * d).abs().max_element());
            max_spec = max_spec.max(sp);
        }
    }
    assert!(inside > 1000, "{inside} pixels inside");
    assert!(max_spec > 0.05, "the triangle has a visible highlight ({max_spec})");
    // The DDA's per-pixel additions round; 1e-7 is far below a level (1/255).
    assert!(worst_gl < 1e-7, "vertex specular: worst {worst_gl}");
    assert!(worst_paper < 1e-7, "no specular: worst {worst_paper}");
    let (cg, cp) = (&gl.objects[0].counters, &paper.objects[0].counters);
    assert_eq!(cg.specular_evaluations, 3, "one specular evaluation per vertex and light");
    assert_eq!(cp.specular_evaluations, 0);
    assert!(gl.objects[0].stages.contains(&"specular") && !paper.objects[0].stages.contains(&"specular"));
    // The DDA adds once per attribute per pixel and twice per attribute (and x) per scanline
    // step: 12 attributes without the specular colour, 15 with it.
    assert_eq!(cg.dda.pixels, cp.dda.pixels);
    let lines = (cp.dda.additions - 12 * cp.dda.pixels) / 26;
    assert_eq!(cp.dda.additions, 12 * cp.dda.pixels + 26 * lines);
    assert_eq!(cg.dda.additions, 15 * cg.dda.pixels + 32 * lines, "three more attributes");
    std::fs::remove_dir_all(dir).unwrap();
}

/// A sphere facing the camera, lit from the viewer, so its highlight sits where the normals
/// point at the camera: the view-axis pole of the CORDIC normals' polar angles. With the poles
/// moved to a perpendicular axis (`pole_axis = "x"` or `"y"`) the worst pixel against the f64
/// normals falls well below the view-axis choice's, at the paper preset's 10 iterations.
#[test]
fn moving_the_pole_off_the_view_axis_removes_the_specks_in_the_highlight() {
    let worst = |axis: &str| {
        let s = scene(&format!(
            "[camera]\nposition = [0, 0, 4]\nlook_at = [0, 0, 0]\nfov = 40\nviewport = [240, 180]\n\n[[light]]\nkind = \"directional\"\ndirection = [0.05, 0.08, 1]\n\n[[object]]\nname = \"ball\"\nshape = \"sphere\"\nsegments = 24\nnormals = \"cordic\"\npole_axis = \"{axis}\"\ncordic = {{ preset = \"paper\", iters = 10 }}\n[object.material]\ncolor = [0.8, 0.6, 0.4]\nka = 0.1\nkd = 0.5\nks = 0.6\nshininess = 40\n"
        ));
        let r = render_frame(&s, 0, &RenderOptions::default());
        let f = render_frame(&s, 0, &RenderOptions { reference: true, ..Default::default() });
        let d: Vec<i32> = r.frame.rgb.iter().zip(&f.frame.rgb).map(|(a, b)| (0..3).map(|k| (a[k] as i32 - b[k] as i32).abs()).max().unwrap()).collect();
        (*d.iter().max().unwrap(), d.iter().filter(|&&e| e > 8).count())
    };
    let (view, x, y) = (worst("view"), worst("x"), worst("y"));
    eprintln!("worst pixel, pixels over 8 levels: view {view:?}, x {x:?}, y {y:?}");
    // Measured: view (23, 171), x (12, 31), y (12, 28). The 10-bit normals alone leave about
    // 12 levels in a highlight of power 40; the view-axis pole doubles that.
    assert!(view.0 >= 18 && view.1 >= 100, "the view-axis pole shows in the highlight ({view:?})");
    for (name, e) in [("x", x), ("y", y)] {
        assert!(e.0 <= 14 && 3 * e.0 < 2 * view.0, "{name}: worst {e:?} against the view axis's {view:?}");
        assert!(3 * e.1 < view.1, "{name}: pixels over 8 levels {e:?} against the view axis's {view:?}");
    }
}

/// A mirroring transform (one negative scale) with back-face culling culls the faces turned
/// away, as the unmirrored object does: the same triangles culled, the same pixels drawn, the
/// same image mirrored (the sphere and the light are symmetric in x).
#[test]
fn a_mirrored_object_with_back_face_culling_is_not_drawn_inside_out() {
    let ball = |sx: f64| {
        scene(&format!(
            "{CAM}\n[[object]]\nname = \"ball\"\nshape = \"sphere\"\nsegments = 24\nscale = [{sx}, 1, 1]\ncull_back = true\n[object.material]\ncolor = [1, 1, 1]\nks = 0.4\nshininess = 16\n"
        ))
    };
    let plain = render_frame(&ball(1.0), 0, &RenderOptions::default());
    let mirrored = render_frame(&ball(-1.0), 0, &RenderOptions::default());
    let (p, m) = (&plain.objects[0].counters, &mirrored.objects[0].counters);
    assert!(p.culled > 0);
    assert_eq!((m.culled, m.pixels_shaded), (p.culled, p.pixels_shaded), "mirrored: culled {} pixels {}, plain: culled {} pixels {}", m.culled, m.pixels_shaded, p.culled, p.pixels_shaded);
    // The mirrored image is the plain one flipped left to right, to within a level.
    let (w, h) = (plain.frame.width, plain.frame.height);
    let mut worst = 0i32;
    for y in 0..h {
        for x in 0..w {
            let a = plain.frame.rgb[(y * w + x) as usize];
            let b = mirrored.frame.rgb[(y * w + (w - 1 - x)) as usize];
            worst = worst.max((0..3).map(|k| (a[k] as i32 - b[k] as i32).abs()).max().unwrap());
        }
    }
    assert!(worst <= 2, "the mirrored frame differs from the flipped plain one by {worst} levels");
}

#[test]
fn two_objects_of_one_name_are_refused_naming_the_second() {
    let text = format!("{CAM}\n[[object]]\nname = \"ball\"\nshape = \"sphere\"\n\n[[object]]\nname = \"ball\"\nshape = \"cube\"\n");
    let e = Scene::parse(&text, &data().join("dup.toml")).unwrap_err().to_string();
    assert!(e.contains("object[1].name") && e.contains("object[0]") && e.contains("dup.toml:"), "{e}");
    let line: usize = e.split("dup.toml:").nth(1).unwrap().split(':').next().unwrap().parse().unwrap();
    assert_eq!(text.lines().nth(line - 1).map(str::trim), Some("name = \"ball\""), "{e}");
    assert!(line > text.find("[[object]]\nname = \"ball\"\nshape = \"cube\"").map(|k| text[..k].lines().count()).unwrap(), "{e}");
}
