use faer::Side;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMat, Triplet};
use gensim_mesh::Vec3;
use gensim_physics::{GarmentPhysics, LossWeights, Terms};

use crate::RefineError;

/// Refinement's preconditioner: (H + δI) for the approximate Hessian H of
/// [`GarmentPhysics::hessian_triplets`] without its smoothing part (`system_weights`;
/// assembled and analysed once: its pattern and its position-free parts never change) plus [`GarmentPhysics::bending_hessian_diagonal`] at the
/// positions of the last [`Preconditioner::factor`], factored by faer's sparse Cholesky. δ, a
/// millionth of the first factorisation's mean diagonal, keeps the directions H leaves free (a
/// garment's translation without pins) solvable.
pub struct Preconditioner {
    /// The position-free part with δ on the diagonal, lower triangle.
    base: SparseColMat<usize, f64>,
    symbolic: SymbolicLlt<usize>,
    /// Index in `base`'s values of each diagonal entry.
    diagonal: Vec<usize>,
    llt: Llt<usize, f64>,
}

impl Preconditioner {
    /// Assembles and factors H at `x`.
    pub fn new(physics: &GarmentPhysics, x: &[Vec3], pins: &[u32], weights: &LossWeights) -> Result<Self, RefineError> {
        let n = x.len();
        let mut t = physics.hessian_triplets(pins, &system_weights(weights));
        // Every diagonal entry is in the pattern, so the bending part can be added in place.
        t.extend((0..n as u32).map(|i| (i, i, 0.0)));
        // The lower triangle, as `hessian_triplets` gives it.
        let triplets: Vec<Triplet<usize, usize, f64>> =
            t.into_iter().map(|(i, j, v)| Triplet::new(i as usize, j as usize, v)).collect();
        let mut base = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets).map_err(fail)?;
        let symbolic = SymbolicLlt::try_new(base.symbolic(), Side::Lower).map_err(fail)?;
        let diagonal = diagonal_slots(&base);
        let bending = physics.bending_hessian_diagonal(x, weights);
        let values = base.val();
        let mean = diagonal.iter().zip(&bending).map(|(&k, b)| values[k] + b).sum::<f64>() / n.max(1) as f64;
        let delta = if mean.is_finite() && mean > 0.0 { 1e-6 * mean } else { 1.0 };
        let values = base.val_mut();
        for &k in &diagonal {
            values[k] += delta;
        }
        let llt = Self::factor_at(&base, &symbolic, &diagonal, &bending)?;
        Ok(Self { base, symbolic, diagonal, llt })
    }

    /// Factors H again with the bending part at `x` (the numeric factorisation only).
    pub fn factor(&mut self, physics: &GarmentPhysics, x: &[Vec3], weights: &LossWeights) -> Result<(), RefineError> {
        let bending = physics.bending_hessian_diagonal(x, weights);
        self.llt = Self::factor_at(&self.base, &self.symbolic, &self.diagonal, &bending)?;
        Ok(())
    }

    fn factor_at(
        base: &SparseColMat<usize, f64>,
        symbolic: &SymbolicLlt<usize>,
        diagonal: &[usize],
        bending: &[f64],
    ) -> Result<Llt<usize, f64>, RefineError> {
        let mut a = base.clone();
        let values = a.val_mut();
        for (&k, b) in diagonal.iter().zip(bending) {
            values[k] += b;
        }
        Llt::try_new_with_symbolic(symbolic.clone(), a.as_ref(), Side::Lower).map_err(fail)
    }

    /// (H + δI)⁻¹ q for flat coordinates q (3 per vertex).
    pub fn solve(&self, q: &[f64]) -> Vec<f64> {
        let n = q.len() / 3;
        let mut rhs = faer::Mat::<f64>::from_fn(n, 3, |i, k| q[3 * i + k]);
        self.llt.solve_in_place(rhs.as_mut());
        (0..3 * n).map(|j| rhs[(j / 3, j % 3)]).collect()
    }
}

/// The weights whose approximate Hessian is factored: `weights` without smoothing, a weak
/// regulariser orders of magnitude below the springs, whose 2-ring pattern would fill the
/// factor far beyond the springs' edges (`docs/measurements/refinement.md`).
fn system_weights(weights: &LossWeights) -> LossWeights {
    LossWeights { gamma: Terms { smoothing: 0.0, ..weights.gamma }, ..*weights }
}

fn fail(e: impl std::fmt::Debug) -> RefineError {
    RefineError::Invalid(format!("refinement preconditioner: {e:?}"))
}

/// Index in `a`'s values of each diagonal entry (every one is in the pattern).
fn diagonal_slots(a: &SparseColMat<usize, f64>) -> Vec<usize> {
    let (col_ptr, rows) = (a.symbolic().col_ptr(), a.symbolic().row_idx());
    (0..a.ncols()).map(|j| (col_ptr[j]..col_ptr[j + 1]).find(|&k| rows[k] == j).unwrap_or(col_ptr[j])).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use gensim_scene::{FabricLibrary, GarmentType, SceneSpec, generate_scene};

    #[test]
    fn refactoring_matches_a_fresh_build_and_solves_the_system() {
        let spec = SceneSpec {
            garment: GarmentType::SkirtShort,
            vertices: 400,
            pose: "walk".into(),
            shape: "default".into(),
            fabric: "cotton".into(),
            seed: 1,
        };
        let scene = generate_scene(&spec, &FabricLibrary::embedded()).expect("scene");
        let physics = GarmentPhysics::new(&scene.garment, &scene.fabric);
        let w = LossWeights::default();
        let x0 = scene.garment.positions.clone();
        let x1: Vec<Vec3> =
            x0.iter().enumerate().map(|(i, p)| p + Vec3::new(0.0, 0.003 * (i as f64).sin(), 0.0)).collect();
        let mut p = Preconditioner::new(&physics, &x0, &scene.pins, &w).expect("factors");
        p.factor(&physics, &x1, &w).expect("factors");
        let fresh = Preconditioner::new(&physics, &x1, &scene.pins, &w).expect("factors");
        let q: Vec<f64> = (0..3 * x0.len()).map(|i| (i as f64 * 0.37).cos()).collect();
        let (a, b) = (p.solve(&q), fresh.solve(&q));
        // Same system but δ (taken at each one's first positions).
        let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let diff = a.iter().zip(&b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(diff <= 1e-3 * scale, "{diff} against {scale}");
        // H (x solved) = q, checked through the triplets (without δ, a millionth of the mean
        // diagonal: to 1e-4 of q).
        let mut t = physics.hessian_triplets(&scene.pins, &system_weights(&w));
        let bending = physics.bending_hessian_diagonal(&x1, &w);
        t.extend(bending.iter().enumerate().map(|(i, &v)| (i as u32, i as u32, v)));
        let mut hq = vec![0.0; q.len()];
        for &(i, j, v) in &t {
            for k in 0..3 {
                hq[3 * i as usize + k] += v * b[3 * j as usize + k];
                if i != j {
                    hq[3 * j as usize + k] += v * b[3 * i as usize + k];
                }
            }
        }
        let err = hq.iter().zip(&q).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(err < 1e-4, "residual {err} (|q| ≤ 1)");
    }
}
