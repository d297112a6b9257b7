use crate::{Topology, TriMesh, boundary_loops, connected_components};

/// What the manifold check found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ManifoldReport {
    /// Edges with more than two faces.
    pub non_manifold_edges: usize,
    /// Vertices whose incident faces do not form a single fan.
    pub non_manifold_vertices: usize,
    /// Interior edges traversed in the same direction by both faces (inconsistent orientation).
    pub inconsistent_edges: usize,
    pub boundary_loops: usize,
    pub components: usize,
    /// V − E + F.
    pub euler_characteristic: i64,
    /// Vertices used by no face.
    pub unreferenced_vertices: usize,
}

impl ManifoldReport {
    /// Edge- and vertex-manifold and consistently oriented.
    pub fn is_manifold(&self) -> bool {
        self.non_manifold_edges == 0 && self.non_manifold_vertices == 0 && self.inconsistent_edges == 0
    }
    /// Manifold, no boundary and every vertex used: a closed surface.
    pub fn is_watertight(&self) -> bool {
        self.is_manifold() && self.boundary_loops == 0 && self.unreferenced_vertices == 0
    }
}

pub fn manifold_report(mesh: &TriMesh, topo: &Topology) -> ManifoldReport {
    let non_manifold_edges = topo.edge_faces.iter().filter(|f| f.len() > 2).count();
    let mut inconsistent_edges = 0;
    for (e, faces) in topo.edge_faces.iter().enumerate() {
        if faces.len() != 2 {
            continue;
        }
        let dir = |f: u32| {
            let f = f as usize;
            let k = (0..3).find(|&k| topo.face_edges[f][k] as usize == e).unwrap_or(0);
            mesh.faces[f][(k + 1) % 3]
        };
        // Consistent neighbours traverse the shared edge in opposite directions.
        if dir(faces[0]) == dir(faces[1]) {
            inconsistent_edges += 1;
        }
    }
    // A vertex is manifold when its faces are connected through edges that contain it.
    let mut non_manifold_vertices = 0;
    let mut unreferenced_vertices = 0;
    for v in 0..mesh.n_vertices() {
        let faces = topo.faces_of(v);
        if faces.is_empty() {
            unreferenced_vertices += 1;
            continue;
        }
        let mut seen = vec![false; faces.len()];
        let mut stack = vec![0usize];
        seen[0] = true;
        while let Some(i) = stack.pop() {
            for &e in &topo.face_edges[faces[i] as usize] {
                let [a, b] = topo.edges[e as usize];
                if a as usize != v && b as usize != v {
                    continue;
                }
                for &g in &topo.edge_faces[e as usize] {
                    if let Some(j) = faces.iter().position(|&x| x == g)
                        && !seen[j]
                    {
                        seen[j] = true;
                        stack.push(j);
                    }
                }
            }
        }
        if seen.iter().any(|s| !s) {
            non_manifold_vertices += 1;
        }
    }
    let (_, components) = connected_components(mesh.n_vertices(), topo);
    ManifoldReport {
        non_manifold_edges,
        non_manifold_vertices,
        inconsistent_edges,
        boundary_loops: boundary_loops(mesh, topo).len(),
        components: components - unreferenced_vertices,
        euler_characteristic: mesh.n_vertices() as i64 - topo.edges.len() as i64 + mesh.n_faces() as i64,
        unreferenced_vertices,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vec3;

    /// A closed tetrahedron, outward orientation.
    pub(crate) fn tetrahedron() -> TriMesh {
        TriMesh::new(
            vec![Vec3::zeros(), Vec3::x(), Vec3::y(), Vec3::z()],
            vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
        )
        .expect("valid")
    }

    #[test]
    fn tetrahedron_is_a_closed_sphere() {
        let m = tetrahedron();
        let r = manifold_report(&m, &Topology::new(&m));
        assert!(r.is_watertight(), "{r:?}");
        assert_eq!(r.euler_characteristic, 2);
        assert_eq!(r.components, 1);
    }

    #[test]
    fn flipped_face_and_open_face_are_found() {
        let mut m = tetrahedron();
        m.faces[3] = [1, 3, 2];
        let r = manifold_report(&m, &Topology::new(&m));
        assert_eq!(r.inconsistent_edges, 3);
        m.faces.pop();
        let r = manifold_report(&m, &Topology::new(&m));
        assert_eq!(r.boundary_loops, 1);
        assert!(!r.is_watertight());
    }

    #[test]
    fn bow_tie_vertex_is_non_manifold() {
        let m =
            TriMesh::new(vec![Vec3::zeros(), Vec3::x(), Vec3::y(), -Vec3::x(), -Vec3::y()], vec![[0, 1, 2], [0, 3, 4]])
                .expect("valid");
        let r = manifold_report(&m, &Topology::new(&m));
        assert_eq!(r.non_manifold_vertices, 1);
        assert_eq!(r.boundary_loops, 2);
    }
}
