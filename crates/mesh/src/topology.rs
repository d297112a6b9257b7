use rustc_hash::FxHashMap;

use crate::TriMesh;

/// Connectivity of a triangle mesh, built once and shared by the operators that need it.
///
/// Edges are unique and stored with `e[0] < e[1]`. Face `f`'s edge `k` is the one opposite
/// corner `k` (between corners `k+1` and `k+2`).
#[derive(Debug, Clone)]
pub struct Topology {
    /// #E unique edges, smaller index first.
    pub edges: Vec<[u32; 2]>,
    /// #E lists of the faces that contain each edge (1 on a boundary, 2 inside, more if non-manifold).
    pub edge_faces: Vec<Vec<u32>>,
    /// #F × 3 edge indices, `face_edges[f][k]` opposite corner `k`.
    pub face_edges: Vec<[u32; 3]>,
    /// CSR offsets into `neighbours`, #V+1 entries.
    pub neighbour_offsets: Vec<u32>,
    /// Vertex adjacency (1-ring), sorted per vertex.
    pub neighbours: Vec<u32>,
    /// CSR offsets into `incident_faces`, #V+1 entries.
    pub face_offsets: Vec<u32>,
    /// Faces incident to each vertex.
    pub incident_faces: Vec<u32>,
}

impl Topology {
    pub fn new(mesh: &TriMesh) -> Self {
        let nv = mesh.n_vertices();
        let mut index: FxHashMap<(u32, u32), u32> = FxHashMap::default();
        index.reserve(mesh.n_faces() * 3 / 2 + 8);
        let mut edges = Vec::with_capacity(mesh.n_faces() * 3 / 2 + 8);
        let mut edge_faces: Vec<Vec<u32>> = Vec::with_capacity(edges.capacity());
        let mut face_edges = Vec::with_capacity(mesh.n_faces());
        for (f, face) in mesh.faces.iter().enumerate() {
            let mut fe = [0u32; 3];
            for k in 0..3 {
                let (a, b) = (face[(k + 1) % 3], face[(k + 2) % 3]);
                let key = (a.min(b), a.max(b));
                let e = *index.entry(key).or_insert_with(|| {
                    edges.push([key.0, key.1]);
                    edge_faces.push(Vec::with_capacity(2));
                    (edges.len() - 1) as u32
                });
                edge_faces[e as usize].push(f as u32);
                fe[k] = e;
            }
            face_edges.push(fe);
        }
        let (neighbour_offsets, neighbours) = csr(nv, edges.iter().flat_map(|&[a, b]| [(a, b), (b, a)]));
        let (face_offsets, incident_faces) =
            csr(nv, mesh.faces.iter().enumerate().flat_map(|(f, t)| t.iter().map(move |&v| (v, f as u32))));
        Self { edges, edge_faces, face_edges, neighbour_offsets, neighbours, face_offsets, incident_faces }
    }

    /// The 1-ring of vertex `v`.
    pub fn neighbours_of(&self, v: usize) -> &[u32] {
        &self.neighbours[self.neighbour_offsets[v] as usize..self.neighbour_offsets[v + 1] as usize]
    }

    /// Faces around vertex `v`.
    pub fn faces_of(&self, v: usize) -> &[u32] {
        &self.incident_faces[self.face_offsets[v] as usize..self.face_offsets[v + 1] as usize]
    }

    /// Edges on exactly one face.
    pub fn boundary_edges(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.edges.len()).filter(|&e| self.edge_faces[e].len() == 1)
    }
}

/// Compressed rows from (row, value) pairs; values sorted within a row.
fn csr(n: usize, pairs: impl Iterator<Item = (u32, u32)> + Clone) -> (Vec<u32>, Vec<u32>) {
    let mut offsets = vec![0u32; n + 1];
    for (r, _) in pairs.clone() {
        offsets[r as usize + 1] += 1;
    }
    for i in 0..n {
        offsets[i + 1] += offsets[i];
    }
    let mut fill = offsets.clone();
    let mut values = vec![0u32; offsets[n] as usize];
    for (r, v) in pairs {
        values[fill[r as usize] as usize] = v;
        fill[r as usize] += 1;
    }
    for i in 0..n {
        values[offsets[i] as usize..offsets[i + 1] as usize].sort_unstable();
    }
    (offsets, values)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vec3;

    #[test]
    fn two_triangles_share_one_edge() {
        let m = TriMesh::new(
            vec![Vec3::zeros(), Vec3::x(), Vec3::new(1.0, 1.0, 0.0), Vec3::y()],
            vec![[0, 1, 2], [0, 2, 3]],
        )
        .expect("valid");
        let t = Topology::new(&m);
        assert_eq!(t.edges.len(), 5);
        assert_eq!(t.boundary_edges().count(), 4);
        assert_eq!(t.neighbours_of(0), &[1, 2, 3]);
        assert_eq!(t.faces_of(2), &[0, 1]);
        let shared = t.edges.iter().position(|&e| e == [0, 2]).expect("edge 0-2");
        assert_eq!(t.edge_faces[shared], vec![0, 1]);
        assert_eq!(t.face_edges[0][1], shared as u32); // opposite corner 1 (vertex 1) is edge 2-0
    }
}
