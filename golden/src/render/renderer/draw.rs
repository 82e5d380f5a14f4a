//! Drawing one object into a band's colour and depth: the modes it is drawn in, near-plane
//! clipping, the rasterizer's spans, the CORDIC normals of a band in one batch, and the shading
//! of each span.

use crate::cordic::AnglePorts;
use glam::{DVec3, DVec4};
use rayon::prelude::*;

use crate::cordic::CordicInput;
use crate::raster::{scan_triangle_rows, DdaCounters, ScreenVertex};
use crate::render::slerp;
use crate::scene::{GouraudSpecular, Light, NormalMode, Object, Scene, ShadingMode};
use crate::texture::{Filter, FilterUnit, Lod, Sampler};

/// Camera-space near plane.
use super::options::{ObjectCounters, RenderOptions, UnitTrace, BAND_ROWS, NEAR};

/// The modes an object is drawn with (its own, or the reference's).
#[derive(Clone, Debug)]
pub(super) struct Modes<'a> {
    pub(super) shading: ShadingMode,
    pub(super) normals: NormalMode,
    pub(super) sampler: Option<Sampler>,
    pub(super) obj: &'a Object,
}

pub(super) fn modes<'a>(o: &'a Object, opts: &RenderOptions) -> Modes<'a> {
    if opts.reference {
        let sampler = o.material.texture.as_ref().map(|(_, s)| {
            let mut cfg = s.unit.config().clone();
            cfg.weight_threshold = 0;
            cfg.merge_msbs = 0;
            Sampler { unit: FilterUnit::new(cfg).expect("a valid unit without reductions stays valid"), filter: Filter::Trilinear, wrap: s.wrap }
        });
        Modes { shading: ShadingMode::Phong, normals: NormalMode::Linear, sampler, obj: o }
    } else {
        Modes { shading: o.shading, normals: o.normals, sampler: o.material.texture.as_ref().map(|(_, s)| s.clone()), obj: o }
    }
}

/// A vertex after the camera transform: position, and the attributes clipping carries.
#[derive(Clone, Debug)]
struct CamVertex {
    p: DVec3,
    n: DVec3,
    uv: [f64; 2],
    /// Gouraud light intensity (rgb).
    light: DVec3,
    /// Gouraud specular colour (rgb; zero unless `gouraud_specular = "vertex"`).
    spec: DVec3,
}

fn lerp_v(a: &CamVertex, b: &CamVertex, t: f64) -> CamVertex {
    CamVertex { p: a.p.lerp(b.p, t), n: a.n.lerp(b.n, t), uv: [a.uv[0] + (b.uv[0] - a.uv[0]) * t, a.uv[1] + (b.uv[1] - a.uv[1]) * t], light: a.light.lerp(b.light, t), spec: a.spec.lerp(b.spec, t) }
}

/// Clip a triangle against z = -NEAR (Sutherland-Hodgman): 0, 3 or 4 vertices.
fn clip_near(tri: [CamVertex; 3]) -> Vec<CamVertex> {
    let inside = |v: &CamVertex| v.p.z <= -NEAR;
    if tri.iter().all(inside) {
        return tri.to_vec();
    }
    let mut out = Vec::with_capacity(4);
    for k in 0..3 {
        let (a, b) = (&tri[k], &tri[(k + 1) % 3]);
        if inside(a) {
            out.push(a.clone());
        }
        if inside(a) != inside(b) {
            let t = (-NEAR - a.p.z) / (b.p.z - a.p.z);
            out.push(lerp_v(a, b, t));
        }
    }
    out
}

/// The lights in camera space.
#[derive(Clone, Copy, Debug)]
enum CamLight {
    Dir { l: DVec3, h: DVec3, color: DVec3 },
    Point { pos: DVec3, color: DVec3 },
}

struct Shader<'a> {
    lights: Vec<CamLight>,
    view_dir: DVec3,
    ambient: f64,
    m: &'a crate::scene::Material,
    fast: bool,
}

