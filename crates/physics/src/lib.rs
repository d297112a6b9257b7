//! The garment's physics energy in plain f64: the six terms of the user's card (gravity,
//! restrain, pin, bending, smoothing, collision) as [`Terms`], their weights
//! ([`LossWeights`]), the rest-state data computed once per garment ([`GarmentPhysics`]), the
//! weighted total with its exact gradient, and an approximate Hessian for preconditioning.
//! Refinement minimises it; the tensor losses of `gensim-losses` are tested against it.
//!
//! Architecture invariant: no burn; pure functions of meshes and positions.

mod energy_input;
mod garment_physics;
mod hinge_frame;
mod loss_weights;
mod physics_gradient;
mod physics_hessian;
mod physics_terms;
mod stretch_cost;
mod terms;

pub use energy_input::EnergyInput;
pub use garment_physics::GarmentPhysics;
pub use loss_weights::LossWeights;
pub use physics_terms::{
    BodyContact, GRAVITY, HINGE_AREA_FLOOR, NORMAL_PRODUCT_FLOOR, PIN_SCALE_M, boundary_vertices, hinge_cos_sin,
    hinge_stiffness, physics_terms,
};
pub use stretch_cost::{STRAIN_LIMIT_STIFFENING, stretch_cost, stretch_cost_slope};
pub use terms::Terms;
