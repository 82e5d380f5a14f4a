//! A z-buffered rasterizer of Phong-shaded meshes whose per-pixel normals come from a chosen
//! source: f64 linear interpolation and normalization (the reference), spherical
//! interpolation, or the bit-accurate CORDIC vector interpolator. It is what `agr report
//! accuracy` renders the teapot with to show the quality a viewer sees at each precision; the
//! reference and the approximation always come from this same rasterizer.
//!
//! Conventions: a pinhole camera (look-at, vertical field of view); pixel centres at
//! (x + 0.5, y + 0.5), row 0 at the top; scan conversion by the DDA of [`crate::raster`]
//! (edge walking, top-left fill rule: a pixel on a shared edge belongs to exactly one
//! triangle); depth test on the interpolated camera-space z; both windings drawn. Normals are interpolated in screen space
//! (as the paper's DDA does): per scanline, the span's end normals are the barycentric
//! interpolation of the vertex normals at its first and last covered pixel centre, and the
//! pixels between come from the normal source over that span. Shading is Blinn-Phong with
//! one directional light and the viewer at infinity, so H is constant (the paper's
//! assumption d): I = k_a c + k_d max(N.L, 0) c + k_s max(N.H, 0)^s, per channel, clamped,
//! rounded to 8 bits.

use glam::{DMat4, DVec3, DVec4};

use crate::interp::Interp;
use crate::mesh::Mesh;

/// A pinhole camera.
#[derive(Clone, Copy, Debug)]
pub struct Camera {
    pub eye: DVec3,
    pub target: DVec3,
    pub up: DVec3,
    pub fov_y_deg: f64,
    pub width: u32,
    pub height: u32,
}

/// Material and light of the Phong render.
#[derive(Clone, Copy, Debug)]
pub struct Shading {
    pub color: [f64; 3],
    pub ka: f64,
    pub kd: f64,
    pub ks: f64,
    pub shininess: f64,
    /// Direction towards the light, world space.
    pub light: DVec3,
}

impl Default for Shading {
    fn default() -> Self {
        Shading { color: [0.85, 0.55, 0.25], ka: 0.1, kd: 0.7, ks: 0.5, shininess: 30.0, light: DVec3::new(0.4, 0.7, 0.6) }
    }
}

/// Where the per-pixel normals come from.
#[derive(Clone, Debug)]
pub enum NormalSource {
    /// f64 linear interpolation, then normalization: the reference.
    Linear,
    /// f64 spherical interpolation over each span.
    Slerp,
    /// The bit-accurate CORDIC vector interpolator at `iters` iterations.
    Cordic { interp: Box<Interp>, iters: u32 },
}

/// An RGB8 frame, row-major, row 0 at the top.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Frame {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<[u8; 3]>,
}

impl Frame {
    /// PSNR (Eq. 10) against a reference: 10 log10(255^2 / MSE) over every channel of every
    /// pixel; infinite for identical frames.
    pub fn psnr(&self, reference: &Frame) -> f64 {
        assert_eq!((self.width, self.height), (reference.width, reference.height));
        let mut se = 0.0;
        for (a, b) in self.rgb.iter().zip(&reference.rgb) {
            for c in 0..3 {
                let d = a[c] as f64 - b[c] as f64;
                se += d * d;
            }
        }
        let mse = se / (3.0 * self.rgb.len() as f64);
        if mse == 0.0 {
            f64::INFINITY
        } else {
            10.0 * (255.0f64 * 255.0 / mse).log10()
        }
    }
}

/// What a render did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct RenderCounters {
    pub triangles: u64,
    /// Pixel centres covered (before the depth test).
    pub fragments: u64,
    pub pixels_shaded: u64,
    pub spans: u64,
    pub cordic_vectors: u64,
}

