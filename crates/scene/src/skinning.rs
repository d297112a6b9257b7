use gensim_mesh::Vec3;
use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};

/// An affine map `x ↦ m·x + t`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Affine {
    pub m: Matrix3<f64>,
    pub t: Vec3,
}

impl Affine {
    pub fn identity() -> Self {
        Self { m: Matrix3::identity(), t: Vec3::zeros() }
    }

    pub fn apply(&self, x: &Vec3) -> Vec3 {
        self.m * x + self.t
    }

    /// `self ∘ other` (other first).
    pub fn compose(&self, other: &Affine) -> Affine {
        Affine { m: self.m * other.m, t: self.m * other.t + self.t }
    }

    /// Inverse, when `m` is invertible.
    pub fn inverse(&self) -> Option<Affine> {
        let mi = self.m.try_inverse()?;
        Some(Affine { m: mi, t: -(mi * self.t) })
    }
}

/// Linear-blend-skinning weights: up to four (joint, weight) pairs per vertex, weights ≥ 0
/// summing to one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SkinWeights {
    pub joints: Vec<[u8; 4]>,
    pub weights: Vec<[f64; 4]>,
}

impl SkinWeights {
    /// From dense per-vertex weight rows (one entry per joint): keeps the four largest and
    /// renormalises.
    pub fn from_dense(rows: &[Vec<f64>]) -> Self {
        let mut joints = Vec::with_capacity(rows.len());
        let mut weights = Vec::with_capacity(rows.len());
        for row in rows {
            let mut order: Vec<usize> = (0..row.len()).collect();
            order.sort_by(|&a, &b| row[b].total_cmp(&row[a]));
            let mut j = [0u8; 4];
            let mut w = [0.0; 4];
            for k in 0..4.min(order.len()) {
                j[k] = order[k] as u8;
                w[k] = row[order[k]].max(0.0);
            }
            let sum: f64 = w.iter().sum();
            if sum > 0.0 {
                w.iter_mut().for_each(|x| *x /= sum);
            } else {
                w = [1.0, 0.0, 0.0, 0.0];
            }
            joints.push(j);
            weights.push(w);
        }
        Self { joints, weights }
    }

    /// `Σ_k w_k · T_{j_k}(x)` for vertex `v`.
    pub fn blend(&self, v: usize, x: &Vec3, transforms: &[Affine]) -> Vec3 {
        let mut out = Vec3::zeros();
        for k in 0..4 {
            let w = self.weights[v][k];
            if w > 0.0 {
                out += transforms[self.joints[v][k] as usize].apply(x) * w;
            }
        }
        out
    }

    /// The blended affine map of vertex `v` (`Σ w_k T_k`).
    pub fn blended_map(&self, v: usize, transforms: &[Affine]) -> Affine {
        let mut m = Matrix3::zeros();
        let mut t = Vec3::zeros();
        for k in 0..4 {
            let w = self.weights[v][k];
            let tr = &transforms[self.joints[v][k] as usize];
            m += tr.m * w;
            t += tr.t * w;
        }
        Affine { m, t }
    }

    pub fn len(&self) -> usize {
        self.weights.len()
    }

    pub fn is_empty(&self) -> bool {
        self.weights.is_empty()
    }
}
