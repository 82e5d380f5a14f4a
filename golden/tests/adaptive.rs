//! The perception controller end to end: a still, near, textured teapot keeps full quality
//! while a fast, far one is rendered cheaply; a stage the scene does not need does no work;
//! the energy of a frame follows the stages it ran.

use std::path::{Path, PathBuf};

use golden::adaptive::render_adaptive;
use golden::renderer::{render_frame, RenderOptions};
use golden::scene::{Scene, ShadingMode};
use golden::texture::Filter;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

#[test]
fn a_still_near_teapot_keeps_full_quality_and_a_fast_far_one_is_cheap() {
    let s = Scene::load(&root().join("scenes/teapot_adaptive.toml")).unwrap();
    let r = render_adaptive(&s, 0);
    let (near, far) = (&r.decisions[0], &r.decisions[1]);
    assert_eq!(near.observation.speed_px, 0.0);
    assert_eq!((near.shading, near.cordic_iters, near.filter), (ShadingMode::Phong, Some(10), Some(Filter::Trilinear)), "{near:?}");
    assert!(far.observation.speed_px > 10.0 && far.observation.distance > 30.0);
    assert_eq!((far.shading, far.filter), (ShadingMode::Gouraud, Some(Filter::Bilinear)), "{far:?}");
    let saved = |k: usize| 100.0 * (1.0 - r.energy[k].0.total / r.energy[k].1.total);
    assert!(saved(0).abs() < 0.01, "the near teapot costs what the reference does: {}", saved(0));
    assert!(saved(1) > 50.0, "the far teapot: {}", saved(1));
    let (_, _, total) = r.totals();
    assert!(total > 5.0 && total < saved(1));
    assert!(r.psnr_db.is_finite() && r.psnr_db > 35.0, "PSNR {}", r.psnr_db);
    // The near teapot's pixels are exactly the reference's where the far one does not reach.
    assert_eq!(r.adaptive.objects[0].stages, vec!["transform", "raster", "pixel-lighting", "specular", "cordic", "texture"]);
}

const CAM: &str = "[camera]\nposition = [0, 1, 8]\nlook_at = [0, 0, 0]\nfov = 45\nviewport = [160, 120]\n\n[[light]]\nkind = \"directional\"\ndirection = [0.3, 0.8, 0.5]\n";

