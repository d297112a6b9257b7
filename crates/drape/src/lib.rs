//! The drape pipeline behind `gensim drape`: load a scene, run the stages (LBS or motion-aware
//! ARAP, then optionally the network with its guard, then optionally refinement), measure the
//! result, write it.
//!
//! Architecture invariant: the pipeline owns no state between drapes; everything a drape needs
//! is its [`DrapeInput`] and [`DrapeOptions`].

mod batch;
mod batch_job;
mod body_files;
mod drape;
mod drape_input;
mod drape_report;
mod error;
mod pen_guard;
mod pen_runtime;
mod sequence;
mod sequence_report;
mod stages;
mod temporal_jitter;

pub use batch::{BatchEvent, BatchOptions, BatchSummary, GARMENTS_DIR, RESULTS_FILE, Shard, run_batch};
pub use batch_job::BatchJob;
pub use body_files::BodyFiles;
pub use drape::{
    Corrected, DrapeOptions, StagesResult, correct_and_refine, drape, pin_bindings, pin_targets, run_stages,
    scene_metrics,
};
pub use drape_input::{DrapeInput, read_pins};
pub use drape_report::DrapeReport;
pub use error::DrapeError;
pub use gensim_refine::{RefineConfig, RefineMethod, refinement_weights};
pub use pen_guard::{
    GUARD_BISECTIONS, GUARD_LOCAL_RINGS, GUARD_SCALES, GuardCandidate, PenGuardReport, SurfaceContact, guard_correction,
};
pub use pen_runtime::{PenRuntime, export_model, resolve_model};
pub use sequence::{
    ANIMATION_FILE, CONTACT_SHEET, DEFAULT_RESTART_STRETCH, FRAMES_DIR, SEQUENCE_REPORT, SequenceEvent, SequenceInput,
    SequenceOptions, drape_sequence,
};
pub use sequence_report::{FrameReport, SequenceReport};
pub use stages::{Alignment, Stages};
pub use temporal_jitter::TemporalJitter;