impl Shader<'_> {
    /// A light's L, H and colour at camera-space point p.
    fn towards(&self, l: &CamLight, p: DVec3) -> (DVec3, DVec3, DVec3) {
        match *l {
            CamLight::Dir { l, h, color } => (l, h, color),
            CamLight::Point { pos, color } => {
                let lv = (pos - p).normalize_or_zero();
                (lv, (lv + self.view_dir).normalize_or_zero(), color)
            }
        }
    }

    /// Eq. 1 with N.H; `spec` false for Gouraud's vertex intensities (which leave out the
    /// colour too: it is applied per pixel).
    fn eval(&self, n: DVec3, p: DVec3, color: DVec3, spec: bool, ctr: &mut ObjectCounters) -> DVec3 {
        let mut i = color * (self.m.ka * self.ambient);
        for l in &self.lights {
            let (lv, hv, lc) = self.towards(l, p);
            ctr.lighting_evaluations += 1;
            let nl = n.dot(lv);
            if nl <= 0.0 {
                continue;
            }
            let mut c = color * (self.m.kd * nl);
            if spec && self.m.ks > 0.0 {
                ctr.specular_evaluations += 1;
                c += DVec3::splat(self.m.ks * self.power(n.dot(hv).max(0.0)));
            }
            i += c * lc;
        }
        i
    }

    /// Eq. 1's specular term alone (the lights that face the surface), for OpenGL-style
    /// Gouraud vertices; the lighting evaluation itself is counted by [`Shader::eval`].
    fn specular(&self, n: DVec3, p: DVec3, ctr: &mut ObjectCounters) -> DVec3 {
        let mut i = DVec3::ZERO;
        if self.m.ks <= 0.0 {
            return i;
        }
        for l in &self.lights {
            let (lv, hv, lc) = self.towards(l, p);
            if n.dot(lv) <= 0.0 {
                continue;
            }
            ctr.specular_evaluations += 1;
            i += DVec3::splat(self.m.ks * self.power(n.dot(hv).max(0.0))) * lc;
        }
        i
    }

    /// The specular power of t = N.H: t^s, or Eq. 11 (Schlick's form) for Fast Phong.
    fn power(&self, t: f64) -> f64 {
        let s = self.m.shininess;
        if self.fast { t / (s - s * t + t) } else { t.powf(s) }
    }
}

