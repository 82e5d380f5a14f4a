//! The paper's Fig. 14 on a real mesh: the distribution of the angle gamma between the two
//! vertex normals of every edge, and, per gamma bin, how far the interpolated normals stray
//! from spherical interpolation (the CORDIC interpolator, the exact f64 polar path, and
//! linear interpolation plus normalization), at the same parameter t = k / (n - 1).

use crate::cordic::AnglePorts;
use glam::DVec3;
use serde::Serialize;

use crate::interp::reference::{angle_between, nlerp, polar_path, slerp};
use crate::interp::Interp;
use crate::mesh::Mesh;

/// One gamma bin (degrees, [lo, hi)).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct GammaBin {
    pub lo_deg: f64,
    pub hi_deg: f64,
    pub edges: u64,
    pub fraction: f64,
    pub cumulative: f64,
    /// Largest and mean (over edges) of the largest deviation along the edge, degrees.
    pub cordic_max_deg: f64,
    pub cordic_mean_deg: f64,
    pub polar_max_deg: f64,
    pub nlerp_max_deg: f64,
}

/// The whole report.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct GammaReport {
    /// The axis of the polar angles' poles (the mesh's own axes; `view` is its z).
    pub pole_axis: crate::scene::PoleAxis,
    pub edges: u64,
    /// Edges skipped because a vertex normal vanished.
    pub skipped: u64,
    pub steps: u32,
    pub iters: u32,
    pub bins: Vec<GammaBin>,
    /// Fraction of edges with gamma below 30 degrees (the paper: over 90% on its teapot).
    pub below_30_deg: f64,
}

/// Measure every edge of a mesh with spans of `steps` steps at `iters` CORDIC iterations, the
/// polar angles' poles on `axis` of the mesh (the normals relabelled into the interpolator's
/// frame first: a rotation, so every angle between vectors is the same in either frame).
pub fn gamma_report(it: &Interp, mesh: &Mesh, steps: u32, iters: u32, bin_deg: f64, axis: crate::scene::PoleAxis) -> Result<GammaReport, crate::InputError> {
    let c = it.cordic();
    let normals: Vec<Option<DVec3>> = mesh.vertex_normals().into_iter().map(|n| n.map(|n| DVec3::from_array(axis.to_frame(n.to_array())))).collect();
    let polars: Vec<Option<crate::interp::Polar>> = normals.iter().map(|n| n.and_then(|n| it.to_polar(n.to_array()).ok())).collect();
    let nbins = (180.0 / bin_deg).ceil() as usize;
    let mut bins: Vec<GammaBin> = (0..nbins)
        .map(|b| GammaBin { lo_deg: b as f64 * bin_deg, hi_deg: ((b + 1) as f64 * bin_deg).min(180.0), ..Default::default() })
        .collect();
    let mut rep = GammaReport { pole_axis: axis, steps, iters, ..Default::default() };
    let polar_f64 = |n: DVec3| (n.y.atan2(n.x), n.z.clamp(-1.0, 1.0).asin());
    for (a, b) in mesh.edges() {
        let (Some(na), Some(nb), Some(pa), Some(pb)) = (normals[a as usize], normals[b as usize], polars[a as usize], polars[b as usize]) else {
            rep.skipped += 1;
            continue;
        };
        let gamma = angle_between(na, nb).to_degrees();
        let span = it.setup(pa, pb, steps)?;
        let out = it.emulate_span(&span, iters);
        let ((ta, fa), (tb, fb)) = (polar_f64(na), polar_f64(nb));
        let (mut dc, mut dp, mut dn) = (0.0f64, 0.0f64, 0.0f64);
        for (k, v) in out.iter().enumerate() {
            let t = if steps == 1 { 0.0 } else { k as f64 / (steps - 1) as f64 };
            let s = slerp(na, nb, t);
            let d = DVec3::new(c.output_value(v[0]), c.output_value(v[1]), c.output_value(v[2]));
            dc = dc.max(angle_between(d, s));
            dp = dp.max(angle_between(polar_path(ta, fa, tb, fb, t), s));
            dn = dn.max(angle_between(nlerp(na, nb, t), s));
        }
        let bin = &mut bins[((gamma / bin_deg) as usize).min(nbins - 1)];
        bin.edges += 1;
        bin.cordic_max_deg = bin.cordic_max_deg.max(dc.to_degrees());
        bin.cordic_mean_deg += dc.to_degrees();
        bin.polar_max_deg = bin.polar_max_deg.max(dp.to_degrees());
        bin.nlerp_max_deg = bin.nlerp_max_deg.max(dn.to_degrees());
        rep.edges += 1;
        if gamma < 30.0 {
            rep.below_30_deg += 1.0;
        }
    }
    let total = rep.edges.max(1) as f64;
    let mut cum = 0.0;
    for b in &mut bins {
        if b.edges > 0 {
            b.cordic_mean_deg /= b.edges as f64;
        }
        b.fraction = b.edges as f64 / total;
        cum += b.fraction;
        b.cumulative = cum;
    }
    rep.below_30_deg /= total;
    // Drop the empty tail.
    while bins.last().is_some_and(|b| b.edges == 0) {
        bins.pop();
    }
    rep.bins = bins;
    Ok(rep)
}
