use crate::{TriMesh, Vec3};

/// Face areas in m² (#F).
pub fn face_areas(mesh: &TriMesh) -> Vec<f64> {
    (0..mesh.n_faces())
        .map(|f| {
            let [a, b, c] = mesh.triangle(f);
            0.5 * (b - a).cross(&(c - a)).norm()
        })
        .collect()
}

/// Unit face normals (#F), `(b−a)×(c−a)` normalised; zero for a zero-area face.
pub fn face_normals(mesh: &TriMesh) -> Vec<Vec3> {
    (0..mesh.n_faces())
        .map(|f| {
            let [a, b, c] = mesh.triangle(f);
            safe_normalize((b - a).cross(&(c - a)))
        })
        .collect()
}

/// Area-weighted vertex normals (#V): the normalised sum of the incident faces' unnormalised
/// normals. Zero for a vertex whose faces all have zero area.
pub fn vertex_normals(mesh: &TriMesh) -> Vec<Vec3> {
    let mut n = vec![Vec3::zeros(); mesh.n_vertices()];
    for (f, t) in mesh.faces.iter().enumerate() {
        let [a, b, c] = mesh.triangle(f);
        let w = (b - a).cross(&(c - a));
        for &v in t {
            n[v as usize] += w;
        }
    }
    n.into_iter().map(safe_normalize).collect()
}

/// v/|v|, or zero when |v| is below 1e-300 (no NaN from degenerate input).
pub(crate) fn safe_normalize(v: Vec3) -> Vec3 {
    let l = v.norm();
    if l > 1e-300 { v / l } else { Vec3::zeros() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_right_triangle() {
        let m = TriMesh::new(vec![Vec3::zeros(), Vec3::x(), Vec3::y()], vec![[0, 1, 2]]).expect("valid");
        assert!((face_areas(&m)[0] - 0.5).abs() < 1e-15);
        assert!((face_normals(&m)[0] - Vec3::z()).norm() < 1e-15);
        assert!((vertex_normals(&m)[2] - Vec3::z()).norm() < 1e-15);
    }

    #[test]
    fn zero_area_face_gives_zero_normal_not_nan() {
        let m = TriMesh::new(vec![Vec3::zeros(), Vec3::x(), 2.0 * Vec3::x()], vec![[0, 1, 2]]).expect("valid");
        assert_eq!(face_normals(&m)[0], Vec3::zeros());
        assert_eq!(face_areas(&m)[0], 0.0);
    }
}
