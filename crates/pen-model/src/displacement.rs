use burn::tensor::{
    Tensor,
    activation::{sigmoid, softplus},
};
use serde::{Deserialize, Serialize};

/// How the decoder's raw outputs make the magnitude and the direction.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DisplacementForm {
    /// Four outputs (r_w, b1, b2, r_ρ): w = min(s·softplus(r_w − 4), w_max) and the direction
    /// of (1 − ρ) b + ρ n ([`displacement`]). Its magnitude starts in softplus's flat tail.
    #[default]
    Softplus,
    /// Three outputs (b1, b2, r_n), a vector in the body frame u = b1 t1 + b2 t2 + ρ n with
    /// ρ = ½(r_n + √(r_n² + 1e-8)) ≥ 0: w = min(s |u|, w_max), d = u / |u|
    /// ([`linear_displacement`]). Linear in the tangent plane, so no output sits in a flat tail.
    Linear,
    /// Three outputs, a vector v in the world frame, less its inward part:
    /// u = v − min(v · n, 0) n, w = min(s |u|, w_max), d = u / |u| ([`world_displacement`]). A
    /// sag or a slide under gravity is the same v at every vertex, where in the body frame it
    /// turns with each vertex's normal.
    World,
}

impl DisplacementForm {
    /// Outputs of the decoder.
    pub fn outputs(self) -> usize {
        match self {
            Self::Softplus => 4,
            Self::Linear | Self::World => 3,
        }
    }
}

/// The decoder's raw outputs turned into a displacement that never points into the body.
///
/// For vertex i with closest-body frame (n, t1, t2) (outward normal, downhill tangent, n × t1)
/// and raw outputs (r_w, b1, b2, r_ρ):
/// - magnitude w = min(s · softplus(r_w − 4), w_max) ≥ 0;
/// - tangent vector b = b1 t1 + b2 t2 (any length, so it can vanish smoothly);
/// - convex factor ρ = sigmoid(r_ρ) ∈ [0, 1];
/// - direction d = u / sqrt(|u|² + 1e-12) with u = (1 − ρ) b + ρ n.
///
/// Since b ⟂ n, d · n = ρ / sqrt(|u|² + 1e-12) ≥ 0: the displacement w d has a non-negative
/// component along the body normal, i.e. it never points into the local body surface.
/// Output = aligned + w d.
#[derive(Debug, Clone)]
pub struct Displacement {
    /// [N] magnitudes w.
    pub magnitude: Tensor<1>,
    /// [N, 3] unit (or zero) directions d.
    pub direction: Tensor<2>,
}

/// # Shapes
/// - `raw`: [N, 4] (r_w, b1, b2, r_ρ); `normal`, `tangent1`, `tangent2`: [N, 3].
pub fn displacement(
    raw: Tensor<2>,
    normal: &Tensor<2>,
    tangent1: &Tensor<2>,
    tangent2: &Tensor<2>,
    scale_m: f64,
    max_m: f64,
) -> Displacement {
    let n = raw.dims()[0];
    let col = |k: usize| raw.clone().slice([0..n, k..k + 1]); // [N, 1]
    let magnitude = (softplus(col(0) - 4.0, 1.0) * scale_m).clamp_max(max_m).reshape([n]);
    let rho = sigmoid(col(3)); // [N, 1]
    let b = tangent1.clone() * col(1) + tangent2.clone() * col(2); // [N, 3]
    let u = b * (-rho.clone() + 1.0) + normal.clone() * rho; // [N, 3]
    let len = (u.clone().powi_scalar(2).sum_dim(1) + 1e-12).sqrt(); // [N, 1]
    Displacement { magnitude, direction: u / len }
}

/// The [`DisplacementForm::Linear`] decoding: d · n = ρ / |u| ≥ 0, so it never points into
/// the local body surface either.
///
/// # Shapes
/// - `raw`: [N, 3] (b1, b2, r_n); `normal`, `tangent1`, `tangent2`: [N, 3].
pub fn linear_displacement(
    raw: Tensor<2>,
    normal: &Tensor<2>,
    tangent1: &Tensor<2>,
    tangent2: &Tensor<2>,
    scale_m: f64,
    max_m: f64,
) -> Displacement {
    let n = raw.dims()[0];
    let col = |k: usize| raw.clone().slice([0..n, k..k + 1]); // [N, 1]
    let r = col(2);
    let rho = (r.clone() + (r.powi_scalar(2) + 1e-8).sqrt()) * 0.5; // [N, 1], ≥ 0
    let u = tangent1.clone() * col(0) + tangent2.clone() * col(1) + normal.clone() * rho; // [N, 3]
    scaled_vector(u, scale_m, max_m)
}

/// The [`DisplacementForm::World`] decoding: d · n = max(v · n, 0) / |u| ≥ 0, so it never
/// points into the local body surface.
///
/// # Shapes
/// - `raw`: [N, 3] v; `normal`: [N, 3]. The tangents are not used (the same signature as the
///   other forms).
pub fn world_displacement(
    raw: Tensor<2>,
    normal: &Tensor<2>,
    _tangent1: &Tensor<2>,
    _tangent2: &Tensor<2>,
    scale_m: f64,
    max_m: f64,
) -> Displacement {
    let inward = (raw.clone() * normal.clone()).sum_dim(1).clamp_max(0.0); // [N, 1]
    scaled_vector(raw - normal.clone() * inward, scale_m, max_m)
}

/// w = min(s |u|, w_max), d = u / |u|. Shapes: `u` [N, 3].
fn scaled_vector(u: Tensor<2>, scale_m: f64, max_m: f64) -> Displacement {
    let n = u.dims()[0];
    let len = (u.clone().powi_scalar(2).sum_dim(1) + 1e-12).sqrt(); // [N, 1]
    let magnitude = (len.clone() * scale_m).clamp_max(max_m).reshape([n]);
    Displacement { magnitude, direction: u / len }
}

impl Displacement {
    /// aligned + w d. Shapes: `aligned` [N, 3] → [N, 3].
    pub fn apply(&self, aligned: Tensor<2>) -> Tensor<2> {
        let n = self.magnitude.dims()[0];
        aligned + self.direction.clone() * self.magnitude.clone().reshape([n, 1])
    }
}
