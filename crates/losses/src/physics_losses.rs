use burn::tensor::Tensor;

use crate::{
    GarmentGraph, LossInputs, LossWeights, Terms, bending_loss, collision_loss, gravity_loss, pin_loss, restrain_loss,
    smoothing_loss,
};

/// The six terms, each [1], unweighted; `Terms::weighted_sum` gives `Σ γ_k L_k`, [1].
pub type LossTerms = Terms<Tensor<1>>;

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
    Terms {
        gravity: gravity_loss(graph, x.clone()),
        restrain: restrain_loss(graph, x.clone()),
        pin: pin_loss(graph, x.clone(), inputs),
        bending: bending_loss(graph, x.clone()),
        smoothing: smoothing_loss(graph, x),
        collision,
    }
}
