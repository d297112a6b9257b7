use burn::module::{Module, Param};
use burn::tensor::{Device, IndexingUpdateOp, Tensor};

use crate::displacement::{Displacement, DisplacementForm, displacement, linear_displacement, world_displacement};
use crate::sample_features::NODE_PIN_COLUMN;
use crate::{
    COARSE_EDGE_FEATURES, EDGE_FEATURES, MessagePassing, Mlp, NODE_FEATURES, PenBatch, PenConfig, PointNetEncoder,
    SpringHead,
};

/// The physics enforcing network: PointNet++ encoders of the aligned garment and of the body
/// near it, node and edge encoders to the latent width, L message-passing steps and the
/// body-aware displacement decoder ([`displacement`]).
#[derive(Module, Debug)]
pub struct PenModel {
    pub garment_encoder: PointNetEncoder,
    pub body_encoder: PointNetEncoder,
    pub node_encoder: Mlp,
    pub edge_encoder: Mlp,
    pub steps: Vec<MessagePassing>,
    /// The coarse level: its edge encoder (none without coarse steps) and its steps.
    pub coarse_edge_encoder: Vec<Mlp>,
    pub coarse_steps: Vec<MessagePassing>,
    pub decoder: Mlp,
    /// The learnt relaxation step after the decoder, one head applied `spring_steps` times
    /// (none in models made before it).
    pub springs: Vec<SpringHead>,
    /// Iterations of the relaxation step (not trained).
    pub spring_steps: usize,
    /// s and w_max of the magnitude (not trained).
    pub displacement_scale_m: f64,
    pub max_displacement_m: f64,
    /// Passes of the displacement low-pass filter (not trained).
    pub output_smoothing: usize,
    /// The decoder's output form: 0 softplus, 1 linear, 2 world ([`DisplacementForm`]; not
    /// trained).
    pub decoder_form: usize,
}

/// What a forward pass returns.
#[derive(Debug, Clone)]
pub struct PenOutput {
    /// [N, 3] corrected positions = aligned + w d.
    pub positions: Tensor<2>,
    pub displacement: Displacement,
}

impl PenModel {
    pub fn new(c: &PenConfig, device: &Device) -> Self {
        let (h, p) = (c.latent.max(1), c.point_features.max(1));
        Self {
            garment_encoder: PointNetEncoder::new(p, device),
            body_encoder: PointNetEncoder::new(p, device),
            node_encoder: Mlp::new(NODE_FEATURES + 2 * p, h, h, device),
            edge_encoder: Mlp::new(EDGE_FEATURES, h, h, device),
            steps: (0..c.message_steps).map(|_| MessagePassing::new(h, device)).collect(),
            coarse_edge_encoder: (c.coarse_steps > 0)
                .then(|| Mlp::new(COARSE_EDGE_FEATURES, h, h, device))
                .into_iter()
                .collect(),
            coarse_steps: (0..c.coarse_steps).map(|_| MessagePassing::new(h, device)).collect(),
            decoder: {
                let mut d = Mlp::new(h, h, c.displacement.outputs(), device);
                if c.displacement != DisplacementForm::Softplus {
                    // A fresh linear decoder returns the aligned input: training starts there.
                    let out = c.displacement.outputs();
                    d.second.weight = Param::from_tensor(Tensor::zeros([h, out], device));
                    d.second.bias = Some(Param::from_tensor(Tensor::zeros([out], device)));
                }
                d
            },
            springs: (c.spring_steps > 0)
                .then(|| SpringHead::new(h, c.spring_hidden.max(1), device))
                .into_iter()
                .collect(),
            spring_steps: c.spring_steps,
            displacement_scale_m: c.displacement_scale_m,
            max_displacement_m: c.max_displacement_m,
            output_smoothing: c.output_smoothing,
            decoder_form: match c.displacement {
                DisplacementForm::Softplus => 0,
                DisplacementForm::Linear => 1,
                DisplacementForm::World => 2,
            },
        }
    }

    /// Geometry encoders and node/edge encoders: (η [N, H], π [E, H]).
    pub fn encode(&self, batch: &PenBatch) -> (Tensor<2>, Tensor<2>) {
        let g = self.garment_encoder.forward(&batch.garment_points); // [N, C]
        let b = self.body_encoder.forward(&batch.body_points); // [N, C]
        let nodes = self.node_encoder.forward(Tensor::cat(vec![batch.node.clone(), g, b], 1)); // [N, H]
        let edges = self.edge_encoder.forward(batch.edge.clone()); // [E, H]
        (nodes, edges)
    }

