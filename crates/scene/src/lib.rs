//! The scene kit: everything a drape needs that SMPL and CLOTH3D would otherwise provide, made
//! by this project. A procedural posable mannequin ([`Mannequin`]), a pose library
//! ([`Pose`]), garment templates ([`GarmentTemplate`]), fabrics ([`Fabric`]) and the scene
//! folder format ([`Scene`]).
//!
//! Architecture invariant: no burn, no tensors; geometry in f64.

mod body_description;
mod body_field;
mod body_frames;
mod body_repair;
mod body_shape;
mod error;
mod mannequin;
mod marching_tetrahedra;
mod pose;
pub mod sdf;
mod skeleton;
mod skinning;
mod surface_relax;

pub use body_description::{PoseDescription, ShapeDescription, parse_pose, parse_shape};
pub use body_field::{BodyField, BodyPart, Chain, PartKind, girth_factors};
pub use body_frames::BodyFrames;
pub use body_repair::{BodyRepair, BodyRepairReport, WELD_TOLERANCE_M};
pub use body_shape::BodyShape;
pub use error::SceneError;
pub use mannequin::Mannequin;
pub use marching_tetrahedra::{RawMesh, marching_tetrahedra};
pub use pose::{POSE_NAMES, Pose, joint_limits};
pub use skeleton::{A_POSE_ARM_DEG, Joint, N_JOINTS, Skeleton};
pub use skinning::{Affine, SkinWeights};
pub use surface_relax::{clip_mesh, gradient, project, relax};
mod garment;
mod garment_type;
mod pins;
pub use garment::{GarmentTemplate, MIN_CLEARANCE_M, VERTEX_RANGE, build_garment, push_outside, push_outside_of};
pub use garment_type::{GarmentType, PinRegion};
pub use pins::{PIN_BAND_M, find_pins};
mod fabric;
mod scene;
mod scene_generator;
pub use fabric::{Fabric, FabricLibrary};
pub use scene::{
    BODY_SKIN, BODY_TARGET, BODY_TEMPLATE, BodySkin, GARMENT_TEMPLATE, SCENE_TOML, Scene, SceneConfig, SceneMesh,
};
pub use scene_generator::{SceneSpec, generate_scene, mannequin_scene};
