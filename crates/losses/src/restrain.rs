use burn::tensor::Tensor;

use gensim_physics::STRAIN_LIMIT_STIFFENING;

use crate::GarmentGraph;

/// Edge lengths `|x_a − x_b|` (smooth at zero length).
///
/// # Shapes
/// - `x`: [N, 3]. Returns [E].
pub(crate) fn edge_lengths(graph: &GarmentGraph, x: Tensor<2>) -> Tensor<1> {
    let e = graph.rest_length.dims()[0];
    let d = x.clone().select(0, graph.edge_a.clone()) - x.select(0, graph.edge_b.clone()); // [E, 3]
    (d.powi_scalar(2).sum_dim(1).reshape([e]) + 1e-20).sqrt()
}

/// Restrain: `Σ_e ½ k_s a_e c(φ_e)` per garment (J), φ_e = (l_e − l̂_e)/l̂_e, k_s the fabric's
/// membrane stiffness, a_e a third of the rest area of the edge's faces, and
/// c(φ) = φ² + (S − 1) relu(|φ − μ| − σ)² (`gensim_physics::stretch_cost`): an elastic
/// membrane at rest at φ = 0, S-fold stiffer beyond the fabric's band μ ± σ (S = 1: linear). Rest lengths
/// are floored at 1e-9 m.
///
/// # Shapes
/// - `x`: [N, 3]. Returns [1].
pub fn restrain_loss(graph: &GarmentGraph, x: Tensor<2>) -> Tensor<1> {
    let l = edge_lengths(graph, x); // [E]
    let phi = (l - graph.rest_length.clone()) / graph.rest_length.clone();
    let excess = ((phi.clone() - graph.stretch_mean.clone()).abs() - graph.stretch_std.clone()).clamp_min(0.0);
    let cost = phi.powi_scalar(2) + excess.powi_scalar(2) * (STRAIN_LIMIT_STIFFENING - 1.0);
    (cost * graph.restrain_weight.clone()).sum()
}
