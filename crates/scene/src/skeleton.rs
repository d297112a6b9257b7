use gensim_mesh::Vec3;
use serde::{Deserialize, Serialize};

use crate::BodyShape;

/// Number of joints of the mannequin skeleton.
pub const N_JOINTS: usize = 17;

/// The mannequin's joints. Each joint owns one bone, from the joint to its tip
/// ([`Skeleton::tips`]): the next joint down the chain, or an end site (head top, hand, toe).
/// `L*` is the body's left, on +x; the body faces +z; y is up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Joint {
    Pelvis,
    Spine,
    Chest,
    Neck,
    Head,
    LShoulder,
    LElbow,
    LWrist,
    RShoulder,
    RElbow,
    RWrist,
    LHip,
    LKnee,
    LAnkle,
    RHip,
    RKnee,
    RAnkle,
}

impl Joint {
    pub const ALL: [Joint; N_JOINTS] = [
        Joint::Pelvis,
        Joint::Spine,
        Joint::Chest,
        Joint::Neck,
        Joint::Head,
        Joint::LShoulder,
        Joint::LElbow,
        Joint::LWrist,
        Joint::RShoulder,
        Joint::RElbow,
        Joint::RWrist,
        Joint::LHip,
        Joint::LKnee,
        Joint::LAnkle,
        Joint::RHip,
        Joint::RKnee,
        Joint::RAnkle,
    ];

    pub fn index(self) -> usize {
        self as usize
    }

    /// Parent joint; `None` for the root (pelvis).
    pub fn parent(self) -> Option<Joint> {
        use Joint::*;
        Some(match self {
            Pelvis => return None,
            Spine | LHip | RHip => Pelvis,
            Chest => Spine,
            Neck | LShoulder | RShoulder => Chest,
            Head => Neck,
            LElbow => LShoulder,
            LWrist => LElbow,
            RElbow => RShoulder,
            RWrist => RElbow,
            LKnee => LHip,
            LAnkle => LKnee,
            RKnee => RHip,
            RAnkle => RKnee,
        })
    }

    /// snake_case name, as in pose files.
    pub fn name(self) -> &'static str {
        use Joint::*;
        match self {
            Pelvis => "pelvis",
            Spine => "spine",
            Chest => "chest",
            Neck => "neck",
            Head => "head",
            LShoulder => "l_shoulder",
            LElbow => "l_elbow",
            LWrist => "l_wrist",
            RShoulder => "r_shoulder",
            RElbow => "r_elbow",
            RWrist => "r_wrist",
            LHip => "l_hip",
            LKnee => "l_knee",
            LAnkle => "l_ankle",
            RHip => "r_hip",
            RKnee => "r_knee",
            RAnkle => "r_ankle",
        }
    }

    /// The mirror joint (left ↔ right); central joints map to themselves.
    pub fn mirror(self) -> Joint {
        use Joint::*;
        match self {
            LShoulder => RShoulder,
            LElbow => RElbow,
            LWrist => RWrist,
            RShoulder => LShoulder,
            RElbow => LElbow,
            RWrist => LWrist,
            LHip => RHip,
            LKnee => RKnee,
            LAnkle => RAnkle,
            RHip => LHip,
            RKnee => LKnee,
            RAnkle => LAnkle,
            j => j,
        }
    }
}

/// Rest (A-pose) joint positions and bone tips of a body shape, in metres.
#[derive(Debug, Clone, PartialEq)]
pub struct Skeleton {
    pub joints: [Vec3; N_JOINTS],
    /// End of each joint's bone.
    pub tips: [Vec3; N_JOINTS],
}

/// Angle of the rest arms below the horizontal (the A-pose), degrees.
pub const A_POSE_ARM_DEG: f64 = 45.0;

