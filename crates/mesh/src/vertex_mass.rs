use crate::{Topology, TriMesh, face_areas};

/// Barycentric vertex areas in m² (#V): a third of the area of each incident face.
pub fn vertex_areas(mesh: &TriMesh) -> Vec<f64> {
    let mut area = vec![0.0; mesh.n_vertices()];
    for (t, a) in mesh.faces.iter().zip(face_areas(mesh)) {
        for &v in t {
            area[v as usize] += a / 3.0;
        }
    }
    area
}

/// Lumped vertex masses in kg (#V): `density_kg_m2 ×` [`vertex_areas`]. Mass is therefore
/// proportional to the area around a vertex.
pub fn vertex_masses(mesh: &TriMesh, density_kg_m2: f64) -> Vec<f64> {
    vertex_areas(mesh).into_iter().map(|a| density_kg_m2 * a).collect()
}

/// Per edge of `topo`: a third of the summed area of its faces (`face_area`: one per face of the mesh).
pub fn edge_areas(topo: &Topology, face_area: &[f64]) -> Vec<f64> {
    let mut a = vec![0.0; topo.edges.len()];
    for (f, edges) in topo.face_edges.iter().enumerate() {
        for &e in edges {
            a[e as usize] += face_area[f] / 3.0;
        }
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vec3;

    #[test]
    fn total_mass_is_density_times_area() {
        let m = TriMesh::new(
            vec![Vec3::zeros(), Vec3::x(), Vec3::new(1.0, 1.0, 0.0), Vec3::y()],
            vec![[0, 1, 2], [0, 2, 3]],
        )
        .expect("valid");
        let masses = vertex_masses(&m, 0.2);
        assert!((masses.iter().sum::<f64>() - 0.2).abs() < 1e-15);
        assert!((masses[0] - 0.2 / 3.0).abs() < 1e-15); // vertex 0 touches both faces: 2 × 0.1/3
    }
}
