//! A bounding-volume hierarchy over the faces of a mesh, for exact closest-face searches from
//! points far from the surface (where a uniform grid has to visit many empty cells).

use crate::Vec3;

/// Faces per leaf at most.
const LEAF_SIZE: usize = 4;

/// Axis-aligned boxes in f32 (padded outward so f32 rounding never makes a lower bound too
/// large), in a flat array: node 0 is the root, an internal node's children are adjacent.
pub(crate) struct FaceBvh {
    nodes: Vec<Node>,
    /// Face indices; a leaf holds `order[first..first + count]`.
    order: Vec<u32>,
}

#[derive(Clone, Copy)]
struct Node {
    lo: [f32; 3],
    hi: [f32; 3],
    /// Leaf: first index into `order`; internal: index of the left child (right = left + 1).
    first: u32,
    /// Faces in a leaf; 0 for an internal node.
    count: u32,
}

impl FaceBvh {
    /// Builds the tree over `boxes` (one (lo, hi) per face) by median splits on the longest
    /// axis of the box centres. O(n log n).
    pub(crate) fn new(boxes: &[(Vec3, Vec3)]) -> Self {
        let centre: Vec<[f64; 3]> = boxes.iter().map(|(a, b)| std::array::from_fn(|k| 0.5 * (a[k] + b[k]))).collect();
        let mut order: Vec<u32> = (0..boxes.len() as u32).collect();
        let blank = Node { lo: [0.0; 3], hi: [0.0; 3], first: 0, count: 0 };
        let mut nodes = Vec::with_capacity(2 * boxes.len() / LEAF_SIZE + 2);
        nodes.push(blank);
        // (node, start, end) still to split.
        let mut work = vec![(0usize, 0usize, boxes.len())];
        while let Some((node, start, end)) = work.pop() {
            // Box of the faces and box of their centres, in one pass.
            let mut b = [[f64::INFINITY; 3], [f64::NEG_INFINITY; 3], [f64::INFINITY; 3], [f64::NEG_INFINITY; 3]];
            for &f in &order[start..end] {
                let (lo, hi) = &boxes[f as usize];
                let c = &centre[f as usize];
                for k in 0..3 {
                    b[0][k] = b[0][k].min(lo[k]);
                    b[1][k] = b[1][k].max(hi[k]);
                    b[2][k] = b[2][k].min(c[k]);
                    b[3][k] = b[3][k].max(c[k]);
                }
            }
            let (lo, hi) = (Vec3::from(b[0]), Vec3::from(b[1]));
            nodes[node].lo = pad(lo, hi, -1.0);
            nodes[node].hi = pad(lo, hi, 1.0);
            if end - start <= LEAF_SIZE {
                nodes[node].first = start as u32;
                nodes[node].count = (end - start) as u32;
                continue;
            }
            let axis = (0..3).max_by(|&i, &j| (b[3][i] - b[2][i]).total_cmp(&(b[3][j] - b[2][j]))).unwrap_or(0);
            let mid = (end - start) / 2;
            order[start..end]
                .select_nth_unstable_by(mid, |&x, &y| centre[x as usize][axis].total_cmp(&centre[y as usize][axis]));
            let left = nodes.len();
            nodes.push(blank);
            nodes.push(blank);
            nodes[node].first = left as u32;
            work.push((left, start, start + mid));
            work.push((left + 1, start + mid, end));
        }
        Self { nodes, order }
    }

