use faer::sparse::{SparseColMat, Triplet};

use crate::{MeshError, TriMesh};

/// Largest |cot| used anywhere: the cotangent of an angle of about 0.057°. Triangles with
/// smaller angles (slivers, 1e-9 m² faces) are treated as if they had that angle, so weights
/// stay finite.
pub const COT_CLAMP: f64 = 1e3;

/// Per-face cotangents of the three corner angles, clamped to ±[`COT_CLAMP`].
/// `cot[f][k]` is the cotangent at corner `k`, which is opposite edge (k+1, k+2).
#[derive(Debug, Clone)]
pub struct CotanWeights {
    pub cot: Vec<[f64; 3]>,
}

/// Cotangents of every face corner (see [`CotanWeights`]).
pub fn cotan_weights(mesh: &TriMesh) -> CotanWeights {
    let cot = (0..mesh.n_faces())
        .map(|f| {
            let p = mesh.triangle(f);
            let mut c = [0.0; 3];
            for (k, ck) in c.iter_mut().enumerate() {
                let u = p[(k + 1) % 3] - p[k];
                let v = p[(k + 2) % 3] - p[k];
                let cross = u.cross(&v).norm();
                let dot = u.dot(&v);
                // cot = cos/sin = dot/|cross|; guard the division for degenerate corners.
                let raw = if cross > 1e-300 { dot / cross } else { COT_CLAMP * dot.signum() };
                *ck = raw.clamp(-COT_CLAMP, COT_CLAMP);
            }
            c
        })
        .collect();
    CotanWeights { cot }
}

/// The cotangent Laplacian `L` (#V × #V), libigl's convention:
/// `L_ij = ½ (cot α_ij + cot β_ij)` for an edge ij (α, β the angles opposite it),
/// `L_ii = −Σ_j L_ij`. So `L·1 = 0`, `L` is symmetric, and for a mesh without obtuse angles
/// it is negative semi-definite. `−xᵀ L x` is the Dirichlet energy of a function `x`.
pub fn cotan_laplacian(mesh: &TriMesh) -> Result<SparseColMat<usize, f64>, MeshError> {
    let w = cotan_weights(mesh);
    let mut triplets = Vec::with_capacity(mesh.n_faces() * 12);
    for (t, c) in mesh.faces.iter().zip(&w.cot) {
        for k in 0..3 {
            let (i, j) = (t[(k + 1) % 3] as usize, t[(k + 2) % 3] as usize);
            let h = 0.5 * c[k];
            triplets.push(Triplet::new(i, j, h));
            triplets.push(Triplet::new(j, i, h));
            triplets.push(Triplet::new(i, i, -h));
            triplets.push(Triplet::new(j, j, -h));
        }
    }
    let n = mesh.n_vertices();
    // Duplicates are summed by faer; it fails only on out-of-range indices.
    SparseColMat::try_new_from_triplets(n, n, &triplets).map_err(|e| MeshError::Sparse(format!("{e:?}")))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vec3;

    #[test]
    fn equilateral_corner_cotangent() {
        let m = TriMesh::new(vec![Vec3::zeros(), Vec3::x(), Vec3::new(0.5, 3f64.sqrt() / 2.0, 0.0)], vec![[0, 1, 2]])
            .expect("valid");
        for c in cotan_weights(&m).cot[0] {
            assert!((c - 1.0 / 3f64.sqrt()).abs() < 1e-12);
        }
    }

    #[test]
    fn degenerate_face_weights_are_finite() {
        let m = TriMesh::new(vec![Vec3::zeros(), Vec3::x(), 2.0 * Vec3::x()], vec![[0, 1, 2]]).expect("valid");
        assert!(cotan_weights(&m).cot[0].iter().all(|c| c.is_finite() && c.abs() <= COT_CLAMP));
    }
}