    /// The whole network. Shapes: see [`PenBatch`]; returns positions [N, 3].
    pub fn forward(&self, batch: &PenBatch) -> PenOutput {
        let (mut nodes, mut edges) = self.encode(batch);
        nodes = self.coarse_pass(nodes, batch);
        for step in &self.steps {
            (edges, nodes) = step.forward(edges, nodes, &batch.edge_a, &batch.edge_b, &batch.inv_degree);
        }
        let raw = self.decoder.forward(nodes.clone()); // [N, 4] or [N, 3]
        let decode = match self.decoder_form {
            1 => linear_displacement,
            2 => world_displacement,
            _ => displacement,
        };
        let d = decode(
            raw,
            &batch.normal,
            &batch.tangent1,
            &batch.tangent2,
            self.displacement_scale_m,
            self.max_displacement_m,
        );
        let n = batch.n_vertices;
        if self.output_smoothing == 0 && self.springs.is_empty() {
            return PenOutput { positions: d.apply(batch.aligned.clone()), displacement: d };
        }
        let mut delta = d.direction.clone() * d.magnitude.clone().reshape([n, 1]); // [N, 3]
        let inv = batch.inv_degree.clone(); // [N, 1]
        let ring_inv = inv.clone() / (inv + 1.0); // 1 / (degree + 1)
        let (a, b) = (&batch.edge_a, &batch.edge_b);
        for _ in 0..self.output_smoothing {
            let sums = delta
                .zeros_like()
                .select_assign(0, a.clone(), delta.clone().select(0, b.clone()), IndexingUpdateOp::Add)
                .select_assign(0, b.clone(), delta.clone().select(0, a.clone()), IndexingUpdateOp::Add); // [N, 3]
            delta = (sums + delta) * ring_inv.clone();
        }
        if let Some(spring) = self.springs.first() {
            let mut x = batch.aligned.clone() + delta; // [N, 3]
            let pinned = batch.node.clone().slice([0..n, NODE_PIN_COLUMN..NODE_PIN_COLUMN + 1]); // [N, 1]
            let free = batch.inv_degree.clone() * (-pinned + 1.0); // [N, 1]
            let inputs = spring.prepare(&edges, &nodes, &batch.edge);
            for _ in 0..self.spring_steps {
                x = spring.forward(x, &inputs, &batch.edge_a, &batch.edge_b, &free);
            }
            delta = x - batch.aligned.clone();
        }
        // Averaging vectors of neighbouring frames, or pulls along edges, can point inward:
        // project back.
        let dn = (delta.clone() * batch.normal.clone()).sum_dim(1).clamp_max(0.0); // [N, 1]
        delta = delta - batch.normal.clone() * dn;
        PenOutput { positions: batch.aligned.clone() + delta, displacement: d }
    }

    /// The coarse level: vertex latents pooled into the garment centres (weighted means over
    /// the vertices that interpolate from each), the coarse steps there, and the result read
    /// back through the interpolation weights and added. Without coarse steps (or a batch
    /// without the coarse graph) `nodes` is returned as is.
    ///
    /// # Shapes
    /// `nodes` [N, H] → pooled [S, H] → coarse steps [S, H] → interpolated [N, H].
    fn coarse_pass(&self, nodes: Tensor<2>, batch: &PenBatch) -> Tensor<2> {
        let (Some(encoder), Some(c)) = (self.coarse_edge_encoder.first(), batch.coarse.as_ref()) else { return nodes };
        if self.coarse_steps.is_empty() {
            return nodes;
        }
        let g = &batch.garment_points;
        let h = nodes.dims()[1];
        let rows = nodes.clone().select(0, c.pool_vertex.clone()) * c.pool_weight.clone(); // [N·k, H]
        let mut coarse = Tensor::zeros([g.n_centres, h], &nodes.device()).select_assign(
            0,
            g.interp_index.clone(),
            rows,
            IndexingUpdateOp::Add,
        ); // [S, H]
        let mut coarse_edges = encoder.forward(c.edge.clone()); // [Ec, H]
        for step in &self.coarse_steps {
            (coarse_edges, coarse) = step.forward(coarse_edges, coarse, &c.edge_a, &c.edge_b, &c.inv_degree);
        }
        nodes + g.interpolate(coarse)
    }

    /// Number of trained scalars.
    pub fn n_parameters(&self) -> usize {
        self.num_params()
    }
}