/// Draw one object at time t into colour and depth (bands in parallel).
pub(super) fn draw_object(scene: &Scene, md: &Modes, t: f64, color: &mut [DVec3], depth: &mut [f64], ctr: &mut ObjectCounters, trace: Option<&mut UnitTrace>) {
    let o = md.obj;
    let cam = &scene.camera;
    let (w, h) = (cam.width, cam.height);
    let view = cam.view(t);
    let model = o.model(t);
    let mv = view * model;
    let nm = mv.inverse().transpose();
    // A mirroring transform (negative determinant: an odd number of negative scales) turns
    // every triangle's winding around: its front faces wind clockwise on screen.
    let mirrored = mv.determinant() < 0.0;
    let centre = mv.transform_point3(DVec3::ZERO);
    let view_dir = (-centre).normalize_or_zero();
    let lights: Vec<CamLight> = scene
        .lights
        .iter()
        .map(|l| match *l {
            Light::Directional { direction, color } => {
                let lv = (view * DVec4::from((direction, 0.0))).truncate().normalize();
                CamLight::Dir { l: lv, h: (lv + view_dir).normalize_or_zero(), color }
            }
            Light::Point { position, color } => CamLight::Point { pos: view.transform_point3(position), color },
        })
        .collect();
    let shader = Shader { lights, view_dir, ambient: scene.ambient, m: &o.material, fast: md.shading == ShadingMode::FastPhong };
    let mesh = &o.mesh;
    let tan = (cam.fov_deg.to_radians() / 2.0).tan();
    let aspect = w as f64 / h as f64;
    let gouraud = md.shading == ShadingMode::Gouraud;
    let vertex_spec = gouraud && o.gouraud_specular == GouraudSpecular::Vertex;
    // Vertices in camera space; Gouraud intensities per vertex.
    let mut vctr = ObjectCounters::default();
    let verts: Vec<CamVertex> = (0..mesh.positions.len())
        .map(|i| {
            let p = mv.transform_point3(mesh.positions[i]);
            let n = nm.transform_vector3(mesh.normals[i]).normalize_or_zero();
            let uv = mesh.uvs.as_ref().map(|u| [u[i][0] * o.material.uv_scale[0], u[i][1] * o.material.uv_scale[1]]).unwrap_or([0.0, 0.0]);
            let light = if gouraud { shader.eval(n, p, DVec3::ONE, false, &mut vctr) } else { DVec3::ZERO };
            let spec = if vertex_spec { shader.specular(n, p, &mut vctr) } else { DVec3::ZERO };
            CamVertex { p, n, uv, light, spec }
        })
        .collect();
    ctr.add(&vctr);
    // Triangle setup: cull, clip, project.
    struct Setup {
        v: [ScreenVertex; 3],
        flat: Option<DVec3>,
        /// Screen-space gradients of (u iw, v iw, iw): d/dx, d/dy.
        grad: [[f64; 2]; 3],
    }
    let project = |v: &CamVertex| -> ScreenVertex {
        let iw = 1.0 / -v.p.z;
        let x = (v.p.x * iw / (tan * aspect) + 1.0) * 0.5 * w as f64;
        let y = (1.0 - v.p.y * iw / tan) * 0.5 * h as f64;
        let mut attrs = vec![iw, v.n.x, v.n.y, v.n.z, v.uv[0] * iw, v.uv[1] * iw, v.light.x, v.light.y, v.light.z, v.p.x * iw, v.p.y * iw, v.p.z * iw];
        // The specular colour is a DDA attribute only where it is used (its additions count).
        if vertex_spec {
            attrs.extend([v.spec.x, v.spec.y, v.spec.z]);
        }
        ScreenVertex { x, y, attrs }
    };
    let mut setups = Vec::new();
    for tri in &mesh.triangles {
        ctr.triangles += 1;
        let [a, b, c] = tri.map(|i| verts[i as usize].clone());
        let face = (b.p - a.p).cross(c.p - a.p);
        let face = if mirrored { -face } else { face };
        if o.cull_back && face.dot(a.p) >= 0.0 {
            ctr.culled += 1;
            continue;
        }
        let flat = if md.shading == ShadingMode::Flat {
            let n = face.normalize_or_zero();
            let n = if n.dot(-a.p) < 0.0 { -n } else { n };
            Some(n)
        } else {
            None
        };
        let poly = clip_near([a, b, c]);
        if poly.len() < 3 {
            continue;
        }
        if poly.len() == 4 || poly.iter().any(|v| v.p.z > -NEAR * 1.0000001) {
            ctr.clipped += 1;
        }
        for k in 1..poly.len() - 1 {
            let sv = [project(&poly[0]), project(&poly[k]), project(&poly[k + 1])];
            let (x0, y0) = (sv[0].x, sv[0].y);
            let (dx1, dy1, dx2, dy2) = (sv[1].x - x0, sv[1].y - y0, sv[2].x - x0, sv[2].y - y0);
            let det = dx1 * dy2 - dx2 * dy1;
            if det.abs() < 1e-12 {
                continue;
            }
            let grad = [4usize, 5, 0].map(|a| {
                let (d1, d2) = (sv[1].attrs[a] - sv[0].attrs[a], sv[2].attrs[a] - sv[0].attrs[a]);
                [(d1 * dy2 - d2 * dy1) / det, (dx1 * d2 - dx2 * d1) / det]
            });
            let flat_color = flat.map(|n| {
                let centroid = (poly[0].p + poly[k].p + poly[k + 1].p) / 3.0;
                let mut c2 = ObjectCounters::default();
                let col = shader.eval(n, centroid, o.material.color, true, &mut c2);
                ctr.lighting_evaluations += c2.lighting_evaluations;
                ctr.specular_evaluations += c2.specular_evaluations;
                col
            });
            setups.push(Setup { v: sv, flat: flat_color, grad });
        }
    }
    // Each band's triangles, in order: those whose rows meet it (the others draw nothing there).
    let n_bands = h.div_ceil(BAND_ROWS) as usize;
    let mut in_band: Vec<Vec<usize>> = vec![Vec::new(); n_bands];
    for (t, s) in setups.iter().enumerate() {
        if let Some((first, end)) = crate::raster::triangle_rows([&s.v[0], &s.v[1], &s.v[2]]) {
            let (first, end) = (first.max(0), end.min(h as i64));
            if first < end {
                for band in &mut in_band[(first / BAND_ROWS as i64) as usize..=((end - 1) / BAND_ROWS as i64) as usize] {
                    band.push(t);
                }
            }
        }
    }
    // Bands in parallel.
    let rows = BAND_ROWS as usize * w as usize;
    let tracing = trace.is_some();
    // Slerp and CORDIC normals are computed per span ahead of the shading (band_normals).
    let per_span_normals = matches!(md.shading, ShadingMode::Phong | ShadingMode::FastPhong) && (md.normals == NormalMode::Slerp || (md.normals == NormalMode::Cordic && o.cordic.is_some()));
    let mut bands: Vec<(ObjectCounters, UnitTrace)> = color
        .par_chunks_mut(rows)
        .zip(depth.par_chunks_mut(rows))
        .enumerate()
        .map(|(b, (col, dep))| {
            let mut bc = ObjectCounters::default();
            let mut bt = UnitTrace::default();
            let mut dda = DdaCounters::default();
            let y_lo = b as u32 * BAND_ROWS;
            let y_hi = (y_lo + BAND_ROWS).min(h);
            // Two passes over the band's spans: first every span's normals (the CORDIC steps
            // of all of them in one batch), then the shading, in the same order as one pass.
            if !per_span_normals {
                for s in in_band[b].iter().map(|&t| &setups[t]) {
                    scan_triangle_rows([&s.v[0], &s.v[1], &s.v[2]], w, y_lo, y_hi, &mut dda, |span| {
                        shade_span(md, &shader, s.flat, &s.grad, span, y_lo, w, col, dep, &mut bc, None, tracing.then_some(&mut bt));
                    });
                }
                bc.dda = dda;
                return (bc, bt);
            }
            let mut spans = BandSpans::default();
            for &t in &in_band[b] {
                let s = &setups[t];
                scan_triangle_rows([&s.v[0], &s.v[1], &s.v[2]], w, y_lo, y_hi, &mut dda, |span| spans.push(t, span));
            }
            let normals = band_normals(md, &spans, &mut bc, tracing.then_some(&mut bt));
            for (k, (t, span)) in spans.iter().enumerate() {
                let s = &setups[t];
                shade_span(md, &shader, s.flat, &s.grad, &span, y_lo, w, col, dep, &mut bc, normals.as_ref().map(|n| &n.values[n.ranges[k].clone()]), tracing.then_some(&mut bt));
            }
            bc.dda = dda;
            (bc, bt)
        })
        .collect();
    for (b, _) in &bands {
        ctr.add(b);
    }
    if let Some(tr) = trace {
        for (_, bt) in bands.iter_mut() {
            tr.append(bt);
        }
    }
}

