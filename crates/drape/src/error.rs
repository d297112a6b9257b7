/// Errors of the drape pipeline: what went wrong, in words a user can act on.
#[derive(Debug, thiserror::Error)]
pub enum DrapeError {
    #[error(transparent)]
    Mesh(#[from] gensim_mesh::MeshError),
    #[error(transparent)]
    Scene(#[from] gensim_scene::SceneError),
    #[error(transparent)]
    Arap(#[from] gensim_arap::ArapError),
    #[error(transparent)]
    Pen(#[from] gensim_pen::PenError),
    #[error(transparent)]
    Refine(#[from] gensim_refine::RefineError),
    #[error(transparent)]
    Tensor(#[from] gensim_tensor::TensorError),
    #[error("unknown stages '{0}' (one of lbs, arap, then optionally +pen, then optionally +refine)")]
    UnknownStages(String),
    #[error("cannot read pins file {path}: {message}")]
    Pins { path: String, message: String },
    /// A frame of a sequence failed (`message` holds the cause and its causes).
    #[error("frame {frame}: {message}")]
    Frame { frame: usize, message: String },
    #[error("{0}")]
    Invalid(String),
}
