use burn::module::{Module, Param};
use burn::nn::{Linear, LinearConfig};
use burn::tensor::{Device, IndexingUpdateOp, Int, Tensor, activation::relu};

use crate::sample_features::{EDGE_REST_LENGTH_COLUMN, LOCAL_SCALE};

/// One learnt relaxation step along the mesh edges: every edge pulls (or pushes) each of its
/// end points along the edge, by a coefficient read from the edge's latent, the end point's
/// latent and the edge's strain now:
///
/// x_a ← x_a + (1/deg a) Σ_b c_ab (x_b − x_a),  c_ab = tanh(w · relu(W_e π_ab + W_n η_a + w_s ε_ab + b)).
///
/// The message-passing latents are symmetric in an edge's ends and carry no direction, so the
/// decoder alone cannot say "towards the stretched neighbour"; this head can, with the signed
/// edge vectors, in the form of a spring force (c = 1 is one umbrella step). Its last layer
/// starts at zero, so a fresh head leaves the positions as they are. Rest lengths come from the
/// edge features, which clamp them at 20 cm.
#[derive(Module, Debug)]
pub struct SpringHead {
    pub edge_in: Linear,
    pub node_in: Linear,
    pub strain_in: Linear,
    pub out: Linear,
}

impl SpringHead {
    pub fn new(latent: usize, hidden: usize, device: &Device) -> Self {
        let mut out = LinearConfig::new(hidden, 1).init(device);
        out.weight = Param::from_tensor(Tensor::zeros([hidden, 1], device));
        out.bias = Some(Param::from_tensor(Tensor::zeros([1], device)));
        Self {
            edge_in: LinearConfig::new(latent, hidden).init(device),
            node_in: LinearConfig::new(latent, hidden).with_bias(false).init(device),
            strain_in: LinearConfig::new(1, hidden).with_bias(false).init(device),
            out,
        }
    }

    /// What the steps share: the parts of the coefficient (W_e π + b [E, Hs], W_n η [N, Hs]) and
    /// the rest lengths [E, 1]. Shapes: `edges` π [E, H], `nodes` η [N, H], `edge_features`
    /// [E, EDGE_FEATURES].
    pub fn prepare(&self, edges: &Tensor<2>, nodes: &Tensor<2>, edge_features: &Tensor<2>) -> SpringInputs {
        let ne = edge_features.dims()[0];
        let rest =
            edge_features.clone().slice([0..ne, EDGE_REST_LENGTH_COLUMN..EDGE_REST_LENGTH_COLUMN + 1]) / LOCAL_SCALE;
        SpringInputs {
            edge: self.edge_in.forward(edges.clone()),
            node: self.node_in.forward(nodes.clone()),
            rest: rest.clamp_min(1e-6),
        }
    }

    /// One step.
    ///
    /// # Shapes
    /// - `x`: [N, 3] positions now, `a`, `b`: [E] end points, `free`: [N, 1] 1 / degree where the vertex may move, 0 where it is pinned.
    /// - Returns the moved positions [N, 3].
    pub fn forward(
        &self,
        x: Tensor<2>,
        inputs: &SpringInputs,
        a: &Tensor<1, Int>,
        b: &Tensor<1, Int>,
        free: &Tensor<2>,
    ) -> Tensor<2> {
        let d = x.clone().select(0, b.clone()) - x.clone().select(0, a.clone()); // [E, 3], a → b
        let len = (d.clone().powi_scalar(2).sum_dim(1) + 1e-16).sqrt(); // [E, 1]
        let strain = (len / inputs.rest.clone() - 1.0).clamp(-1.0, 10.0) * 10.0; // [E, 1]
        let shared = inputs.edge.clone() + self.strain_in.forward(strain); // [E, Hs]
        let coefficient = |end: &Tensor<1, Int>| {
            self.out.forward(relu(shared.clone() + inputs.node.clone().select(0, end.clone()))).tanh() // [E, 1]
        };
        let (ca, cb) = (coefficient(a), coefficient(b));
        let pull = x.zeros_like().select_assign(0, a.clone(), d.clone() * ca, IndexingUpdateOp::Add).select_assign(
            0,
            b.clone(),
            -d * cb,
            IndexingUpdateOp::Add,
        ); // [N, 3]
        x + pull * free.clone()
    }
}

