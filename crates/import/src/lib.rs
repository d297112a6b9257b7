//! Importers of third-party assets, fetched by `scripts/fetch-assets.sh` and never committed:
//! the Anny body (MakeHuman's hm08 base mesh, `cmu_mb` rig, skinning weights and macro shape
//! targets, CC0) read straight from the `anny` wheel ([`AnnyModel`]), posed by linear blend
//! skinning ([`AnnyBody`]); CMU motion-capture BVH clips ([`Bvh`]) retargeted onto it
//! ([`retarget_bvh`]); garments carried from the mannequin onto it ([`transfer_garment`]); and
//! Anny scenes ([`anny_scene`]).
//!
//! Architecture invariant: no burn, no Python; geometry in f64, metres, y up.

mod anny_body;
mod anny_model;
mod anny_rig;
mod anny_scene;
mod assets;
mod bvh;
mod error;
mod garment_transfer;
mod makehuman_target;
mod phenotype;
mod rig_pose;
mod wheel_archive;

pub use anny_body::AnnyBody;
pub use anny_model::{ANNY_RIG, AnnyModel};
pub use anny_rig::{AnnyRig, JointAnchor, RigBone};
pub use anny_scene::{AnnyMotion, anny_garment, anny_scene, generate_anny_scene, shared_anny};
pub use assets::{ANNY_WHEEL, anny_wheel_path, assets_dir, cmu_bvh_dir};
pub use bvh::{Bvh, BvhJoint, Channel};
pub use error::ImportError;
pub use garment_transfer::transfer_garment;
pub use makehuman_target::MakeHumanTarget;
pub use phenotype::Phenotype;
pub use rig_pose::{
    anny_bone_of, clip_floor, pose_on_anny, require_cmu_joints, retarget_bvh, retarget_bvh_above,
    retarget_bvh_on_mannequin,
};
pub use wheel_archive::WheelArchive;
