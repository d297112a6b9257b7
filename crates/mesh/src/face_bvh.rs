//! A bounding-volume hierarchy over the faces of a mesh, for exact closest-face searches.

use wide::f32x4;

use crate::Vec3;

/// Faces per leaf at most: one chunk of [`crate::face_bounds::FaceBounds::scan`], whose
/// bounds are computed together. Since scans work by chunks, 32 measured best (paired example
/// runs, the fastest of seven: long skirt 5.65 → 4.86 ms, t-shirt 4.87 → 4.49, band 5.54 →
/// 5.20 against 8; 24 alike; 16 and 64 slower; 2026-12-15). Before, 8 had beaten 4 and 16.
const LEAF_SIZE: usize = 32;
const _: () = assert!(LEAF_SIZE <= crate::face_bounds::CHUNK_FACES);

/// Children per node: a node's four boxes are tested as one SSE vector.
const WIDTH: usize = 4;

/// A 4-ary tree of axis-aligned f32 boxes (padded outward so f32 rounding never makes a lower
/// bound too large). Each internal node holds the boxes of its children, so a step of the
/// search reads one 128-byte node and tests its four children without touching them.
pub(crate) struct FaceBvh {
    /// Internal nodes; node 0 holds the root (as child 0; the others are empty).
    nodes: Vec<Node>,
    /// Face indices; a leaf holds `order[first..first + count]` (its slots).
    order: Vec<u32>,
}

/// A child reference: an internal node index, or a leaf (`LEAF | first slot`, with its count;
/// an empty child is an empty leaf).
const LEAF: u32 = 1 << 31;

#[derive(Clone, Copy)]
#[repr(C, align(64))]
struct Node {
    /// The children's box bounds, per axis the four side by side: lo x, y, z, then hi x, y, z
    /// (an empty child: lo = +∞, hi = −∞).
    bounds: [[f32; WIDTH]; 6],
    child: [u32; WIDTH],
    /// Faces of each child when it is a leaf (0 for an internal node or an empty child).
    count: [u32; WIDTH],
}

const EMPTY: Node = Node {
    bounds: [
        [f32::INFINITY; WIDTH],
        [f32::INFINITY; WIDTH],
        [f32::INFINITY; WIDTH],
        [f32::NEG_INFINITY; WIDTH],
        [f32::NEG_INFINITY; WIDTH],
        [f32::NEG_INFINITY; WIDTH],
    ],
    // Empty leaves: visiting one tests nothing.
    child: [LEAF; WIDTH],
    count: [0; WIDTH],
};

/// One child while building: its box and reference.
struct Built {
    lo: [f32; 3],
    hi: [f32; 3],
    child: u32,
    count: u32,
}

impl FaceBvh {
    /// Builds the tree over `boxes` (one (lo, hi) per face) by median splits on the longest
    /// axis of the box centres, two levels of them per node. O(n log n).
    pub(crate) fn new(boxes: &[(Vec3, Vec3)]) -> Self {
        let centre: Vec<[f64; 3]> = boxes.iter().map(|(a, b)| std::array::from_fn(|k| 0.5 * (a[k] + b[k]))).collect();
        let mut tree = Self {
            nodes: Vec::with_capacity(boxes.len() / LEAF_SIZE / 2 + 2),
            order: (0..boxes.len() as u32).collect(),
        };
        tree.nodes.push(EMPTY);
        if !boxes.is_empty() {
            let root = tree.build(boxes, &centre, 0, boxes.len());
            tree.nodes[0].set_child(0, &root);
        }
        tree
    }

