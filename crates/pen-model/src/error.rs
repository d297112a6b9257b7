use std::path::PathBuf;

use thiserror::Error;

#[derive(Debug, Error)]
pub enum PenError {
    #[error(transparent)]
    Mesh(#[from] gensim_mesh::MeshError),
    #[error("{what}: expected {expected} rows, got {got}")]
    Shape { what: &'static str, expected: usize, got: usize },
    #[error("a batch needs at least one garment")]
    EmptyBatch,
    #[error("the body has no vertices near the garment and no closest points could be found")]
    NoBody,
    #[error("pin index {index} is out of range for a garment of {n} vertices")]
    PinOutOfRange { index: u32, n: usize },
    #[error("PEN config {path}: {message}")]
    Config { path: PathBuf, message: String },
    #[error("checkpoint {path}: {message}")]
    Checkpoint { path: PathBuf, message: String },
    #[error("checkpoint {path} does not exist")]
    MissingCheckpoint { path: PathBuf },
    #[error("I/O on {path}")]
    Io { path: PathBuf, source: std::io::Error },
}
