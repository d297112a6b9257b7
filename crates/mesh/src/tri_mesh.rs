use crate::{MeshError, Vec3};

/// An indexed triangle mesh with optional per-corner UVs.
///
/// Faces are counter-clockwise seen from outside (the normal `(b−a)×(c−a)` points out).
/// UVs, when present, are indexed per face corner by `uv_faces` so that seams do not split
/// vertices (the topology stays that of the surface).
#[derive(Debug, Clone, PartialEq)]
pub struct TriMesh {
    /// in/out V: #V positions in metres.
    pub positions: Vec<Vec3>,
    /// in F: #F triangles, indices into `positions`.
    pub faces: Vec<[u32; 3]>,
    /// Texture coordinates, indexed by `uv_faces`.
    pub uvs: Vec<[f64; 2]>,
    /// #F triangles of indices into `uvs`; empty when the mesh has no UVs.
    pub uv_faces: Vec<[u32; 3]>,
}

impl TriMesh {
    /// A mesh without UVs, validated.
    pub fn new(positions: Vec<Vec3>, faces: Vec<[u32; 3]>) -> Result<Self, MeshError> {
        let mesh = Self { positions, faces, uvs: Vec::new(), uv_faces: Vec::new() };
        mesh.validate()?;
        Ok(mesh)
    }

    pub fn n_vertices(&self) -> usize {
        self.positions.len()
    }

    pub fn n_faces(&self) -> usize {
        self.faces.len()
    }

    /// The three corner positions of face `f`.
    pub fn triangle(&self, f: usize) -> [Vec3; 3] {
        let [a, b, c] = self.faces[f];
        [self.positions[a as usize], self.positions[b as usize], self.positions[c as usize]]
    }

    /// Checks what every algorithm here relies on: vertices and faces exist, coordinates are
    /// finite, indices are in range, no face repeats a vertex, UV indices are consistent.
    /// Zero-area faces with distinct vertices are allowed (operators guard against them).
    pub fn validate(&self) -> Result<(), MeshError> {
        if self.positions.is_empty() {
            return Err(MeshError::NoVertices);
        }
        if self.faces.is_empty() {
            return Err(MeshError::NoFaces);
        }
        check_finite(&self.positions)?;
        let n = self.positions.len();
        for (f, face) in self.faces.iter().enumerate() {
            for &i in face {
                if i as usize >= n {
                    return Err(MeshError::IndexOutOfRange { face: f, index: i, n_vertices: n });
                }
            }
            if face[0] == face[1] || face[0] == face[2] {
                return Err(MeshError::RepeatedVertexInFace { face: f, index: face[0] });
            }
            if face[1] == face[2] {
                return Err(MeshError::RepeatedVertexInFace { face: f, index: face[1] });
            }
        }
        if !self.uv_faces.is_empty() {
            if self.uv_faces.len() != self.faces.len() {
                return Err(MeshError::BadUvs(format!(
                    "{} UV faces for {} faces",
                    self.uv_faces.len(),
                    self.faces.len()
                )));
            }
            if let Some(bad) = self.uv_faces.iter().flatten().find(|&&i| i as usize >= self.uvs.len()) {
                return Err(MeshError::BadUvs(format!("UV index {bad} out of {} UVs", self.uvs.len())));
            }
            if self.uvs.iter().flatten().any(|c| !c.is_finite()) {
                return Err(MeshError::BadUvs("non-finite texture coordinate".into()));
            }
        }
        Ok(())
    }

    /// Same mesh with other positions (same topology); positions are validated to be finite.
    pub fn with_positions(&self, positions: Vec<Vec3>) -> Result<Self, MeshError> {
        if positions.len() != self.positions.len() {
            return Err(MeshError::MalformedObj {
                path: None,
                reason: format!("{} positions for a mesh of {} vertices", positions.len(), self.positions.len()),
            });
        }
        check_finite(&positions)?;
        Ok(Self { positions, ..self.clone() })
    }

    /// Axis-aligned bounding box (min, max).
    pub fn bounding_box(&self) -> (Vec3, Vec3) {
        bounding_box(&self.positions)
    }
}

/// Axis-aligned bounding box (min, max) of a point set; (+∞, −∞) when empty.
pub fn bounding_box(points: &[Vec3]) -> (Vec3, Vec3) {
    let mut lo = Vec3::repeat(f64::INFINITY);
    let mut hi = Vec3::repeat(f64::NEG_INFINITY);
    for p in points {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    (lo, hi)
}

pub(crate) fn check_finite(points: &[Vec3]) -> Result<(), MeshError> {
    match points.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        Some(v) => {
            let p = points[v];
            Err(MeshError::NonFinite { vertex: v, x: p.x, y: p.y, z: p.z })
        }
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri() -> (Vec<Vec3>, Vec<[u32; 3]>) {
        (vec![Vec3::zeros(), Vec3::x(), Vec3::y()], vec![[0, 1, 2]])
    }

    #[test]
    fn rejects_bad_input() {
        let (p, f) = tri();
        assert!(TriMesh::new(p.clone(), f.clone()).is_ok());
        assert!(matches!(TriMesh::new(vec![], f.clone()), Err(MeshError::NoVertices)));
        assert!(matches!(TriMesh::new(p.clone(), vec![]), Err(MeshError::NoFaces)));
        assert!(matches!(TriMesh::new(p.clone(), vec![[0, 1, 3]]), Err(MeshError::IndexOutOfRange { index: 3, .. })));
        assert!(matches!(TriMesh::new(p.clone(), vec![[0, 1, 1]]), Err(MeshError::RepeatedVertexInFace { .. })));
        let mut nan = p.clone();
        nan[1].y = f64::NAN;
        assert!(matches!(TriMesh::new(nan, f), Err(MeshError::NonFinite { vertex: 1, .. })));
    }
}
