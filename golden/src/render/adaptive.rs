//! Perception-driven adaptive rendering: per object and frame, observe what the viewer can
//! see (screen speed, distance, retinal velocity, texture detail), let the rules of
//! [`crate::hvp`] pick the cheapest modes, render those, and weigh the energy saved against a
//! full-quality reference of the same frame.
//!
//! Observation: the object's surface points (its vertices) projected at the frame time and
//! one frame later give the screen speed in pixels per frame (their mean displacement, so a
//! spinning object counts as moving), which the viewing geometry turns into degrees per
//! second; the distance is its centre's (its mesh's bounding-box centre); the texture detail is the texel density of the
//! object's front-facing triangles (texture-space area over screen area, in texels of level 0
//! per pixel), brought to the mip level that density selects, as cycles per degree.
//! Applying the decision: Gouraud replaces Phong (and Fast Phong); Fast Phong replaces the
//! specular power of a Phong object with k_s > 0; a CORDIC-normal object runs the rule's
//! iterations (within its core's R..=N); a textured object is filtered bilinearly in the DVS
//! mode. Objects with `adaptive` overrides follow them.

use glam::DVec3;
use serde::Serialize;

use crate::hvp::{degrees_per_second, texture_cycles_per_degree, Decision, Energy, Observation, Work};
use crate::renderer::{render_frame, ObjectReport, RenderOptions, RenderedFrame};
use crate::scene::{NormalMode, Object, Scene, ShadingMode};
use crate::texture::Filter;

/// What the controller saw and chose for one object.
#[derive(Clone, Debug, Serialize)]
pub struct ObjectDecision {
    pub name: String,
    pub observation: Observation,
    pub decision: Decision,
    pub shading: ShadingMode,
    pub cordic_iters: Option<u32>,
    pub filter: Option<Filter>,
    /// Changes the rules asked for that the energy model said would cost more than the
    /// object's own modes, and were not made (each says why).
    pub withheld: Vec<String>,
    /// Why the rules decided as they did: each rule, what it observed and its threshold
    /// ([`crate::hvp::Rules::explain`]).
    pub why: Vec<String>,
    /// The energy the control map expected of this decision, % of full quality (its cell's
    /// calibrated figure; None without one, or when forcing or a withheld change made the
    /// decision another than the map's).
    pub expected_energy_pct: Option<f64>,
    /// The energy the frame then measured for the object, % of its full-quality reference.
    pub measured_energy_pct: Option<f64>,
}

fn centre(o: &Object) -> DVec3 {
    let (lo, hi) = o.mesh.bounds();
    (lo + hi) * 0.5
}

/// The camera's view matrix and its projection of a camera-space point to pixel coordinates
/// (x right, y down; None behind the camera).
fn projection(scene: &Scene, t: f64) -> (glam::DMat4, impl Fn(DVec3) -> Option<(f64, f64)>) {
    let cam = &scene.camera;
    let view = cam.view(t);
    let (w, h) = (cam.width as f64, cam.height as f64);
    let tan = (cam.fov_deg.to_radians() / 2.0).tan();
    (view, move |p: DVec3| (p.z < -1e-6).then(|| ((p.x / (-p.z * tan * w / h) + 1.0) * 0.5 * w, (1.0 - p.y / (-p.z * tan)) * 0.5 * h)))
}

/// Most vertices [`surface_speed`] follows (evenly spaced through the mesh).
const SPEED_SAMPLES: usize = 512;

