//! Draped sequences as animation files a 3D tool opens: a glTF 2.0 binary (`.glb`) holding each
//! mesh once, its frames as morph targets, and one animation that plays them at the clip's
//! frame rate ([`MorphAnimation`]).
//!
//! Architecture invariant: no burn; positions are written as f32 (glTF's only float type).

mod glb;
mod morph_animation;

pub use glb::{GLB_MAGIC, glb_chunks};
pub use morph_animation::{AnimatedMesh, AnimationError, MorphAnimation};
