use gensim_mesh::Vec3;

use crate::hinge_frame::HingeFrame;
use crate::{GarmentPhysics, LossWeights, NORMAL_PRODUCT_FLOOR, PIN_SCALE_M};

impl GarmentPhysics {
    /// The parts that do not depend on the positions of a positive semi-definite approximation
    /// H of the Hessian of the weighted total of [`GarmentPhysics::total_and_gradient`], the
    /// same #V × #V matrix for each of the three coordinates, as (row, column, value) triplets
    /// of its lower triangle (row ≥ column; duplicates are to be summed): with
    /// [`GarmentPhysics::bending_hessian_diagonal`] on the diagonal, a preconditioner for
    /// second-order refinement. Its parts:
    /// - smoothing, exact: 2 Lᵀ C L (the term is quadratic in x);
    /// - restrain: a spring of stiffness 2 γ2 w_e / l̂² on every edge (w_e = ½ k_s a_e: the
    ///   term's curvature along the edge inside the fabric's band);
    /// - pins: 2 γ3 / (P ℓ²) on each pinned vertex's diagonal.
    ///
    /// Gravity is linear and the collision term is left out (it changes with the contacts).
    pub fn hessian_triplets(&self, pins: &[u32], weights: &LossWeights) -> Vec<(u32, u32, f64)> {
        let n = self.n_vertices();
        let mut t: Vec<(u32, u32, f64)> = Vec::new();
        // Smoothing: rows of L (cotangent weights, the diagonal the negated row sum), then
        // c_i L_ij L_ik for every pair in row i.
        let mut rows: Vec<Vec<(u32, f64)>> = vec![Vec::new(); n];
        for (f, c) in self.faces.iter().zip(&self.cot) {
            for k in 0..3 {
                let (i, j) = (f[(k + 1) % 3], f[(k + 2) % 3]);
                let w = 0.5 * c[k];
                rows[i as usize].push((j, w));
                rows[j as usize].push((i, w));
            }
        }
        let den: f64 =
            (0..n).filter(|&i| !self.boundary[i] && self.vertex_area[i] > 0.0).map(|i| self.vertex_area[i]).sum();
        for (i, row) in rows.iter_mut().enumerate() {
            let diag: f64 = -row.iter().map(|r| r.1).sum::<f64>();
            row.push((i as u32, diag));
            // Each neighbour once (an interior edge came from both its faces): 4× fewer pairs.
            row.sort_unstable_by_key(|r| r.0);
            row.dedup_by(|next, kept| {
                let same = next.0 == kept.0;
                if same {
                    kept.1 += next.1;
                }
                same
            });
            let area = self.vertex_area[i];
            if self.boundary[i] || area <= 0.0 || den <= 0.0 {
                continue;
            }
            let ci = weights.gamma.smoothing * area / (4.0 * area.max(1e-18).powi(2) * den);
            if ci == 0.0 {
                // No smoothing weight: no entries (its 2-ring pattern would fill a factor).
                continue;
            }
            for &(j, lj) in row.iter() {
                for &(k, lk) in row.iter() {
                    if j >= k {
                        t.push((j, k, 2.0 * ci * lj * lk));
                    }
                }
            }
        }
        // Restrain springs.
        for (&[a, b], (&l0, &w)) in self.edges.iter().zip(self.rest_length.iter().zip(&self.stretch_weight)) {
            let k = 2.0 * weights.gamma.restrain * w / (l0 * l0);
            t.extend([(a, a, k), (b, b, k), (a.max(b), a.min(b), -k)]);
        }
        // Pins.
        if !pins.is_empty() {
            let k = 2.0 * weights.gamma.pin / (pins.len() as f64 * PIN_SCALE_M * PIN_SCALE_M);
            t.extend(pins.iter().map(|&p| (p, p, k)));
        }
        t
    }

