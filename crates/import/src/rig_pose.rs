use gensim_mesh::{Vec3, rotation_between};
use gensim_scene::{Joint, N_JOINTS, Pose, Skeleton};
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
    retarget_bvh_above(body, bvh, frame, clip_floor(bvh))
}

/// [`retarget_bvh`] with the clip's floor ([`clip_floor`]) measured once, for many frames.
pub fn retarget_bvh_above(
    body: &AnnyBody,
    bvh: &Bvh,
    frame: usize,
    floor: f64,
) -> Result<(Vec<UnitQuaternion<f64>>, Vec3), ImportError> {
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
            Some(j) => pointed_like(bvh, &g_bvh, j, body.tails[b] - body.heads[b]),
            None => parent,
        };
    }
    // Root height: scale the clip by leg length (hip socket → knee → ankle).
    let bone_len = |b: &str| body.index_of(b).map_or(0.0, |i| (body.tails[i] - body.heads[i]).norm());
    let anny_leg = leg_length(["LeftUpLeg", "LeftLeg"].into_iter().map(bone_len));
    let root_b = body.parents.iter().position(Option::is_none).unwrap_or(0);
    let root_j = matched[root_b].unwrap_or(0);
    let height = root_height(bvh, &p_bvh, root_j, anny_leg, floor)?;
    Ok((g, Vec3::new(0.0, height - body.heads[root_b].y, 0.0)))
}

/// The global rotation that points a bone of rest direction `rest` where BVH joint `j`'s bone
/// points at a frame of global rotations `g_bvh`.
fn pointed_like(bvh: &Bvh, g_bvh: &[UnitQuaternion<f64>], j: usize, rest: Vec3) -> UnitQuaternion<f64> {
    match (rest.try_normalize(1e-9), bvh.rest_direction(j)) {
        (Some(da), Some(db)) => g_bvh[j] * UnitQuaternion::from_rotation_matrix(&rotation_between(&da, &db)),
        _ => g_bvh[j],
    }
}

/// Height of BVH joint `root_j` above the clip's floor, scaled to a body whose leg (hip socket to
/// ankle) is `body_leg_m` long.
fn root_height(bvh: &Bvh, p_bvh: &[Vec3], root_j: usize, body_leg_m: f64, floor: f64) -> Result<f64, ImportError> {
    let off = |n: &str| bvh.index_of(n).map_or(0.0, |i| bvh.joints[i].offset.norm());
    let bvh_leg = leg_length(["LeftLeg", "LeftFoot"].into_iter().map(off));
    if !(body_leg_m > 1e-6 && bvh_leg > 1e-9) {
        return Err(ImportError::Invalid("cannot measure leg lengths of the clip or the body".into()));
    }
    Ok((p_bvh[root_j].y - floor) * body_leg_m / bvh_leg)
}

/// The joints of a CMU clip that the retargets use: the [`anny_bone_of`] bone of every mannequin
/// joint. A clip without one of them is refused by [`require_cmu_joints`].
pub fn require_cmu_joints(bvh: &Bvh) -> Result<(), ImportError> {
    let missing: Vec<&str> =
        Joint::ALL.iter().map(|&j| anny_bone_of(j)).filter(|n| bvh.index_of(n).is_none()).collect();
    if missing.is_empty() {
        Ok(())
    } else {
        Err(ImportError::Invalid(format!(
            "the BVH clip has no joint {} (a CMU clip names its joints Hips, Spine, LeftUpLeg, LeftArm, ...)",
            missing.join(", ")
        )))
    }
}

/// The joint a mannequin bone ends at (the skeleton's tip), where it is a joint.
fn main_child(joint: Joint) -> Option<Joint> {
    use Joint::*;
    Some(match joint {
        Pelvis => Spine,
        Spine => Chest,
        Chest => Neck,
        Neck => Head,
        LShoulder => LElbow,
        LElbow => LWrist,
        RShoulder => RElbow,
        RElbow => RWrist,
        LHip => LKnee,
        LKnee => LAnkle,
        RHip => RKnee,
        RKnee => RAnkle,
        Head | LWrist | RWrist | LAnkle | RAnkle => return None,
    })
}

/// Retargets frame `frame` of a CMU BVH clip onto the mannequin's rest skeleton `rest` as a
/// scene-kit [`Pose`]: as [`retarget_bvh`], each mannequin joint's bone is pointed where its
/// [`anny_bone_of`] BVH bone points, and the root keeps the clip's height above its `floor`
/// scaled by leg length, without horizontal travel. A mannequin bone that ends at a joint is
/// matched with the clip's rest line between the two joints' bones: the clip's own direction
/// of a bone with several children (its hips: both legs and the back) points elsewhere.
pub fn retarget_bvh_on_mannequin(rest: &Skeleton, bvh: &Bvh, frame: usize, floor: f64) -> Result<Pose, ImportError> {
    require_cmu_joints(bvh)?;
    let (g_bvh, p_bvh) = bvh.global_pose(frame)?;
    let mut global = [UnitQuaternion::identity(); N_JOINTS];
    let mut pose = Pose::rest();
    let mut root_j = 0;
    for j in Joint::ALL {
        let b = bvh.index_of(anny_bone_of(j)).unwrap_or(0);
        if j.parent().is_none() {
            root_j = b;
        }
        let towards = main_child(j).and_then(|c| bvh.index_of(anny_bone_of(c)));
        global[j.index()] =
            match towards.and_then(|c| (bvh.rest_position(c) - bvh.rest_position(b)).try_normalize(1e-9)) {
                Some(db) => match (rest.tip(j) - rest.joint(j)).try_normalize(1e-9) {
                    Some(da) => g_bvh[b] * UnitQuaternion::from_rotation_matrix(&rotation_between(&da, &db)),
                    None => g_bvh[b],
                },
                None => pointed_like(bvh, &g_bvh, b, rest.tip(j) - rest.joint(j)),
            };
        let parent = j.parent().map_or(UnitQuaternion::identity(), |p| global[p.index()]);
        let local = (parent.inverse() * global[j.index()]).to_rotation_matrix();
        let (x, y, z) = local.euler_angles();
        pose.rotations_deg.insert(j.name().to_string(), [x.to_degrees(), y.to_degrees(), z.to_degrees()]);
    }
    let leg = (rest.joint(Joint::LKnee) - rest.joint(Joint::LHip)).norm()
        + (rest.joint(Joint::LAnkle) - rest.joint(Joint::LKnee)).norm();
    let height = root_height(bvh, &p_bvh, root_j, leg, floor)?;
    pose.root_translation_m = [0.0, height - rest.joint(Joint::Pelvis).y, 0.0];
    Ok(pose)
}

/// The clip's floor: the lowest joint or end site over every 10th frame.
pub fn clip_floor(bvh: &Bvh) -> f64 {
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
