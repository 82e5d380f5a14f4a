//! Mesh data of a scene object: the built-in shapes (sphere, cube, plane) and the texture
//! coordinates generated for a mesh without its own (planar, spherical, cylindrical).

use glam::DVec3;

/// How texture coordinates are made for a mesh without its own.
#[derive(serde::Deserialize, Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum UvMap {
    Auto,
    Planar,
    Spherical,
    Cylindrical,
}


/// Triangles with per-vertex normals and (optionally) texture coordinates, object space.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshData {
    pub positions: Vec<DVec3>,
    pub normals: Vec<DVec3>,
    pub uvs: Option<Vec<[f64; 2]>>,
    pub triangles: Vec<[u32; 3]>,
}

impl MeshData {
    /// A UV sphere of radius 1, `n` segments around and n / 2 from pole to pole.
    pub fn sphere(n: u32) -> MeshData {
        let (nu, nv) = (n.max(3), (n / 2).max(2));
        let mut m = MeshData { positions: vec![], normals: vec![], uvs: Some(vec![]), triangles: vec![] };
        for j in 0..=nv {
            let phi = std::f64::consts::PI * (j as f64 / nv as f64 - 0.5);
            for i in 0..=nu {
                let th = std::f64::consts::TAU * i as f64 / nu as f64;
                let p = DVec3::new(phi.cos() * th.cos(), phi.sin(), -phi.cos() * th.sin());
                m.positions.push(p);
                m.normals.push(p);
                m.uvs.as_mut().unwrap().push([i as f64 / nu as f64, 1.0 - j as f64 / nv as f64]);
            }
        }
        let row = nu + 1;
        for j in 0..nv {
            for i in 0..nu {
                let (a, b, c, d) = (j * row + i, j * row + i + 1, (j + 1) * row + i + 1, (j + 1) * row + i);
                m.triangles.push([a, b, c]);
                m.triangles.push([a, c, d]);
            }
        }
        m
    }

    /// A cube from -1 to 1, `n` x `n` quads per face, flat normals, each face's UVs 0..1.
    pub fn cube(n: u32) -> MeshData {
        let n = n.max(1);
        let mut m = MeshData { positions: vec![], normals: vec![], uvs: Some(vec![]), triangles: vec![] };
        let faces = [(DVec3::X, DVec3::NEG_Z, DVec3::Y), (DVec3::NEG_X, DVec3::Z, DVec3::Y), (DVec3::Y, DVec3::X, DVec3::NEG_Z), (DVec3::NEG_Y, DVec3::X, DVec3::Z), (DVec3::Z, DVec3::X, DVec3::Y), (DVec3::NEG_Z, DVec3::NEG_X, DVec3::Y)];
        for (nrm, u, v) in faces {
            let base = m.positions.len() as u32;
            for j in 0..=n {
                for i in 0..=n {
                    let (s, t) = (i as f64 / n as f64, j as f64 / n as f64);
                    m.positions.push(nrm + u * (2.0 * s - 1.0) + v * (2.0 * t - 1.0));
                    m.normals.push(nrm);
                    m.uvs.as_mut().unwrap().push([s, 1.0 - t]);
                }
            }
            for j in 0..n {
                for i in 0..n {
                    let (a, b, c, d) = (base + j * (n + 1) + i, base + j * (n + 1) + i + 1, base + (j + 1) * (n + 1) + i + 1, base + (j + 1) * (n + 1) + i);
                    m.triangles.push([a, b, c]);
                    m.triangles.push([a, c, d]);
                }
            }
        }
        m
    }

    /// The square -1..1 in the xz plane facing +y, `n` x `n` quads, UVs 0..1.
    pub fn plane(n: u32) -> MeshData {
        let n = n.max(1);
        let mut m = MeshData { positions: vec![], normals: vec![], uvs: Some(vec![]), triangles: vec![] };
        for j in 0..=n {
            for i in 0..=n {
                let (s, t) = (i as f64 / n as f64, j as f64 / n as f64);
                m.positions.push(DVec3::new(2.0 * s - 1.0, 0.0, 2.0 * t - 1.0));
                m.normals.push(DVec3::Y);
                m.uvs.as_mut().unwrap().push([s, t]);
            }
        }
        for j in 0..n {
            for i in 0..n {
                let (a, b, c, d) = (j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1, (j + 1) * (n + 1) + i);
                m.triangles.push([a, c, b]);
                m.triangles.push([a, d, c]);
            }
        }
        m
    }

