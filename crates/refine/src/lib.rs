//! Test-time refinement: minimises the garment's physics energy (`gensim-physics`) over its
//! positions, by L-BFGS preconditioned with an approximate Hessian factored once, or by Adam,
//! keeping vertices in front of the body; then [`push_out`] moves what is left inside it out.
//!
//! Architecture invariant: no burn; the energy and its gradient come from `gensim-physics`.

mod error;
mod lbfgs;
mod preconditioner;
mod push_out;
mod refine;

pub use error::RefineError;
pub use preconditioner::Preconditioner;
pub use push_out::{PUSH_OUT_MAX_M, PushOutReport, push_out};
pub use refine::{
    DEFAULT_ITERATIONS, GarmentRefiner, RefineConfig, RefineMethod, refine, refine_garment, refinement_weights,
};