/// The object's screen speed in pixels per frame: the mean distance its surface points (its
/// vertices, at most [`SPEED_SAMPLES`] of them) move on screen from `t` to `t + dt` (the
/// camera's views `view_t` and `view_dt` at those times), so that a spinning object moves as
/// fast as its surface does, not as its centre, and a still object moves as the camera does;
/// points behind the camera at either time are left out.
fn surface_speed(o: &Object, view_t: &glam::DMat4, view_dt: &glam::DMat4, project: &impl Fn(DVec3) -> Option<(f64, f64)>, t: f64, dt: f64) -> f64 {
    let (a, b) = (*view_t * o.model(t), *view_dt * o.model(t + dt));
    let p = &o.mesh.positions;
    let step = p.len().div_ceil(SPEED_SAMPLES).max(1);
    let (mut sum, mut n) = (0.0, 0usize);
    for v in p.iter().step_by(step) {
        if let (Some(x), Some(y)) = (project(a.transform_point3(*v)), project(b.transform_point3(*v))) {
            sum += ((x.0 - y.0).powi(2) + (x.1 - y.1).powi(2)).sqrt();
            n += 1;
        }
    }
    if n > 0 { sum / n as f64 } else { 0.0 }
}

/// What the viewer can see of an object in frame `index`.
pub fn observe(scene: &Scene, o: &Object, index: u32) -> Observation {
    let cam = &scene.camera;
    let fps = scene.animation.fps;
    let t = index as f64 / fps;
    let (view, project) = projection(scene, t);
    let c = centre(o);
    let now = (view * o.model(t)).transform_point3(c);
    let speed_px = surface_speed(o, &view, &cam.view(t + 1.0 / fps), &project, t, 1.0 / fps);
    let ppd = scene.viewing.pixels_per_degree(cam.width);
    let rho_cpd = o.material.texture.as_ref().and_then(|(tex, _)| {
        let uvs = o.mesh.uvs.as_ref()?;
        let mv = view * o.model(t);
        let (mut uv_area, mut px_area) = (0.0, 0.0);
        for tri in &o.mesh.triangles {
            let p: Vec<DVec3> = tri.iter().map(|&i| mv.transform_point3(o.mesh.positions[i as usize])).collect();
            if (p[1] - p[0]).cross(p[2] - p[0]).dot(p[0]) >= 0.0 {
                continue; // back-facing
            }
            let s: Option<Vec<(f64, f64)>> = p.iter().map(|&q| project(q)).collect();
            let Some(s) = s else { continue };
            let a = ((s[1].0 - s[0].0) * (s[2].1 - s[0].1) - (s[2].0 - s[0].0) * (s[1].1 - s[0].1)).abs() / 2.0;
            let u: Vec<[f64; 2]> = tri.iter().map(|&i| uvs[i as usize]).collect();
            let b = ((u[1][0] - u[0][0]) * (u[2][1] - u[0][1]) - (u[2][0] - u[0][0]) * (u[1][1] - u[0][1])).abs() / 2.0;
            px_area += a;
            uv_area += b * o.material.uv_scale[0] * o.material.uv_scale[1];
        }
        if px_area <= 0.0 {
            return None;
        }
        let l0 = &tex.levels[0];
        let tpp = (uv_area * l0.width as f64 * l0.height as f64 / px_area).sqrt();
        let at_level = if tpp > 1.0 { tpp / 2f64.powf(tpp.log2().floor()) } else { tpp };
        Some(texture_cycles_per_degree(at_level, ppd))
    });
    Observation { speed_px, distance: now.length(), velocity_deg_s: degrees_per_second(speed_px, fps, ppd), rho_cpd }
}

/// Put an object in the modes of a decision: Gouraud replaces Phong (and Fast Phong); Fast
/// Phong replaces the specular power of a Phong object with k_s > 0; CORDIC normals run the
/// decision's iterations within their core's R..=N; a texture is filtered bilinearly in the
/// DVS mode.
pub fn apply(o: &mut Object, d: &Decision) {
    let phong = matches!(o.shading, ShadingMode::Phong | ShadingMode::FastPhong);
    if phong && d.gouraud {
        o.shading = ShadingMode::Gouraud;
    } else if o.shading == ShadingMode::Phong && d.fast_phong && o.material.ks > 0.0 {
        o.shading = ShadingMode::FastPhong;
    }
    if let Some((interp, iters)) = &mut o.cordic {
        let c = interp.cordic().config();
        *iters = d.cordic_iters.clamp(c.rom_iterations, c.iterations);
    }
    if let Some((_, sampler)) = &mut o.material.texture {
        if d.bilinear {
            sampler.filter = Filter::Bilinear;
        }
    }
}

