use crate::{Topology, TriMesh};

/// Which faces of a mesh [`orient_outward`] turns over, and what it found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Reorientation {
    /// Per face: whether its winding is reversed.
    pub flip: Vec<bool>,
    /// Faces reversed.
    pub flipped: usize,
    /// Edges with two faces that still disagree (a non-orientable piece).
    pub conflicts: usize,
}

impl Reorientation {
    /// Reverses the winding of each flipped face of `faces` (`[a, b, c]` → `[a, c, b]`); any
    /// mesh with the same face list (a body in another pose) takes the same flips.
    pub fn apply(&self, faces: &mut [[u32; 3]]) {
        for (f, &flip) in faces.iter_mut().zip(&self.flip) {
            if flip {
                f.swap(1, 2);
            }
        }
    }
}

/// Whether two faces are the same triangle wound the same way (one a rotation of the other's
/// corners).
pub fn same_winding(a: [u32; 3], b: [u32; 3]) -> bool {
    a == b || a == [b[1], b[2], b[0]] || a == [b[2], b[0], b[1]]
}

/// A piece's enclosed volume, as a share of its bounding box's, below which an open piece is
/// taken for a sheet, whose outside is ambiguous.
const SHEET_VOLUME_SHARE: f64 = 0.05;

/// Orients the faces of `mesh` (`topo`: its topology) consistently and outwards, as the body
/// queries' signs need: faces joined by an edge with two faces come to traverse it in opposite
/// directions, and each piece so joined is turned to enclose a positive volume. A piece that is
/// open and nearly flat (a sheet) keeps the winding most of its faces had. Exports with
/// inverted normals or a patch of reversed faces are common, and either makes the inside of a
/// body its outside.
pub fn orient_outward(mesh: &TriMesh, topo: &Topology) -> Reorientation {
    let nf = mesh.n_faces();
    // Per edge with two faces: whether both run through it the same way (then one of them is
    // to be turned relative to the other). One pass over the faces' corners.
    let mut seen_forward: Vec<Option<bool>> = vec![None; topo.edges.len()];
    let mut same = vec![false; topo.edges.len()];
    for (f, edges) in topo.face_edges.iter().enumerate() {
        for (k, &e) in edges.iter().enumerate() {
            let e = e as usize;
            let forward = mesh.faces[f][(k + 1) % 3] == topo.edges[e][0];
            match seen_forward[e] {
                None => seen_forward[e] = Some(forward),
                Some(first) => same[e] = first == forward,
            }
        }
    }
    let mut flip = vec![false; nf];
    let mut piece = vec![false; nf];
    let mut conflicts = 0;
    let mut stack = Vec::new();
    for seed in 0..nf {
        if piece[seed] {
            continue;
        }
        piece[seed] = true;
        let mut members = vec![seed as u32];
        let mut closed = true;
        stack.push(seed);
        while let Some(f) = stack.pop() {
            for &e in &topo.face_edges[f] {
                let e = e as usize;
                let [a, b] = topo.edge_faces[e][..] else {
                    closed = false;
                    continue;
                };
                let g = if a as usize == f { b } else { a } as usize;
                // Consistent neighbours run through their edge in opposite directions.
                let want = flip[f] ^ same[e];
                if !piece[g] {
                    piece[g] = true;
                    flip[g] = want;
                    members.push(g as u32);
                    stack.push(g);
                } else if flip[g] != want && g > f {
                    conflicts += 1;
                }
            }
        }
        // Volume enclosed (about the piece's first corner) and bounding box, in one pass.
        let origin = mesh.positions[mesh.faces[seed][0] as usize];
        let (mut volume, mut lo, mut hi) = (0.0, origin, origin);
        for &f in &members {
            let t = mesh.faces[f as usize].map(|v| mesh.positions[v as usize]);
            let [p, q, r] = if flip[f as usize] { [t[0], t[2], t[1]] } else { t }.map(|c| c - origin);
            volume += p.dot(&q.cross(&r)) / 6.0;
            for c in t {
                lo = lo.inf(&c);
                hi = hi.sup(&c);
            }
        }
        let extent = hi - lo;
        let inverted = if closed || volume.abs() >= SHEET_VOLUME_SHARE * extent.x * extent.y * extent.z {
            volume < 0.0
        } else {
            // A sheet: the winding most of its faces had.
            2 * members.iter().filter(|&&f| flip[f as usize]).count() > members.len()
        };
        if inverted {
            for &f in &members {
                flip[f as usize] = !flip[f as usize];
            }
        }
    }
    let flipped = flip.iter().filter(|&&f| f).count();
    Reorientation { flip, flipped, conflicts }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Vec3, manifold_report};

    /// A closed octahedron of radius r at `centre`, outward.
    fn octahedron(r: f64, centre: Vec3) -> TriMesh {
        let p = [
            Vec3::new(r, 0.0, 0.0),
            Vec3::new(-r, 0.0, 0.0),
            Vec3::new(0.0, r, 0.0),
            Vec3::new(0.0, -r, 0.0),
            Vec3::new(0.0, 0.0, r),
            Vec3::new(0.0, 0.0, -r),
        ];
        let faces = vec![[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
        TriMesh::new(p.iter().map(|q| q + centre).collect(), faces).expect("octahedron")
    }

    fn volume(m: &TriMesh) -> f64 {
        m.faces
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|v| m.positions[v as usize]);
                a.dot(&b.cross(&c)) / 6.0
            })
            .sum()
    }

    fn oriented(m: &TriMesh) -> (TriMesh, Reorientation) {
        let r = orient_outward(m, &Topology::new(m));
        let mut out = m.clone();
        r.apply(&mut out.faces);
        (out, r)
    }

    #[test]
    fn an_outward_mesh_is_left_as_it_is() {
        let m = octahedron(1.0, Vec3::new(0.3, 2.0, -1.0));
        let (out, r) = oriented(&m);
        assert_eq!((r.flipped, r.conflicts), (0, 0));
        assert_eq!(out.faces, m.faces);
    }

    #[test]
    fn inverted_and_mixed_windings_come_out_consistent_and_outward() {
        let m = octahedron(1.0, Vec3::new(0.0, 1.0, 0.0));
        let mut inverted = m.clone();
        inverted.faces.iter_mut().for_each(|f| f.swap(1, 2));
        let mut mixed = m.clone();
        for k in [1, 4, 6] {
            mixed.faces[k].swap(0, 1);
        }
        for bad in [inverted, mixed] {
            assert!(volume(&bad) < volume(&m) - 1e-9);
            let (out, r) = oriented(&bad);
            assert!(r.flipped > 0 && r.conflicts == 0);
            assert_eq!(manifold_report(&out, &Topology::new(&out)).inconsistent_edges, 0);
            assert!((volume(&out) - volume(&m)).abs() < 1e-12, "{} against {}", volume(&out), volume(&m));
        }
    }

    #[test]
    fn each_piece_is_turned_on_its_own() {
        let a = octahedron(1.0, Vec3::zeros());
        let b = octahedron(0.2, Vec3::new(3.0, 0.0, 0.0));
        let mut positions = a.positions.clone();
        positions.extend(&b.positions);
        let mut faces = a.faces.clone();
        // The small piece inverted.
        faces.extend(b.faces.iter().map(|f| [f[0] + 6, f[2] + 6, f[1] + 6]));
        let m = TriMesh::new(positions, faces).expect("two pieces");
        let (out, r) = oriented(&m);
        assert_eq!(r.flipped, 8);
        assert_eq!(&out.faces[..8], &a.faces[..]);
        assert!(volume(&out) > volume(&a));
    }

    #[test]
    fn a_sheet_keeps_the_winding_most_of_its_faces_had() {
        // A flat strip of four triangles, one of them reversed.
        let positions = (0..6).map(|i| Vec3::new((i / 2) as f64, (i % 2) as f64, 0.0)).collect();
        let faces = vec![[0, 2, 1], [1, 2, 3], [2, 4, 3], [3, 4, 5]];
        let mut m = TriMesh::new(positions, faces).expect("strip");
        m.faces[2].swap(1, 2);
        let (out, r) = oriented(&m);
        assert_eq!(r.flipped, 1);
        assert_eq!(out.faces[2], [2, 4, 3]);
        assert_eq!(manifold_report(&out, &Topology::new(&out)).inconsistent_edges, 0);
    }
}