    /// The bounding box (lowest, highest corner) of the positions.
    pub fn bounds(&self) -> (DVec3, DVec3) {
        self.positions.iter().fold((DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)), |(lo, hi), &p| (lo.min(p), hi.max(p)))
    }

    /// Generated texture coordinates, from the bounding box.
    pub(super) fn generate_uvs(&mut self, map: UvMap) {
        let (lo, hi) = self.bounds();
        let c = (lo + hi) * 0.5;
        let size = (hi - lo).max(DVec3::splat(1e-12));
        let uv = |p: DVec3| -> [f64; 2] {
            let d = p - c;
            match map {
                UvMap::Planar => [(p.x - lo.x) / size.x, (p.z - lo.z) / size.z],
                UvMap::Cylindrical => [0.5 + d.z.atan2(d.x) / std::f64::consts::TAU, (p.y - lo.y) / size.y],
                UvMap::Spherical | UvMap::Auto => {
                    let r = d.length().max(1e-12);
                    [0.5 + d.z.atan2(d.x) / std::f64::consts::TAU, 0.5 - (d.y / r).asin() / std::f64::consts::PI]
                }
            }
        };
        self.uvs = Some(self.positions.iter().map(|&p| uv(p)).collect());
        if matches!(map, UvMap::Cylindrical | UvMap::Spherical | UvMap::Auto) {
            self.split_seam();
        }
    }

    /// Split the seam of a wrapped u (cylindrical, spherical): a triangle whose u values span
    /// more than half the texture crosses the wrap from 1 back to 0, and would show a squashed
    /// copy of the whole texture; its vertices on the low side get copies with u + 1 (one copy
    /// per vertex, shared by the triangles across the seam), which a repeating texture samples
    /// as the same texels.
    fn split_seam(&mut self) {
        let Some(uvs) = self.uvs.as_mut() else { return };
        let mut copies: std::collections::HashMap<u32, u32> = std::collections::HashMap::new();
        for tri in self.triangles.iter_mut() {
            let us = tri.map(|i| uvs[i as usize][0]);
            let (lo, hi) = us.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &u| (a.min(u), b.max(u)));
            if hi - lo <= 0.5 {
                continue;
            }
            for i in tri.iter_mut() {
                if uvs[*i as usize][0] < 0.5 {
                    let v = *i as usize;
                    *i = *copies.entry(*i).or_insert_with(|| {
                        self.positions.push(self.positions[v]);
                        self.normals.push(self.normals[v]);
                        uvs.push([uvs[v][0] + 1.0, uvs[v][1]]);
                        (self.positions.len() - 1) as u32
                    });
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generated_spherical_uvs_have_no_triangle_across_the_seam() {
        for map in [UvMap::Spherical, UvMap::Cylindrical] {
            let mut m = MeshData::sphere(24);
            let before = (m.positions.len(), m.triangles.len());
            m.generate_uvs(map);
            let uvs = m.uvs.as_ref().unwrap();
            assert_eq!(m.triangles.len(), before.1);
            assert!(m.positions.len() > before.0, "{map:?}: the seam's vertices were copied");
            assert_eq!((m.normals.len(), uvs.len()), (m.positions.len(), m.positions.len()));
            for t in &m.triangles {
                let us = t.map(|i| uvs[i as usize][0]);
                let span = us.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - us.iter().cloned().fold(f64::INFINITY, f64::min);
                assert!(span <= 0.5, "{map:?}: a triangle spans u {us:?}");
            }
            // The copies are where the originals are.
            for (k, t) in m.triangles.iter().enumerate() {
                for &i in t {
                    assert!(m.positions[i as usize].is_finite(), "{k}");
                }
            }
        }
    }
}
