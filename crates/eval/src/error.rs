use std::path::PathBuf;

/// Why a benchmark, the demo, the stability suite or the evaluation could not run.
#[derive(Debug, thiserror::Error)]
pub enum EvalError {
    #[error("{path}: {message}")]
    Config { path: PathBuf, message: String },
    #[error("I/O on {path}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error(transparent)]
    Mesh(#[from] gensim_mesh::MeshError),
    #[error(transparent)]
    Scene(#[from] gensim_scene::SceneError),
    #[error(transparent)]
    Draw(#[from] gensim_scene_draw::DrawError),
    #[error(transparent)]
    Arap(#[from] gensim_arap::ArapError),
    #[error(transparent)]
    Refine(#[from] gensim_refine::RefineError),
    #[error(transparent)]
    Loss(#[from] gensim_losses::LossError),
    #[error(transparent)]
    Pen(#[from] gensim_pen::PenError),
    #[error(transparent)]
    Drape(#[from] gensim_drape::DrapeError),
    #[error(transparent)]
    Render(#[from] gensim_render::RenderError),
    #[error("{0}")]
    Invalid(String),
}
