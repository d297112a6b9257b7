use crate::{Topology, TriMesh};

/// Boundary loops as ordered vertex lists, following each boundary face's orientation.
/// On a non-manifold boundary (a vertex with more than two boundary edges) a loop ends where
/// it cannot continue uniquely; every boundary edge still lands in exactly one list.
pub fn boundary_loops(mesh: &TriMesh, topo: &Topology) -> Vec<Vec<u32>> {
    // next[a] = b for each directed boundary half-edge a→b (as oriented in its face).
    let mut next: std::collections::HashMap<u32, Vec<u32>> = std::collections::HashMap::new();
    for e in topo.boundary_edges() {
        let f = topo.edge_faces[e][0] as usize;
        let k = (0..3).find(|&k| topo.face_edges[f][k] as usize == e).unwrap_or(0);
        let t = mesh.faces[f];
        next.entry(t[(k + 1) % 3]).or_default().push(t[(k + 2) % 3]);
    }
    let mut starts: Vec<u32> = next.keys().copied().collect();
    starts.sort_unstable();
    let mut loops = Vec::new();
    for s in starts {
        while let Some(mut v) = next.get_mut(&s).and_then(|n| n.pop()) {
            let mut lp = vec![s];
            while v != s {
                lp.push(v);
                match next.get_mut(&v).and_then(|n| n.pop()) {
                    Some(w) => v = w,
                    None => break,
                }
            }
            loops.push(lp);
        }
    }
    loops
}
