use crate::{Outcome, scratch_file};

/// A BVH motion clip, read as `--motion` reads it; an accepted clip's first and last frames
/// are posed (the forward kinematics a retarget runs).
pub fn bvh(data: &[u8]) -> Outcome {
    let path = scratch_file("clip.bvh", data);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) => return Outcome::Refused(e.to_string()),
    };
    let clip = match gensim_import::Bvh::parse(&text, "clip.bvh") {
        Ok(c) => c,
        Err(e) => return Outcome::Refused(e.to_string()),
    };
    let last = clip.n_frames().saturating_sub(1);
    for frame in [0, last] {
        if let Err(e) = clip.global_pose(frame) {
            return Outcome::Refused(e.to_string());
        }
    }
    Outcome::Accepted
}