/// The spans of a band, in scan order: (triangle, y, x0, count) and their attributes (start
/// and step, one arena).
#[derive(Default)]
struct BandSpans {
    spans: Vec<(usize, u32, u32, u32)>,
    attrs: Vec<f64>,
    n: usize,
}

impl BandSpans {
    fn push(&mut self, triangle: usize, s: &crate::raster::Span) {
        self.n = s.start.len();
        self.spans.push((triangle, s.y, s.x0, s.count));
        self.attrs.extend_from_slice(s.start);
        self.attrs.extend_from_slice(s.step);
    }

    fn iter(&self) -> impl Iterator<Item = (usize, crate::raster::Span<'_>)> {
        let n = self.n;
        self.spans.iter().enumerate().map(move |(k, &(t, y, x0, count))| {
            let a = &self.attrs[2 * n * k..2 * n * (k + 1)];
            (t, crate::raster::Span { y, x0, count, start: &a[..n], step: &a[n..] })
        })
    }
}

/// Every span's per-pixel normals, one slice per span (`ranges`), for Phong with slerp or
/// CORDIC normals (None otherwise: the shading normalizes the interpolated normal).
struct BandNormals {
    values: Vec<DVec3>,
    ranges: Vec<std::ops::Range<usize>>,
}

/// A piece of a span's CORDIC normals: its steps from the batch, or f64 normals where the
/// vector interpolator refused the piece.
enum Piece {
    Cordic(std::ops::Range<usize>),
    Fallback(u32, u32),
}

