use gensim_mesh::Vec3;

use crate::sdf::{Primitive, frame_along, smin};
use crate::{BodyShape, Joint, Skeleton};

/// Which chain of the body a part belongs to: parts are smoothly blended within a chain and
/// with the torso, never across chains (legs and arms stay separate).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Chain {
    Torso,
    NeckHead,
    LArm,
    RArm,
    LLeg,
    RLeg,
}

/// What a part is, for garments that cover some of the body and not the rest.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PartKind {
    Torso,
    Neck,
    Head,
    UpperArm,
    Forearm,
    Hand,
    Thigh,
    Shin,
    Foot,
}

/// One primitive of the mannequin, with the bone that carries it.
#[derive(Debug, Clone, Copy)]
pub struct BodyPart {
    pub primitive: Primitive,
    pub bone: Joint,
    pub chain: Chain,
    pub kind: PartKind,
}

/// Blend radii of the smooth unions, as fractions of the height scale.
const K_TORSO: f64 = 0.06;
const K_LIMB: f64 = 0.02;
const K_ARM_TORSO: f64 = 0.03;
const K_LEG_TORSO: f64 = 0.05;
const K_NECK: f64 = 0.035;

/// The mannequin as an implicit solid: the smooth union of round cones and ellipsoids placed on
/// the rest skeleton of a shape. Negative inside, about a distance near the surface.
#[derive(Debug, Clone)]
pub struct BodyField {
    pub parts: Vec<BodyPart>,
    /// Height scale (height / 1.75 m) used for blend radii.
    pub scale: f64,
}

/// Radial scale factors of a shape: (chest, waist, hip, arm, leg, head), relative to the
/// canonical 1.75 m body.
pub fn girth_factors(shape: &BodyShape) -> [f64; 6] {
    let s = shape.height_m / 1.75;
    let chest = shape.chest_girth_m / 0.95;
    let waist = shape.waist_girth_m / 0.80;
    let hip = shape.hip_girth_m / 0.98;
    [chest, waist, hip, 0.5 * s + 0.5 * chest, 0.5 * s + 0.5 * hip, s]
}

impl BodyField {
    pub fn new(shape: &BodyShape) -> Self {
        use Joint::*;
        let sk = Skeleton::rest(shape);
        let s = shape.height_m / 1.75;
        let f = shape.femininity;
        let [chest_g, waist_g, hip_g, arm_g, leg_g, _] = girth_factors(shape);
        let mut parts = Vec::new();
        let mut add = |primitive, bone, chain, kind| parts.push(BodyPart { primitive, bone, chain, kind });
        let e = Primitive::ellipsoid;
        // Torso: pelvis, abdomen, chest and shoulder girdle.
        let pelvis = sk.joint(Pelvis);
        add(
            e(
                pelvis + Vec3::new(0.0, -0.01 * s, -0.01 * s),
                Vec3::new((0.158 + 0.012 * f) * hip_g, 0.12 * s, 0.118 * hip_g),
            ),
            Pelvis,
            Chain::Torso,
            PartKind::Torso,
        );
        let spine = sk.joint(Spine);
        add(
            e(spine + Vec3::new(0.0, 0.03 * s, 0.012 * s), Vec3::new(0.132 * waist_g, 0.13 * s, 0.1 * waist_g)),
            Spine,
            Chain::Torso,
            PartKind::Torso,
        );
        let chest = sk.joint(Chest);
        add(
            e(chest + Vec3::new(0.0, 0.0, 0.012 * s), Vec3::new(0.152 * chest_g, 0.15 * s, 0.112 * chest_g)),
            Chest,
            Chain::Torso,
            PartKind::Torso,
        );
        let sh_l = sk.joint(LShoulder);
        add(
            e(Vec3::new(0.0, sh_l.y - 0.005 * s, -0.015 * s), Vec3::new(sh_l.x + 0.01 * s, 0.065 * s, 0.085 * chest_g)),
            Chest,
            Chain::Torso,
            PartKind::Torso,
        );
        // Neck and head.
        let neck = sk.joint(Neck);
        let head = sk.joint(Head);
        add(
            Primitive::RoundCone { a: neck - Vec3::new(0.0, 0.04 * s, 0.0), b: head, ra: 0.058 * s, rb: 0.05 * s },
            Neck,
            Chain::NeckHead,
            PartKind::Neck,
        );
        add(
            e(head + Vec3::new(0.0, 0.085 * s, 0.012 * s), Vec3::new(0.074 * s, 0.105 * s, 0.092 * s)),
            Head,
            Chain::NeckHead,
            PartKind::Head,
        );
        // Arms.
        for (chain, sh, el, wr) in [(Chain::LArm, LShoulder, LElbow, LWrist), (Chain::RArm, RShoulder, RElbow, RWrist)]
        {
            let (p_sh, p_el, p_wr, p_tip) = (sk.joint(sh), sk.joint(el), sk.joint(wr), sk.tip(wr));
            add(
                Primitive::RoundCone { a: p_sh, b: p_sh + (p_el - p_sh) * 0.15, ra: 0.052 * arm_g, rb: 0.047 * arm_g },
                sh,
                chain,
                PartKind::UpperArm,
            );
            add(
                Primitive::RoundCone { a: p_sh, b: p_el, ra: 0.046 * arm_g, rb: 0.037 * arm_g },
                sh,
                chain,
                PartKind::UpperArm,
            );
            add(
                Primitive::RoundCone { a: p_el, b: p_wr, ra: 0.037 * arm_g, rb: 0.026 * arm_g },
                el,
                chain,
                PartKind::Forearm,
            );
            let dir = p_tip - p_wr;
            // Hand: flat ellipsoid, palm facing the body (thin along the frontal-plane normal).
            let mut axes = frame_along(&dir);
            let thin = Vec3::z().cross(&dir).normalize();
            let wide = dir.normalize().cross(&thin);
            axes.set_column(1, &wide);
            axes.set_column(2, &thin);
            add(
                Primitive::Ellipsoid {
                    center: p_wr + dir * 0.45,
                    axes,
                    radii: Vec3::new(0.55 * dir.norm(), 0.045 * s, 0.022 * s),
                },
                wr,
                chain,
                PartKind::Hand,
            );
        }
        // Legs.
        for (chain, hip, knee, ankle) in [(Chain::LLeg, LHip, LKnee, LAnkle), (Chain::RLeg, RHip, RKnee, RAnkle)] {
            let (p_hip, p_knee, p_ankle, p_toe) = (sk.joint(hip), sk.joint(knee), sk.joint(ankle), sk.tip(ankle));
            add(
                Primitive::RoundCone { a: p_hip, b: p_knee, ra: 0.076 * leg_g, rb: 0.05 * leg_g },
                hip,
                chain,
                PartKind::Thigh,
            );
            add(
                Primitive::RoundCone { a: p_knee, b: p_ankle, ra: 0.049 * leg_g, rb: 0.033 * leg_g },
                knee,
                chain,
                PartKind::Shin,
            );
            let calf = p_knee + (p_ankle - p_knee) * 0.3 + Vec3::new(0.0, 0.0, -0.018 * s);
            add(
                Primitive::Ellipsoid {
                    center: calf,
                    axes: frame_along(&(p_knee - p_ankle)),
                    radii: Vec3::new(0.12 * s, 0.05 * leg_g, 0.05 * leg_g),
                },
                knee,
                chain,
                PartKind::Shin,
            );
            let foot_dir = Vec3::new(p_toe.x - p_ankle.x, 0.0, p_toe.z - p_ankle.z);
            let center = Vec3::new(p_ankle.x, p_ankle.y - 0.04 * s, p_ankle.z) + foot_dir * 0.42;
            add(
                Primitive::Ellipsoid {
                    center,
                    axes: frame_along(&foot_dir),
                    radii: Vec3::new(0.125 * s, 0.045 * s, 0.036 * s),
                },
                ankle,
                chain,
                PartKind::Foot,
            );
        }
        Self { parts, scale: s }
    }

