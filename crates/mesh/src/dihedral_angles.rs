use crate::{Hinge, TriMesh, Vec3, face_geometry::safe_normalize};

/// Signed dihedral angle (radians, in (−π, π]) at each hinge: the rotation about the hinge
/// edge `a→b` that takes the normal of `faces[0]` to the normal of `faces[1]`,
/// `θ = atan2((n0 × n1)·ê, n0·n1)`. A flat hinge gives 0; a convex fold (like a cube edge
/// seen from outside) gives a positive angle. Zero-area faces give 0, never NaN.
pub fn dihedral_angles(positions: &[Vec3], hinges: &[Hinge]) -> Vec<f64> {
    hinges
        .iter()
        .map(|h| {
            let [a, b] = h.edge.map(|i| positions[i as usize]);
            let [c, d] = h.opposite.map(|i| positions[i as usize]);
            // faces[0] = (a, b, c) counter-clockwise; faces[1] = (b, a, d).
            let n0 = safe_normalize((b - a).cross(&(c - a)));
            let n1 = safe_normalize((a - b).cross(&(d - b)));
            let e = safe_normalize(b - a);
            n0.cross(&n1).dot(&e).atan2(n0.dot(&n1))
        })
        .collect()
}

/// Mesh positions variant of [`dihedral_angles`].
pub fn mesh_dihedral_angles(mesh: &TriMesh, hinges: &[Hinge]) -> Vec<f64> {
    dihedral_angles(&mesh.positions, hinges)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Topology, interior_edges};

    fn hinge_mesh(fold: f64) -> TriMesh {
        // Two triangles sharing edge (0,1) along x; the second rotated by `fold` about x.
        let d = Vec3::new(0.5, -fold.cos(), fold.sin());
        TriMesh::new(vec![Vec3::zeros(), Vec3::x(), Vec3::new(0.5, 1.0, 0.0), d], vec![[0, 1, 2], [1, 0, 3]])
            .expect("valid")
    }

    #[test]
    fn flat_is_zero_and_folds_have_the_right_magnitude() {
        for fold in [0.0, 0.3, 1.0, 2.5] {
            let m = hinge_mesh(fold);
            let h = interior_edges(&m, &Topology::new(&m));
            assert_eq!(h.len(), 1);
            let theta = dihedral_angles(&m.positions, &h)[0];
            assert!((theta.abs() - fold).abs() < 1e-12, "fold {fold} gave {theta}");
        }
    }

    #[test]
    fn folded_flat_hinge_is_finite() {
        let m = hinge_mesh(std::f64::consts::PI - 1e-12);
        let h = interior_edges(&m, &Topology::new(&m));
        assert!(dihedral_angles(&m.positions, &h)[0].is_finite());
    }
}
