//! Drape metrics, plain f64 Rust, shared by `gensim drape --json`, benchmarks and evaluation.
//!
//! Architecture invariant: no burn; metrics are pure functions of meshes.

mod collision_metrics;
mod drape_metrics;
mod edge_metrics;

pub use collision_metrics::{CollisionMetrics, collision_metrics};
pub use drape_metrics::{DrapeMetrics, drape_metrics};
pub use edge_metrics::{EdgeMetrics, edge_metrics};