    /// Signed distance to the whole body.
    pub fn eval(&self, p: &Vec3) -> f64 {
        self.eval_selected(p, |_| true, 1.0)
    }

    /// Signed distance to the parts for which `keep(part)` holds, with every blend radius
    /// multiplied by `blend` (garments use > 1 to bridge concave regions). Chains are blended
    /// with the torso and never with each other.
    pub fn eval_selected(&self, p: &Vec3, keep: impl Fn(&BodyPart) -> bool, blend: f64) -> f64 {
        let mut chain_value = [f64::INFINITY; 6];
        let s = self.scale * blend;
        for part in &self.parts {
            if !keep(part) {
                continue;
            }
            let c = part.chain as usize;
            let k = if part.chain == Chain::Torso { K_TORSO } else { K_LIMB };
            chain_value[c] = smin(chain_value[c], part.primitive.sdf(p), k * s);
        }
        let torso = chain_value[Chain::Torso as usize];
        let mut best = torso;
        let legs = chain_value[Chain::LLeg as usize].min(chain_value[Chain::RLeg as usize]);
        for (value, k) in [
            (chain_value[Chain::NeckHead as usize], K_NECK),
            (chain_value[Chain::LArm as usize], K_ARM_TORSO),
            (chain_value[Chain::RArm as usize], K_ARM_TORSO),
            (legs, K_LEG_TORSO),
        ] {
            if value.is_finite() {
                best = best.min(if torso.is_finite() { smin(torso, value, k * s) } else { value });
            }
        }
        best
    }

    /// Index of the part whose own distance is smallest at `p`.
    pub fn nearest_part(&self, p: &Vec3) -> usize {
        let mut best = (f64::INFINITY, 0);
        for (i, part) in self.parts.iter().enumerate() {
            let d = part.primitive.sdf(p);
            if d < best.0 {
                best = (d, i);
            }
        }
        best.1
    }

    /// Bounding box of the body (min, max), with a margin.
    pub fn bounds(&self, margin: f64) -> (Vec3, Vec3) {
        let mut lo = Vec3::repeat(f64::INFINITY);
        let mut hi = Vec3::repeat(f64::NEG_INFINITY);
        for part in &self.parts {
            let (c, r) = match part.primitive {
                Primitive::RoundCone { a, b, ra, rb } => ((a + b) / 2.0, (a - b).norm() / 2.0 + ra.max(rb)),
                Primitive::Ellipsoid { center, radii, .. } => (center, radii.max()),
            };
            lo = lo.inf(&(c - Vec3::repeat(r)));
            hi = hi.sup(&(c + Vec3::repeat(r)));
        }
        (lo - Vec3::repeat(margin), hi + Vec3::repeat(margin))
    }
}
