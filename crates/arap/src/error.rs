/// Why an ARAP or LBS alignment could not run.
#[derive(Debug, thiserror::Error)]
pub enum ArapError {
    #[error(transparent)]
    Mesh(#[from] gensim_mesh::MeshError),
    #[error("no handles: no garment vertex is within {threshold_m} m of the template body and no pins were given")]
    NoHandles { threshold_m: f64 },
    #[error(
        "the garment does not rest on the template body: its nearest vertex is {nearest_m:.3} m from it (more than \
         {limit_m} m); check that both are in metres with Y up and that the garment was fitted on this template body"
    )]
    NotOnBody { limit_m: f64, nearest_m: f64 },
    #[error("handle index {index} is not a garment vertex (garment has {n_vertices})")]
    BadHandle { index: u32, n_vertices: usize },
    #[error("body meshes do not correspond: template has {template} vertices, target has {target}")]
    BodyMismatch { template: usize, target: usize },
    #[error("the ARAP system could not be factored: {0}")]
    Factorisation(String),
    #[error("invalid ARAP configuration: {0}")]
    Config(String),
    #[error("the solve produced non-finite positions at step {step}")]
    NonFinite { step: usize },
}
