//! The physics enforcing network (PEN) of GenSim: it corrects an aligned (ARAP or LBS) garment
//! so that it obeys physics, for any garment on any body.
//!
//! Pipeline of one forward pass ([`PenModel::forward`]):
//! 1. [`SampleFeatures::new`] (plain Rust, outside autodiff): closest body points, node and edge
//!    features, farthest-point sampling and grouping for the two PointNet++ encoders, with the
//!    body culled to the garment's neighbourhood.
//! 2. [`PenBatch::new`] stacks samples into one disjoint graph on a device.
//! 3. Encoders → L message-passing steps → decoder → [`Displacement`], which never points into
//!    the body; output = aligned + w · d.
//!
//! [`save_model`] / [`load_model`] write and read a model file (burnpack or safetensors) that
//! carries its own config.

mod atomic_file;
mod coarse_graph;
mod displacement;
mod error;
mod message_passing;
mod mlp;
mod model_file;
mod pen_batch;
mod pen_config;
mod pen_model;
mod point_net;
mod point_sampling;
mod sample_features;
mod spring_head;

pub use atomic_file::{replace_durably, temp_path};
pub use coarse_graph::{COARSE_EDGE_FEATURES, CoarseGraph};
pub use displacement::{Displacement, DisplacementForm, displacement, linear_displacement, world_displacement};
pub use error::PenError;
pub use message_passing::MessagePassing;
pub use mlp::Mlp;
pub use model_file::{CONFIG_KEY, ModelFormat, load_model, load_model_static, save_model};
pub use pen_batch::{CoarseTensors, GroupTensors, PenBatch};
pub use pen_config::PenConfig;
pub use pen_model::{PenModel, PenOutput};
pub use point_net::PointNetEncoder;
pub use point_sampling::{farthest_point_sampling, interpolation_weights, k_nearest};
pub use sample_features::{
    EDGE_FEATURES, EDGE_REST_LENGTH_COLUMN, FABRIC_NAMES, GROUP_FEATURES, NODE_FEATURES, NODE_PIN_COLUMN, PenSample,
    PointGroups, SampleFeatures, body_tangents,
};
pub use spring_head::{SpringHead, SpringInputs};