/// The interpolated (unnormalized) normal at pixel k of a span: attributes 1..=3 of
/// [`crate::raster::Span::at`], without building the whole attribute vector.
fn normal_at(span: &crate::raster::Span, k: u32) -> DVec3 {
    let c = |j: usize| span.start[j] + span.step[j] * k as f64;
    DVec3::new(c(1), c(2), c(3))
}

fn band_normals(md: &Modes, spans: &BandSpans, ctr: &mut ObjectCounters, trace: Option<&mut UnitTrace>) -> Option<BandNormals> {
    let o = md.obj;
    let phong = matches!(md.shading, ShadingMode::Phong | ShadingMode::FastPhong);
    if !phong || md.normals == NormalMode::Linear {
        return None;
    }
    let mut values = Vec::new();
    let mut ranges = Vec::with_capacity(spans.spans.len());
    match (md.normals, &o.cordic) {
        (NormalMode::Slerp, _) => {
            for (_, span) in spans.iter() {
                let steps = span.count;
                let (na, nb) = (normal_at(&span, 0).normalize_or_zero(), normal_at(&span, steps - 1).normalize_or_zero());
                let from = values.len();
                values.extend((0..steps).map(|k| slerp(na, nb, if steps == 1 { 0.0 } else { k as f64 / (steps - 1) as f64 })));
                ranges.push(from..values.len());
            }
        }
        (NormalMode::Cordic, Some((interp, iters))) => {
            let core = interp.cordic();
            let axis = o.pole_axis;
            let max = interp.max_steps();
            // Pass 1: each span cut into pieces no longer than the step counter; the end
            // normals of every piece through the vectoring in one batch; each piece's CORDIC
            // inputs appended to one batch (in scan order: the trace's order).
            let mut cuts: Vec<(usize, u32, u32)> = Vec::new();
            let mut ends: Vec<[f64; 3]> = Vec::new();
            for (k, (_, span)) in spans.iter().enumerate() {
                let steps = span.count;
                let mut k0 = 0;
                while k0 < steps {
                    let k1 = (k0 + max).min(steps);
                    cuts.push((k, k0, k1));
                    ends.push(axis.to_frame(normal_at(&span, k0).normalize_or_zero().to_array()));
                    ends.push(axis.to_frame(normal_at(&span, k1 - 1).normalize_or_zero().to_array()));
                    k0 = k1;
                }
                ctr.cordic_vectors += steps as u64;
                ctr.cordic_iterations += steps as u64 * *iters as u64;
            }
            let mut polar = Vec::new();
            interp.to_polar_batch(&ends, &mut polar);
            let mut inputs: Vec<CordicInput> = Vec::new();
            let mut pieces: Vec<Vec<Piece>> = (0..spans.spans.len()).map(|_| Vec::new()).collect();
            for (j, &(k, k0, k1)) in cuts.iter().enumerate() {
                match polar[2 * j].zip(polar[2 * j + 1]).and_then(|(pa, pb)| interp.setup(pa, pb, k1 - k0).ok()) {
                    Some(s) => {
                        let from = inputs.len();
                        inputs.extend(interp.span_inputs(&s, *iters));
                        pieces[k].push(Piece::Cordic(from..inputs.len()));
                    }
                    None => pieces[k].push(Piece::Fallback(k0, k1)),
                }
            }
            let results = interp.emulate_inputs(&inputs);
            if let Some(tr) = trace {
                tr.cordic.extend_from_slice(&inputs);
            }
            // Pass 2: the normals of every span, piece by piece.
            for ((_, span), p) in spans.iter().zip(&pieces) {
                let from = values.len();
                for piece in p {
                    match piece {
                        Piece::Cordic(r) => values.extend(results[r.clone()].iter().map(|v| DVec3::from_array(axis.from_frame([core.output_value(v[0]), core.output_value(v[1]), core.output_value(v[2])])))),
                        Piece::Fallback(k0, k1) => values.extend((*k0..*k1).map(|k| normal_at(&span, k).normalize_or_zero())),
                    }
                }
                ranges.push(from..values.len());
            }
        }
        _ => return None,
    }
    Some(BandNormals { values, ranges })
}

