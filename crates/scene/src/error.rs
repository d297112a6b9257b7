use std::path::PathBuf;

/// Errors of the scene kit.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error(transparent)]
    Mesh(#[from] gensim_mesh::MeshError),
    #[error("cannot access {path}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("bad TOML in {path}: {message}")]
    Toml { path: PathBuf, message: String },
    #[error("unknown {what} '{name}' (known: {known})")]
    Unknown { what: &'static str, name: String, known: String },
    #[error("invalid parameter: {0}")]
    Invalid(String),
    #[error(
        "body meshes do not correspond: template has {template} vertices / {template_faces} faces, target has {target} / {target_faces}"
    )]
    TopologyMismatch { template: usize, target: usize, template_faces: usize, target_faces: usize },
    /// A mesh of the scene lies beyond the scale of a body; `file` names it (a scene folder's
    /// file name unless the caller knows the user's path).
    #[error("{file}: {reason}")]
    OutOfRange { mesh: crate::SceneMesh, file: PathBuf, reason: String },
    #[error("surface extraction failed: {0}")]
    Extraction(String),
}
