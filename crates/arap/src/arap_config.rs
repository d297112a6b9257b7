use serde::{Deserialize, Serialize};

use crate::ArapError;

/// Settings of the motion-aware ARAP alignment (`[arap]` in configs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ArapConfig {
    /// Garment vertices closer than this to the template body (or inside it) become handles
    /// that follow the body, metres.
    pub handle_threshold_m: f64,
    /// n_itr: the body motion template → target is split into this many steps (t = 1/n_itr).
    pub n_steps: usize,
    /// Local/global iterations per step, warm-started from the previous step.
    pub iterations_per_step: usize,
    /// Extra iterations at the last step (convergence at the target body).
    pub final_iterations: usize,
    /// Record the energy after every iteration (costs about one local step each), not only at
    /// the end of each step.
    pub energy_every_iteration: bool,
    /// Body follow: free vertices up to `follow_band_m` beyond the handle threshold are pulled
    /// toward where the body carries them with this weight (in cotangent-weight units; fading
    /// to 0 across the band). 0: off, GenSim's plain motion-aware ARAP.
    pub follow_weight: f64,
    /// Width of the body-follow band beyond the handle threshold, metres.
    pub follow_band_m: f64,
    /// Body contact: every `contact_every_steps` steps (and at the last), handles that the body
    /// carried into another of its parts are pushed out of it, and after the solve free
    /// vertices inside the body or nearer than `contact_margin_m` to it are pulled, from the
    /// next solve on, toward the point `contact_margin_m` in front of their closest body face
    /// (bound to it, so the target moves with the body), with this weight (cotangent-weight
    /// units). 0: off (GenSim's plain motion-aware ARAP; faster).
    pub contact_weight: f64,
    /// Distance in front of the body surface that body contact keeps vertices at, metres.
    pub contact_margin_m: f64,
    /// Body contact queries the body every this many steps (and at the last step).
    pub contact_every_steps: usize,
    /// Handle release: handles with an edge that an alignment without body contact stretched or
    /// compressed by more than this (relative length change) are let go before the alignment
    /// that counts: cloth slides where the skin under it stretches (an armpit under a raised
    /// arm) rather than stretch with it.
    pub release_strain: f64,
    /// How many such probes may let handles go (the first runs the whole motion, each later one
    /// settles the previous probe on the target with the handles left); 0: none (every handle
    /// follows the body, GenSim's motion-aware ARAP).
    pub release_rounds: usize,
}

impl Default for ArapConfig {
    fn default() -> Self {
        Self {
            handle_threshold_m: 0.02,
            n_steps: 10,
            iterations_per_step: 2,
            final_iterations: 2,
            energy_every_iteration: false,
            follow_weight: 0.0,
            follow_band_m: 0.05,
            contact_weight: 1.0,
            contact_margin_m: 0.003,
            contact_every_steps: 1,
            release_strain: 0.2,
            release_rounds: 2,
        }
    }
}

impl ArapConfig {
    pub(crate) fn energy_report(&self) -> crate::EnergyReport {
        if self.energy_every_iteration { crate::EnergyReport::EveryIteration } else { crate::EnergyReport::Last }
    }

    /// The body-follow band, 0 when the term is off.
    pub fn active_follow_band(&self) -> f64 {
        if self.follow_weight > 0.0 { self.follow_band_m } else { 0.0 }
    }

    /// Reads a TOML file of these keys (`configs/arap.toml`), validated; unknown keys are errors.
    pub fn load(path: &std::path::Path) -> Result<Self, ArapError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| ArapError::Config(format!("cannot read {}: {e}", path.display())))?;
        let cfg: Self = toml::from_str(&text).map_err(|e| ArapError::Config(format!("in {}: {e}", path.display())))?;
        cfg.validate()?;
        Ok(cfg)
    }

    pub fn validate(&self) -> Result<(), ArapError> {
        // (A range holds no NaN and no infinity.)
        if !(0.0..=1e6).contains(&self.follow_weight) || !(0.0..=1.0).contains(&self.follow_band_m) {
            return Err(ArapError::Config(format!(
                "follow_weight = {} must be in 0..=1e6 and follow_band_m = {} in 0..=1",
                self.follow_weight, self.follow_band_m
            )));
        }
        if !(0.0..=1e6).contains(&self.contact_weight) || !(0.0..=0.05).contains(&self.contact_margin_m) {
            return Err(ArapError::Config(format!(
                "contact_weight = {} must be in 0..=1e6 and contact_margin_m = {} in 0..=0.05",
                self.contact_weight, self.contact_margin_m
            )));
        }
        if !(0.0..=10.0).contains(&self.release_strain) || self.release_rounds > 100 {
            return Err(ArapError::Config(format!(
                "release_strain = {} must be in 0..=10 and release_rounds = {} in 0..=100",
                self.release_strain, self.release_rounds
            )));
        }
        if self.contact_every_steps == 0 {
            return Err(ArapError::Config("contact_every_steps must be at least 1".into()));
        }
        if !(self.handle_threshold_m.is_finite() && self.handle_threshold_m >= 0.0) {
            return Err(ArapError::Config(format!("handle_threshold_m = {} must be ≥ 0", self.handle_threshold_m)));
        }
        if self.n_steps == 0 || self.n_steps > 10_000 {
            return Err(ArapError::Config(format!("n_steps = {} must be in 1..=10000", self.n_steps)));
        }
        if self.iterations_per_step + self.final_iterations == 0 || self.iterations_per_step > 10_000 {
            return Err(ArapError::Config("iterations_per_step must be in 1..=10000".into()));
        }
        Ok(())
    }
}
