use std::path::PathBuf;

use thiserror::Error;

#[derive(Debug, Error)]
pub enum TrainError {
    #[error("training config {path}: {message}")]
    Config { path: PathBuf, message: String },
    #[error("I/O on {path}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error(transparent)]
    Scene(#[from] gensim_scene::SceneError),
    #[error(transparent)]
    Import(#[from] gensim_import::ImportError),
    #[error(transparent)]
    Arap(#[from] gensim_arap::ArapError),
    #[error(transparent)]
    Mesh(#[from] gensim_mesh::MeshError),
    #[error(transparent)]
    Loss(#[from] gensim_losses::LossError),
    #[error(transparent)]
    Refine(#[from] gensim_refine::RefineError),
    #[error(transparent)]
    Pen(#[from] gensim_pen::PenError),
    #[error(transparent)]
    Device(#[from] gensim_tensor::TensorError),
    #[error(transparent)]
    Draw(#[from] gensim_scene_draw::DrawError),
    #[error("checkpoint {path}: {message}")]
    Checkpoint { path: PathBuf, message: String },
    #[error("{count} steps had a NaN or infinite loss or gradient (limit {limit}); stopping")]
    TooManyBadSteps { count: usize, limit: usize },
    #[error("--resume: no checkpoint in {0}")]
    NothingToResume(PathBuf),
    #[error("--resume: the config differs from the one the run in {0} started with")]
    ConfigChanged(PathBuf),
}
