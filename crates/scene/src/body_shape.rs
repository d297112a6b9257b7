use rand::Rng;
use serde::{Deserialize, Serialize};

/// Shape parameters of the procedural mannequin. Girths are circumferences in metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BodyShape {
    /// Standing height in metres (top of head; legs at `leg_length_scale` = 1).
    pub height_m: f64,
    /// Chest girth at the bust line.
    pub chest_girth_m: f64,
    /// Waist girth at the navel.
    pub waist_girth_m: f64,
    /// Hip girth at the widest point of the pelvis.
    pub hip_girth_m: f64,
    /// Arm length relative to the proportions of `height_m`.
    pub arm_length_scale: f64,
    /// Leg length relative to the proportions of `height_m`.
    pub leg_length_scale: f64,
    /// 0 = masculine (broad shoulders, narrow hips), 1 = feminine.
    pub femininity: f64,
}

impl Default for BodyShape {
    fn default() -> Self {
        Self {
            height_m: 1.75,
            chest_girth_m: 0.95,
            waist_girth_m: 0.80,
            hip_girth_m: 0.98,
            arm_length_scale: 1.0,
            leg_length_scale: 1.0,
            femininity: 0.5,
        }
    }
}

impl BodyShape {
    /// Rejects shapes the mannequin cannot build (non-finite or outside generous human ranges).
    pub fn validate(&self) -> Result<(), crate::SceneError> {
        let checks = [
            ("height_m", self.height_m, 1.2, 2.2),
            ("chest_girth_m", self.chest_girth_m, 0.6, 1.5),
            ("waist_girth_m", self.waist_girth_m, 0.5, 1.5),
            ("hip_girth_m", self.hip_girth_m, 0.6, 1.6),
            ("arm_length_scale", self.arm_length_scale, 0.8, 1.2),
            ("leg_length_scale", self.leg_length_scale, 0.8, 1.2),
            ("femininity", self.femininity, 0.0, 1.0),
        ];
        for (name, v, lo, hi) in checks {
            if !(v.is_finite() && (lo..=hi).contains(&v)) {
                return Err(crate::SceneError::Invalid(format!("{name} = {v} is outside [{lo}, {hi}]")));
            }
        }
        Ok(())
    }

    /// A random plausible shape: height 1.5–1.95 m, girths ±15% around proportions that follow
    /// femininity, limb scales ±6%.
    pub fn random(rng: &mut impl Rng) -> Self {
        let fem: f64 = rng.random_range(0.0..=1.0);
        let h: f64 = rng.random_range(1.5..1.95);
        let s = h / 1.75;
        let mut g = |base: f64| base * s * rng.random_range(0.85..1.15);
        Self {
            height_m: h,
            chest_girth_m: g(0.98 - 0.06 * fem),
            waist_girth_m: g(0.86 - 0.14 * fem),
            hip_girth_m: g(0.94 + 0.08 * fem),
            arm_length_scale: rng.random_range(0.94..1.06),
            leg_length_scale: rng.random_range(0.94..1.06),
            femininity: fem,
        }
    }

    /// This shape with every girth scaled by `factor` (e.g. 1.3 for +30%).
    pub fn with_girth_scale(mut self, factor: f64) -> Self {
        self.chest_girth_m *= factor;
        self.waist_girth_m *= factor;
        self.hip_girth_m *= factor;
        self
    }
}
