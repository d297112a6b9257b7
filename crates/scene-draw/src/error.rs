/// Why a scene could not be drawn or built.
#[derive(Debug, thiserror::Error)]
pub enum DrawError {
    #[error(transparent)]
    Mesh(#[from] gensim_mesh::MeshError),
    #[error(transparent)]
    Scene(#[from] gensim_scene::SceneError),
    #[error(transparent)]
    Import(#[from] gensim_import::ImportError),
    #[error("{0}")]
    Invalid(String),
}
