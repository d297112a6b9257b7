use gensim_mesh::{Topology, TriMesh, Vec3};
use gensim_scene::Fabric;

use crate::{EnergyInput, GarmentPhysics, Terms};

/// Gravity, m/s² (y up).
pub const GRAVITY: f64 = 9.81;
/// Length scale of the pin term: a pin 1 cm off its target costs 1.
pub const PIN_SCALE_M: f64 = 0.01;
/// Floor of |n0|·|n1| (m⁴, two faces of about 5e-9 m² each) in dihedral angles: below it a hinge
/// counts as degenerate (cos = sin ≈ 0) instead of dividing by zero. Its square is still a normal
/// f32, so the backward pass of the tensor version cannot overflow.
pub const NORMAL_PRODUCT_FLOOR: f64 = 1e-16;

/// Closest body point and outward normal per garment vertex (computed outside autodiff).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyContact {
    pub point: Vec3,
    pub normal: Vec3,
}

/// How far below a vertex [`BodyContact::far_below`] puts its plane, metres.
const FAR_PLANE_M: f64 = 1e3;

impl BodyContact {
    /// The plane of a vertex at `p` with no body within reach: far below it, so that no move
    /// before the next search brings it within the collision margin (its term stays zero, as
    /// against a body that far).
    pub fn far_below(p: &Vec3) -> Self {
        Self { point: p - Vec3::y() * FAR_PLANE_M, normal: Vec3::y() }
    }
}

impl From<&gensim_mesh::ClosestPoint> for BodyContact {
    fn from(c: &gensim_mesh::ClosestPoint) -> Self {
        Self { point: c.point, normal: c.normal }
    }
}

/// Hinges whose two faces together have less area than this times the squared hinge length are
/// treated as if they had that area (slivers from surface extraction would otherwise weigh
/// billions of times more than a regular hinge).
pub const HINGE_AREA_FLOOR: f64 = 0.1;

/// Hinge stiffness k = 1.5 k_b |e|² / A, with A = the two faces' rest area floored at
/// [`HINGE_AREA_FLOOR`] · |e|²: at most 15 k_b. The factor makes a hinge's energy for a small
/// fold that of the reference simulator's quadratic bending (Bergou et al. 2006) with the same
/// k_b, half that of discrete shells' usual 3.
pub fn hinge_stiffness(bending_stiffness_nm: f64, edge_len_sq: f64, area: f64) -> f64 {
    1.5 * bending_stiffness_nm * edge_len_sq / area.max(HINGE_AREA_FLOOR * edge_len_sq).max(1e-18)
}

/// The six physics terms of one garment at `input` (unweighted), in plain f64: the reference
/// the tensor losses are tested against, and the energy parts of `drape --json`. Definitions
/// (per garment):
///
/// - `gravity` = Σ_i m_i g (y_i − ŷ_i), J (ŷ: template heights, so the template scores 0).
/// - `restrain` = Σ_e ½ k_s a_e c(φ_e), φ_e = (l_e − l̂_e)/l̂_e, J: an elastic membrane of the
///   fabric's stiffness k_s, a_e a third of the rest area of the edge's faces, with
///   c = [`stretch_cost`](crate::stretch_cost) (stiffer beyond the band μ ± σ by
///   [`STRAIN_LIMIT_STIFFENING`](crate::STRAIN_LIMIT_STIFFENING)).
/// - `pin` = mean_p |x_p − t_p|² / (1 cm)² (0 without pins).
/// - `bending` = Σ_h k_h · 2(1 − cos(θ_h − θ̂_h)), k_h = 1.5B|ê_h|²/(Â_0 + Â_1) (discrete shells,
///   Grinspun et al. 2003, with 2(1 − cos Δθ) ≈ Δθ² that stays smooth at folds θ ≈ π), J.
/// - `smoothing` = Σ_{i interior} A_i |Δx_i|² / Σ A_i, Δx_i = (1/2A_i) Σ_j (cot α + cot β)(x_j − x_i)
///   with rest weights and areas (the GenSim paper's Eq. 7, normalised by area so resolution
///   does not matter), m⁻².
/// - `collision` = mean_i relu(ε − d_i)² / ε², d_i = (x_i − c_i)·n_i against the closest body
///   point c_i and its outward normal n_i.
///
/// Evaluating many deformations of one garment: [`GarmentPhysics`] keeps the rest-state parts.
pub fn physics_terms(rest: &TriMesh, fabric: &Fabric, input: &EnergyInput<'_>) -> Terms<f64> {
    GarmentPhysics::new(rest, fabric).terms(input)
}

