use gensim_mesh::{Topology, TriMesh, Vec3, cotan_weights, edge_areas, face_areas, interior_edges, vertex_areas};
use gensim_scene::Fabric;

use crate::{
    EnergyInput, GRAVITY, PIN_SCALE_M, Terms, boundary_vertices, hinge_cos_sin, hinge_stiffness, stretch_cost,
};

/// The rest-state parts of the six physics terms of one garment in one fabric (topology, rest
/// lengths, hinge angles and stiffnesses, cotangent weights, areas), computed once, so that many
/// deformations of the garment can be scored (the PEN guard scores several candidates per
/// drape). [`GarmentPhysics::terms`] gives the same numbers as
/// [`physics_terms`](crate::physics_terms), bit for bit: the arithmetic is the same, in the
/// same order.
#[derive(Debug, Clone)]
pub struct GarmentPhysics {
    pub(crate) rest_y: Vec<f64>,
    /// Per vertex: density × area × g.
    pub(crate) weight_n: Vec<f64>,
    pub(crate) vertex_area: Vec<f64>,
    pub(crate) edges: Vec<[u32; 2]>,
    pub(crate) rest_length: Vec<f64>,
    /// Per edge: ½ k_s a_e (J), k_s the fabric's membrane stiffness, a_e a third of the rest
    /// area of the edge's faces (so the edges share out the garment's area).
    pub(crate) stretch_weight: Vec<f64>,
    pub(crate) stretch_mean: f64,
    pub(crate) stretch_std: f64,
    /// Per interior edge: the edge, the opposite vertices, rest (cos, sin) and stiffness.
    pub(crate) hinges: Vec<Hinge>,
    pub(crate) faces: Vec<[u32; 3]>,
    pub(crate) cot: Vec<[f64; 3]>,
    /// Per edge of `edges`: its cotangent Laplacian weight, ½ Σ cot over its faces (the same
    /// operator as `laplacian`'s face loop, one pass over the edges).
    pub(crate) edge_cot: Vec<f64>,
    pub(crate) boundary: Vec<bool>,
}

#[derive(Debug, Clone, Copy)]
pub(crate) struct Hinge {
    pub(crate) edge: [usize; 2],
    pub(crate) opposite: [usize; 2],
    /// The two faces, and ±1 for each: the hinge's normals n0 = (b−a)×(c−a) and
    /// n1 = (a−b)×(d−b) are these faces' area normals times these signs (−1 only where the
    /// mesh's orientation flips across the edge).
    pub(crate) faces: [usize; 2],
    pub(crate) face_sign: [f64; 2],
    pub(crate) rest_cos_sin: (f64, f64),
    pub(crate) stiffness: f64,
}

impl GarmentPhysics {
    pub fn new(rest: &TriMesh, fabric: &Fabric) -> Self {
        Self::with_topology(rest, &Topology::new(rest), fabric)
    }

