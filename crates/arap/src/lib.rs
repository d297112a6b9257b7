//! Motion-aware ARAP pre-deformation (GenSim §3.1) and the direct-LBS baseline.
//!
//! `arap_precompute` factors the spokes-and-rims system once per garment; `arap_solve` runs
//! local/global iterations against it; `prepare_arap` / `run_arap` bind handles to the body and
//! walk the body motion in `n_steps` steps.
//!
//! Architecture invariant: no burn, no tensors, no file system.

mod arap_config;
mod arap_precompute;
mod arap_solve;
mod body_contact;
mod error;
mod fast_rotation;
mod handle_binding;
mod handle_release;
mod lbs_baseline;
mod motion_aware_arap;
#[cfg(test)]
mod test_strip;

pub use arap_config::ArapConfig;
pub use arap_precompute::{ARAP_MIN_COT, ArapData, RigidGroup, Role, arap_precompute, arap_precompute_with};
pub use arap_solve::{ArapState, EnergyReport, arap_energy, arap_solve, kabsch};
pub use body_contact::{CONTACT_REACH_M, CONTACT_STEP_REACH_M, STEP_MOTION_M, detect_contacts, push_out_of_body};
pub use error::ArapError;
pub use fast_rotation::{closest_rotation, closest_rotation_svd};
pub use handle_binding::{HandleBinding, bind_to_body, bind_to_body_reusing, face_frame, place_bindings};
pub use handle_release::holding_handles;
pub use lbs_baseline::{lbs_frames, lbs_skinned};
pub use motion_aware_arap::{
    ArapResult, NOT_ON_BODY_M, PreparedArap, align_releasing, carry_prepared, prepare_arap, prepare_arap_with_handles,
    release_handles, run_arap, run_arap_on, run_arap_with, template_query_margin,
};