/// What [`SpringHead::prepare`] computes once for all steps: [E, Hs], [N, Hs] and the rest
/// lengths [E, 1] (at least 1 µm).
#[derive(Debug, Clone)]
pub struct SpringInputs {
    pub edge: Tensor<2>,
    pub node: Tensor<2>,
    pub rest: Tensor<2>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::tensor::TensorData;
    use gensim_tensor::{cpu_device, ints, to_vec};

    /// A square with its diagonal; each edge's features hold only the rest length column.
    fn square(device: &Device) -> (Tensor<2>, Tensor<2>, Tensor<1, Int>, Tensor<1, Int>) {
        let x = Tensor::from_data(
            TensorData::new(vec![0.0f32, 0., 0., 1., 0., 0., 1., 1., 0., 0., 1., 0.], [4, 3]),
            device,
        );
        let (a, b) = ([0u32, 1, 2, 3, 0], [1u32, 2, 3, 0, 2]);
        let rest = [1.0f32, 1.0, 1.0, 1.0, 2f32.sqrt()];
        let feats: Vec<f32> = rest
            .iter()
            .flat_map(|&l| {
                let mut f = [0.0f32; 9];
                f[EDGE_REST_LENGTH_COLUMN] = l * LOCAL_SCALE as f32;
                f
            })
            .collect();
        (x, Tensor::from_data(TensorData::new(feats, [5, 9]), device), ints(&a, device), ints(&b, device))
    }

    #[test]
    fn a_fresh_head_moves_nothing_and_a_unit_pull_is_an_umbrella_step() {
        let device = cpu_device();
        let (x, feats, a, b) = square(&device);
        let mut head = SpringHead::new(4, 8, &device);
        let (edges, nodes) = (Tensor::ones([5, 4], &device), Tensor::ones([4, 4], &device));
        // Vertex 3 pinned; the others move by 1 / degree of their pulls.
        let degree = [3.0f32, 2.0, 3.0, 2.0];
        let free: Vec<f32> = degree.iter().enumerate().map(|(i, d)| if i == 3 { 0.0 } else { 1.0 / d }).collect();
        let free = Tensor::from_data(TensorData::new(free, [4, 1]), &device);
        let x0 = to_vec(x.clone());
        let y = to_vec(head.forward(x.clone(), &head.prepare(&edges, &nodes, &feats), &a, &b, &free));
        assert!(y.iter().zip(&x0).all(|(p, q)| (p - q).abs() < 1e-7));
        // Coefficient tanh(atanh 0.5) = 0.5 on every edge: half-way to the neighbours' mean.
        head.out.bias =
            Some(Param::from_tensor(Tensor::from_data(TensorData::new(vec![0.5f32.atanh()], [1]), &device)));
        let y = to_vec(head.forward(x, &head.prepare(&edges, &nodes, &feats), &a, &b, &free));
        let p = |i: usize| [x0[3 * i], x0[3 * i + 1], x0[3 * i + 2]];
        let neighbours: [&[usize]; 4] = [&[1, 3, 2], &[0, 2], &[1, 3, 0], &[2, 0]];
        for (i, nb) in neighbours.iter().enumerate() {
            for k in 0..3 {
                let mean = nb.iter().map(|&j| p(j)[k]).sum::<f64>() / nb.len() as f64;
                let want = if i == 3 { p(i)[k] } else { p(i)[k] + 0.5 * (mean - p(i)[k]) };
                assert!((y[3 * i + k] - want).abs() < 1e-6, "vertex {i} axis {k}: {} vs {want}", y[3 * i + k]);
            }
        }
    }
}
