//! Triangle meshes from OBJ files (through `tobj`), with area-weighted vertex normals.

use std::collections::HashMap;
use std::path::Path;

use glam::DVec3;
use thiserror::Error;

/// A mesh that could not be read; the message names the file.
#[derive(Debug, Error)]
#[error("{path}: {message}")]
pub struct MeshError {
    pub path: String,
    pub message: String,
}

/// Positions and triangles (indices into positions), and the file's own vertex normals and
/// texture coordinates when every model of it has them.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Mesh {
    pub positions: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
    pub normals: Option<Vec<DVec3>>,
    pub uvs: Option<Vec<[f64; 2]>>,
}

impl Mesh {
    /// Load every model of an OBJ file into one mesh (faces triangulated).
    pub fn load_obj(path: &Path) -> Result<Mesh, MeshError> {
        let err = |m: String| MeshError { path: path.display().to_string(), message: m };
        let opts = tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() };
        let (models, _) = tobj::load_obj(path, &opts).map_err(|e| err(e.to_string()))?;
        let mut mesh = Mesh::default();
        let has_n = !models.is_empty() && models.iter().all(|m| !m.mesh.normals.is_empty());
        let has_uv = !models.is_empty() && models.iter().all(|m| !m.mesh.texcoords.is_empty());
        let (mut normals, mut uvs) = (Vec::new(), Vec::new());
        for m in models {
            let base = mesh.positions.len() as u32;
            let p = &m.mesh.positions;
            mesh.positions.extend(p.chunks_exact(3).map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64)));
            if has_n {
                normals.extend(m.mesh.normals.chunks_exact(3).map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64).normalize_or_zero()));
            }
            if has_uv {
                uvs.extend(m.mesh.texcoords.chunks_exact(2).map(|c| [c[0] as f64, 1.0 - c[1] as f64]));
            }
            for t in m.mesh.indices.chunks_exact(3) {
                mesh.triangles.push([base + t[0], base + t[1], base + t[2]]);
            }
        }
        if mesh.triangles.is_empty() {
            return Err(err("no triangles".into()));
        }
        if let Some(k) = mesh.positions.iter().position(|p| !p.is_finite()) {
            return Err(err(format!("vertex {} has a coordinate that is not a finite number ({:?})", k + 1, mesh.positions[k].to_array())));
        }
        if has_n && normals.len() == mesh.positions.len() {
            mesh.normals = Some(normals);
        }
        if has_uv && uvs.len() == mesh.positions.len() {
            // OBJ's v runs up the image; texel row 0 (t = 0) is the image's top row.
            mesh.uvs = Some(uvs);
        }
        Ok(mesh)
    }

    /// Area-weighted vertex normals: each face's unnormalized normal (twice its area times
    /// its unit normal) added to its vertices, vertices at the same position welded (an OBJ
    /// duplicates seam vertices), then normalized. `None` where the sum vanishes.
    ///
    /// Positions weld by value: `-0.0` and `+0.0` are one position (adding `0.0` maps `-0.0`
    /// to `+0.0` and leaves every other value, NaN aside, which `from_obj` refuses).
    pub fn vertex_normals(&self) -> Vec<Option<DVec3>> {
        let bits = |c: f64| (c + 0.0).to_bits();
        let key = |p: DVec3| (bits(p.x), bits(p.y), bits(p.z));
        let mut weld: HashMap<(u64, u64, u64), usize> = HashMap::new();
        let ids: Vec<usize> = self
            .positions
            .iter()
            .map(|&p| {
                let n = weld.len();
                *weld.entry(key(p)).or_insert(n)
            })
            .collect();
        let mut acc = vec![DVec3::ZERO; weld.len()];
        for t in &self.triangles {
            let [a, b, c] = t.map(|i| self.positions[i as usize]);
            let n = (b - a).cross(c - a);
            for &i in t {
                acc[ids[i as usize]] += n;
            }
        }
        ids.iter().map(|&w| {
            let n = acc[w];
            (n.length() > 1e-300).then(|| n.normalize())
        }).collect()
    }

    /// Every edge once, as (smaller index, larger index), in a fixed order.
    pub fn edges(&self) -> Vec<(u32, u32)> {
        let mut e: Vec<(u32, u32)> = self
            .triangles
            .iter()
            .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
            .map(|(a, b)| (a.min(b), a.max(b)))
            .collect();
        e.sort_unstable();
        e.dedup();
        e
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cube_normals_point_along_the_diagonals() {
        let dir = std::env::temp_dir().join(format!("agr-mesh-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("cube.obj");
        let mut s = String::new();
        for v in 0..8 {
            s.push_str(&format!("v {} {} {}\n", v & 1, (v >> 1) & 1, (v >> 2) & 1));
        }
        // 12 outward triangles of the unit cube (1-based indices).
        for f in ["1 3 4", "1 4 2", "5 6 8", "5 8 7", "1 2 6", "1 6 5", "3 7 8", "3 8 4", "1 5 7", "1 7 3", "2 4 8", "2 8 6"] {
            s.push_str(&format!("f {f}\n"));
        }
        std::fs::write(&p, s).unwrap();
        let m = Mesh::load_obj(&p).unwrap();
        assert_eq!(m.triangles.len(), 12);
        assert_eq!(m.edges().len(), 18);
        for (i, n) in m.vertex_normals().into_iter().enumerate() {
            let n = n.unwrap();
            let corner = m.positions[i] * 2.0 - DVec3::ONE;
            // Each corner touches 3 faces of equal area (some with two triangles): the normal
            // is the corner's direction from the centre, up to the triangle split.
            assert!(n.dot(corner.normalize()) > 0.9, "{i}: {n:?}");
        }
        assert!(Mesh::load_obj(&dir.join("missing.obj")).unwrap_err().to_string().contains("missing.obj"));
        std::fs::remove_dir_all(dir).unwrap();
    }

    /// A seam whose two copies differ only in the sign of a zero coordinate is one position.
    #[test]
    fn signed_zeros_weld() {
        // Two triangles meeting along the edge from (0, 0, 0) to (0, 1, 0); the right one's
        // copies of that edge have x = -0.0, as a mirrored OBJ half writes them.
        let m = Mesh {
            positions: vec![
                DVec3::new(0.0, 0.0, 0.0), DVec3::new(0.0, 1.0, 0.0), DVec3::new(-1.0, 0.0, -1.0),
                DVec3::new(-0.0, 0.0, 0.0), DVec3::new(-0.0, 1.0, -0.0), DVec3::new(1.0, 0.0, -1.0),
            ],
            triangles: vec![[0, 2, 1], [3, 4, 5]],
            normals: None,
            uvs: None,
        };
        let n = m.vertex_normals();
        for (a, b) in [(0, 3), (1, 4)] {
            assert_eq!(n[a], n[b], "copies {a} and {b} of one seam position");
            // Both faces add to the seam vertex: its normal lies between them, along -z.
            let v = n[a].unwrap();
            assert!(v.x.abs() < 1e-12 && v.z < -0.99, "{v:?}");
        }
    }

    /// On the teapot (whose seams carry both +0.0 and -0.0), every two vertices at equal
    /// positions (f64 `==`) get the same normal.
    #[test]
    fn teapot_seams_have_one_normal() {
        let t = Mesh::load_obj(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../data/teapot.obj"))).unwrap();
        let n = t.vertex_normals();
        let mut order: Vec<usize> = (0..t.positions.len()).collect();
        let k = |p: DVec3| [p.x, p.y, p.z];
        order.sort_by(|&a, &b| k(t.positions[a]).partial_cmp(&k(t.positions[b])).unwrap());
        let (mut pairs, mut signed) = (0, 0);
        for w in order.windows(2) {
            let (a, b) = (w[0], w[1]);
            if t.positions[a] == t.positions[b] {
                pairs += 1;
                let bits = |p: DVec3| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
                if bits(t.positions[a]) != bits(t.positions[b]) {
                    signed += 1;
                }
                assert_eq!(n[a], n[b], "vertices {a} and {b} at {:?}", t.positions[a]);
            }
        }
        assert!(pairs > 0 && signed > 0, "the teapot has seams that differ in a zero's sign ({pairs} pairs, {signed} signed)");
    }
}

#[cfg(test)]
mod obj_tests {
    use super::*;

    #[test]
    fn the_files_own_normals_and_uvs_are_kept() {
        let dir = std::env::temp_dir().join(format!("agr-obj-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("t.obj");
        std::fs::write(&p, "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 2\nf 1/1/1 2/2/1 3/3/1\n").unwrap();
        let m = Mesh::load_obj(&p).unwrap();
        assert_eq!(m.normals.as_ref().unwrap(), &vec![DVec3::Z; 3]);
        assert_eq!(m.uvs.as_ref().unwrap()[2], [0.0, 0.0], "v = 1 is the top row, t = 0");
        let t = Mesh::load_obj(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../data/teapot.obj"))).unwrap();
        assert!(t.normals.is_none() && t.uvs.is_none(), "the teapot has positions only");
        // A vertex that is not a finite number: an error naming the file and the vertex.
        for bad in ["nan", "inf", "-inf"] {
            let q = dir.join("bad.obj");
            std::fs::write(&q, format!("v 0 0 0\nv 1 {bad} 0\nv 0 1 0\nf 1 2 3\n")).unwrap();
            let e = Mesh::load_obj(&q).unwrap_err().to_string();
            assert!(e.contains("bad.obj") && e.contains("vertex 2"), "{bad}: {e}");
        }
        std::fs::remove_dir_all(dir).unwrap();
    }
}
