use std::collections::BTreeMap;

use gensim_mesh::Vec3;
use nalgebra::{Rotation3, UnitQuaternion};
use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::{Joint, N_JOINTS, SceneError};

/// A body pose: one rotation per joint relative to the rest A-pose, as Euler angles in degrees
/// about the world axes of the rest pose, applied x, then y, then z (`R = Rz·Ry·Rx`), plus a root
/// translation. Conventions (body faces +z, left on +x):
/// x: flexion (negative swings a hanging limb forward, positive bends a knee or leans the spine
/// forward); y: twist about the vertical; z: abduction (positive lifts the left arm or leg
/// outwards, negative the right).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pose {
    #[serde(default)]
    pub rotations_deg: BTreeMap<String, [f64; 3]>,
    #[serde(default)]
    pub root_translation_m: [f64; 3],
}

/// Joint limits in degrees: [[x_min, x_max], [y_min, y_max], [z_min, z_max]].
pub fn joint_limits(j: Joint) -> [[f64; 2]; 3] {
    use Joint::*;
    let left = match j {
        Pelvis => [[-30.0, 30.0], [-45.0, 45.0], [-20.0, 20.0]],
        Spine => [[-30.0, 45.0], [-30.0, 30.0], [-25.0, 25.0]],
        Chest => [[-20.0, 30.0], [-30.0, 30.0], [-20.0, 20.0]],
        Neck => [[-40.0, 50.0], [-60.0, 60.0], [-30.0, 30.0]],
        Head => [[-30.0, 30.0], [-40.0, 40.0], [-20.0, 20.0]],
        LShoulder | RShoulder => [[-110.0, 50.0], [-60.0, 60.0], [-50.0, 135.0]],
        LElbow | RElbow => [[-145.0, 0.0], [-60.0, 60.0], [0.0, 0.0]],
        LWrist | RWrist => [[-60.0, 60.0], [-30.0, 30.0], [-30.0, 30.0]],
        LHip | RHip => [[-150.0, 30.0], [-40.0, 40.0], [-30.0, 60.0]],
        LKnee | RKnee => [[0.0, 150.0], [0.0, 0.0], [0.0, 0.0]],
        LAnkle | RAnkle => [[-45.0, 30.0], [-20.0, 20.0], [-20.0, 20.0]],
    };
    // Right side: y and z mirror.
    if matches!(j, RShoulder | RElbow | RWrist | RHip | RKnee | RAnkle) {
        [left[0], [-left[1][1], -left[1][0]], [-left[2][1], -left[2][0]]]
    } else {
        left
    }
}

/// Names of the poses in [`Pose::library`].
pub const POSE_NAMES: [&str; 8] =
    ["a-pose", "t-pose", "walk", "sit", "leg-raised", "arms-raised", "torso-twist", "crouch"];

impl Pose {
    /// The rest A-pose (no rotation).
    pub fn rest() -> Self {
        Self { rotations_deg: BTreeMap::new(), root_translation_m: [0.0; 3] }
    }

    /// The rest pose with the listed joints set (Euler degrees).
    pub fn from_list(list: &[(Joint, [f64; 3])]) -> Self {
        let mut p = Self::rest();
        for (j, r) in list {
            p.rotations_deg.insert(j.name().to_string(), *r);
        }
        p
    }

    /// A pose of the library by name (see [`POSE_NAMES`]).
    pub fn library(name: &str) -> Result<Self, SceneError> {
        use Joint::*;
        Ok(match name {
            "a-pose" => Self::rest(),
            "t-pose" => Self::from_list(&[(LShoulder, [0.0, 0.0, 45.0]), (RShoulder, [0.0, 0.0, -45.0])]),
            "walk" => Self::from_list(&[
                (Pelvis, [0.0, 6.0, 0.0]),
                (LHip, [-28.0, 0.0, 0.0]),
                (LKnee, [12.0, 0.0, 0.0]),
                (RHip, [18.0, 0.0, 0.0]),
                (RKnee, [35.0, 0.0, 0.0]),
                (RAnkle, [-10.0, 0.0, 0.0]),
                (LShoulder, [20.0, 0.0, -10.0]),
                (RShoulder, [-20.0, 0.0, 10.0]),
                (LElbow, [-15.0, 0.0, 0.0]),
                (RElbow, [-30.0, 0.0, 0.0]),
            ]),
            "sit" => Self::from_list(&[
                (LHip, [-90.0, 0.0, 5.0]),
                (RHip, [-90.0, 0.0, -5.0]),
                (LKnee, [90.0, 0.0, 0.0]),
                (RKnee, [90.0, 0.0, 0.0]),
                (LElbow, [-40.0, 0.0, 0.0]),
                (RElbow, [-40.0, 0.0, 0.0]),
            ]),
            "leg-raised" => {
                Self::from_list(&[(LHip, [-70.0, 0.0, 0.0]), (LKnee, [60.0, 0.0, 0.0]), (Spine, [-5.0, 0.0, 0.0])])
            }
            "arms-raised" => Self::from_list(&[(LShoulder, [0.0, 0.0, 120.0]), (RShoulder, [0.0, 0.0, -120.0])]),
            "torso-twist" => {
                Self::from_list(&[(Spine, [0.0, 18.0, 0.0]), (Chest, [0.0, 18.0, 0.0]), (Neck, [0.0, -10.0, 0.0])])
            }
            "crouch" => Self::from_list(&[
                (Spine, [25.0, 0.0, 0.0]),
                (LHip, [-100.0, 0.0, 10.0]),
                (RHip, [-100.0, 0.0, -10.0]),
                (LKnee, [120.0, 0.0, 0.0]),
                (RKnee, [120.0, 0.0, 0.0]),
                (LAnkle, [-25.0, 0.0, 0.0]),
                (RAnkle, [-25.0, 0.0, 0.0]),
                (LShoulder, [-40.0, 0.0, 0.0]),
                (RShoulder, [-40.0, 0.0, 0.0]),
            ]),
            other => {
                return Err(SceneError::Unknown { what: "pose", name: other.into(), known: POSE_NAMES.join(", ") });
            }
        })
    }