/// What [`apply`] can change of an object, as the renderer sees it: its shading, the CORDIC
/// iterations it runs and its texture filter. Two objects alike but for their modes render
/// alike when these are equal.
pub fn modes_of(o: &Object) -> (ShadingMode, Option<u32>, Option<Filter>) {
    (o.shading, cordic_iters_of(o), o.material.texture.as_ref().map(|t| t.1.filter))
}

/// The CORDIC iterations an object runs at (CORDIC-normal Phong objects only).
pub fn cordic_iters_of(o: &Object) -> Option<u32> {
    (o.normals == NormalMode::Cordic && o.shading != ShadingMode::Gouraud).then(|| o.cordic.as_ref().map(|c| c.1)).flatten()
}

/// The scene with every object in the modes the rules (or its control map) pick for frame
/// `index`.
pub fn adapt(scene: &Scene, index: u32) -> (Scene, Vec<ObjectDecision>) {
    let mut out = scene.clone();
    let mut decisions = Vec::new();
    for o in out.objects.iter_mut() {
        let obs = observe(scene, o, index);
        let mut d = scene.rules.decide_object(&o.name, &obs, &o.overrides);
        let why = scene.rules.explain(&o.name, &obs, &o.overrides);
        let mut withheld = Vec::new();
        // Fast Phong only where it is cheaper than the exact power it replaces.
        if d.fast_phong && o.shading == ShadingMode::Phong && o.material.ks > 0.0 && !scene.energy.fast_phong_saves(o.material.shininess) {
            d.fast_phong = false;
            withheld.push(format!(
                "fast-phong: {:.2} per specular evaluation against {:.2} for the exact power {}",
                scene.energy.specular_cost(o.material.shininess, true),
                scene.energy.specular_cost(o.material.shininess, false),
                o.material.shininess
            ));
        }
        let expected = (withheld.is_empty() && o.overrides == crate::hvp::Overrides::default()).then(|| scene.rules.expected_energy_pct(&o.name, &obs)).flatten();
        apply(o, &d);
        let mut decision = decision_of(o, obs, d, withheld, why);
        decision.expected_energy_pct = expected;
        decisions.push(decision);
    }
    (out, decisions)
}

fn decision_of(o: &Object, observation: Observation, decision: Decision, withheld: Vec<String>, why: Vec<String>) -> ObjectDecision {
    ObjectDecision {
        name: o.name.clone(),
        observation,
        decision,
        shading: o.shading,
        cordic_iters: cordic_iters_of(o),
        filter: o.material.texture.as_ref().map(|t| t.1.filter),
        withheld,
        why,
        expected_energy_pct: None,
        measured_energy_pct: None,
    }
}

/// The cost guard: an object whose adapted modes cost more, by the energy model on the
/// frame just drawn, than its own modes in the `authored` frame goes back to its own modes
/// (its decision says so). Both frame paths run it: the whole frame, and with spread lights
/// each light's draw. Returns whether any did (the adapted frame must then be drawn
/// again).
fn guard_costs(scene: &Scene, adapted: &mut Scene, decisions: &mut [ObjectDecision], adaptive: &RenderedFrame, authored: &RenderedFrame) -> bool {
    let mut any = false;
    for (k, d) in decisions.iter_mut().enumerate() {
        let ea = scene.energy.energy(&work(&adaptive.objects[k], &adapted.objects[k])).total;
        let eo = scene.energy.energy(&work(&authored.objects[k], &scene.objects[k])).total;
        if ea > eo * (1.0 + 1e-12) {
            adapted.objects[k] = scene.objects[k].clone();
            let mut withheld = std::mem::take(&mut d.withheld);
            withheld.push(format!("all: the adapted modes ({}) would cost {ea:.1} against {eo:.1} in the object's own modes", modes_label(d)));
            let why = std::mem::take(&mut d.why);
            *d = decision_of(&adapted.objects[k], d.observation.clone(), d.decision.clone(), withheld, why);
            any = true;
        }
    }
    any
}

