use burn::module::Module;
use burn::nn::{Linear, LinearConfig};
use burn::tensor::{Device, IndexingUpdateOp, Int, Tensor, activation::relu};

use crate::Mlp;

/// One message-passing step (the GenSim paper's Algorithm 1), with residuals:
/// - edge update π'_ij = π_ij + W_o relu(W_π π_ij + A η_i + A η_j + max(B η_i, B η_j) + b), a
///   two-layer MLP of (π_ij, η_i, η_j) that is symmetric in i and j, so an undirected edge needs
///   no orientation;
/// - node update η'_k = η_k + N_node([mean of π' over the edges at k, η_k]).
///
/// The node projections A η and B η are computed once per node and gathered, which costs N
/// rather than E matrix rows.
#[derive(Module, Debug)]
pub struct MessagePassing {
    pub edge_in: Linear,
    pub node_sum: Linear,
    pub node_max: Linear,
    pub edge_out: Linear,
    pub node: Mlp,
}

impl MessagePassing {
    pub fn new(latent: usize, device: &Device) -> Self {
        let no_bias = |i, o| LinearConfig::new(i, o).with_bias(false).init(device);
        Self {
            edge_in: LinearConfig::new(latent, latent).init(device),
            node_sum: no_bias(latent, latent),
            node_max: no_bias(latent, latent),
            edge_out: LinearConfig::new(latent, latent).init(device),
            node: Mlp::new(2 * latent, latent, latent, device),
        }
    }

    /// # Shapes
    /// - `edges` π: [E, H], `nodes` η: [N, H], `a`, `b`: [E] end points, `inv_degree`: [N, 1].
    /// - Returns (π' [E, H], η' [N, H]).
    pub fn forward(
        &self,
        edges: Tensor<2>,
        nodes: Tensor<2>,
        a: &Tensor<1, Int>,
        b: &Tensor<1, Int>,
        inv_degree: &Tensor<2>,
    ) -> (Tensor<2>, Tensor<2>) {
        let sum = self.node_sum.forward(nodes.clone()); // [N, H]
        let mx = self.node_max.forward(nodes.clone()); // [N, H]
        // max(p, q) = q + relu(p − q): burn flex's `max_pair` is several times slower.
        let (ma, mb) = (mx.clone().select(0, a.clone()), mx.select(0, b.clone())); // [E, H] each
        let pair = sum.clone().select(0, a.clone()) + sum.select(0, b.clone()) + mb.clone() + relu(ma - mb); // [E, H]
        let edges = edges.clone() + self.edge_out.forward(relu(self.edge_in.forward(edges) + pair)); // [E, H]
        let agg = nodes.zeros_like().select_assign(0, a.clone(), edges.clone(), IndexingUpdateOp::Add).select_assign(
            0,
            b.clone(),
            edges.clone(),
            IndexingUpdateOp::Add,
        ) * inv_degree.clone(); // [N, H]
        let nodes = nodes.clone() + self.node.forward(Tensor::cat(vec![agg, nodes], 1));
        (edges, nodes)
    }
}