    /// Exact nearest face to `p` among those `test` can beat `best_d2` with: visits the nodes
    /// nearest first and prunes any whose box is no nearer than the best so far. `test(face)`
    /// returns the face's squared distance to `p`; `best` starts at (`best_d2`, `best_face`)
    /// and is returned updated.
    pub(crate) fn nearest(
        &self,
        p: &Vec3,
        mut best_d2: f64,
        mut best_face: usize,
        mut test: impl FnMut(usize) -> f64,
    ) -> (f64, usize) {
        let q = [p.x as f32, p.y as f32, p.z as f32];
        let mut stack: [u32; 64] = [0; 64];
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let n = &self.nodes[stack[top] as usize];
            if f64::from(box_distance2(&q, n)) > best_d2 * (1.0 + crate::body_query::TIE) {
                continue;
            }
            if n.count > 0 {
                for &f in &self.order[n.first as usize..(n.first + n.count) as usize] {
                    let d2 = test(f as usize);
                    if crate::body_query::closer(d2, f as usize, best_d2, best_face) {
                        best_d2 = best_d2.min(d2);
                        best_face = f as usize;
                    }
                }
                continue;
            }
            let (l, r) = (n.first, n.first + 1);
            let (dl, dr) = (box_distance2(&q, &self.nodes[l as usize]), box_distance2(&q, &self.nodes[r as usize]));
            // Nearer child on top of the stack; the depth is ~log2(n / LEAF_SIZE) < 64.
            let (near, far, dnear, dfar) = if dl <= dr { (l, r, dl, dr) } else { (r, l, dr, dl) };
            let keep = best_d2 * (1.0 + crate::body_query::TIE);
            if f64::from(dfar) <= keep && top < stack.len() {
                stack[top] = far;
                top += 1;
            }
            if f64::from(dnear) <= keep && top < stack.len() {
                stack[top] = near;
                top += 1;
            }
        }
        (best_d2, best_face)
    }
}

/// The box corner in f32, moved outward by 10 µm plus a relative 1e-6 of its extent.
fn pad(lo: Vec3, hi: Vec3, side: f64) -> [f32; 3] {
    let c = if side < 0.0 { lo } else { hi };
    std::array::from_fn(|k| (c[k] + side * (1e-5 + 1e-6 * (hi[k] - lo[k]).abs() + 1e-7 * c[k].abs())) as f32)
}

/// Squared distance from q to a node's box (0 inside).
fn box_distance2(q: &[f32; 3], n: &Node) -> f32 {
    let mut d2 = 0.0;
    for k in 0..3 {
        let e = (n.lo[k] - q[k]).max(q[k] - n.hi[k]).max(0.0);
        d2 += e * e;
    }
    d2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_box_matches_brute_force() {
        // Unit boxes on a jittered 3D lattice; distance to a box is exact in this test.
        let boxes: Vec<(Vec3, Vec3)> = (0..500)
            .map(|i| {
                let c = Vec3::new((i % 10) as f64, ((i / 10) % 10) as f64, (i / 100) as f64) * 0.3
                    + Vec3::new((i as f64 * 0.37).sin(), (i as f64 * 0.73).cos(), (i as f64 * 1.3).sin()) * 0.05;
                (c - Vec3::repeat(0.01), c + Vec3::repeat(0.01))
            })
            .collect();
        let bvh = FaceBvh::new(&boxes);
        let dist2 = |p: &Vec3, f: usize| {
            let (a, b) = boxes[f];
            (0..3).map(|k| (a[k] - p[k]).max(p[k] - b[k]).max(0.0).powi(2)).sum::<f64>()
        };
        for i in 0..300 {
            let t = i as f64;
            let p = Vec3::new((t * 0.11).sin() * 3.0 + 1.5, (t * 0.07).cos() * 3.0, (t * 0.05).sin() * 2.0 + 0.6);
            let (d2, f) = bvh.nearest(&p, f64::INFINITY, usize::MAX, |f| dist2(&p, f));
            let brute = (0..boxes.len()).map(|f| dist2(&p, f)).fold(f64::INFINITY, f64::min);
            assert!((d2 - brute).abs() < 1e-12, "{d2} vs {brute}");
            assert!((dist2(&p, f) - brute).abs() < 1e-12);
        }
        // An upper bound that nothing beats leaves the answer as it was.
        let (d2, f) = bvh.nearest(&Vec3::zeros(), 0.0, 7, |f| dist2(&Vec3::zeros(), f));
        assert_eq!((d2, f), (0.0, 7));
    }
}
