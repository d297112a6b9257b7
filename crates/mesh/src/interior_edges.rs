use crate::{Topology, TriMesh};

/// An interior edge with its two faces' opposite vertices: the hinge that bending acts on.
///
/// `edge = [a, b]` is oriented as in face `faces[0]` (a→b counter-clockwise there), `opposite[0]`
/// is that face's third vertex, `opposite[1]` the third vertex of the other face.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Hinge {
    pub edge: [u32; 2],
    pub opposite: [u32; 2],
    pub faces: [u32; 2],
}

/// All manifold interior edges (exactly two faces). Non-manifold edges are left out.
pub fn interior_edges(mesh: &TriMesh, topo: &Topology) -> Vec<Hinge> {
    let mut out = Vec::new();
    for (e, faces) in topo.edge_faces.iter().enumerate() {
        if faces.len() != 2 {
            continue;
        }
        let (f0, f1) = (faces[0] as usize, faces[1] as usize);
        let k0 = (0..3).find(|&k| topo.face_edges[f0][k] as usize == e).unwrap_or(0);
        let k1 = (0..3).find(|&k| topo.face_edges[f1][k] as usize == e).unwrap_or(0);
        let t0 = mesh.faces[f0];
        out.push(Hinge {
            edge: [t0[(k0 + 1) % 3], t0[(k0 + 2) % 3]],
            opposite: [t0[k0], mesh.faces[f1][k1]],
            faces: [f0 as u32, f1 as u32],
        });
    }
    out
}
