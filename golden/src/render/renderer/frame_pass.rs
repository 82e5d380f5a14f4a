//! One frame of a scene ([`render_frame`]): the bands drawn in parallel, each object in its
//! modes, the sub-frames of motion blur averaged.

use glam::DVec3;

use crate::scene::{NormalMode, Scene, ShadingMode};

/// Camera-space near plane.
use super::draw::{draw_object, modes, Modes};
use super::options::{stages, ObjectCounters, ObjectReport, RenderOptions, RenderedFrame, UnitTrace};
use super::output::to_frame;

/// Render frame `index` of a scene.
pub fn render_frame(scene: &Scene, index: u32, opts: &RenderOptions) -> RenderedFrame {
    let cam = &scene.camera;
    let n = (cam.width * cam.height) as usize;
    let t0 = index as f64 / scene.animation.fps;
    let all: Vec<Modes> = scene.objects.iter().map(|o| modes(o, opts)).collect();
    let mut reports: Vec<ObjectCounters> = vec![ObjectCounters::default(); all.len()];
    let mut traces: Vec<UnitTrace> = vec![UnitTrace::default(); if opts.trace { all.len() } else { 0 }];
    let mut base_col = vec![scene.background; n];
    let mut base_dep = vec![0.0f64; n];
    for (k, md) in all.iter().enumerate() {
        if !scene.in_motion(md.obj) {
            draw_object(scene, md, t0, &mut base_col, &mut base_dep, &mut reports[k], traces.get_mut(k));
            reports[k].subframes = 1;
        }
    }
    let moving = all.iter().any(|m| scene.in_motion(m.obj));
    let subframes = if moving { scene.animation.subframes } else { 1 };
    let final_col = if moving {
        let mut acc = vec![DVec3::ZERO; n];
        let dt = scene.animation.shutter / scene.animation.fps;
        for s in 0..subframes {
            let ts = t0 + dt * ((s as f64 + 0.5) / subframes as f64 - 0.5);
            let mut col = base_col.clone();
            let mut dep = base_dep.clone();
            for (k, md) in all.iter().enumerate() {
                if scene.in_motion(md.obj) {
                    draw_object(scene, md, ts, &mut col, &mut dep, &mut reports[k], traces.get_mut(k));
                    reports[k].subframes += 1;
                }
            }
            for (a, c) in acc.iter_mut().zip(&col) {
                *a += c.clamp(DVec3::ZERO, DVec3::ONE);
            }
        }
        acc.into_iter().map(|c| c / subframes as f64).collect()
    } else {
        base_col
    };
    let frame = to_frame(&final_col, cam.width, cam.height);
    let objects = all
        .iter()
        .zip(reports)
        .map(|(m, counters)| {
            let cordic = (m.normals == NormalMode::Cordic && matches!(m.shading, ShadingMode::Phong | ShadingMode::FastPhong)).then_some(m.obj.cordic.as_ref()).flatten();
            ObjectReport {
            name: m.obj.name.clone(),
            shading: m.shading,
            normals: m.normals,
            cordic_iters: cordic.map(|c| c.1),
            cordic_config: cordic.map(|c| c.0.cordic().config().hash()),
            filter: m.sampler.as_ref().map(|s| s.filter),
            texture_config: m.sampler.as_ref().map(|s| s.unit.config().hash()),
            moving: scene.in_motion(m.obj),
            stages: stages(m.shading, &counters),
            counters,
        }
        })
        .collect();
    RenderedFrame { frame, linear: final_col, subframes, objects, traces }
}
