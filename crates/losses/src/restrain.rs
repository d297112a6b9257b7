use burn::tensor::Tensor;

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

/// Restrain: `mean_e relu(|φ_e − μ| − σ)² / σ²` per garment, φ_e = (l_e − l̂_e)/l̂_e.
///
/// The robust variant of ((φ − μ)/σ)²: a dead band of one σ around the fabric's rest stretch μ
/// costs nothing (so the template itself, φ = 0, scores 0 for every fabric with μ < σ), and
/// beyond it the cost grows quadratically in units of σ. Rest lengths are floored at 1e-9 m.
///
/// # Shapes
/// - `x`: [N, 3]. Returns [1].
pub fn restrain_loss(graph: &GarmentGraph, x: Tensor<2>) -> Tensor<1> {
    let l = edge_lengths(graph, x); // [E]
    let phi = (l - graph.rest_length.clone()) / graph.rest_length.clone();
    let excess = ((phi - graph.stretch_mean.clone()).abs() - graph.stretch_std.clone()).clamp_min(0.0);
    (excess.powi_scalar(2) * graph.restrain_weight.clone()).sum()
}
