use burn::tensor::Tensor;

use crate::GarmentGraph;

use gensim_physics::NORMAL_PRODUCT_FLOOR;

/// Bending: `Σ_h k_h · 2(1 − cos(θ_h − θ̂_h))` per garment (J), k_h = 1.5B|ê_h|²/(Â_0 + Â_1)
/// (discrete shells, Grinspun et al. 2003; B the fabric's bending stiffness). 2(1 − cos Δθ)
/// equals Δθ² for small changes and, unlike Δθ² through atan2, stays smooth at folds (θ ≈ π).
/// cos θ = n0·n1/(|n0||n1|), sin θ = (n0×n1)·ê/(|n0||n1|) with the unnormalised face normals.
///
/// # Shapes
/// - `x`: [N, 3]. Returns [1].
pub fn bending_loss(graph: &GarmentGraph, x: Tensor<2>) -> Tensor<1> {
    let h = graph.hinge_rest_cos.dims()[0];
    if h == 0 {
        return x.sum() * 0.0;
    }
    let all = x.clone().select(0, graph.hinge.clone()); // [4H, 3]
    let [a, b, c, d] = [0, 1, 2, 3].map(|k| all.clone().narrow(0, k * h, h)); // 4 × [H, 3]
    let ab = b.clone() - a.clone();
    let n0 = ab.clone().cross(c - a.clone(), 1); // [H, 3]
    let n1 = (a - b.clone()).cross(d - b, 1); // [H, 3]
    let norm = |v: Tensor<2>| (v.powi_scalar(2).sum_dim(1).reshape([h]) + 1e-30).sqrt(); // [H]
    let l = (norm(n0.clone()) * norm(n1.clone())).clamp_min(NORMAL_PRODUCT_FLOOR);
    let e_len = norm(ab.clone()).clamp_min(1e-12);
    let cos = (n0.clone() * n1.clone()).sum_dim(1).reshape([h]) / l.clone();
    let sin = (n0.cross(n1, 1) * ab).sum_dim(1).reshape([h]) / (l * e_len);
    let one_minus = -(cos * graph.hinge_rest_cos.clone() + sin * graph.hinge_rest_sin.clone()) + 1.0;
    (one_minus * graph.bending_weight.clone()).sum()
}
