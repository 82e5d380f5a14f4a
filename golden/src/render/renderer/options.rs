//! What a render is asked for ([`RenderOptions`]) and what it reports: per object its modes
//! and counters ([`ObjectReport`], [`ObjectCounters`]), the units' workload ([`UnitTrace`]), and
//! the frame ([`RenderedFrame`]).

use glam::DVec3;
use serde::Serialize;

use crate::cordic::CordicInput;
use crate::raster::DdaCounters;
use crate::render::Frame;
use crate::scene::{NormalMode, ShadingMode};
use crate::texture::{Filter, FilterCounters, Footprint};

/// Camera-space near plane.

/// Camera-space near plane.
pub const NEAR: f64 = 0.01;
/// Rows per parallel band.
pub const BAND_ROWS: u32 = 16;

/// Options of a render.
#[derive(Clone, Copy, Debug, Default)]
pub struct RenderOptions {
    /// Render the full-quality reference: every object Phong with f64 normals, its texture
    /// trilinear without MAC reductions, the exact specular power; the same motion blur.
    pub reference: bool,
    /// Record what each object sends to the hardware units ([`RenderedFrame::traces`]).
    pub trace: bool,
}

/// What one object's drawing sent to the hardware units in a frame, in the order a
/// scan-line renderer sends it (band by band from the top, triangle by triangle, span by span;
/// sub-frame by sub-frame under motion blur).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct UnitTrace {
    /// The CORDIC's inputs, one per span step, at the object's iterations (the spans the
    /// vector interpolator could set up; a span it refuses is drawn with f64 normals).
    pub cordic: Vec<CordicInput>,
    /// The texture unit's footprints, one per shaded textured pixel (see
    /// [`crate::texture::Beat::stream`] for the beats they make).
    pub texture: Vec<Footprint>,
}

impl UnitTrace {
    pub(super) fn append(&mut self, o: &mut UnitTrace) {
        self.cordic.append(&mut o.cordic);
        self.texture.append(&mut o.texture);
    }
}

/// What one object cost in a frame.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ObjectCounters {
    pub triangles: u64,
    pub culled: u64,
    /// Triangles the near plane cut (each drawn as one or two).
    pub clipped: u64,
    pub fragments: u64,
    pub pixels_shaded: u64,
    /// Evaluations of Eq. 1 (per pixel, per vertex or per triangle, times the lights).
    pub lighting_evaluations: u64,
    pub specular_evaluations: u64,
    pub cordic_vectors: u64,
    pub cordic_iterations: u64,
    pub texture_samples: u64,
    pub filter: FilterCounters,
    /// Sub-frames the object was drawn in.
    pub subframes: u64,
    pub dda: DdaCounters,
}

impl ObjectCounters {
    pub(super) fn add(&mut self, o: &ObjectCounters) {
        self.triangles += o.triangles;
        self.culled += o.culled;
        self.clipped += o.clipped;
        self.fragments += o.fragments;
        self.pixels_shaded += o.pixels_shaded;
        self.lighting_evaluations += o.lighting_evaluations;
        self.specular_evaluations += o.specular_evaluations;
        self.cordic_vectors += o.cordic_vectors;
        self.cordic_iterations += o.cordic_iterations;
        self.texture_samples += o.texture_samples;
        self.filter.add(&o.filter);
        self.dda.spans += o.dda.spans;
        self.dda.pixels += o.dda.pixels;
        self.dda.additions += o.dda.additions;
    }
}

/// One object's modes and counters in a frame.
#[derive(Clone, Debug, Serialize)]
pub struct ObjectReport {
    pub name: String,
    pub shading: ShadingMode,
    pub normals: NormalMode,
    pub cordic_iters: Option<u32>,
    /// The configuration hash of the CORDIC core that ran (with `cordic_iters`).
    pub cordic_config: Option<String>,
    pub filter: Option<Filter>,
    /// The configuration hash of the texture filter unit that ran.
    pub texture_config: Option<String>,
    pub moving: bool,
    /// The stages that ran: transform and raster always; one of triangle-, vertex- and
    /// pixel-lighting; specular, cordic, texture and motion-blur only when they did work.
    pub stages: Vec<&'static str>,
    pub counters: ObjectCounters,
}

pub(super) fn stages(shading: ShadingMode, c: &ObjectCounters) -> Vec<&'static str> {
    let mut v = vec!["transform", "raster"];
    v.push(match shading {
        ShadingMode::Flat => "triangle-lighting",
        ShadingMode::Gouraud => "vertex-lighting",
        _ => "pixel-lighting",
    });
    for (name, ran) in [("specular", c.specular_evaluations > 0), ("cordic", c.cordic_vectors > 0), ("texture", c.texture_samples > 0), ("motion-blur", c.subframes > 1)] {
        if ran {
            v.push(name);
        }
    }
    v
}

/// A rendered frame and what it cost.
#[derive(Clone, Debug)]
pub struct RenderedFrame {
    pub frame: Frame,
    /// The frame before clamping and rounding (light adds up here).
    pub linear: Vec<DVec3>,
    pub subframes: u32,
    pub objects: Vec<ObjectReport>,
    /// Per object, with [`RenderOptions::trace`] (else empty).
    pub traces: Vec<UnitTrace>,
}
