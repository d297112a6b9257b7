use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

use gensim_metrics::DrapeMetrics;
use gensim_scene::BodyFrames;
use serde::Serialize;

use crate::{DrapeError, PenGuardReport, SEQUENCE_REPORT, SequenceOptions};

/// One frame of a sequence in `report.json`.
#[derive(Debug, Clone, Serialize)]
pub struct FrameReport {
    /// Its number in the clip.
    pub frame: usize,
    /// Started from the previous frame's drape and kept (else draped from the template: the
    /// first frame, a cut, `--independent`, or a warm drape that left too much inside the body).
    pub warm: bool,
    /// The body jumped (farther than `CUT_M`) since the previous frame, which is no motion: the
    /// frame is draped from the template and the jitter starts again.
    pub cut: bool,
    /// This frame's jitter term (the second difference centred on the frame before), mm.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub jitter_mm: Option<f64>,
    /// Milliseconds: body (made, checked and queried ahead on another thread), arap (with
    /// arap_prepare on warm frames), pen, pen_guard, refine, restart (a warm frame's inside
    /// check, and its drape from the template when that or its stretch fails), drape (the
    /// frame's draping), and
    /// write and metrics (on the writing thread while the next frame drapes).
    pub stage_ms: BTreeMap<String, f64>,
    pub metrics: DrapeMetrics,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pen_guard: Option<PenGuardReport>,
}

/// `report.json` of `gensim sequence` (and what `--json` prints).
#[derive(Debug, Clone, Serialize)]
pub struct SequenceReport {
    pub stages: String,
    /// `warm` (each frame from the previous one) or `independent` (each from the template).
    pub mode: String,
    /// The stages of a frame started from the previous frame's drape.
    pub warm_stages: String,
    pub warm_refine_iters: usize,
    pub n_vertices: usize,
    pub body_vertices: usize,
    pub frames_planned: usize,
    pub frames_done: usize,
    /// Seconds between frames of the animation.
    pub frame_time_s: f64,
    /// Wall time of the whole sequence (bodies, drapes, files), seconds.
    pub seconds: f64,
    pub frames_per_second: f64,
    /// Temporal jitter, mm (README defines it); absent under three frames.
    pub jitter_mm: Option<f64>,
    /// The worst frame's share of vertices inside the body, %, and deepest penetration, mm.
    pub max_collision_pct: f64,
    pub max_penetration_mm: f64,
    /// The worst frame's share of garment faces the cloth crosses itself through, %.
    pub max_self_crossed_pct: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub animation: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_sheet: Option<String>,
    /// Why the sequence stopped early.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    pub frames: Vec<FrameReport>,
}

impl SequenceReport {
    pub(crate) fn new(
        opts: &SequenceOptions<'_>,
        bodies: &dyn BodyFrames,
        n_vertices: usize,
        body_vertices: usize,
    ) -> Self {
        Self {
            stages: opts.drape.stages.name(),
            mode: if opts.independent { "independent" } else { "warm" }.into(),
            warm_stages: opts.warm_stages().name(),
            warm_refine_iters: opts.warm_refine_iters,
            n_vertices,
            body_vertices,
            frames_planned: bodies.len(),
            frames_done: 0,
            frame_time_s: bodies.frame_time_s(),
            seconds: 0.0,
            frames_per_second: 0.0,
            jitter_mm: None,
            max_collision_pct: 0.0,
            max_penetration_mm: 0.0,
            max_self_crossed_pct: 0.0,
            animation: None,
            contact_sheet: None,
            error: None,
            frames: Vec::new(),
        }
    }

    pub(crate) fn push_frame(&mut self, row: FrameReport) {
        self.max_collision_pct = self.max_collision_pct.max(row.metrics.collision_pct);
        self.max_penetration_mm = self.max_penetration_mm.max(row.metrics.penetration_mm_max);
        self.max_self_crossed_pct = self.max_self_crossed_pct.max(row.metrics.self_crossed_pct);
        self.frames.push(row);
        self.frames_done = self.frames.len();
    }

    pub(crate) fn finish(&mut self, t0: Instant) {
        self.seconds = t0.elapsed().as_secs_f64();
        self.frames_per_second = if self.seconds > 0.0 { self.frames_done as f64 / self.seconds } else { 0.0 };
    }

    /// Writes `report.json` into `out`.
    pub fn write(&self, out: &Path) -> Result<(), DrapeError> {
        let path = out.join(SEQUENCE_REPORT);
        let text = serde_json::to_string_pretty(self).map_err(|e| DrapeError::Invalid(e.to_string()))?;
        std::fs::write(&path, text).map_err(|e| DrapeError::Invalid(format!("cannot write {}: {e}", path.display())))
    }

    /// One line for a person.
    pub fn summary(&self) -> String {
        format!(
            "{} frames ({}, {}): {:.1} frames/s, jitter {} mm, at most {:.2}% of vertices inside the body",
            self.frames_done,
            self.mode,
            self.stages,
            self.frames_per_second,
            self.jitter_mm.map_or("-".into(), |j| format!("{j:.3}")),
            self.max_collision_pct
        )
    }
}
