use burn::tensor::{IndexingUpdateOp, Tensor};

use crate::GarmentGraph;

/// Smoothing: `Σ_{i interior} A_i |Δx_i|² / Σ_interior A_i` per garment (m⁻²), with
/// Δx_i = (1/2A_i) Σ_j (cot α_ij + cot β_ij)(x_j − x_i) the cotangent Laplacian of the
/// positions (seed's Eq. 7) under rest weights and areas. Dividing by the area makes it a mean
/// squared curvature density, independent of the mesh resolution. Boundary vertices, whose
/// Laplacian is dominated by the missing neighbours, are left out.
///
/// # Shapes
/// - `x`: [N, 3]. Returns [1].
pub fn smoothing_loss(graph: &GarmentGraph, x: Tensor<2>) -> Tensor<1> {
    let n = graph.n_vertices;
    let e = graph.lap_weight.dims()[0];
    let xa = x.clone().select(0, graph.edge_a.clone()); // [E, 3]
    let xb = x.clone().select(0, graph.edge_b.clone()); // [E, 3]
    let w = graph.lap_weight.clone().reshape([e, 1]); // [E, 1]
    let flow = (xb - xa) * w; // [E, 3]: w_ab (x_b − x_a)
    let lap = x.zeros_like().select_assign(0, graph.edge_a.clone(), flow.clone(), IndexingUpdateOp::Add).select_assign(
        0,
        graph.edge_b.clone(),
        -flow,
        IndexingUpdateOp::Add,
    ); // [N, 3]
    (lap.powi_scalar(2).sum_dim(1).reshape([n]) * graph.smoothing_weight.clone()).sum()
}