fn scene(objects: &str) -> Scene {
    Scene::parse(&format!("{CAM}{objects}"), &root().join("scenes/test.toml")).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn stages_a_scene_does_not_call_for_do_no_work() {
    let s = scene(concat!(
        "[[object]]\nname = \"plain\"\nshape = \"sphere\"\nposition = [-2, 0, 0]\nshading = \"gouraud\"\nnormals = \"linear\"\n[object.material]\nks = 0.6\n",
        "[[object]]\nname = \"matte\"\nshape = \"sphere\"\nposition = [0, 0, 0]\nnormals = \"cordic\"\n[object.material]\nks = 0\n",
        "[[object]]\nname = \"mover\"\nshape = \"cube\"\nposition = [2, 0, 0]\nvelocity = [0, 3, 0]\n[object.material]\ntexture = \"../data/grass.png\"\n",
    ));
    let r = render_frame(&s, 0, &RenderOptions::default());
    let [plain, matte, mover] = [&r.objects[0], &r.objects[1], &r.objects[2]];
    // No texture: no sampler.
    for o in [plain, matte] {
        assert_eq!(o.counters.texture_samples, 0);
        assert_eq!(o.counters.filter, Default::default());
        assert!(!o.stages.contains(&"texture"));
    }
    // Still objects: one pass, no motion-blur sub-frames; the mover gets them.
    assert_eq!((plain.counters.subframes, matte.counters.subframes, mover.counters.subframes), (1, 1, 8));
    assert!(mover.stages.contains(&"motion-blur") && !plain.stages.contains(&"motion-blur"));
    // k_s = 0: no specular term.
    assert_eq!(matte.counters.specular_evaluations, 0);
    assert!(!matte.stages.contains(&"specular"));
    assert!(matte.counters.cordic_vectors > 0, "Phong with CORDIC normals runs the CORDIC");
    // Gouraud: no per-pixel normals, no CORDIC, no specular.
    assert_eq!((plain.counters.cordic_vectors, plain.counters.specular_evaluations), (0, 0));
    assert!(plain.stages.contains(&"vertex-lighting"));
    assert!(mover.counters.texture_samples > 0 && mover.counters.filter.trilinear_samples + mover.counters.filter.bilinear_samples == mover.counters.texture_samples);
    // The cost follows the stages: nothing charged to a stage that did not run.
    let m = &s.energy;
    for (o, rep) in s.objects.iter().zip(&r.objects) {
        let e = m.energy(&golden::adaptive::work(rep, o));
        assert!((e.total - (e.dda + e.lighting + e.specular + e.normals + e.texture)).abs() < 1e-6);
        if rep.counters.texture_samples == 0 {
            assert_eq!(e.texture, 0.0);
        }
        if rep.counters.specular_evaluations == 0 {
            assert_eq!(e.specular, 0.0);
        }
        if rep.shading == ShadingMode::Gouraud {
            assert_eq!(e.normals, 0.0);
        }
    }
}

#[test]
fn forcing_a_rule_changes_only_that_rule() {
    let obj = |force: &str| {
        scene(&format!(
            "[[object]]\nname = \"t\"\nmesh = \"../data/teapot.obj\"\nvelocity = [150, 0, 0]\n[object.material]\nks = 0.5\nshininess = 64\n[object.adaptive]\n{force}\n"
        ))
    };
    let auto = render_adaptive(&obj(""), 0);
    assert_eq!(auto.decisions[0].shading, ShadingMode::Gouraud, "fast: Gouraud");
    let keep = render_adaptive(&obj("gouraud = \"off\""), 0);
    assert_eq!(keep.decisions[0].shading, ShadingMode::FastPhong, "Gouraud forced off: Fast Phong still applies");
    let full = render_adaptive(&obj("gouraud = \"off\"\nfast_phong = \"off\""), 0);
    assert_eq!(full.decisions[0].shading, ShadingMode::Phong);
    // Everything forced off: the reference itself (Phong, f64 normals, no texture here).
    assert_eq!(full.psnr_db, f64::INFINITY);
    assert!(keep.psnr_db.is_finite() && auto.psnr_db.is_finite());
    let e = |r: &golden::adaptive::AdaptiveFrame| r.totals().0.total;
    assert!(e(&auto) < e(&keep) && e(&keep) < e(&full));
    let bad = Scene::parse(&format!("{CAM}[[object]]\nname = \"t\"\nshape = \"cube\"\n[object.adaptive]\ngouraud = \"maybe\"\n"), Path::new("x.toml")).unwrap_err();
    assert_eq!(bad.key, "object[0].adaptive.gouraud");
}

#[test]
fn lights_spread_over_frames_add_up_to_the_full_image() {
    let s = Scene::load(&root().join("scenes/teapot_lights_spread.toml")).unwrap();
    let frames = golden::adaptive::render_adaptive_frames(&s, 0..5);
    let p: Vec<f64> = frames.iter().map(|f| f.psnr_db).collect();
    assert!(p[0] < p[1] && p[1] < p[2], "{p:?}");
    assert_eq!((p[3], p[4]), (f64::INFINITY, f64::INFINITY), "complete after four frames: {p:?}");
    for f in &frames {
        let (a, r) = (&f.adaptive.objects[0].counters, &f.reference.objects[0].counters);
        assert_eq!(4 * a.lighting_evaluations, r.lighting_evaluations, "one light of four per frame");
        assert!(f.totals().2 > 10.0);
    }
    // A run that starts late (or one frame alone) draws the lights it missed first: it shows
    // what the run from the scene change shows, pixel for pixel, at the same energy.
    for k in [1, 3, 4] {
        let late = golden::adaptive::render_adaptive(&s, k);
        assert_eq!(late.adaptive.frame, frames[k as usize].adaptive.frame, "frame {k} alone");
        assert_eq!(late.totals().0.total, frames[k as usize].totals().0.total, "frame {k} alone");
    }
    let mut cache = golden::adaptive::LightCache::default();
    let skipped: Vec<_> = [0, 2, 4].iter().map(|&k| golden::adaptive::render_adaptive_cached(&s, k, &mut cache)).collect();
    assert_eq!(skipped[2].adaptive.frame, frames[4].adaptive.frame, "frames 0, 2, 4");
}

/// A spinning object moves on screen as fast as its surface does: a teapot turning 1,080
/// degrees per second in place is fast, not still, and a still one is still.
#[test]
fn a_spinning_object_is_seen_moving_at_its_surface_speed() {
    let spin = |w: f64| scene(&format!("[[object]]\nname = \"t\"\nmesh = \"../data/teapot.obj\"\nangular_velocity = [0, {w}, 0]\n"));
    let still = golden::adaptive::observe(&spin(0.0), &spin(0.0).objects[0], 0);
    assert_eq!(still.speed_px, 0.0);
    let s = spin(1080.0);
    let o = golden::adaptive::observe(&s, &s.objects[0], 0);
    // 18 degrees a frame: the surface of a teapot some 40 pixels wide sweeps several pixels a
    // frame (its bounding-box centre, near the axis, hardly moves).
    assert!(o.speed_px > 5.0, "{o:?}");
    assert!(o.velocity_deg_s > 10.0, "{o:?}");
}

/// Each decision says why, rule by rule, with what was observed and the threshold, and says
/// the same as the decision it explains.
#[test]
fn a_decision_names_the_rule_and_threshold_that_fired() {
    let s = scene("[[object]]\nname = \"t\"\nmesh = \"../data/teapot.obj\"\nposition = [0, 0, -30]\nvelocity = [150, 0, 0]\n[object.material]\nks = 0.5\nshininess = 64\n");
    let r = render_adaptive(&s, 0);
    let d = &r.decisions[0];
    let line = |rule: &str| d.why.iter().find(|l| l.starts_with(rule)).unwrap_or_else(|| panic!("no {rule} line: {:?}", d.why)).clone();
    let g = line("gouraud: ");
    assert!(g.contains(&format!("{:.1} px/frame", d.observation.speed_px)) && g.contains(&format!("at {:.1} units", d.observation.distance)), "{g}");
    assert_eq!(g.contains(" >= "), d.decision.gouraud, "{g}: {:?}", d.decision);
    assert_eq!(line("fast-phong: ").contains(" >= "), d.decision.fast_phong);
    assert!(line("cordic: ").contains(&format!("{} iterations", d.decision.cordic_iters)));
    assert_eq!(line("bilinear: "), "bilinear: no texture");
    // A forced rule says so.
    let f = scene("[[object]]\nname = \"t\"\nshape = \"sphere\"\n[object.adaptive]\ngouraud = \"on\"\n");
    assert!(render_adaptive(&f, 0).decisions[0].why.contains(&"gouraud: forced on".to_string()));
}

/// A camera that travels is the world travelling the other way: a still teapot seen from a
/// camera moving at v (directional light, so the lighting does not depend on where the
/// camera is) is observed at the speed, and drawn with the motion blur, of the teapot moving
/// at -v before a still camera.
#[test]
fn a_moving_camera_moves_every_object_on_screen_as_the_opposite_motion_would() {
    let cam_scene = |v: &str, o: &str| with_camera_table(v, o);
    fn with_camera_table(cam_v: &str, obj_v: &str) -> Scene {
        let cam = CAM.replacen("viewport = [160, 120]\n", &format!("viewport = [160, 120]\nvelocity = {cam_v}\n"), 1);
        let text = format!("{cam}\n[animation]\nframes = 2\nfps = 30\nsubframes = 4\n\n[[object]]\nname = \"t\"\nmesh = \"../data/teapot.obj\"\nvelocity = {obj_v}\n[object.material]\nks = 0.5\nshininess = 30\n");
        Scene::parse(&text, &root().join("scenes/test.toml")).unwrap_or_else(|e| panic!("{e}"))
    }
    let (moving_camera, moving_object) = (cam_scene("[12, 0, 0]", "[0, 0, 0]"), cam_scene("[0, 0, 0]", "[-12, 0, 0]"));
    let (a, b) = (golden::adaptive::observe(&moving_camera, &moving_camera.objects[0], 1), golden::adaptive::observe(&moving_object, &moving_object.objects[0], 1));
    assert!(a.speed_px > 5.0, "{a:?}");
    assert!((a.speed_px - b.speed_px).abs() < 1e-6 && (a.distance - b.distance).abs() < 1e-9, "{a:?} against {b:?}");
    let (fa, fb) = (render_frame(&moving_camera, 1, &RenderOptions::default()), render_frame(&moving_object, 1, &RenderOptions::default()));
    assert_eq!((fa.subframes, fb.subframes), (4, 4), "a still object before a moving camera is blurred too");
    assert!(fa.frame.psnr(&fb.frame) > 50.0, "PSNR {}", fa.frame.psnr(&fb.frame));
    let still = cam_scene("[0, 0, 0]", "[0, 0, 0]");
    assert_eq!(golden::adaptive::observe(&still, &still.objects[0], 1).speed_px, 0.0);
    // A camera velocity that is not a number is refused, naming the key.
    let bad = CAM.replacen("viewport = [160, 120]\n", "viewport = [160, 120]\nvelocity = [1e300, 0, 0]\n", 1);
    let e = Scene::parse(&format!("{bad}\n[[object]]\nname = \"t\"\nshape = \"cube\"\n"), &root().join("scenes/test.toml")).unwrap_err();
    assert_eq!(e.key, "camera.velocity", "{e}");
}

/// The cost guard holds on both frame paths: a far, fast, dense teapot (Gouraud's lighting of
/// every vertex costs more than Phong's of its few pixels) keeps its own Phong whether the
/// frame is drawn whole or, with spread lights, one light at a time; the decision says why.
#[test]
fn a_mode_that_costs_more_is_withheld_with_spread_lights_too() {
    let text = |spread: bool| {
        format!(
            "[camera]\nposition = [0, 1.5, 0]\nlook_at = [0, 1.5, -1]\nfov = 50\nviewport = [320, 240]\n\n[animation]\nframes = 2\nfps = 30\nsubframes = 2\n\n\
             [[light]]\nkind = \"directional\"\ndirection = [0.3, 0.8, 0.5]\n\n[[light]]\nkind = \"directional\"\ndirection = [-0.5, 0.2, 0.8]\n\n\
             [hvp]\nspread_lights = {spread}\n\n[[object]]\nname = \"d80\"\nmesh = \"../data/teapot.obj\"\nposition = [1, 3, -80]\nvelocity = [-40, 0, 0]\n[object.material]\nks = 0.5\nshininess = 30\n"
        )
    };
    for spread in [false, true] {
        let s = Scene::parse(&text(spread), &root().join("scenes/test.toml")).unwrap_or_else(|e| panic!("{e}"));
        let frames = golden::adaptive::render_adaptive_frames(&s, 0..2);
        for (i, f) in frames.iter().enumerate() {
            let d = &f.decisions[0];
            assert!(d.decision.gouraud, "spread {spread}, frame {i}: the rules ask for Gouraud here: {d:?}");
            assert_eq!(d.shading, ShadingMode::Phong, "spread {spread}, frame {i}: {d:?}");
            assert!(d.withheld.iter().any(|w| w.starts_with("all:")), "spread {spread}, frame {i}: {:?}", d.withheld);
        }
    }
}