/// Render a mesh with per-vertex normals (world space) under `model`.
pub fn render_phong(mesh: &Mesh, normals: &[DVec3], model: DMat4, cam: &Camera, sh: &Shading, src: &NormalSource) -> (Frame, RenderCounters) {
    let (w, h) = (cam.width as usize, cam.height as usize);
    let view = look_at(cam.eye, cam.target, cam.up);
    let aspect = cam.width as f64 / cam.height as f64;
    let tan = (cam.fov_y_deg.to_radians() / 2.0).tan();
    let mv = view * model;
    let normal_m = mv.inverse().transpose();
    let light = (view * DVec4::from((sh.light.normalize(), 0.0))).truncate().normalize();
    let half = (light + DVec3::Z).normalize();
    // Camera space: positions, normals; screen: x right, y down.
    let cs: Vec<DVec3> = mesh.positions.iter().map(|&p| mv.transform_point3(p)).collect();
    let ns: Vec<DVec3> = normals.iter().map(|&n| normal_m.transform_vector3(n).normalize_or_zero()).collect();
    let screen: Vec<Option<(f64, f64)>> = cs
        .iter()
        .map(|&p| {
            if p.z > -0.01 {
                return None;
            }
            let (nx, ny) = (p.x / (-p.z * tan * aspect), p.y / (-p.z * tan));
            Some(((nx + 1.0) * 0.5 * cam.width as f64, (1.0 - ny) * 0.5 * cam.height as f64))
        })
        .collect();
    let mut depth = vec![f64::NEG_INFINITY; w * h];
    let mut rgb = vec![[0u8; 3]; w * h];
    let mut ctr = RenderCounters::default();
    let shade = |n: DVec3| -> [u8; 3] {
        let nl = n.dot(light).max(0.0);
        let nh = n.dot(half).max(0.0);
        let spec = if nl > 0.0 { sh.ks * nh.powf(sh.shininess) } else { 0.0 };
        let mut o = [0u8; 3];
        for c in 0..3 {
            let v = sh.ka * sh.color[c] + sh.kd * nl * sh.color[c] + spec;
            o[c] = (v.clamp(0.0, 1.0) * 255.0).round() as u8;
        }
        o
    };
    let mut dda = crate::raster::DdaCounters::default();
    for t in &mesh.triangles {
        let [ia, ib, ic] = t.map(|i| i as usize);
        let (Some(a), Some(b), Some(c)) = (screen[ia], screen[ib], screen[ic]) else { continue };
        let area = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
        if area.abs() < 1e-12 {
            continue;
        }
        ctr.triangles += 1;
        let sv = |i: usize, p: (f64, f64)| crate::raster::ScreenVertex { x: p.0, y: p.1, attrs: vec![cs[i].z, ns[i].x, ns[i].y, ns[i].z] };
        let (va, vb, vc) = (sv(ia, a), sv(ib, b), sv(ic, c));
        crate::raster::scan_triangle([&va, &vb, &vc], cam.width, cam.height, &mut dda, |span| {
            let n_at = |v: &[f64]| DVec3::new(v[1], v[2], v[3]);
            let steps = span.count;
            let (na, nb) = (n_at(&span.at(0)).normalize_or_zero(), n_at(&span.at(steps - 1)).normalize_or_zero());
            let span_normals: Option<Vec<DVec3>> = match src {
                NormalSource::Linear => None,
                NormalSource::Slerp => Some((0..steps).map(|k| slerp(na, nb, if steps == 1 { 0.0 } else { k as f64 / (steps - 1) as f64 })).collect()),
                NormalSource::Cordic { interp, iters } => {
                    let setup = interp.to_polar(na.to_array()).and_then(|pa| interp.to_polar(nb.to_array()).map(|pb| (pa, pb))).and_then(|(pa, pb)| interp.setup(pa, pb, steps.min(interp.max_steps())));
                    match setup {
                        Ok(s) if steps <= interp.max_steps() => {
                            ctr.cordic_vectors += steps as u64;
                            let core = interp.cordic();
                            Some(interp.emulate_span(&s, *iters).iter().map(|o| DVec3::new(core.output_value(o[0]), core.output_value(o[1]), core.output_value(o[2]))).collect())
                        }
                        _ => None,
                    }
                }
            };
            ctr.spans += 1;
            ctr.fragments += steps as u64;
            let y = span.y as usize;
            span.walk(|x, at| {
                let i = y * w + x as usize;
                if at[0] <= depth[i] {
                    return;
                }
                depth[i] = at[0];
                let n = match &span_normals {
                    Some(v) => v[(x - span.x0) as usize],
                    None => n_at(at).normalize_or_zero(),
                };
                rgb[i] = shade(n);
                ctr.pixels_shaded += 1;
            });
        });
    }
    (Frame { width: cam.width, height: cam.height, rgb }, ctr)
}

/// The right-handed view matrix: the camera at `eye` looks down its -z axis at `target`.
pub fn look_at(eye: DVec3, target: DVec3, up: DVec3) -> DMat4 {
    let f = (target - eye).normalize();
    let s = f.cross(up).normalize();
    let u = s.cross(f);
    DMat4::from_cols(
        DVec4::new(s.x, u.x, -f.x, 0.0),
        DVec4::new(s.y, u.y, -f.y, 0.0),
        DVec4::new(s.z, u.z, -f.z, 0.0),
        DVec4::new(-s.dot(eye), -u.dot(eye), f.dot(eye), 1.0),
    )
}

