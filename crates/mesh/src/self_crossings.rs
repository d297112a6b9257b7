use rayon::prelude::*;
use rustc_hash::FxHashMap;

use crate::Vec3;

/// A face spanning more grid cells than this is degenerate or far out of scale: left out.
const MAX_CELLS_PER_FACE: i64 = 1 << 16;

/// The faces that one of the mesh's own edges passes through, an edge sharing no vertex with
/// the face: where cloth crosses itself. Each face once, ascending. An edge that only touches a
/// face's plane or boundary does not count. Empty for a mesh with a non-finite position or an
/// index out of range.
///
/// # Parameters
/// - `positions`: #V positions.
/// - `faces`: #F triangles, `edges`: the mesh's edges (each once), indices into `positions`.
pub fn self_crossed_faces(positions: &[Vec3], faces: &[[u32; 3]], edges: &[[u32; 2]]) -> Vec<u32> {
    let n = positions.len() as u32;
    let out_of_range = faces.iter().flatten().chain(edges.iter().flatten()).any(|&v| v >= n);
    if faces.is_empty()
        || edges.is_empty()
        || out_of_range
        || !positions.iter().all(|p| p.iter().all(|c| c.is_finite()))
    {
        return Vec::new();
    }
    let p = |v: u32| positions[v as usize];
    let mean_edge = edges.iter().map(|e| (p(e[0]) - p(e[1])).norm()).sum::<f64>() / edges.len() as f64;
    let cell = 2.0 * mean_edge;
    if !(cell > 0.0 && cell.is_finite()) {
        return Vec::new();
    }
    let key = |q: &Vec3| [(q.x / cell).floor() as i64, (q.y / cell).floor() as i64, (q.z / cell).floor() as i64];
    let cells_of = |pts: &[Vec3]| {
        let (lo, hi) = pts.iter().fold((pts[0], pts[0]), |(lo, hi), q| (lo.inf(q), hi.sup(q)));
        (key(&lo), key(&hi))
    };
    let span = |lo: [i64; 3], hi: [i64; 3]| {
        (0..3).map(|k| hi[k].saturating_sub(lo[k]).saturating_add(1).max(0)).fold(1i64, i64::saturating_mul)
    };
    let mut grid: FxHashMap<[i64; 3], Vec<u32>> = FxHashMap::default();
    for (f, t) in faces.iter().enumerate() {
        let (lo, hi) = cells_of(&t.map(p));
        if span(lo, hi) > MAX_CELLS_PER_FACE {
            continue;
        }
        for i in lo[0]..=hi[0] {
            for j in lo[1]..=hi[1] {
                for k in lo[2]..=hi[2] {
                    grid.entry([i, j, k]).or_default().push(f as u32);
                }
            }
        }
    }
    let mut crossed: Vec<u32> = edges
        .par_iter()
        .with_min_len(256)
        .flat_map_iter(|e| {
            let (a, b) = (p(e[0]), p(e[1]));
            let (lo, hi) = cells_of(&[a, b]);
            let mut near: Vec<u32> = Vec::new();
            if span(lo, hi) <= MAX_CELLS_PER_FACE {
                for i in lo[0]..=hi[0] {
                    for j in lo[1]..=hi[1] {
                        for k in lo[2]..=hi[2] {
                            if let Some(fs) = grid.get(&[i, j, k]) {
                                near.extend(
                                    fs.iter().copied().filter(|&f| !faces[f as usize].iter().any(|v| e.contains(v))),
                                );
                            }
                        }
                    }
                }
            }
            near.sort_unstable();
            near.dedup();
            near.retain(|&f| segment_crosses_triangle(a, b, faces[f as usize].map(p)));
            near
        })
        .collect();
    crossed.sort_unstable();
    crossed.dedup();
    crossed
}

/// Whether the segment a–b passes through the triangle t: its ends strictly on either side of
/// the triangle's plane, and the point where it meets the plane strictly inside the triangle.
fn segment_crosses_triangle(a: Vec3, b: Vec3, t: [Vec3; 3]) -> bool {
    let [p, q, r] = t;
    let n = (q - p).cross(&(r - p));
    let (da, db) = ((a - p).dot(&n), (b - p).dot(&n));
    // (Written as a test of crossing: a NaN product crosses nothing.)
    let crosses_plane = da * db < 0.0;
    if !crosses_plane {
        return false;
    }
    let x = a + (b - a) * (da / (da - db));
    let inside = |u: Vec3, v: Vec3| (v - u).cross(&(x - u)).dot(&n) > 0.0;
    inside(p, q) && inside(q, r) && inside(r, p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Topology, TriMesh};

    /// A unit square in the plane y = 0 (two triangles), and a second one stood up through it
    /// (in x = `at`) or beside it.
    fn two_squares(at: f64, through: bool) -> TriMesh {
        let lift = if through { -0.5 } else { 0.1 };
        let p = vec![
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 1.0),
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(at, lift, 0.2),
            Vec3::new(at, lift + 1.0, 0.2),
            Vec3::new(at, lift + 1.0, 0.8),
            Vec3::new(at, lift, 0.8),
        ];
        TriMesh::new(p, vec![[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7]]).expect("mesh")
    }

    fn crossed(m: &TriMesh) -> Vec<u32> {
        self_crossed_faces(&m.positions, &m.faces, &Topology::new(m).edges)
    }

    #[test]
    fn a_sheet_pushed_through_another_crosses_it_and_one_beside_it_does_not() {
        // The standing square's vertical edges at z = 0.2 and 0.8 pierce the lying one; its
        // diagonal too. The lying square's faces are crossed; the standing one's are crossed by
        // the lying square's diagonal and its edges at x = 0.4.
        let through = two_squares(0.4, true);
        let faces = crossed(&through);
        assert!(faces.contains(&0) && faces.contains(&1), "{faces:?}");
        assert!(crossed(&two_squares(0.4, false)).is_empty());
        // A flat sheet never crosses itself.
        let sheet =
            TriMesh::new(two_squares(0.4, true).positions[..4].to_vec(), vec![[0, 2, 1], [0, 3, 2]]).expect("mesh");
        assert!(crossed(&sheet).is_empty());
    }

    #[test]
    fn bad_input_gives_nothing_and_no_panic() {
        let mut m = two_squares(0.4, true);
        m.positions[5].x = f64::NAN;
        assert!(crossed(&m).is_empty());
        m.positions[5].x = 1e300;
        m.positions[6].x = -1e300;
        assert!(self_crossed_faces(&m.positions, &m.faces, &[[0, 1], [5, 6]]).len() <= 4);
        assert!(self_crossed_faces(&m.positions, &m.faces, &[[0, 99]]).is_empty());
    }

    #[test]
    fn touching_is_not_crossing() {
        // The standing square's lower edge lies in the lying square's plane: no end is strictly
        // below it.
        let mut m = two_squares(0.4, false);
        for v in [4, 7] {
            m.positions[v].y = 0.0;
        }
        assert!(crossed(&m).is_empty());
    }
}
