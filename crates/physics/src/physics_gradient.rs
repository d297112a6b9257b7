use gensim_mesh::Vec3;

use crate::{
    EnergyInput, GarmentPhysics, LossWeights, NORMAL_PRODUCT_FLOOR, PIN_SCALE_M, stretch_cost, stretch_cost_slope,
};

impl GarmentPhysics {
    /// The weighted total `Σ γ_k L_k` of [`GarmentPhysics::terms`] and its exact gradient with
    /// respect to every position (#V, J/m in the weights' units), in one pass, plain f64: what
    /// test-time refinement minimises. The value equals `terms(..).weighted_sum(γ)` up to
    /// rounding (tested to 1e-12 relative); the gradient matches central differences (tested).
    /// `contacts` empty: no collision term. A hinge whose normals' product is below the floor
    /// of [`hinge_cos_sin`](crate::hinge_cos_sin) is differentiated through its floored form;
    /// an edge of zero length has no stretch gradient.
    ///
    /// Panics when `input.x` does not hold one position per vertex, as `terms` does.
    pub fn total_and_gradient(&self, input: &EnergyInput<'_>) -> (f64, Vec<Vec3>) {
        self.total_with::<true>(input)
    }

    /// The value of [`GarmentPhysics::total_and_gradient`] alone, bit for bit (the same
    /// arithmetic in the same order, the gradient's left out): for line-search trials.
    pub fn total(&self, input: &EnergyInput<'_>) -> f64 {
        self.total_with::<false>(input).0
    }

    /// The total, and with `GRAD` its gradient (else an empty vector).
    fn total_with<const GRAD: bool>(&self, input: &EnergyInput<'_>) -> (f64, Vec<Vec3>) {
        let (x, weights) = (input.x, input.weights);
        assert_eq!(x.len(), self.n_vertices(), "one position per garment vertex");
        // Bending (the largest part) on one core, the other terms on the other.
        let ((total, mut grad), (bending, bending_grad)) =
            rayon::join(|| self.other_terms::<GRAD>(input), || self.bending_and_gradient::<GRAD>(x, weights));
        grad.iter_mut().zip(bending_grad).for_each(|(g, b)| *g += b);
        (total + bending, grad)
    }

