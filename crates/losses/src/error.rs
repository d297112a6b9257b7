/// Why a loss graph could not be built.
#[derive(Debug, thiserror::Error)]
pub enum LossError {
    #[error(transparent)]
    Mesh(#[from] gensim_mesh::MeshError),
    #[error("a loss batch needs at least one garment")]
    EmptyBatch,
    #[error("pin {index} is not a vertex of garment {garment} ({n_vertices} vertices)")]
    BadPin { garment: usize, index: u32, n_vertices: usize },
    #[error("{what}: expected {expected} rows, got {got}")]
    Shape { what: &'static str, expected: usize, got: usize },
}