    /// The subtree over `order[start..end]` (non-empty).
    fn build(&mut self, boxes: &[(Vec3, Vec3)], centre: &[[f64; 3]], start: usize, end: usize) -> Built {
        let mut b = [[f64::INFINITY; 3], [f64::NEG_INFINITY; 3]];
        for &f in &self.order[start..end] {
            let (lo, hi) = &boxes[f as usize];
            for k in 0..3 {
                b[0][k] = b[0][k].min(lo[k]);
                b[1][k] = b[1][k].max(hi[k]);
            }
        }
        let (lo, hi) = (Vec3::from(b[0]), Vec3::from(b[1]));
        let (lo, hi) = (pad(lo, hi, -1.0), pad(lo, hi, 1.0));
        if end - start <= LEAF_SIZE {
            return Built { lo, hi, child: LEAF | start as u32, count: (end - start) as u32 };
        }
        // Two levels of median splits: up to four children.
        let mid = self.split(centre, start, end);
        let mut ranges = Vec::with_capacity(WIDTH);
        for (s, e) in [(start, mid), (mid, end)] {
            if e - s > LEAF_SIZE {
                let m = self.split(centre, s, e);
                ranges.extend([(s, m), (m, e)]);
            } else {
                ranges.push((s, e));
            }
        }
        let node = self.nodes.len();
        self.nodes.push(EMPTY);
        for (k, (s, e)) in ranges.into_iter().enumerate() {
            let c = self.build(boxes, centre, s, e);
            self.nodes[node].set_child(k, &c);
        }
        Built { lo, hi, child: node as u32, count: 0 }
    }

    /// Orders `order[start..end]` (more than one face) about its median along the longest axis
    /// of the box centres; returns the median's slot.
    fn split(&mut self, centre: &[[f64; 3]], start: usize, end: usize) -> usize {
        let mut b = [[f64::INFINITY; 3], [f64::NEG_INFINITY; 3]];
        for &f in &self.order[start..end] {
            let c = &centre[f as usize];
            for k in 0..3 {
                b[0][k] = b[0][k].min(c[k]);
                b[1][k] = b[1][k].max(c[k]);
            }
        }
        let axis = (0..3).max_by(|&i, &j| (b[1][i] - b[0][i]).total_cmp(&(b[1][j] - b[0][j]))).unwrap_or(0);
        let mid = start + (end - start) / 2;
        self.order[start..end].select_nth_unstable_by(mid - start, |&x, &y| {
            centre[x as usize][axis].total_cmp(&centre[y as usize][axis])
        });
        mid
    }

    /// Visits, nearest box first, every leaf whose box is nearer to `p` than the bound
    /// (squared distance, starting at `bound2`): `leaf(slots)` tests the faces of one leaf
    /// (slots `slots` of [`FaceBvh::order`]) and returns the bound as it then is (the best
    /// squared distance so far, say).
    pub(crate) fn nearest(&self, p: &Vec3, mut bound2: f64, mut leaf: impl FnMut(std::ops::Range<usize>) -> f64) {
        let q = [p.x as f32, p.y as f32, p.z as f32].map(f32x4::splat);
        // (child reference, count, squared box distance); the depth is ~log4(n / LEAF_SIZE),
        // and each level leaves at most three siblings on the stack.
        let mut stack: [(u32, u32, f32); 64] = [(0, 0, 0.0); 64];
        stack[0] = (self.nodes[0].child[0], self.nodes[0].count[0], box_distances2(&q, &self.nodes[0])[0]);
        let mut top = 1usize;
        let keep = |bound2: f64| (bound2 * (1.0 + crate::body_query::TIE)) as f32 * (1.0 + 1e-6);
        while top > 0 {
            top -= 1;
            let (child, count, d2) = stack[top];
            if d2 > keep(bound2) {
                continue;
            }
            if child & LEAF != 0 {
                let first = (child & !LEAF) as usize;
                bound2 = leaf(first..first + count as usize);
                continue;
            }
            let n = &self.nodes[child as usize];
            let d = box_distances2(&q, n);
            let keep = keep(bound2);
            // The children within the bound, farthest first, so the nearest is popped next.
            for k in sort4_descending(d) {
                let k = k as usize;
                if d[k] <= keep && top < stack.len() {
                    stack[top] = (n.child[k], n.count[k], d[k]);
                    top += 1;
                }
            }
        }
    }