    /// Gravity, restrain, pin, smoothing and collision: (weighted sum, gradient if `GRAD`).
    fn other_terms<const GRAD: bool>(&self, input: &EnergyInput<'_>) -> (f64, Vec<Vec3>) {
        let EnergyInput { x, pins, pin_targets, contacts, weights } = *input;
        let gamma = &weights.gamma;
        let n = x.len();
        let mut grad = if GRAD { vec![Vec3::zeros(); n] } else { Vec::new() };
        let mut total = 0.0;

        // Gravity: Σ m_i g (y_i − ŷ_i).
        for i in 0..n {
            total += gamma.gravity * self.weight_n[i] * (x[i].y - self.rest_y[i]);
            if GRAD {
                grad[i].y += gamma.gravity * self.weight_n[i];
            }
        }

        // Restrain: Σ_e ½ k_s a_e c(φ_e), c = stretch_cost.
        let (mu, sigma) = (self.stretch_mean, self.stretch_std);
        for (&[a, b], (&l0, &w)) in self.edges.iter().zip(self.rest_length.iter().zip(&self.stretch_weight)) {
            let (a, b) = (a as usize, b as usize);
            let e = x[a] - x[b];
            let l = e.norm();
            let phi = (l - l0) / l0;
            let w = gamma.restrain * w;
            total += w * stretch_cost(phi, mu, sigma);
            if GRAD && l > 0.0 {
                let g = e * (w * stretch_cost_slope(phi, mu, sigma) / (l0 * l));
                grad[a] += g;
                grad[b] -= g;
            }
        }

        // Pin: mean_p |x_p − t_p|² / ℓ².
        if !pins.is_empty() {
            let per_pin = gamma.pin / (pins.len() as f64 * PIN_SCALE_M * PIN_SCALE_M);
            for (&p, t) in pins.iter().zip(pin_targets) {
                let d = x[p as usize] - t;
                total += per_pin * d.norm_squared();
                if GRAD {
                    grad[p as usize] += d * (2.0 * per_pin);
                }
            }
        }

        // Smoothing: Σ_i c_i |(Lx)_i|², c_i = A_i / (4 A_i² Σ A) over interior vertices; L is
        // symmetric, so the gradient is 2 L (c ⊙ Lx).
        let lap = self.edge_laplacian(x);
        let den: f64 =
            (0..n).filter(|&i| !self.boundary[i] && self.vertex_area[i] > 0.0).map(|i| self.vertex_area[i]).sum();
        if den > 0.0 {
            let mut u = if GRAD { vec![Vec3::zeros(); n] } else { Vec::new() };
            for i in 0..n {
                let area = self.vertex_area[i];
                if self.boundary[i] || area <= 0.0 {
                    continue;
                }
                let ci = gamma.smoothing * area / (4.0 * area.max(1e-18).powi(2) * den);
                total += ci * lap[i].norm_squared();
                if GRAD {
                    u[i] = lap[i] * (2.0 * ci);
                }
            }
            if GRAD {
                for (i, g) in self.edge_laplacian(&u).into_iter().enumerate() {
                    grad[i] += g;
                }
            }
        }

        // Collision: mean_i relu(ε − d_i)² / ε², d_i = (x_i − c_i)·n_i.
        if !contacts.is_empty() {
            let eps = weights.collision_margin_m.max(1e-9);
            let per_vertex = gamma.collision / (n as f64 * eps * eps);
            for (i, c) in contacts.iter().enumerate().take(n) {
                let depth = (eps - (x[i] - c.point).dot(&c.normal)).max(0.0);
                if depth > 0.0 {
                    total += per_vertex * depth * depth;
                    if GRAD {
                        grad[i] -= c.normal * (2.0 * per_vertex * depth);
                    }
                }
            }
        }
        (total, grad)
    }