    /// [`GarmentPhysics::new`] with the rest mesh's topology already built (`topo` must be
    /// `Topology::new(rest)`).
    pub fn with_topology(rest: &TriMesh, topo: &Topology, fabric: &Fabric) -> Self {
        let r = &rest.positions;
        let areas = face_areas(rest);
        let vertex_area = vertex_areas(rest);
        let weight_n = vertex_area.iter().map(|&a| fabric.density_kg_m2 * a * GRAVITY).collect();
        let rest_length = topo.edges.iter().map(|&[a, b]| (r[a as usize] - r[b as usize]).norm().max(1e-9)).collect();
        let stretch_weight = edge_areas(topo, &areas).iter().map(|a| 0.5 * fabric.stretch_stiffness_n_m * a).collect();
        let hinges = interior_edges(rest, topo)
            .iter()
            .map(|h| {
                let [a, b] = h.edge.map(|i| i as usize);
                let [c, d] = h.opposite.map(|i| i as usize);
                let area = areas[h.faces[0] as usize] + areas[h.faces[1] as usize];
                let faces = h.faces.map(|f| f as usize);
                // Whether a face runs through `from` then `to` (counter-clockwise there).
                let runs = |f: usize, from: usize, to: usize| {
                    let t = rest.faces[f].map(|i| i as usize);
                    (0..3).any(|k| t[k] == from && t[(k + 1) % 3] == to)
                };
                let sign = |ok: bool| if ok { 1.0 } else { -1.0 };
                Hinge {
                    edge: [a, b],
                    opposite: [c, d],
                    faces,
                    face_sign: [sign(runs(faces[0], a, b)), sign(runs(faces[1], b, a))],
                    rest_cos_sin: hinge_cos_sin(r[a], r[b], r[c], r[d]),
                    stiffness: hinge_stiffness(fabric.bending_stiffness_nm, (r[b] - r[a]).norm_squared(), area),
                }
            })
            .collect();
        let cot = cotan_weights(rest).cot;
        let mut edge_cot = vec![0.0; topo.edges.len()];
        for (fe, c) in topo.face_edges.iter().zip(&cot) {
            for k in 0..3 {
                edge_cot[fe[k] as usize] += 0.5 * c[k];
            }
        }
        Self {
            rest_y: r.iter().map(|p| p.y).collect(),
            weight_n,
            vertex_area,
            edges: topo.edges.clone(),
            rest_length,
            stretch_weight,
            stretch_mean: fabric.stretch_mean,
            stretch_std: fabric.stretch_std,
            hinges,
            faces: rest.faces.clone(),
            cot,
            edge_cot,
            boundary: boundary_vertices(rest, topo),
        }
    }

    pub fn n_vertices(&self) -> usize {
        self.rest_y.len()
    }

    /// The six unweighted terms at `input.x` (#V positions, panics on another length); only the
    /// collision margin of `input.weights` is used. Definitions: [`physics_terms`](crate::physics_terms).
    pub fn terms(&self, input: &EnergyInput<'_>) -> Terms<f64> {
        let EnergyInput { x, pins, pin_targets, contacts, weights } = *input;
        let collision_margin_m = weights.collision_margin_m;
        assert_eq!(x.len(), self.n_vertices(), "one position per garment vertex");
        let gravity = (0..x.len()).map(|i| self.weight_n[i] * (x[i].y - self.rest_y[i])).sum();
        let (mu, sigma) = (self.stretch_mean, self.stretch_std);
        let restrain = self
            .edges
            .iter()
            .zip(self.rest_length.iter().zip(&self.stretch_weight))
            .map(|(&[a, b], (&l0, &w))| {
                let phi = ((x[a as usize] - x[b as usize]).norm() - l0) / l0;
                w * stretch_cost(phi, mu, sigma)
            })
            .sum::<f64>();
        let pin = if pins.is_empty() {
            0.0
        } else {
            pins.iter().zip(pin_targets).map(|(&p, t)| (x[p as usize] - t).norm_squared()).sum::<f64>()
                / (pins.len() as f64 * PIN_SCALE_M * PIN_SCALE_M)
        };
        // Accumulated in hinge order from -0.0, as `Iterator::sum` does.
        let mut bending = -0.0_f64;
        for h in &self.hinges {
            let (cos1, sin1, cos0, sin0) = self.hinge_angles(x, h);
            bending += h.stiffness * 2.0 * (1.0 - (cos1 * cos0 + sin1 * sin0));
        }
        let lap = self.laplacian(x);
        let (mut num, mut den) = (0.0, 0.0);
        for ((&area, &boundary), l) in self.vertex_area.iter().zip(&self.boundary).zip(&lap) {
            if boundary || area <= 0.0 {
                continue;
            }
            let delta = l / (2.0 * area.max(1e-18));
            num += area * delta.norm_squared();
            den += area;
        }
        let smoothing = if den > 0.0 { num / den } else { 0.0 };
        let collision = if contacts.is_empty() {
            0.0
        } else {
            let eps = collision_margin_m.max(1e-9);
            contacts
                .iter()
                .zip(x)
                .map(|(c, p)| (eps - (p - c.point).dot(&c.normal)).max(0.0).powi(2) / (eps * eps))
                .sum::<f64>()
                / x.len() as f64
        };
        Terms { gravity, restrain, pin, bending, smoothing, collision }
    }