#[allow(clippy::too_many_arguments)]
fn shade_span(md: &Modes, shader: &Shader, flat: Option<DVec3>, grad: &[[f64; 2]; 3], span: &crate::raster::Span, y_lo: u32, w: u32, col: &mut [DVec3], dep: &mut [f64], ctr: &mut ObjectCounters, span_normals: Option<&[DVec3]>, mut trace: Option<&mut UnitTrace>) {
    let o = md.obj;
    let n_at = |a: &[f64]| DVec3::new(a[1], a[2], a[3]);
    let steps = span.count;
    let yl = (span.y - y_lo) as usize;
    let tex = o.material.texture.as_ref().zip(md.sampler.as_ref());
    ctr.fragments += steps as u64;
    span.walk(|x, a| {
        let i = yl * w as usize + x as usize;
        let iw = a[0];
        if iw <= dep[i] {
            return;
        }
        dep[i] = iw;
        ctr.pixels_shaded += 1;
        let mut base = o.material.color;
        if let Some(((texture, _), sampler)) = tex {
            let (u, v) = (a[4] / iw, a[5] / iw);
            let d = |g: [f64; 2], num: f64| -> [f64; 2] { [(g[0] * iw - num * grad[2][0]) / (iw * iw), (g[1] * iw - num * grad[2][1]) / (iw * iw)] };
            let (du, dv) = (d(grad[0], a[4]), d(grad[1], a[5]));
            let lod = Lod::Derivatives { ds_dx: du[0], dt_dx: dv[0], ds_dy: du[1], dt_dy: dv[1] };
            // Sampler::sample, with the footprint kept for the trace.
            if let Ok(f) = sampler.footprint(texture, u, v, lod) {
                if let Some(tr) = trace.as_deref_mut() {
                    tr.texture.push(f);
                }
                let t = sampler.filter_footprint(&f, &mut ctr.filter);
                ctr.texture_samples += 1;
                let max = ((1u32 << texture.bits) - 1) as f64;
                let tc = if texture.channels == 1 { DVec3::splat(t[0] as f64 / max) } else { DVec3::new(t[0] as f64, t[1] as f64, t[2] as f64) / max };
                base *= tc;
            }
        }
        let c = match md.shading {
            ShadingMode::Flat => {
                let f = flat.unwrap_or(DVec3::ZERO);
                // The flat colour was evaluated with the material colour; a texture modulates it.
                if tex.is_some() { f * base / o.material.color.max(DVec3::splat(1e-12)) } else { f }
            }
            ShadingMode::Gouraud if a.len() > 12 => DVec3::new(a[6], a[7], a[8]) * base + DVec3::new(a[12], a[13], a[14]),
            ShadingMode::Gouraud => DVec3::new(a[6], a[7], a[8]) * base,
            _ => {
                let n = match span_normals {
                    Some(v) => v[(x - span.x0) as usize],
                    None => n_at(a).normalize_or_zero(),
                };
                let p = DVec3::new(a[9], a[10], a[11]) / iw;
                shader.eval(n, p, base, true, ctr)
            }
        };
        col[i] = c;
    });
}
