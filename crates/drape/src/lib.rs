//! The drape pipeline behind `gensim drape` and `gensim bench`: load a scene, run the stages,
//! measure them, write the result.

mod bench;
mod demo;
mod device;
mod drape;
mod drape_input;
mod drape_report;
mod error;
mod lbfgs;
mod pen_guard;
mod pen_runtime;
mod preconditioner;
mod refine;
mod stability;
mod stages;

pub use bench::{BenchRow, bench_arap, bench_losses, bench_pen, bench_query, bench_refine, median, walk_skirt_scene};
pub use demo::{BODY_RGB, DemoGarment, GARMENT_RGB, run_demo, stages_file_name};
pub use device::pick_device;
pub use drape::{DrapeOptions, StagesResult, drape, pin_targets, run_stages, scene_metrics};
pub use drape_input::{DrapeInput, read_pins};
pub use drape_report::DrapeReport;
pub use error::DrapeError;
pub use pen_guard::{
    GUARD_BISECTIONS, GUARD_LOCAL_RINGS, GUARD_SCALES, GuardCandidate, PenGuardReport, SurfaceContact, guard_correction,
};
pub use pen_runtime::PenRuntime;
pub use refine::{RefineConfig, RefineMethod, refine, refinement_weights};
pub use stability::{StabilityRow, stability_suite};
pub use stages::{Alignment, Stages};
