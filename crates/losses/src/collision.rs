use burn::tensor::Tensor;

use crate::{GarmentGraph, LossInputs};

/// Collision: `mean_i relu(ε − d_i)² / ε²` per garment, d_i = (x_i − c_i)·n_i the signed distance
/// along the body normal at the closest body point c_i (constants, computed outside autodiff).
/// Zero for vertices at least ε outside the body; 1 for a vertex on the surface; grows
/// quadratically with depth inside.
///
/// # Shapes
/// - `x`: [N, 3]; `inputs.contact_points`, `inputs.contact_normals`: [N, 3]. Returns [1].
pub fn collision_loss(graph: &GarmentGraph, x: Tensor<2>, inputs: &LossInputs, margin_m: f64) -> Tensor<1> {
    let n = graph.n_vertices;
    let eps = margin_m.max(1e-9);
    let d = ((x - inputs.contact_points.clone()) * inputs.contact_normals.clone()).sum_dim(1).reshape([n]); // [N]
    let pen = (-d + eps).clamp_min(0.0) / eps;
    (pen.powi_scalar(2) * graph.vertex_weight.clone()).sum()
}
