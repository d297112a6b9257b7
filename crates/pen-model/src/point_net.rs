use burn::module::Module;
use burn::nn::{Linear, LinearConfig};
use burn::tensor::{Device, Tensor, activation::relu};

use crate::{GROUP_FEATURES, GroupTensors, Mlp};

/// One PointNet++ level: set abstraction (shared MLP over each centre's group, max pool, then a
/// layer that also sees the centre's position) and feature propagation (inverse-distance
/// interpolation of the centre features onto the garment vertices).
#[derive(Module, Debug)]
pub struct PointNetEncoder {
    pub shared: Mlp,
    pub centre: Linear,
}

impl PointNetEncoder {
    pub fn new(channels: usize, device: &Device) -> Self {
        Self {
            shared: Mlp::new(GROUP_FEATURES, channels, channels, device),
            centre: LinearConfig::new(channels + 3, channels).init(device),
        }
    }

    /// Per-vertex features.
    ///
    /// # Shapes
    /// - `g.groups`: [S·K, 6] → shared MLP [S·K, C] → max over K [S, C]
    /// - with `g.centres` [S, 3]: [S, C + 3] → [S, C]
    /// - interpolation: rows `g.interp_index` [N·k] → [N, k, C] · `g.interp_weight` [N, k, 1],
    ///   summed over k → returns [N, C].
    pub fn forward(&self, g: &GroupTensors) -> Tensor<2> {
        let (s, k) = (g.n_centres, g.group_size);
        let per_point = relu(self.shared.forward(g.groups.clone())); // [S·K, C]
        let c = per_point.dims()[1];
        let pooled = per_point.reshape([s, k, c]).max_dim(1).reshape([s, c]); // [S, C]
        let centre = relu(self.centre.forward(Tensor::cat(vec![pooled, g.centres.clone()], 1))); // [S, C]
        g.interpolate(centre)
    }
}
