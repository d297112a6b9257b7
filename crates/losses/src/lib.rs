//! GenSim's unsupervised physics losses as differentiable burn tensors.
//!
//! Each term lives in its own file with its formula; [`GarmentGraph`] holds the constant
//! per-batch data of one or more garments (a disjoint union), [`LossInputs`] what changes per
//! sample (pin targets, closest body points), [`physics_losses`] evaluates all six terms and
//! [`LossWeights`] combines them. The f64 reference implementations are
//! `gensim_physics::physics_terms`; the tests compare the two and check gradients by finite
//! differences.
//!
//! Architecture invariant: losses are pure functions of tensors; closest body points are
//! computed outside autodiff and passed in as constants.

mod bending;
mod collision;
mod error;
mod garment_graph;
mod gravity;
mod physics_losses;
mod pin;
mod restrain;
mod smoothing;

pub use bending::bending_loss;
pub use collision::collision_loss;
pub use error::LossError;
pub use garment_graph::{GarmentGraph, GarmentSpec, LossInputs};
pub use gensim_physics::{LossWeights, Terms};
pub use gravity::gravity_loss;
pub use physics_losses::{ActiveTerms, LossTerms, physics_losses, physics_losses_of};
pub use pin::pin_loss;
pub use restrain::restrain_loss;
pub use smoothing::smoothing_loss;
