use burn::tensor::Tensor;

use crate::{
    GarmentGraph, LossInputs, LossWeights, bending_loss, collision_loss, gravity_loss, pin_loss, restrain_loss,
    smoothing_loss,
};

/// The six terms, each [1], unweighted.
#[derive(Debug, Clone)]
pub struct LossTerms {
    pub gravity: Tensor<1>,
    pub restrain: Tensor<1>,
    pub pin: Tensor<1>,
    pub bending: Tensor<1>,
    pub smoothing: Tensor<1>,
    pub collision: Tensor<1>,
}

impl LossTerms {
    /// `Σ γ_k L_k`, [1].
    pub fn total(&self, w: &LossWeights) -> Tensor<1> {
        self.gravity.clone() * w.gravity
            + self.restrain.clone() * w.restrain
            + self.pin.clone() * w.pin
            + self.bending.clone() * w.bending
            + self.smoothing.clone() * w.smoothing
            + self.collision.clone() * w.collision
    }

    /// (name, tensor) pairs, for logging.
    pub fn named(&self) -> [(&'static str, &Tensor<1>); 6] {
        [
            ("gravity", &self.gravity),
            ("restrain", &self.restrain),
            ("pin", &self.pin),
            ("bending", &self.bending),
            ("smoothing", &self.smoothing),
            ("collision", &self.collision),
        ]
    }
}

/// Evaluates every term at positions `x`.
///
/// # Shapes
/// - `x`: [N, 3] garment positions (the network output); see [`LossInputs`] for the rest.
pub fn physics_losses(graph: &GarmentGraph, x: Tensor<2>, inputs: &LossInputs, weights: &LossWeights) -> LossTerms {
    physics_losses_of(graph, x, inputs, weights, ActiveTerms::ALL)
}

/// Terms a caller knows to be zero (with zero gradient) can be left out: a collision term with
/// every vertex farther from the body than the margin (the pin term skips itself when there are
/// no pins).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ActiveTerms {
    pub collision: bool,
}

impl ActiveTerms {
    pub const ALL: ActiveTerms = ActiveTerms { collision: true };
}

/// [`physics_losses`] with the terms `active` leaves out set to 0 (not evaluated).
pub fn physics_losses_of(
    graph: &GarmentGraph,
    x: Tensor<2>,
    inputs: &LossInputs,
    weights: &LossWeights,
    active: ActiveTerms,
) -> LossTerms {
    let collision = if active.collision {
        collision_loss(graph, x.clone(), inputs, weights.collision_margin_m)
    } else {
        x.clone().sum() * 0.0
    };
    LossTerms {
        gravity: gravity_loss(graph, x.clone()),
        restrain: restrain_loss(graph, x.clone()),
        pin: pin_loss(graph, x.clone(), inputs),
        bending: bending_loss(graph, x.clone()),
        smoothing: smoothing_loss(graph, x),
        collision,
    }
}
