use std::path::PathBuf;

/// Errors of the importers.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    #[error("cannot read {path}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error(
        "{path} is missing: run `scripts/fetch-assets.sh` to download the Anny wheel and the CMU BVH clips into assets/ (or point GENSIM_ASSETS at the folder that holds them)"
    )]
    AssetsMissing { path: PathBuf },
    #[error("{path} is not a readable zip archive: {message}")]
    Archive { path: PathBuf, message: String },
    #[error("{archive} has no entry {entry}")]
    MissingEntry { archive: PathBuf, entry: String },
    #[error("{file}:{line}: {message}")]
    Parse { file: String, line: usize, message: String },
    #[error("invalid input: {0}")]
    Invalid(String),
    #[error(transparent)]
    Mesh(#[from] gensim_mesh::MeshError),
    #[error(transparent)]
    Scene(#[from] gensim_scene::SceneError),
}

impl ImportError {
    pub(crate) fn parse(file: &str, line: usize, message: impl Into<String>) -> Self {
        Self::Parse { file: file.into(), line, message: message.into() }
    }
}