    /// Each leaf's slots (first, count), in slot order.
    pub(crate) fn leaves(&self) -> Vec<(usize, usize)> {
        let mut leaves: Vec<(usize, usize)> = self
            .nodes
            .iter()
            .flat_map(|n| (0..WIDTH).map(move |k| (n.child[k], n.count[k])))
            .filter(|&(child, count)| child & LEAF != 0 && count > 0)
            .map(|(child, count)| ((child & !LEAF) as usize, count as usize))
            .collect();
        leaves.sort_unstable();
        leaves
    }

    /// Face index of each leaf slot (leaves hold consecutive slots).
    pub(crate) fn order(&self) -> &[u32] {
        &self.order
    }
}

/// The box corner in f32, moved outward by 10 µm plus a relative 1e-6 of its extent.
fn pad(lo: Vec3, hi: Vec3, side: f64) -> [f32; 3] {
    let c = if side < 0.0 { lo } else { hi };
    std::array::from_fn(|k| (c[k] + side * (1e-5 + 1e-6 * (hi[k] - lo[k]).abs() + 1e-7 * c[k].abs())) as f32)
}

impl Node {
    /// Sets child k.
    fn set_child(&mut self, k: usize, c: &Built) {
        for a in 0..3 {
            self.bounds[a][k] = c.lo[a];
            self.bounds[3 + a][k] = c.hi[a];
        }
        self.child[k] = c.child;
        self.count[k] = c.count;
    }
}

/// Squared distances from q (each coordinate in all four lanes) to the four children's boxes
/// of node n (0 inside, infinite for an empty child): per axis max(lo − x, x − hi, 0)², summed.
#[inline]
fn box_distances2(q: &[f32x4; 3], n: &Node) -> [f32; WIDTH] {
    let mut d2 = f32x4::ZERO;
    for (a, &x) in q.iter().enumerate() {
        let lo = f32x4::new(n.bounds[a]) - x;
        let hi = x - f32x4::new(n.bounds[3 + a]);
        let e = lo.fast_max(hi).fast_max(f32x4::ZERO);
        d2 += e * e;
    }
    d2.to_array()
}

/// The lanes 0..4 ordered by decreasing `d` (ties: the higher lane first), by a five-step
/// sorting network without branches.
#[inline]
fn sort4_descending(d: [f32; WIDTH]) -> [u8; WIDTH] {
    // Distances are ≥ 0 (or +∞), so their bits order as they do; the lane rides in the low bits
    // of a u64 key.
    let mut k = std::array::from_fn::<u64, WIDTH, _>(|i| (u64::from(d[i].to_bits()) << 2) | i as u64);
    let mut swap = |i: usize, j: usize| {
        let (a, b) = (k[i], k[j]);
        (k[i], k[j]) = (a.max(b), a.min(b));
    };
    swap(0, 1);
    swap(2, 3);
    swap(0, 2);
    swap(1, 3);
    swap(1, 2);
    k.map(|x| (x & 3) as u8)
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
            let (d2, f) = search(&bvh, &p, f64::INFINITY, usize::MAX, &dist2);
            let brute = (0..boxes.len()).map(|f| dist2(&p, f)).fold(f64::INFINITY, f64::min);
            assert!((d2 - brute).abs() < 1e-12, "{d2} vs {brute}");
            assert!((dist2(&p, f) - brute).abs() < 1e-12);
        }
        // An upper bound that nothing beats leaves the answer as it was.
        assert_eq!(search(&bvh, &Vec3::zeros(), 0.0, 7, &dist2), (0.0, 7));
    }

    /// The nearest box through `FaceBvh::nearest`, from the bound (`d2`, `face`).
    fn search(bvh: &FaceBvh, p: &Vec3, d2: f64, face: usize, dist2: &dyn Fn(&Vec3, usize) -> f64) -> (f64, usize) {
        let mut best = (d2, face);
        bvh.nearest(p, d2, |slots| {
            for slot in slots {
                let f = bvh.order()[slot] as usize;
                let d2 = dist2(p, f);
                if crate::body_query::closer(d2, f, best.0, best.1) {
                    best = (best.0.min(d2), f);
                }
            }
            best.0
        });
        best
    }
}