    /// A random pose: each angle drawn from a normal distribution around the rest pose with a
    /// standard deviation of a quarter of its range, clamped to the joint limits. Seeded.
    pub fn random(seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut p = Self::rest();
        for j in Joint::ALL {
            let lim = joint_limits(j);
            let r: [f64; 3] = std::array::from_fn(|a| {
                let [lo, hi] = lim[a];
                // Box–Muller normal sample.
                let (u1, u2): (f64, f64) = (rng.random_range(1e-12..1.0), rng.random_range(0.0..1.0));
                let z = (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
                let centre = 0.0f64.clamp(lo, hi);
                (centre + z * 0.25 * (hi - lo)).clamp(lo, hi)
            });
            p.rotations_deg.insert(j.name().to_string(), r);
        }
        p
    }

    /// Per-joint local rotations (index = joint), checked: unknown joint names and non-finite
    /// angles are errors. Angles beyond the limits are accepted (a user may want them) but
    /// reported by [`Pose::violations`].
    pub fn rotations(&self) -> Result<[UnitQuaternion<f64>; N_JOINTS], SceneError> {
        let mut out = [UnitQuaternion::identity(); N_JOINTS];
        for (name, r) in &self.rotations_deg {
            let j = Joint::ALL.iter().find(|j| j.name() == name).ok_or_else(|| SceneError::Unknown {
                what: "joint",
                name: name.clone(),
                known: Joint::ALL.map(|j| j.name()).join(", "),
            })?;
            if !r.iter().all(|a| a.is_finite()) {
                return Err(SceneError::Invalid(format!("joint {name} has a non-finite angle")));
            }
            let [x, y, z] = r.map(f64::to_radians);
            let rot = Rotation3::from_axis_angle(&Vec3::z_axis(), z)
                * Rotation3::from_axis_angle(&Vec3::y_axis(), y)
                * Rotation3::from_axis_angle(&Vec3::x_axis(), x);
            out[j.index()] = UnitQuaternion::from_rotation_matrix(&rot);
        }
        Ok(out)
    }

    /// Joints whose angles are outside their limits, with the offending axis.
    pub fn violations(&self) -> Vec<(String, usize)> {
        let mut v = Vec::new();
        for j in Joint::ALL {
            if let Some(r) = self.rotations_deg.get(j.name()) {
                let lim = joint_limits(j);
                for a in 0..3 {
                    if r[a] < lim[a][0] - 1e-9 || r[a] > lim[a][1] + 1e-9 {
                        v.push((j.name().to_string(), a));
                    }
                }
            }
        }
        v
    }

    /// `self` blended towards `other` by `t` ∈ [0, 1] (angles interpolated linearly).
    pub fn lerp(&self, other: &Pose, t: f64) -> Pose {
        let mut p = Pose::rest();
        for j in Joint::ALL {
            let a = self.rotations_deg.get(j.name()).copied().unwrap_or([0.0; 3]);
            let b = other.rotations_deg.get(j.name()).copied().unwrap_or([0.0; 3]);
            if a != [0.0; 3] || b != [0.0; 3] {
                p.rotations_deg.insert(j.name().into(), std::array::from_fn(|k| a[k] + (b[k] - a[k]) * t));
            }
        }
        p.root_translation_m = std::array::from_fn(|k| {
            self.root_translation_m[k] + (other.root_translation_m[k] - self.root_translation_m[k]) * t
        });
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn library_poses_are_within_limits_and_random_is_seeded() {
        for name in POSE_NAMES {
            let p = Pose::library(name).expect("known");
            assert!(p.violations().is_empty(), "{name}: {:?}", p.violations());
            p.rotations().expect("valid");
        }
        assert!(Pose::library("moonwalk").is_err());
        assert_eq!(Pose::random(3), Pose::random(3));
        assert_ne!(Pose::random(3), Pose::random(4));
        assert!(Pose::random(5).violations().is_empty());
    }

    #[test]
    fn bad_joint_names_and_nan_angles_are_errors() {
        let mut p = Pose::rest();
        p.rotations_deg.insert("tail".into(), [0.0; 3]);
        assert!(p.rotations().is_err());
        let mut p = Pose::rest();
        p.rotations_deg.insert("l_knee".into(), [f64::NAN, 0.0, 0.0]);
        assert!(p.rotations().is_err());
    }
}
