use burn::tensor::Tensor;

use crate::GarmentGraph;

/// Smoothing: `Σ_{i interior} A_i |Δx_i|² / Σ_interior A_i` per garment (m⁻²), with
/// Δx_i = (1/2A_i) Σ_j (cot α_ij + cot β_ij)(x_j − x_i) the cotangent Laplacian of the
/// positions (the GenSim paper's Eq. 7) under rest weights and areas. Dividing by the area makes it a mean
/// squared curvature density, independent of the mesh resolution. Boundary vertices, whose
/// Laplacian is dominated by the missing neighbours, are left out.
///
/// # Shapes
/// - `x`: [N, 3]. Returns [1].
pub fn smoothing_loss(graph: &GarmentGraph, x: Tensor<2>) -> Tensor<1> {
    let (n, k) = (graph.n_vertices, graph.lap_width);
    // (L x)_i = Σ_k w_ik x_{j_ik} − (Σ_k w_ik) x_i, as one gather (faster than two scatters).
    let neighbours = x.clone().select(0, graph.lap_neighbours.clone()).reshape([n, k, 3]); // [N, K, 3]
    let weighted = neighbours * graph.lap_weight.clone().reshape([n, k, 1]); // [N, K, 3]
    let lap = weighted.sum_dim(1).reshape([n, 3]) - x * graph.lap_weight_sum.clone(); // [N, 3]
    (lap.powi_scalar(2).sum_dim(1).reshape([n]) * graph.smoothing_weight.clone()).sum()
}