    /// The weighted bending term and, if `GRAD`, its gradient. Each face's area normal is
    /// computed once and shared by its hinges; each hinge's derivative lands on its two
    /// normals, and each face's on its three vertices (`HingeFrame::chain`, regrouped by face).
    fn bending_and_gradient<const GRAD: bool>(&self, x: &[Vec3], weights: &LossWeights) -> (f64, Vec<Vec3>) {
        // Per face: N = (p1 − p0) × (p2 − p0) and |N|.
        let normals: Vec<(Vec3, f64)> = self
            .faces
            .iter()
            .map(|t| {
                let p0 = x[t[0] as usize];
                let n = (x[t[1] as usize] - p0).cross(&(x[t[2] as usize] - p0));
                (n, n.norm())
            })
            .collect();
        // Per face: the derivative of the bending energy with respect to its normal N.
        let mut dn = if GRAD { vec![Vec3::zeros(); self.faces.len()] } else { Vec::new() };
        let mut total = 0.0;
        // Bending: Σ_h k_h 2(1 − cos(θ − θ̂)), θ the signed dihedral angle of n0 = (b−a)×(c−a)
        // and n1 = (a−b)×(d−b) about a→b. With C = n0·n1 and S = (n0×n1)·ê, cos θ = C/l and
        // sin θ = S/l, l = |n0||n1| (= √(C² + S²): both normals are ⟂ the edge, and so ê's own
        // change does not move S). Unfloored, dE/dθ = 2k sin(θ − θ̂) and
        // ∂θ/∂n0 = (C (n1×ê) − S n1)/l², ∂θ/∂n1 = (C (ê×n0) − S n0)/l²; floored (l fixed at
        // the floor), E = 2k(1 − (C cos θ̂ + S sin θ̂)/floor) is linear in C and S.
        for h in &self.hinges {
            let [a, b] = h.edge;
            let [f0, f1] = h.faces;
            let [s0, s1] = h.face_sign;
            let ((n0, m0), (n1, m1)) = (normals[f0], normals[f1]);
            let (n0, n1) = (n0 * s0, n1 * s1);
            let u = x[b] - x[a];
            let e = u / u.norm().max(1e-12);
            let (c, s, l_raw) = (n0.dot(&n1), n0.cross(&n1).dot(&e), m0 * m1);
            let l = l_raw.max(NORMAL_PRODUCT_FLOOR);
            let (cos1, sin1) = (c / l, s / l);
            let (cos0, sin0) = h.rest_cos_sin;
            let k = weights.gamma.bending * h.stiffness;
            total += k * 2.0 * (1.0 - (cos1 * cos0 + sin1 * sin0));
            if !GRAD {
                continue;
            }
            let (dc, ds) = if l_raw > NORMAL_PRODUCT_FLOOR {
                // dE/dθ · ∂θ/∂(C, S), with ∂θ/∂C = −S/l², ∂θ/∂S = C/l².
                let de = 2.0 * k * (sin1 * cos0 - cos1 * sin0);
                (-de * s / (l * l), de * c / (l * l))
            } else {
                (-2.0 * k * cos0 / l, -2.0 * k * sin0 / l)
            };
            // ∂C/∂n0 = n1, ∂S/∂n0 = n1×ê; ∂C/∂n1 = n0, ∂S/∂n1 = ê×n0.
            dn[f0] += (n1 * dc + n1.cross(&e) * ds) * s0;
            dn[f1] += (n0 * dc + e.cross(&n0) * ds) * s1;
        }
        // N = u × v (u = p1 − p0, v = p2 − p0): ∂(g·N)/∂u = v×g, ∂(g·N)/∂v = g×u.
        let mut grad = if GRAD { vec![Vec3::zeros(); x.len()] } else { Vec::new() };
        for (t, g) in self.faces.iter().zip(&dn) {
            let [i0, i1, i2] = t.map(|i| i as usize);
            let (u, v) = (x[i1] - x[i0], x[i2] - x[i0]);
            let (du, dv) = (v.cross(g), g.cross(&u));
            grad[i1] += du;
            grad[i2] += dv;
            grad[i0] -= du + dv;
        }
        (total, grad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::BodyContact;
    use gensim_mesh::TriMesh;
    use gensim_scene::FabricLibrary;

    /// A wavy, pinned 7×6 sheet, stretched and folded so that every term is active.
    fn case() -> (GarmentPhysics, Vec<Vec3>, Vec<u32>, Vec<Vec3>, Vec<BodyContact>) {
        case_on(crate::garment_physics::grid_sheet(7, 6))
    }

    fn case_on(rest: TriMesh) -> (GarmentPhysics, Vec<Vec3>, Vec<u32>, Vec<Vec3>, Vec<BodyContact>) {
        let positions = rest.positions.clone();
        let fabric = FabricLibrary::embedded().get("denim").expect("denim is in the library");
        let physics = GarmentPhysics::new(&rest, &fabric);
        let x: Vec<Vec3> = positions
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let (s, t) = (k as f64 * 0.7).sin_cos();
                Vec3::new(p.x * 1.08 + 0.003 * s, p.y - 0.02 * (p.x * 40.0).sin() + 0.002 * t, p.z * 0.97)
            })
            .collect();
        let pins = vec![0, 3, 6];
        let targets = pins.iter().map(|&p| positions[p as usize] + Vec3::new(0.004, -0.002, 0.001)).collect();
        let contacts = x
            .iter()
            .map(|p| BodyContact { point: Vec3::new(p.x, 0.281, p.z), normal: Vec3::new(0.0, 1.0, 0.0) })
            .collect();
        (physics, x, pins, targets, contacts)
    }

    #[test]
    fn value_is_the_weighted_total_of_the_terms() {
        let (physics, x, pins, targets, contacts) = case();
        let w = LossWeights::default();
        let input = EnergyInput { x: &x, pins: &pins, pin_targets: &targets, contacts: &contacts, weights: &w };
        let (total, _) = physics.total_and_gradient(&input);
        let terms = physics.terms(&input);
        let expected = terms.weighted_sum(&w.gamma);
        assert!(terms.restrain > 0.0 && terms.bending > 0.0 && terms.collision > 0.0 && terms.smoothing > 0.0);
        assert!((total - expected).abs() <= 1e-12 * expected.abs(), "{total} against {expected}");
    }

