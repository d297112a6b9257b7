use std::path::PathBuf;

/// Everything that can be wrong with a mesh handed to us by a user.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    #[error("cannot read {path}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("malformed OBJ{}: {reason}", path.as_ref().map(|p| format!(" {}", p.display())).unwrap_or_default())]
    MalformedObj { path: Option<PathBuf>, reason: String },
    /// A mesh read from a file failed validation: which file, and what is wrong.
    #[error("{}: {error}", path.display())]
    InFile { path: PathBuf, error: Box<MeshError> },
    #[error("mesh has no vertices")]
    NoVertices,
    #[error("mesh has no faces")]
    NoFaces,
    #[error("vertex {vertex} has a non-finite coordinate ({x}, {y}, {z})")]
    NonFinite { vertex: usize, x: f64, y: f64, z: f64 },
    #[error("face {face} refers to vertex {index}, but the mesh has only {n_vertices} vertices")]
    IndexOutOfRange { face: usize, index: u32, n_vertices: usize },
    #[error("face {face} is degenerate: it repeats vertex {index}")]
    RepeatedVertexInFace { face: usize, index: u32 },
    #[error("UV data is inconsistent: {0}")]
    BadUvs(String),
    #[error("sparse matrix assembly failed: {0}")]
    Sparse(String),
    #[error("body query needs a non-empty mesh")]
    EmptyBody,
    #[error("point {index} has a non-finite coordinate")]
    NonFiniteQuery { index: usize },
    #[error("face {face} asked for, but the body has {n_faces} faces")]
    NoSuchFace { face: usize, n_faces: usize },
    #[error("{points} query points but {hints} hint faces")]
    HintCount { points: usize, hints: usize },
}
