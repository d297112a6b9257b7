use burn::tensor::Tensor;

use crate::{GarmentGraph, LossInputs};

pub use gensim_physics::PIN_SCALE_M;

/// Pin: `mean_p |x_p − t_p|² / ℓ²` per garment, ℓ = 1 cm; 0 for a batch without pins.
///
/// # Shapes
/// - `x`: [N, 3]; `inputs.pin_targets`: [P, 3]. Returns [1].
pub fn pin_loss(graph: &GarmentGraph, x: Tensor<2>, inputs: &LossInputs) -> Tensor<1> {
    if graph.n_pins == 0 {
        return x.sum() * 0.0;
    }
    let d = x.select(0, graph.pins.clone()) - inputs.pin_targets.clone(); // [P, 3]
    (d.powi_scalar(2).sum_dim(1).reshape([graph.n_pins]) * graph.pin_weight.clone()).sum()
}