impl Skeleton {
    /// Rest skeleton of a shape. Proportions follow common anthropometric ratios of stature
    /// (hip joint ≈ 0.53 H, shoulder ≈ 0.82 H, knee ≈ 0.29 H).
    pub fn rest(shape: &BodyShape) -> Self {
        use Joint::*;
        let s = shape.height_m / 1.75;
        let leg = s * shape.leg_length_scale;
        let arm = s * shape.arm_length_scale;
        let f = shape.femininity;
        let mut j = [Vec3::zeros(); N_JOINTS];
        let mut t = [Vec3::zeros(); N_JOINTS];
        let ankle_y = 0.08 * s;
        let knee_y = ankle_y + 0.42 * leg;
        let hip_y = knee_y + 0.44 * leg;
        let hip_x = (0.082 + 0.012 * f) * s;
        for (side, hip, knee, ankle) in [(1.0, LHip, LKnee, LAnkle), (-1.0, RHip, RKnee, RAnkle)] {
            j[hip.index()] = Vec3::new(side * hip_x, hip_y, 0.0);
            j[knee.index()] = Vec3::new(side * (hip_x + 0.008 * s), knee_y, 0.005 * s);
            j[ankle.index()] = Vec3::new(side * (hip_x + 0.014 * s), ankle_y, -0.01 * s);
            t[ankle.index()] = Vec3::new(side * (hip_x + 0.02 * s), 0.02 * s, 0.15 * s);
        }
        j[Pelvis.index()] = Vec3::new(0.0, hip_y + 0.04 * s, 0.0);
        j[Spine.index()] = Vec3::new(0.0, hip_y + 0.16 * s, -0.01 * s);
        j[Chest.index()] = Vec3::new(0.0, hip_y + 0.36 * s, 0.0);
        j[Neck.index()] = Vec3::new(0.0, hip_y + 0.55 * s, -0.012 * s);
        j[Head.index()] = Vec3::new(0.0, hip_y + 0.63 * s, 0.0);
        t[Head.index()] = Vec3::new(0.0, hip_y + 0.63 * s + 0.18 * s, 0.01 * s);
        let shoulder_x = (0.19 - 0.022 * f) * s;
        let shoulder_y = hip_y + 0.485 * s;
        let a = A_POSE_ARM_DEG.to_radians();
        for (side, sh, el, wr) in [(1.0, LShoulder, LElbow, LWrist), (-1.0, RShoulder, RElbow, RWrist)] {
            let d = Vec3::new(side * a.cos(), -a.sin(), 0.0);
            let p = Vec3::new(side * shoulder_x, shoulder_y, -0.01 * s);
            j[sh.index()] = p;
            j[el.index()] = p + d * (0.29 * arm);
            j[wr.index()] = p + d * (0.54 * arm);
            t[wr.index()] = p + d * (0.72 * arm);
        }
        // Bones that end at their main child joint.
        for (joint, child) in [
            (Pelvis, Spine),
            (Spine, Chest),
            (Chest, Neck),
            (Neck, Head),
            (LShoulder, LElbow),
            (LElbow, LWrist),
            (RShoulder, RElbow),
            (RElbow, RWrist),
            (LHip, LKnee),
            (LKnee, LAnkle),
            (RHip, RKnee),
            (RKnee, RAnkle),
        ] {
            t[joint.index()] = j[child.index()];
        }
        Self { joints: j, tips: t }
    }

    pub fn joint(&self, j: Joint) -> Vec3 {
        self.joints[j.index()]
    }

    pub fn tip(&self, j: Joint) -> Vec3 {
        self.tips[j.index()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parents_come_first_and_mirrors_are_symmetric() {
        for j in Joint::ALL {
            if let Some(p) = j.parent() {
                assert!(p.index() < j.index(), "{j:?}");
            }
            assert_eq!(j.mirror().mirror(), j);
            assert_eq!(Joint::ALL[j.index()], j);
        }
        let s = Skeleton::rest(&BodyShape::default());
        for j in Joint::ALL {
            let (a, b) = (s.joint(j), s.joint(j.mirror()));
            assert!((a.x + b.x).abs() < 1e-12 && (a.y - b.y).abs() < 1e-12);
        }
    }
}
