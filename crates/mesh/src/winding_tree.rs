use rayon::prelude::*;

use crate::{Vec3, winding_number::triangle_solid_angle_fast};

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
    /// (FAR_RATIO × the largest distance from `centre` to a corner of the cluster's faces)².
    far_sq: f64,
    kind: NodeKind,
}

/// A face's area vector (½ (b − a) × (c − a)), its length and the face's centroid.
struct FaceData {
    area_normal: Vec3,
    area: f64,
    centroid: Vec3,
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
        // Per face, once: its area vector, its area and its centroid.
        let faces: Vec<FaceData> = tris
            .iter()
            .map(|&[a, b, c]| {
                let area_normal = (b - a).cross(&(c - a)) * 0.5;
                FaceData { area_normal, area: area_normal.norm(), centroid: (a + b + c) / 3.0 }
            })
            .collect();
        let mut order: Vec<usize> = (0..tris.len()).collect();
        let mut tree = WindingTree { nodes: Vec::new(), tris: Vec::with_capacity(tris.len()) };
        if !tris.is_empty() {
            tree.build(&tris, &faces, &mut order);
        }
        tree
    }

    /// Builds the node over the faces `ids`; returns its index.
    fn build(&mut self, tris: &[[Vec3; 3]], faces: &[FaceData], ids: &mut [usize]) -> usize {
        let mut area_normal = Vec3::zeros();
        let mut weighted = Vec3::zeros();
        let mut area = 0.0;
        for &f in ids.iter() {
            let d = &faces[f];
            area_normal += d.area_normal;
            weighted += d.centroid * d.area;
            area += d.area;
        }
        let centre = if area > 0.0 {
            weighted / area
        } else {
            ids.iter().map(|&f| faces[f].centroid).sum::<Vec3>() / ids.len() as f64
        };
        let radius = ids.iter().flat_map(|&f| tris[f]).map(|p| (p - centre).norm_squared()).fold(0.0, f64::max).sqrt();
        let index = self.nodes.len();
        self.nodes.push(Node {
            centre,
            area_normal,
            far_sq: (FAR_RATIO * radius).powi(2),
            kind: NodeKind::Leaf { start: 0, end: 0 },
        });
        let kind = if ids.len() <= LEAF_FACES {
            let start = self.tris.len();
            self.tris.extend(ids.iter().map(|&f| tris[f]));
            NodeKind::Leaf { start, end: self.tris.len() }
        } else {
            // Split at the median centroid along the widest axis of the centroids' box.
            let (mut lo, mut hi) = (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY));
            for &f in ids.iter() {
                lo = lo.inf(&faces[f].centroid);
                hi = hi.sup(&faces[f].centroid);
            }
            let axis = (hi - lo).imax();
            let mid = ids.len() / 2;
            ids.select_nth_unstable_by(mid, |&a, &b| faces[a].centroid[axis].total_cmp(&faces[b].centroid[axis]));
            let (l, r) = ids.split_at_mut(mid);
            let left = self.build(tris, faces, l);
            let right = self.build(tris, faces, r);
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
        // The tree is balanced (median splits): its depth is about log2 of its leaves, so a
        // fixed stack holds any body; a deeper one falls back to a growable stack.
        let mut fixed = [0usize; 64];
        let mut top = 1;
        let mut spill: Vec<usize> = Vec::new();
        loop {
            let i = if let Some(i) = spill.pop() {
                i
            } else if top > 0 {
                top -= 1;
                fixed[top]
            } else {
                break;
            };
            let node = &self.nodes[i];
            let d = node.centre - p;
            let r2 = d.norm_squared();
            if r2 > node.far_sq {
                let r = r2.sqrt();
                total += node.area_normal.dot(&d) / (r * r * r);
                continue;
            }
            match node.kind {
                NodeKind::Leaf { start, end } => {
                    total += self.tris[start..end].iter().map(|t| triangle_solid_angle_fast(t, p)).sum::<f64>();
                }
                NodeKind::Inner { left, right } => {
                    for child in [left, right] {
                        if top < fixed.len() {
                            fixed[top] = child;
                            top += 1;
                        } else {
                            spill.push(child);
                        }
                    }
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
