//! Every parser a user's file reaches, as a function over raw bytes that must never panic or
//! hang: it either accepts the input or refuses it with a message ([`Outcome`]). The AFL++
//! binaries in `fuzz/afl` call these; `tests/replay.rs` runs the seed corpus and every crash
//! ever found (`fuzz/regressions/<target>/`) through them on each test run.
//!
//! Where a user's file is read from disk, the target writes the bytes to a scratch file and
//! calls the same loader the CLI calls, so that the read (UTF-8 check included) is fuzzed too.

mod anny_wheel;
mod config_files;
mod mesh_file;
mod model_file;
mod motion_file;
mod pins_file;
mod scene_folder;
mod scratch_file;
mod seed_corpus;

pub use anny_wheel::anny_wheel;
pub use config_files::{arap_config, eval_config, fabrics, train_config};
pub use mesh_file::obj;
pub use model_file::model_file;
pub use motion_file::bvh;
pub use pins_file::pins;
pub use scene_folder::{SCENE_PARTS, scene_folder, split_scene};
pub use scratch_file::scratch_file;
pub use seed_corpus::write_seed_corpus;

/// What a parser made of an input.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    Accepted,
    /// Refused, with the message a user would see.
    Refused(String),
}

impl<E: std::fmt::Display> From<Result<(), E>> for Outcome {
    fn from(r: Result<(), E>) -> Self {
        match r {
            Ok(()) => Self::Accepted,
            Err(e) => Self::Refused(e.to_string()),
        }
    }
}

/// A fuzz target: a name (also its corpus folder's) and its function.
pub type Target = (&'static str, fn(&[u8]) -> Outcome);

/// All targets.
pub const TARGETS: &[Target] = &[
    ("obj", obj),
    ("bvh", bvh),
    ("train_config", train_config),
    ("eval_config", eval_config),
    ("arap_config", arap_config),
    ("fabrics", fabrics),
    ("pins", pins),
    ("scene_folder", scene_folder),
    ("model_file", model_file),
    ("anny_wheel", anny_wheel),
];

/// The target of that name.
pub fn target(name: &str) -> Option<fn(&[u8]) -> Outcome> {
    TARGETS.iter().find(|(n, _)| *n == name).map(|(_, f)| *f)
}