/// The modes of a decision, for a message.
fn modes_label(d: &ObjectDecision) -> String {
    let mut v = vec![format!("{:?}", d.shading).to_lowercase()];
    if let Some(i) = d.cordic_iters {
        v.push(format!("CORDIC {i} iterations"));
    }
    if let Some(f) = d.filter {
        v.push(format!("{f:?}").to_lowercase());
    }
    v.join(", ")
}

/// The energy model's inputs from one object's counters.
pub fn work(r: &ObjectReport, o: &Object) -> Work {
    let c = &r.counters;
    let phong = matches!(r.shading, ShadingMode::Phong | ShadingMode::FastPhong);
    Work {
        dda_additions: c.dda.additions,
        lighting_evaluations: c.lighting_evaluations,
        specular_evaluations: c.specular_evaluations,
        shininess: o.material.shininess,
        fast_phong: r.shading == ShadingMode::FastPhong,
        // Every fragment of a span goes through the normal interpolator, as through the CORDIC.
        normalizations: if phong && r.normals != NormalMode::Cordic { c.fragments } else { 0 },
        cordic_vectors: c.cordic_vectors,
        cordic_iterations: c.cordic_iterations,
        macs_performed: c.filter.macs_performed,
        macs_to_add: c.filter.macs_to_add,
        blends: c.filter.blends,
        lerps: c.filter.lerps,
        dvs: r.filter == Some(Filter::Bilinear),
        cordic_config: r.cordic_config.clone().zip(r.cordic_iters).filter(|_| c.cordic_vectors > 0),
        texture_config: r.texture_config.clone().map(|h| (h, c.texture_samples)).filter(|_| c.texture_samples > 0),
    }
}

/// The energy model's inputs for an object's reference frame: the full-quality hardware
/// normalizes a CORDIC-normal object's pixels at the core's full iterations (the reference
/// image itself uses f64 normals).
pub fn reference_work(r: &ObjectReport, o: &Object) -> Work {
    let mut w = work(r, o);
    if let (NormalMode::Cordic, Some((interp, _))) = (o.normals, &o.cordic) {
        let c = interp.cordic().config();
        w.normalizations = 0;
        w.cordic_vectors = r.counters.fragments;
        w.cordic_iterations = r.counters.fragments * c.iterations as u64;
        w.cordic_config = Some((c.hash(), c.iterations));
    }
    w
}

/// One adaptive frame beside its reference (both rounded: their `linear` colours are dropped).
#[derive(Clone, Debug)]
pub struct AdaptiveFrame {
    pub adaptive: RenderedFrame,
    pub reference: RenderedFrame,
    /// The frame in the scene's own modes: what the controller's changes are weighed against.
    pub authored: RenderedFrame,
    pub decisions: Vec<ObjectDecision>,
    /// Per object: (adaptive, reference) energy.
    pub energy: Vec<(Energy, Energy)>,
    /// Per object: the energy in the scene's own modes.
    pub energy_authored: Vec<Energy>,
    /// PSNR of the adaptive frame against the one in the scene's own modes (infinite when the
    /// controller changed nothing visible).
    pub psnr_authored_db: f64,
    pub psnr_db: f64,
    /// SSIM against the reference (see [`crate::render::frame`]).
    pub ssim: f64,
    /// Per object: its quality over its screen region.
    pub quality: Vec<ObjectQuality>,
}

