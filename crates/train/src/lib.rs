//! Unsupervised training of the physics enforcing network (the `train` binary).
//!
//! A run reads a [`TrainConfig`], draws training scenes (tops and skirts) and held-out scenes
//! (other garment types, unseen shapes and poses) from the scene kit (`gensim-scene-draw`),
//! runs ARAP once per scene through a disk cache ([`ArapCache`]), and trains with Adam on the
//! physics losses alone.
//! `out_dir` receives, in order: `config.toml` (first), `log.jsonl` (every step and epoch),
//! `checkpoint/` (model, optimizer and `state.json` after each epoch, atomically), `best.bpk` (the
//! epoch with the lowest validation loss), `curves.png` and finally `model.bpk` (the last epoch).

mod arap_cache;
mod checkpoint;
mod curve_plot;
mod dataset;
mod error;
mod fault_point;
mod finite_gradients;
mod loss_batch;
mod train_config;
mod trainer;

pub use arap_cache::{ArapCache, CacheKey};
pub use checkpoint::{TrainState, checkpoint_dir, state_path, write_atomic};
pub use curve_plot::plot_curves;
pub use dataset::{TrainSample, build_samples, draw_specs};
pub use error::TrainError;
pub use fault_point::{ABORT_AT_ENV, fault_point};
pub use finite_gradients::gradients_are_finite;
pub use loss_batch::{BatchLoss, LossBatch, RunningMeans, TermValues, evaluate, term_values};
pub use train_config::{DataConfig, OptimConfig, TargetConfig, TrainConfig};
pub use trainer::{TrainOptions, TrainSummary, train};
