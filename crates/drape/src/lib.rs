//! The drape pipeline behind `gensim drape` and `gensim bench`: load a scene, run the stages,
//! measure them, write the result.

mod bench;
mod demo;
mod drape;
mod drape_input;
mod drape_report;
mod error;
mod stages;

pub use bench::{BenchRow, bench_arap, bench_losses, bench_query, median, walk_skirt_scene};
pub use demo::{BODY_RGB, DemoGarment, GARMENT_RGB, run_demo};
pub use drape::{drape, run_stages, scene_metrics};
pub use drape_input::{DrapeInput, read_pins};
pub use drape_report::DrapeReport;
pub use error::DrapeError;
pub use stages::Stages;