    #[test]
    fn value_alone_is_the_value_with_the_gradient_bit_for_bit() {
        let (physics, x, pins, targets, contacts) = case();
        let w = LossWeights::default();
        for contacts in [&contacts[..], &[]] {
            let input = EnergyInput { x: &x, pins: &pins, pin_targets: &targets, contacts, weights: &w };
            assert_eq!(physics.total(&input).to_bits(), physics.total_and_gradient(&input).0.to_bits());
        }
    }

    #[test]
    fn gradient_matches_central_differences() {
        let (physics, x, pins, targets, contacts) = case();
        let w = LossWeights::default();
        let input = EnergyInput { x: &x, pins: &pins, pin_targets: &targets, contacts: &contacts, weights: &w };
        let (_, grad) = physics.total_and_gradient(&input);
        let h = 1e-7;
        let mut worst: f64 = 0.0;
        let scale = grad.iter().map(|g| g.norm()).fold(0.0, f64::max);
        for i in 0..x.len() {
            for k in 0..3 {
                let (mut xp, mut xm) = (x.clone(), x.clone());
                xp[i][k] += h;
                xm[i][k] -= h;
                let fp = physics.total_and_gradient(&input.at(&xp)).0;
                let fm = physics.total_and_gradient(&input.at(&xm)).0;
                worst = worst.max(((fp - fm) / (2.0 * h) - grad[i][k]).abs());
            }
        }
        assert!(worst <= 1e-5 * scale, "largest difference {worst} against a gradient scale of {scale}");
    }

    #[test]
    fn faces_wound_against_their_neighbours_change_nothing() {
        // Bending shares each face's normal among its hinges; a face wound the other way gives
        // its hinges the opposite normal, and the energy must not see it.
        let (physics, x, pins, targets, contacts) = case();
        let mut flipped = crate::garment_physics::grid_sheet(7, 6);
        for f in [7, 8, 20] {
            flipped.faces[f].swap(1, 2);
        }
        let (other, ..) = case_on(flipped);
        assert!(other.hinges.iter().any(|h| h.face_sign.contains(&-1.0)), "no hinge crosses a flipped face");
        let w = LossWeights::default();
        let input = EnergyInput { x: &x, pins: &pins, pin_targets: &targets, contacts: &contacts, weights: &w };
        let ((e0, g0), (e1, g1)) = (physics.total_and_gradient(&input), other.total_and_gradient(&input));
        let scale = g0.iter().map(|g| g.norm()).fold(0.0, f64::max);
        assert!((e0 - e1).abs() <= 1e-12 * e0.abs(), "{e0} against {e1}");
        for (i, (a, b)) in g0.iter().zip(&g1).enumerate() {
            assert!((a - b).norm() <= 1e-9 * scale, "vertex {i}: {a:?} against {b:?}");
        }
    }

    #[test]
    fn rest_state_has_only_gravity_gradient() {
        // At rest, no pins or contacts: restrain, bending and smoothing are stationary (the flat
        // sheet's Laplacian vanishes), so the gradient is the gravity weight on y alone.
        let (physics, _, _, _, _) = case();
        let x = crate::garment_physics::grid_sheet(7, 6).positions;
        let w = LossWeights::default();
        let (total, grad) =
            physics.total_and_gradient(&EnergyInput { x: &x, pins: &[], pin_targets: &[], contacts: &[], weights: &w });
        assert!(total.abs() < 1e-12, "{total}");
        for (i, g) in grad.iter().enumerate() {
            assert!(g.x.abs() < 1e-9 && g.z.abs() < 1e-9, "vertex {i}: {g:?}");
            assert!((g.y - w.gamma.gravity * physics.weight_n[i]).abs() < 1e-9, "vertex {i}: {g:?}");
        }
    }
}