/// One object's quality in an adaptive frame, over its screen region ([`screen_rect`]; the
/// pixels of other objects in it count too).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct ObjectQuality {
    /// None: the object is not on screen.
    pub region: Option<crate::render::Rect>,
    /// PSNR over the region (infinite, JSON null: equal to the reference there).
    pub psnr_db: f64,
    /// The visible PSNR over the region at the object's retinal velocity
    /// ([`crate::render::visible`]).
    pub visible_psnr_db: f64,
}

/// The screen rectangle an object can draw into in frame `index`: its bounding box's corners
/// projected at every sub-frame time of the frame (one for a still object), grown by 2 pixels
/// and clipped to the frame; the whole frame if a corner is behind the camera; None if the
/// box is off screen.
pub fn screen_rect(scene: &Scene, o: &Object, index: u32) -> Option<crate::render::Rect> {
    let cam = &scene.camera;
    let (_, project) = projection(scene, 0.0);
    let (w, h) = (cam.width as f64, cam.height as f64);
    let fps = scene.animation.fps;
    let t0 = index as f64 / fps;
    let times: Vec<f64> = if scene.in_motion(o) {
        let (n, dt) = (scene.animation.subframes, scene.animation.shutter / fps);
        (0..n).map(|s| t0 + dt * ((s as f64 + 0.5) / n as f64 - 0.5)).collect()
    } else {
        vec![t0]
    };
    let (lo, hi) = o.mesh.bounds();
    let (mut x0, mut y0, mut x1, mut y1) = (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    for t in times {
        let mv = cam.view(t) * o.model(t);
        for k in 0..8 {
            let c = DVec3::new(if k & 1 == 0 { lo.x } else { hi.x }, if k & 2 == 0 { lo.y } else { hi.y }, if k & 4 == 0 { lo.z } else { hi.z });
            let Some((sx, sy)) = project(mv.transform_point3(c)) else {
                return Some(crate::render::Rect::full(cam.width, cam.height));
            };
            (x0, y0, x1, y1) = (x0.min(sx), y0.min(sy), x1.max(sx), y1.max(sy));
        }
    }
    let clip = |v: f64, max: f64| v.clamp(0.0, max) as u32;
    let r = crate::render::Rect { x0: clip((x0 - 2.0).floor(), w), y0: clip((y0 - 2.0).floor(), h), x1: clip((x1 + 2.0).ceil(), w), y1: clip((y1 + 2.0).ceil(), h) };
    (!r.is_empty()).then_some(r)
}

impl AdaptiveFrame {
    /// Total energy (adaptive, in the scene's own modes) and the percent the controller saved.
    pub fn controller_totals(&self) -> (f64, f64, f64) {
        let a: f64 = self.energy.iter().map(|e| e.0.total).sum();
        let o: f64 = self.energy_authored.iter().map(|e| e.total).sum();
        (a, o, if o > 0.0 { 100.0 * (1.0 - a / o) } else { 0.0 })
    }

    /// Total energy (adaptive, reference) and the percent saved.
    pub fn totals(&self) -> (Energy, Energy, f64) {
        let (mut a, mut r) = (Energy::default(), Energy::default());
        for (x, y) in &self.energy {
            a.add(x);
            r.add(y);
        }
        let saved = if r.total > 0.0 { 100.0 * (1.0 - a.total / r.total) } else { 0.0 };
        (a, r, saved)
    }
}

/// The accumulation buffer of section 4A: the latest contribution of each light, and the frame
/// it holds them for (the one rendered last), so that a run that starts past a scene change,
/// or skips frames, first draws the lights it missed.
#[derive(Clone, Debug, Default)]
pub struct LightCache {
    contributions: Vec<Option<Vec<DVec3>>>,
    last: Option<u32>,
}

/// Render frames `range` adaptively, each beside its reference. With `spread_lights`, frame
/// k after the last scene change draws only light (k - change) mod L (the ambient term with
/// light 0) and shows the sum of the latest contribution of every light: complete from the
/// L-th frame after a change on (for a still view), at 1/L of the lighting work per frame.
/// Every command that renders adaptively (`agr render --adaptive`, `agr report savings`) goes
/// through [`render_adaptive_with`], so they agree frame by frame.
pub fn render_adaptive_frames(scene: &Scene, range: std::ops::Range<u32>) -> Vec<AdaptiveFrame> {
    let mut cache = LightCache::default();
    range.map(|i| render_adaptive_cached(scene, i, &mut cache)).collect()
}

/// [`render_adaptive_frames`] for one frame with its accumulation buffer.
pub fn render_adaptive_cached(scene: &Scene, index: u32, cache: &mut LightCache) -> AdaptiveFrame {
    render_adaptive_with(scene, index, cache, false)
}

/// Frame `index` of a spread-lights run draws this light, counted from this scene change.
fn spread_light(scene: &Scene, index: u32) -> (u32, usize) {
    let change = scene.rules.scene_changes.iter().copied().filter(|&c| c <= index).max().unwrap_or(0);
    (change, ((index - change) as usize) % scene.lights.len())
}

/// Draw frame `index`'s one light adaptively into the cache: (adapted one-light scene, its
/// decisions, its frame).
fn draw_light(scene: &Scene, index: u32, cache: &mut LightCache, opts: &RenderOptions) -> (Scene, Vec<ObjectDecision>, RenderedFrame) {
    let (_, j) = spread_light(scene, index);
    let mut one = scene.clone();
    one.lights = vec![scene.lights[j]];
    if j != 0 {
        one.ambient = 0.0;
        one.background = DVec3::ZERO;
    }
    let (mut adapted, mut decisions) = adapt(&one, index);
    let mut frame = render_frame(&adapted, index, opts);
    // The cost guard, on this light's draw: an object whose adapted modes cost more than its
    // own modes drawing the same light goes back to its own modes. Where every object runs in
    // its own modes the two draws are the same, and there is nothing to weigh.
    let changed = adapted.objects.iter().zip(&one.objects).any(|(a, o)| modes_of(a) != modes_of(o));
    if changed {
        let own = render_frame(&one, index, &RenderOptions::default());
        if guard_costs(&one, &mut adapted, &mut decisions, &frame, &own) {
            frame = render_frame(&adapted, index, opts);
        }
    }
    cache.contributions[j] = Some(std::mem::take(&mut frame.linear));
    cache.last = Some(index);
    (adapted, decisions, frame)
}

/// [`render_adaptive_cached`], with `trace`: the adaptive frame records what it sends to the
/// hardware units ([`RenderedFrame::traces`]; the reference does not).
pub fn render_adaptive_with(scene: &Scene, index: u32, cache: &mut LightCache, trace: bool) -> AdaptiveFrame {
    let opts = RenderOptions { trace, ..Default::default() };
    let n = scene.lights.len();
    if !scene.rules.spread_lights || n < 2 {
        return adaptive_frame(scene, index, &opts);
    }
    let (change, _) = spread_light(scene, index);
    if index == change || cache.contributions.len() != n || cache.last.is_none_or(|l| l < change || l >= index) {
        cache.contributions = vec![None; n];
        cache.last = None;
    }
    // Frames this cache has not seen since the change (a run that starts late or skips):
    // their lights are drawn first, as a run from the change would have drawn them.
    if cache.last.is_none_or(|l| l + 1 < index) {
        let from = cache.last.map_or(change, |l| l + 1).max(index.saturating_sub(n as u32 - 1)).max(change);
        for k in from..index {
            draw_light(scene, k, cache, &RenderOptions::default());
        }
    }
    let (adapted, decisions, mut adaptive) = draw_light(scene, index, cache, &opts);
    let authored = render_frame(scene, index, &RenderOptions::default());
    let (w, h) = (scene.camera.width, scene.camera.height);
    let mut sum = vec![DVec3::ZERO; (w * h) as usize];
    for c in cache.contributions.iter().flatten() {
        for (s, v) in sum.iter_mut().zip(c) {
            *s += *v;
        }
    }
    adaptive.frame = crate::renderer::to_frame(&sum, w, h);
    drop(sum);
    // The reference: every light, this frame.
    let reference = render_frame(scene, index, &RenderOptions { reference: true, ..Default::default() });
    compare(scene, index, &adapted, decisions, adaptive, authored, reference)
}

/// Render frame `index` adaptively and as the full-quality reference (with `spread_lights`,
/// the frames since the last scene change that it needs are drawn first).
pub fn render_adaptive(scene: &Scene, index: u32) -> AdaptiveFrame {
    render_adaptive_cached(scene, index, &mut LightCache::default())
}

fn adaptive_frame(scene: &Scene, index: u32, opts: &RenderOptions) -> AdaptiveFrame {
    let (mut adapted, mut decisions) = adapt(scene, index);
    let mut adaptive = render_frame(&adapted, index, opts);
    let mut authored = render_frame(scene, index, &RenderOptions::default());
    if guard_costs(scene, &mut adapted, &mut decisions, &adaptive, &authored) {
        adaptive = render_frame(&adapted, index, opts);
    }
    // The rounded frames are what is compared and kept (see `crate::render::memory`).
    adaptive.linear = Vec::new();
    authored.linear = Vec::new();
    let reference = render_frame(scene, index, &RenderOptions { reference: true, ..Default::default() });
    compare(scene, index, &adapted, decisions, adaptive, authored, reference)
}

/// Weigh an adaptive frame (of the `adapted` scene) against the reference frame of `scene`.
fn compare(scene: &Scene, index: u32, adapted: &Scene, mut decisions: Vec<ObjectDecision>, adaptive: RenderedFrame, mut authored: RenderedFrame, mut reference: RenderedFrame) -> AdaptiveFrame {
    reference.linear = Vec::new();
    authored.linear = Vec::new();
    let energy_authored = scene.objects.iter().zip(&authored.objects).map(|(o, r)| scene.energy.energy(&work(r, o))).collect();
    let psnr_authored_db = adaptive.frame.psnr(&authored.frame);
    let energy = adapted
        .objects
        .iter()
        .zip(&adaptive.objects)
        .zip(scene.objects.iter().zip(&reference.objects))
        .map(|((ao, ar), (ro, rr))| {
            (scene.energy.energy(&work(ar, ao)), scene.energy.energy(&reference_work(rr, ro)))
        })
        .collect::<Vec<(Energy, Energy)>>();
    for (d, (a, r)) in decisions.iter_mut().zip(&energy) {
        d.measured_energy_pct = (r.total > 0.0).then(|| 100.0 * a.total / r.total);
    }
    let psnr_db = adaptive.frame.psnr(&reference.frame);
    let ssim = adaptive.frame.ssim(&reference.frame);
    let ppd = scene.viewing.pixels_per_degree(scene.camera.width);
    let quality = scene
        .objects
        .iter()
        .zip(&decisions)
        .map(|(o, d)| {
            let region = screen_rect(scene, o, index);
            let (psnr_db, visible_psnr_db) = match region {
                Some(r) => (adaptive.frame.psnr_in(&reference.frame, r), crate::render::visible::visible_psnr(&adaptive.frame, &reference.frame, r, ppd, d.observation.velocity_deg_s, &scene.rules.csf)),
                None => (f64::INFINITY, f64::INFINITY),
            };
            ObjectQuality { region, psnr_db, visible_psnr_db }
        })
        .collect();
    AdaptiveFrame { adaptive, reference, authored, decisions, energy, energy_authored, psnr_authored_db, psnr_db, ssim, quality }
}
