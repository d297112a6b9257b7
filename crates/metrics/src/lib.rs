//! Drape metrics, plain f64 Rust, shared by `gensim drape --json`, benchmarks and evaluation:
//! edge error and stretch, vertices inside the body, the energy's parts, distances between
//! drapes.
//!
//! Architecture invariant: no burn; metrics are pure functions of meshes.

mod collision_metrics;
mod drape_metrics;
mod edge_metrics;
mod vertex_distance;

pub use collision_metrics::{CollisionMetrics, collision_metrics};
pub use drape_metrics::{DrapeMeter, DrapeMetrics, MetricContext, drape_metrics};
pub use edge_metrics::{EdgeMetrics, edge_metrics};
pub use vertex_distance::{VertexDistance, vertex_distance};