    /// The bending term's part of that approximation at `x`, Gauss–Newton and diagonal:
    /// 2 γ4 k_h |∂θ_h/∂x_v|² summed over each vertex's hinges (large where a face is nearly
    /// degenerate, so that a step moves such a vertex little); #V values.
    pub fn bending_hessian_diagonal(&self, x: &[Vec3], weights: &LossWeights) -> Vec<f64> {
        assert_eq!(x.len(), self.n_vertices(), "one position per garment vertex");
        let mut diag = vec![0.0; x.len()];
        // Bending: ∂θ/∂x of the four vertices (the same chain as the gradient's), Gauss–Newton.
        for h in &self.hinges {
            let ([a, b], [c, d]) = (h.edge, h.opposite);
            let f = HingeFrame::new(x, h.edge, h.opposite);
            if f.l <= NORMAL_PRODUCT_FLOOR {
                continue;
            }
            let [du0, dv0, du1, dv1] = f.chain(-f.s / (f.l * f.l), f.c / (f.l * f.l));
            let k = 2.0 * weights.gamma.bending * h.stiffness;
            for (v, j) in [(b, du0 - du1 - dv1), (c, dv0), (a, du1 - du0 - dv0), (d, dv1)] {
                diag[v] += k * j.norm_squared();
            }
        }
        diag
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gensim_scene::FabricLibrary;

    fn sheet() -> (GarmentPhysics, Vec<Vec3>) {
        let rest = crate::garment_physics::grid_sheet(6, 5);
        let positions = rest.positions.clone();
        let physics = GarmentPhysics::new(&rest, &FabricLibrary::embedded().get("cotton").expect("cotton"));
        let x = positions
            .iter()
            .enumerate()
            .map(|(k, p)| p + Vec3::new(0.001 * (k as f64).sin(), 0.004 * (k as f64 * 1.3).cos(), 0.0))
            .collect();
        (physics, x)
    }

    fn dense(t: &[(u32, u32, f64)], n: usize) -> Vec<Vec<f64>> {
        let mut m = vec![vec![0.0; n]; n];
        for &(i, j, v) in t {
            assert!(i >= j, "({i}, {j}) is not in the lower triangle");
            m[i as usize][j as usize] += v;
            if i != j {
                m[j as usize][i as usize] += v;
            }
        }
        m
    }

    #[test]
    fn approximation_is_symmetric_and_positive_semidefinite() {
        let (physics, x) = sheet();
        let n = x.len();
        let w = LossWeights::default();
        let mut t = physics.hessian_triplets(&[0, 5], &w);
        let bending = physics.bending_hessian_diagonal(&x, &w);
        assert!(bending.iter().all(|&b| b >= 0.0) && bending.iter().any(|&b| b > 0.0));
        t.extend(bending.iter().enumerate().map(|(i, &b)| (i as u32, i as u32, b)));
        let m = dense(&t, n);
        for (i, row) in m.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                assert!((v - m[j][i]).abs() <= 1e-9 * row[i].abs().max(1.0), "({i}, {j})");
            }
        }
        for s in 0..5 {
            let v: Vec<f64> = (0..n).map(|i| ((i * 7 + s * 3) as f64).sin()).collect();
            let q: f64 = (0..n).map(|i| v[i] * (0..n).map(|j| m[i][j] * v[j]).sum::<f64>()).sum();
            assert!(q >= -1e-9, "vᵀHv = {q}");
        }
    }

    #[test]
    fn without_smoothing_only_edges_are_coupled() {
        let (physics, _) = sheet();
        let d = LossWeights::default();
        let w = LossWeights { gamma: crate::Terms { smoothing: 0.0, ..d.gamma }, ..d };
        let edges: std::collections::HashSet<[u32; 2]> =
            physics.edges.iter().map(|&[a, b]| [a.max(b), a.min(b)]).collect();
        let t = physics.hessian_triplets(&[], &w);
        assert!(t.iter().all(|&(i, j, _)| i == j || edges.contains(&[i, j])));
        // With smoothing, its 2-ring couples vertices that share no edge.
        assert!(physics.hessian_triplets(&[], &d).iter().any(|&(i, j, _)| i != j && !edges.contains(&[i, j])));
    }

    #[test]
    fn smoothing_part_is_the_exact_hessian() {
        // With only the smoothing weight, H is the term's Hessian: vᵀHv/2 equals the energy of
        // v (the term is quadratic, and zero at x = 0).
        let (physics, x) = sheet();
        let d = LossWeights::default();
        let w = LossWeights { gamma: crate::Terms { smoothing: d.gamma.smoothing, ..crate::Terms::default() }, ..d };
        let m = dense(&physics.hessian_triplets(&[], &w), x.len());
        let (e, _) = physics.total_and_gradient(&crate::EnergyInput {
            x: &x,
            pins: &[],
            pin_targets: &[],
            contacts: &[],
            weights: &w,
        });
        let q: f64 = (0..3)
            .map(|k| (0..x.len()).map(|i| x[i][k] * (0..x.len()).map(|j| m[i][j] * x[j][k]).sum::<f64>()).sum::<f64>())
            .sum();
        assert!(e > 0.0 && (q / 2.0 - e).abs() <= 1e-9 * e, "{} against {e}", q / 2.0);
    }
}
