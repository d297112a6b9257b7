use gensim_mesh::{BodyQuery, MeshError, Topology, TriMesh, Vec3};
use serde::Serialize;

use crate::{collision_metrics, edge_metrics};

/// The metrics object of `gensim drape --json` (keys are stable; later stages add more).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DrapeMetrics {
    pub edge_error_mm: f64,
    pub stretch_p99: f64,
    pub collision_pct: f64,
    pub penetration_mm_max: f64,
}

/// Metrics of a draped garment (`deformed`, same topology as `rest`) on a body.
pub fn drape_metrics(rest: &TriMesh, deformed: &[Vec3], body: &BodyQuery) -> Result<DrapeMetrics, MeshError> {
    let e = edge_metrics(&Topology::new(rest), &rest.positions, deformed);
    let c = collision_metrics(body, deformed)?;
    Ok(DrapeMetrics {
        edge_error_mm: e.edge_error_mm,
        stretch_p99: e.stretch_p99,
        collision_pct: c.collision_pct,
        penetration_mm_max: c.penetration_mm_max,
    })
}
