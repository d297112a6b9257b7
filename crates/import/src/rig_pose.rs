use gensim_mesh::{Vec3, rotation_between};
use gensim_scene::{Joint, Pose};
use nalgebra::UnitQuaternion;

use crate::{AnnyBody, Bvh, ImportError};

/// The `cmu_mb` bone that plays each mannequin joint (same bone: from the joint to the next one
/// down the chain). Unlisted Anny bones (hip sockets, clavicles, lower back, neck base, hands'
/// fingers, toes) keep their rest orientation relative to their parent.
pub fn anny_bone_of(joint: Joint) -> &'static str {
    use Joint::*;
    match joint {
        Pelvis => "Hips",
        Spine => "Spine",
        Chest => "Spine1",
        Neck => "Neck",
        Head => "Head",
        LShoulder => "LeftArm",
        LElbow => "LeftForeArm",
        LWrist => "LeftHand",
        RShoulder => "RightArm",
        RElbow => "RightForeArm",
        RWrist => "RightHand",
        LHip => "LeftUpLeg",
        LKnee => "LeftLeg",
        LAnkle => "LeftFoot",
        RHip => "RightUpLeg",
        RKnee => "RightLeg",
        RAnkle => "RightFoot",
    }
}

/// A pose of the scene kit (mannequin joint rotations, relative to the rest pose in world-aligned
/// frames, the mannequin's convention) on an Anny body: each joint's rotation goes to its
/// [`anny_bone_of`] bone. Returns global rotations per bone and the root translation.
pub fn pose_on_anny(body: &AnnyBody, pose: &Pose) -> Result<(Vec<UnitQuaternion<f64>>, Vec3), ImportError> {
    let rot = pose.rotations()?;
    let mut local = vec![UnitQuaternion::identity(); body.n_bones()];
    for j in Joint::ALL {
        let b = body
            .index_of(anny_bone_of(j))
            .ok_or_else(|| ImportError::Invalid(format!("the Anny rig has no bone {}", anny_bone_of(j))))?;
        local[b] = rot[j.index()];
    }
    let t = Vec3::from(pose.root_translation_m);
    if !t.iter().all(|x| x.is_finite()) {
        return Err(ImportError::Invalid("root translation is not finite".into()));
    }
    Ok((body.globals_from_locals(&local), t))
}

fn leg_length(lengths: impl Iterator<Item = f64>) -> f64 {
    lengths.sum()
}

/// Retargets frame `frame` of a BVH clip with CMU joint names (the `cmu_mb` rig's names) onto an
/// Anny body. Bone directions are matched, not local angles, because the rest poses differ
/// (CMU: T-pose-like offsets; Anny: A-pose): for a bone b present in both,
/// G_anny(b) = G_bvh(b) · R(d_anny(b) → d_bvh(b)), where d are the rest bone directions, so the
/// posed Anny bone points where the posed BVH bone points. Bones the clip lacks keep their rest
/// orientation relative to their parent. Root: the clip's horizontal travel is removed (the body
/// stays where the garment was fitted); its height above the clip's floor (lowest joint over the
/// clip) is scaled by the ratio of leg lengths and kept.
pub fn retarget_bvh(body: &AnnyBody, bvh: &Bvh, frame: usize) -> Result<(Vec<UnitQuaternion<f64>>, Vec3), ImportError> {
    let (g_bvh, p_bvh) = bvh.global_pose(frame)?;
    let matched: Vec<Option<usize>> = body.bone_names.iter().map(|n| bvh.index_of(n)).collect();
    if matched.iter().filter(|m| m.is_some()).count() < 10 {
        return Err(ImportError::Invalid(
            "the BVH clip's joint names do not match the Anny cmu_mb rig (CMU names like Hips, LeftUpLeg, LeftArm are expected)".into(),
        ));
    }
    let mut g = vec![UnitQuaternion::identity(); body.n_bones()];
    for b in 0..body.n_bones() {
        let parent = body.parents[b].map_or(UnitQuaternion::identity(), |p| g[p]);
        g[b] = match matched[b] {
            Some(j) => {
                let d_anny = (body.tails[b] - body.heads[b]).try_normalize(1e-9);
                match (d_anny, bvh.rest_direction(j)) {
                    (Some(da), Some(db)) => {
                        g_bvh[j] * UnitQuaternion::from_rotation_matrix(&rotation_between(&da, &db))
                    }
                    _ => g_bvh[j],
                }
            }
            None => parent,
        };
    }
    // Root height: scale the clip by leg length (hip socket → knee → ankle).
    let bone_len = |b: &str| body.index_of(b).map_or(0.0, |i| (body.tails[i] - body.heads[i]).norm());
    let anny_leg = leg_length(["LeftUpLeg", "LeftLeg"].into_iter().map(bone_len));
    let off = |n: &str| bvh.index_of(n).map_or(0.0, |i| bvh.joints[i].offset.norm());
    let bvh_leg = leg_length(["LeftLeg", "LeftFoot"].into_iter().map(off));
    if !(anny_leg > 1e-6 && bvh_leg > 1e-9) {
        return Err(ImportError::Invalid("cannot measure leg lengths of the clip or the body".into()));
    }
    let scale = anny_leg / bvh_leg;
    let floor = bvh_floor(bvh);
    let root_b = body.parents.iter().position(Option::is_none).unwrap_or(0);
    let root_j = matched[root_b].unwrap_or(0);
    let height = (p_bvh[root_j].y - floor) * scale;
    let rest_height = body.heads[root_b].y;
    Ok((g, Vec3::new(0.0, height - rest_height, 0.0)))
}

/// The clip's floor: the lowest joint or end site over every 10th frame.
fn bvh_floor(bvh: &Bvh) -> f64 {
    let mut lo = f64::INFINITY;
    for f in (0..bvh.n_frames()).step_by(10) {
        if let Ok((g, p)) = bvh.global_pose(f) {
            for (i, j) in bvh.joints.iter().enumerate() {
                lo = lo.min(p[i].y);
                if let Some(e) = j.end_site {
                    lo = lo.min((p[i] + g[i] * e).y);
                }
            }
        }
    }
    if lo.is_finite() { lo } else { 0.0 }
}
