use rayon::prelude::*;

use crate::{Vec3, winding_number::triangle_solid_angle};

/// Faces per leaf.
const LEAF_FACES: usize = 8;

/// A cluster farther than this many of its radii from a query point counts as one dipole.
const FAR_RATIO: f64 = 2.0;

/// Fast generalised winding numbers of one mesh (Barill et al. 2018, first order): a tree of
/// face clusters, each far cluster taken as its area-weighted normal at its centroid and the
/// near leaves summed exactly. Unlike a closest-point sign test it stays right where a mesh
/// passes through itself (a posed body's arm through its torso): ≈0 outside every part, ≥1
/// inside one.
pub struct WindingTree {
    nodes: Vec<Node>,
    /// Face corners in leaf order.
    tris: Vec<[Vec3; 3]>,
}

struct Node {
    /// Area-weighted centroid and the sum of the faces' area vectors (½ (b − a) × (c − a)).
    centre: Vec3,
    area_normal: Vec3,
    /// Largest distance from `centre` to a corner of the cluster's faces.
    radius: f64,
    kind: NodeKind,
}

/// A leaf holds the faces `tris[start..end]`; an inner node its two children's indices.
enum NodeKind {
    Leaf { start: usize, end: usize },
    Inner { left: usize, right: usize },
}

impl WindingTree {
    /// Builds the tree over a mesh's `faces` (indices into `positions`, all in range; a closed
    /// mesh for the numbers to mean inside and outside).
    pub fn new(positions: &[Vec3], faces: &[[u32; 3]]) -> Self {
        let tris: Vec<[Vec3; 3]> = faces.iter().map(|f| f.map(|v| positions[v as usize])).collect();
        let centroids: Vec<Vec3> = tris.iter().map(|t| (t[0] + t[1] + t[2]) / 3.0).collect();
        let mut order: Vec<usize> = (0..tris.len()).collect();
        let mut tree = WindingTree { nodes: Vec::new(), tris: Vec::with_capacity(tris.len()) };
        if !tris.is_empty() {
            tree.build(&tris, &centroids, &mut order);
        }
        tree
    }

    /// Builds the node over the faces `ids`; returns its index.
    fn build(&mut self, tris: &[[Vec3; 3]], centroids: &[Vec3], ids: &mut [usize]) -> usize {
        let mut area_normal = Vec3::zeros();
        let mut weighted = Vec3::zeros();
        let mut area = 0.0;
        for &f in ids.iter() {
            let [a, b, c] = tris[f];
            let n = (b - a).cross(&(c - a)) * 0.5;
            let w = n.norm();
            area_normal += n;
            weighted += centroids[f] * w;
            area += w;
        }
        let centre = if area > 0.0 {
            weighted / area
        } else {
            ids.iter().map(|&f| centroids[f]).sum::<Vec3>() / ids.len() as f64
        };
        let radius = ids.iter().flat_map(|&f| tris[f]).map(|p| (p - centre).norm()).fold(0.0, f64::max);
        let index = self.nodes.len();
        self.nodes.push(Node { centre, area_normal, radius, kind: NodeKind::Leaf { start: 0, end: 0 } });
        let kind = if ids.len() <= LEAF_FACES {
            let start = self.tris.len();
            self.tris.extend(ids.iter().map(|&f| tris[f]));
            NodeKind::Leaf { start, end: self.tris.len() }
        } else {
            // Split at the median centroid along the widest axis of the centroids' box.
            let (mut lo, mut hi) = (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY));
            for &f in ids.iter() {
                lo = lo.inf(&centroids[f]);
                hi = hi.sup(&centroids[f]);
            }
            let axis = (hi - lo).imax();
            let mid = ids.len() / 2;
            ids.select_nth_unstable_by(mid, |&a, &b| centroids[a][axis].total_cmp(&centroids[b][axis]));
            let (l, r) = ids.split_at_mut(mid);
            let left = self.build(tris, centroids, l);
            let right = self.build(tris, centroids, r);
            NodeKind::Inner { left, right }
        };
        self.nodes[index].kind = kind;
        index
    }

    /// The winding number at `p`.
    pub fn winding_number(&self, p: &Vec3) -> f64 {
        if self.nodes.is_empty() {
            return 0.0;
        }
        let mut total = 0.0;
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            let node = &self.nodes[i];
            let d = node.centre - p;
            let r = d.norm();
            if r > FAR_RATIO * node.radius {
                total += node.area_normal.dot(&d) / (r * r * r);
                continue;
            }
            match node.kind {
                NodeKind::Leaf { start, end } => {
                    total += self.tris[start..end].iter().map(|t| triangle_solid_angle(t, p)).sum::<f64>();
                }
                NodeKind::Inner { left, right } => {
                    stack.push(left);
                    stack.push(right);
                }
            }
        }
        total / (4.0 * std::f64::consts::PI)
    }

    /// Winding numbers at many points, in parallel.
    pub fn winding_numbers(&self, points: &[Vec3]) -> Vec<f64> {
        points.par_iter().map(|p| self.winding_number(p)).collect()
    }

    /// Whether `p` is inside the mesh (winding number above ½).
    pub fn is_inside(&self, p: &Vec3) -> bool {
        self.winding_number(p) > 0.5
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body_query::tests::sphere;
    use crate::{TriMesh, winding_number};

    /// Two spheres that pass through each other, as one mesh (a body whose arm is in its torso).
    fn overlapping() -> TriMesh {
        let a = sphere(0.3, 3);
        let b = sphere(0.2, 3);
        let b = TriMesh::new(b.positions.iter().map(|p| p + Vec3::new(0.35, 0.0, 0.0)).collect(), b.faces.clone())
            .expect("test data");
        let k = a.n_vertices() as u32;
        let mut positions = a.positions.clone();
        positions.extend(&b.positions);
        let mut faces = a.faces.clone();
        faces.extend(b.faces.iter().map(|f| f.map(|v| v + k)));
        TriMesh::new(positions, faces).expect("test data")
    }

    #[test]
    fn agrees_with_the_exact_sum_near_and_far() {
        let mesh = overlapping();
        let tree = WindingTree::new(&mesh.positions, &mesh.faces);
        let mut worst: f64 = 0.0;
        // A lattice through both spheres, their overlap and the space around them.
        for i in 0..17 {
            for j in 0..9 {
                for k in 0..9 {
                    let p = Vec3::new(-0.45 + 0.06 * i as f64, -0.36 + 0.09 * j as f64, -0.36 + 0.09 * k as f64);
                    worst = worst.max((tree.winding_number(&p) - winding_number(&mesh, &p)).abs());
                }
            }
        }
        assert!(worst < 0.05, "largest difference {worst}");
    }

    #[test]
    fn counts_overlaps_twice_and_the_outside_as_nothing() {
        let tree = {
            let m = overlapping();
            WindingTree::new(&m.positions, &m.faces)
        };
        let w = |x: f64| tree.winding_number(&Vec3::new(x, 0.0, 0.0));
        assert!((w(0.0) - 1.0).abs() < 0.05);
        assert!((w(0.25) - 2.0).abs() < 0.05);
        assert!((w(0.5) - 1.0).abs() < 0.05);
        assert!(w(0.6).abs() < 0.05);
        assert!(w(-0.35).abs() < 0.05);
    }
}
