//! Drape metrics, plain f64 Rust, shared by `gensim drape --json`, benchmarks and evaluation.
//!
//! Architecture invariant: no burn; metrics are pure functions of meshes.

mod collision_metrics;
mod drape_metrics;
mod edge_metrics;
mod garment_physics;
mod hinge_frame;
mod loss_weights;
mod physics_gradient;
mod physics_hessian;
mod physics_terms;
mod vertex_distance;

pub use collision_metrics::{CollisionMetrics, collision_metrics};
pub use drape_metrics::{DrapeMetrics, MetricContext, drape_metrics};
pub use edge_metrics::{EdgeMetrics, edge_metrics};
pub use garment_physics::GarmentPhysics;
pub use loss_weights::LossWeights;
pub use physics_terms::{
    BodyContact, GRAVITY, HINGE_AREA_FLOOR, NORMAL_PRODUCT_FLOOR, PIN_SCALE_M, PhysicsTerms, boundary_vertices,
    hinge_cos_sin, hinge_stiffness, physics_terms,
};
pub use vertex_distance::{VertexDistance, vertex_distance};