/// cos θ and sin θ of a hinge (a, b) with opposite vertices c (face a,b,c) and d (face b,a,d),
/// θ the signed angle between the face normals about a→b; zero-area faces give (0, 0).
pub fn hinge_cos_sin(a: Vec3, b: Vec3, c: Vec3, d: Vec3) -> (f64, f64) {
    let n0 = (b - a).cross(&(c - a));
    let n1 = (a - b).cross(&(d - b));
    let l = (n0.norm() * n1.norm()).max(NORMAL_PRODUCT_FLOOR);
    let e = (b - a) / (b - a).norm().max(1e-12);
    (n0.dot(&n1) / l, n0.cross(&n1).dot(&e) / l)
}

/// Vertices on a boundary edge.
pub fn boundary_vertices(mesh: &TriMesh, topo: &Topology) -> Vec<bool> {
    let mut b = vec![false; mesh.n_vertices()];
    for e in topo.boundary_edges() {
        for v in topo.edges[e] {
            b[v as usize] = true;
        }
    }
    b
}

#[cfg(test)]
mod hinge_tests {
    use super::*;

    #[test]
    fn sliver_hinges_are_floored() {
        let regular = hinge_stiffness(1e-5, 1e-4, 0.87e-4);
        assert!((regular - 1.5 * 1e-5 / 0.87).abs() < 1e-12);
        let sliver = hinge_stiffness(1e-5, 1e-4, 1e-13);
        assert!((sliver - 15.0 * 1e-5).abs() < 1e-12 && sliver.is_finite());
        assert!(hinge_stiffness(1e-5, 0.0, 0.0).is_finite());
    }

    /// A flat hinge (edge a–b, opposite c and d) folded by 2θ: the bending term equals the
    /// quadratic bending of the reference simulator, ½ k_b · 3/(A_0 + A_1) · |Σ w_i x_i|² with
    /// Bergou's cotangent weights of the flat rest shape, to first order in the fold.
    #[test]
    fn a_small_fold_costs_what_the_simulators_bending_costs() {
        let cot = |o: Vec3, p: Vec3, q: Vec3| {
            let (u, v) = (p - o, q - o);
            u.dot(&v) / u.cross(&v).norm()
        };
        for (h, skew) in [(0.9, 0.0), (0.5, 0.3), (1.4, -0.4)] {
            let (a, b) = (Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0));
            let rest = [a, b, Vec3::new(0.5 + skew, 0.0, h), Vec3::new(0.5 - skew, 0.0, -0.8 * h)];
            let mesh = TriMesh::new(rest.to_vec(), vec![[0, 1, 2], [1, 0, 3]]).expect("a hinge");
            let fabric = gensim_scene::FabricLibrary::embedded().get("cotton").expect("cotton");
            let theta: f64 = 0.02;
            // Both wings rise by θ about the edge (the x axis).
            let fold = |p: Vec3| Vec3::new(p.x, p.z.abs() * theta.sin(), p.z * theta.cos());
            let x = [a, b, fold(rest[2]), fold(rest[3])];
            let w = crate::LossWeights::default();
            let input = EnergyInput { x: &x, pins: &[], pin_targets: &[], contacts: &[], weights: &w };
            let ours = physics_terms(&mesh, &fabric, &input).bending;
            // Bergou's weights for stencil (c, d, a, b).
            let (c, d) = (rest[2], rest[3]);
            let (c1, c2, c3, c4) = (cot(a, b, c), cot(a, b, d), cot(b, a, c), cot(b, a, d));
            let wts = [-c1 - c3, -c2 - c4, c3 + c4, c1 + c2];
            let sum = [x[2], x[3], x[0], x[1]].iter().zip(wts).fold(Vec3::zeros(), |s, (p, k)| s + p * k);
            let area = 0.5 * ((b - a).cross(&(c - a)).norm() + (b - a).cross(&(d - a)).norm());
            let bergou = 0.5 * fabric.bending_stiffness_nm * 3.0 / area * sum.norm_squared();
            assert!(bergou > 0.0 && (ours / bergou - 1.0).abs() < 2e-3, "h {h} skew {skew}: {ours} against {bergou}");
        }
    }
}
