use std::collections::BTreeMap;

use gensim_metrics::DrapeMetrics;
use gensim_scene::BodyRepairReport;
use serde::Serialize;

use crate::PenGuardReport;

/// The JSON object `gensim drape --json` prints.
#[derive(Debug, Clone, Serialize)]
pub struct DrapeReport {
    pub stages: String,
    /// Milliseconds per stage: load, lbs or arap, write, total (stages not run are absent).
    pub stage_ms: BTreeMap<String, f64>,
    pub n_vertices: usize,
    pub n_handles: usize,
    pub metrics: DrapeMetrics,
    /// ARAP energy at the end of each of the n_itr steps (absent for LBS).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub arap_step_energies: Option<Vec<f64>>,
    /// What the PEN guard kept of the network's correction (absent without the network or guard).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pen_guard: Option<PenGuardReport>,
    /// What the bodies' repair changed (absent when nothing: welded seams, turned faces).
    #[serde(skip_serializing_if = "BodyRepairReport::is_none")]
    pub body_repair: BodyRepairReport,
}

impl DrapeReport {
    /// One line for a person: stages, size, time, edge error and vertices inside the body, and
    /// what the bodies' repair changed when it changed something.
    pub fn summary(&self) -> String {
        let repair = &self.body_repair;
        let repaired = if repair.is_none() {
            String::new()
        } else {
            format!(
                "; body repaired: {} vertices welded, {} faces turned outward",
                repair.welded_vertices, repair.turned_faces
            )
        };
        format!(
            "{}: {} vertices, {} handles, {:.1} ms; edge error {:.2} mm, {:.2}% inside the body{repaired}",
            self.stages,
            self.n_vertices,
            self.n_handles,
            self.stage_ms.get("total").copied().unwrap_or(0.0),
            self.metrics.edge_error_mm,
            self.metrics.collision_pct
        )
    }
}
