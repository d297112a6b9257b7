//! Drape any garment on any body: the gensim-rs pipeline as one library.
//!
//! A drape takes a garment resting on a template body, the template body, a target body of the
//! same topology (another pose and/or shape) and a fabric, and returns the garment on the
//! target body: motion-aware ARAP, optionally the physics enforcing network (PEN), then
//! refinement on the physics energy. The default drape, [`Stages::DEFAULT`] (`arap+refine`),
//! needs no network; `arap+pen+refine` takes a [`PenRuntime`].
//!
//! # Example
//! ```
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let fabrics = gensim::FabricLibrary::embedded();
//! let spec = gensim::SceneSpec {
//!     garment: gensim::GarmentType::SkirtShort,
//!     vertices: 800,
//!     pose: "walk".into(),
//!     shape: "default".into(),
//!     fabric: "cotton".into(),
//!     seed: 0,
//! };
//! let scene = gensim::generate_scene(&spec, &fabrics)?;
//! let input = gensim::DrapeInput::Meshes {
//!     garment: scene.garment.clone(),
//!     body_template: scene.body_template.clone(),
//!     body_target: scene.body_target.clone(),
//!     fabric: "cotton".into(),
//!     garment_type: gensim::GarmentType::SkirtShort,
//!     pins: None,
//! };
//! let opts = gensim::DrapeOptions::new(gensim::Stages::DEFAULT, None);
//! let (report, draped) = gensim::drape(&input, &fabrics, &opts, None)?;
//! assert_eq!(draped.n_vertices(), scene.garment.n_vertices());
//! assert!(report.metrics.collision_pct < 1.0);
//! // With the shipped network before refinement:
//! let pen = gensim::PenRuntime::open(None, "cpu")?;
//! let stages = gensim::Stages::parse("arap+pen+refine")?;
//! let (report, _) = gensim::drape(&input, &fabrics, &gensim::DrapeOptions::new(stages, Some(&pen)), None)?;
//! assert!(report.stage_ms.contains_key("pen"));
//! # Ok(())
//! # }
//! ```
//!
//! Architecture invariant: only re-exports; the pipeline lives in the stage crates.

pub use gensim_arap::ArapConfig;
pub use gensim_drape::{
    Alignment, BodyFiles, DrapeError, DrapeInput, DrapeOptions, DrapeReport, FrameReport, PenGuardReport, PenRuntime,
    SequenceEvent, SequenceInput, SequenceOptions, SequenceReport, Stages, StagesResult, drape, drape_sequence,
    pin_targets, read_pins, run_stages, scene_metrics,
};
pub use gensim_mesh::{TriMesh, Vec3, read_obj, write_obj};
pub use gensim_metrics::DrapeMetrics;
pub use gensim_refine::{RefineConfig, RefineMethod};
pub use gensim_scene::{BodyFrames, FabricLibrary, GarmentType, Scene, SceneSpec, generate_scene};
pub use gensim_tensor::pick_device;