/// Spherical interpolation of unit vectors (the shorter arc; a, b when they coincide).
pub fn slerp(a: DVec3, b: DVec3, t: f64) -> DVec3 {
    let d = a.dot(b).clamp(-1.0, 1.0);
    let om = d.acos();
    if om < 1e-9 {
        return a;
    }
    let s = om.sin();
    if s.abs() < 1e-9 {
        return (a * (1.0 - t) + b * t).normalize_or_zero();
    }
    a * (((1.0 - t) * om).sin() / s) + b * ((t * om).sin() / s)
}

/// The teapot view of the reports: the mesh centred, seen from the front-left and above.
pub fn teapot_view(mesh: &Mesh, width: u32, height: u32) -> (DMat4, Camera) {
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for &p in &mesh.positions {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    let centre = (lo + hi) * 0.5;
    let radius = (hi - lo).length() * 0.5;
    let model = DMat4::from_translation(-centre);
    let eye = DVec3::new(-0.9, 0.8, 1.6).normalize() * radius * 2.1;
    (model, Camera { eye, target: DVec3::ZERO, up: DVec3::Y, fov_y_deg: 45.0, width, height })
}

/// Save a frame as PNG, atomically (temporary file, then rename).
pub fn save_png(frame: &Frame, path: &std::path::Path) -> Result<(), image::ImageError> {
    let mut img = image::RgbImage::new(frame.width, frame.height);
    for (i, p) in frame.rgb.iter().enumerate() {
        img.put_pixel(i as u32 % frame.width, i as u32 / frame.width, image::Rgb(*p));
    }
    let tmp = path.with_extension("agr-tmp.png");
    img.save(&tmp)?;
    std::fs::rename(&tmp, path).map_err(image::ImageError::IoError)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad() -> Mesh {
        // Two triangles sharing a diagonal, a unit square in the z = 0 plane.
        Mesh {
            positions: vec![DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, -1.0, 0.0), DVec3::new(1.0, 1.0, 0.0), DVec3::new(-1.0, 1.0, 0.0)],
            triangles: vec![[0, 1, 2], [0, 2, 3]],
        }
    }

    #[test]
    fn shared_edges_are_covered_once_and_a_flat_quad_has_one_colour() {
        let m = quad();
        let n = vec![DVec3::Z; 4];
        let cam = Camera { eye: DVec3::new(0.0, 0.0, 3.0), target: DVec3::ZERO, up: DVec3::Y, fov_y_deg: 60.0, width: 64, height: 48 };
        let sh = Shading { light: DVec3::Z, ..Default::default() };
        let (f, c) = render_phong(&m, &n, DMat4::IDENTITY, &cam, &sh, &NormalSource::Linear);
        let lit: Vec<&[u8; 3]> = f.rgb.iter().filter(|p| **p != [0, 0, 0]).collect();
        assert_eq!(lit.len() as u64, c.fragments, "no pixel covered twice along the shared diagonal");
        // No gaps: every row's lit pixels are contiguous, and so are the lit rows.
        let rows: Vec<Vec<usize>> = (0..48).map(|y| (0..64).filter(|&x| f.rgb[y * 64 + x] != [0, 0, 0]).collect()).collect();
        let lit_rows: Vec<usize> = (0..48).filter(|&y| !rows[y].is_empty()).collect();
        assert_eq!(lit_rows.len(), lit_rows.last().unwrap() - lit_rows[0] + 1);
        for y in &lit_rows {
            let r = &rows[*y];
            assert_eq!(r.len(), r.last().unwrap() - r[0] + 1, "row {y} has a gap");
            assert_eq!(r.len(), rows[lit_rows[0]].len(), "a square");
        }
        // N = L = H = Z: k_a c + k_d c + k_s.
        let want: Vec<u8> = (0..3).map(|k| ((sh.ka * sh.color[k] + sh.kd * sh.color[k] + sh.ks).clamp(0.0, 1.0) * 255.0).round() as u8).collect();
        assert!(lit.iter().all(|p| p.to_vec() == want));
        // The square's screen size: 2 / (2 tan 30 deg * 3) of the height.
        let side = 48.0 / (3.0 * (30f64.to_radians()).tan());
        assert!((lit.len() as f64 - side * side).abs() < 2.0 * side + 4.0, "{} vs {}", lit.len(), side * side);
    }

    #[test]
    fn psnr_of_identical_frames_is_infinite_and_eq_10_otherwise() {
        let a = Frame { width: 2, height: 1, rgb: vec![[10, 20, 30], [40, 50, 60]] };
        let mut b = a.clone();
        assert_eq!(a.psnr(&b), f64::INFINITY);
        b.rgb[0][0] = 13;
        let mse = 9.0 / 6.0;
        assert!((a.psnr(&b) - 10.0 * (65025.0f64 / mse).log10()).abs() < 1e-12);
    }
}
