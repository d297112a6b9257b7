use burn::tensor::Tensor;

use crate::GarmentGraph;

pub use gensim_physics::GRAVITY;

/// Gravity potential `Σ_i m_i g (y_i − ŷ_i)` per garment (J), averaged over the batch.
/// m_i = density × (area around i)/3; ŷ the template heights (a constant offset, so the
/// template scores 0 and gradients are those of Σ m g y).
///
/// # Shapes
/// - `x`: [N, 3] garment positions. Returns [1].
pub fn gravity_loss(graph: &GarmentGraph, x: Tensor<2>) -> Tensor<1> {
    let n = graph.n_vertices;
    let dy = (x.narrow(1, 1, 1) - graph.rest.clone().narrow(1, 1, 1)).reshape([n]); // [N]
    (dy * graph.gravity_weight.clone()).sum()
}
