/// Why refinement could not run or finish.
#[derive(Debug, thiserror::Error)]
pub enum RefineError {
    #[error(transparent)]
    Mesh(#[from] gensim_mesh::MeshError),
    #[error("unknown refinement method {0:?} (adam or lbfgs)")]
    UnknownMethod(String),
    #[error("{0}")]
    Invalid(String),
}
