//! Seeded draws of scenes from the scene kit, shared by training (its two splits) and
//! evaluation (held-out scenes): a [`SceneDraw`] says what to draw from, a [`SampleSpec`] is
//! one drawn scene as text (a body description in the grammar of
//! `gensim_scene::body_description`), and [`SampleSpec::scene`] builds it; a
//! [`SceneRequest`] is a scene asked for by name (`gensim scene`).
//!
//! Architecture invariant: no burn; the same seed and draw give the same scenes.

mod error;
mod garment_store;
mod motion_bodies;
mod sample_spec;
mod scene_draw;
mod scene_request;

pub use error::DrawError;
pub use garment_store::{GarmentStore, SpecGeometry};
pub use motion_bodies::{FrameRange, MotionBodies};
pub use sample_spec::{BodySource, SampleSpec};
pub use scene_draw::{SceneDraw, Split};
pub use scene_request::SceneRequest;