    /// Mean |θ − θ̂| over the hinges at `x`, radians: a readable bending measure, not a term.
    pub fn mean_dihedral_change(&self, x: &[Vec3]) -> f64 {
        let mut sum = -0.0_f64;
        for h in &self.hinges {
            let (cos1, sin1, cos0, sin0) = self.hinge_angles(x, h);
            sum += (sin1 * cos0 - cos1 * sin0).atan2(cos1 * cos0 + sin1 * sin0).abs();
        }
        sum / self.hinges.len().max(1) as f64
    }

    /// (cos θ, sin θ, cos θ̂, sin θ̂) of a hinge at `x` and at rest.
    fn hinge_angles(&self, x: &[Vec3], h: &Hinge) -> (f64, f64, f64, f64) {
        let ([a, b], [c, d]) = (h.edge, h.opposite);
        let (cos1, sin1) = hinge_cos_sin(x[a], x[b], x[c], x[d]);
        let (cos0, sin0) = h.rest_cos_sin;
        (cos1, sin1, cos0, sin0)
    }
}

impl GarmentPhysics {
    /// (L x)_i = Σ_j ½(cot α + cot β)(x_j − x_i), rest weights, summed face by face.
    pub(crate) fn laplacian(&self, x: &[Vec3]) -> Vec<Vec3> {
        let mut lap = vec![Vec3::zeros(); x.len()];
        for (t, c) in self.faces.iter().zip(&self.cot) {
            for k in 0..3 {
                let (i, j) = (t[(k + 1) % 3] as usize, t[(k + 2) % 3] as usize);
                let w = 0.5 * c[k];
                lap[i] += (x[j] - x[i]) * w;
                lap[j] += (x[i] - x[j]) * w;
            }
        }
        lap
    }

    /// [`GarmentPhysics::laplacian`] summed edge by edge: equal up to rounding, half the work
    /// (the gradient's two products).
    pub(crate) fn edge_laplacian(&self, x: &[Vec3]) -> Vec<Vec3> {
        let mut lap = vec![Vec3::zeros(); x.len()];
        for (&[i, j], &w) in self.edges.iter().zip(&self.edge_cot) {
            let (i, j) = (i as usize, j as usize);
            let d = (x[j] - x[i]) * w;
            lap[i] += d;
            lap[j] -= d;
        }
        lap
    }
}

/// A flat nx × ny sheet of 2 cm squares at y = 0.3 m, two triangles a square (tests).
#[cfg(test)]
pub(crate) fn grid_sheet(nx: usize, ny: usize) -> TriMesh {
    let positions: Vec<Vec3> =
        (0..ny).flat_map(|j| (0..nx).map(move |i| Vec3::new(i as f64 * 0.02, 0.3, j as f64 * 0.02))).collect();
    let mut faces = Vec::new();
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let v = (j * nx + i) as u32;
            faces.push([v, v + nx as u32, v + 1]);
            faces.push([v + 1, v + nx as u32, v + nx as u32 + 1]);
        }
    }
    TriMesh::new(positions, faces).expect("a valid sheet")
}

#[cfg(test)]
mod tests {
    use super::*;
    use gensim_scene::FabricLibrary;

    #[test]
    fn edge_laplacian_is_the_face_laplacian() {
        let rest = grid_sheet(6, 5);
        let physics = GarmentPhysics::new(&rest, &FabricLibrary::embedded().get("silk").expect("silk"));
        let x: Vec<Vec3> = rest
            .positions
            .iter()
            .enumerate()
            .map(|(k, p)| p + Vec3::new(0.003 * (k as f64).sin(), 0.01 * (k as f64 * 0.7).cos(), 0.002))
            .collect();
        let (faces, edges) = (physics.laplacian(&x), physics.edge_laplacian(&x));
        let scale = faces.iter().map(|l| l.norm()).fold(0.0, f64::max);
        assert!(scale > 0.0);
        for (i, (a, b)) in faces.iter().zip(&edges).enumerate() {
            assert!((a - b).norm() <= 1e-12 * scale, "vertex {i}: {a:?} against {b:?}");
        }
    }
}
