//! The one boundary between the f64 geometry crates and f32 burn tensors, and the device a
//! tensor lives on (`--device cpu|ndarray|gpu`).
//!
//! Architecture invariant: geometry crates never see a tensor; everything that crosses into or
//! out of burn goes through these functions.

mod device;
mod error;
mod tensor_data;

pub use device::{cpu_device, ndarray_device, pick_device};
pub use error::TensorError;
pub use tensor_data::{floats, ints, points, positions, to_vec};
