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
}

impl Default for ArapConfig {
    fn default() -> Self {
        Self {
            handle_threshold_m: 0.02,
            n_steps: 10,
            iterations_per_step: 2,
            final_iterations: 2,
            energy_every_iteration: false,
        }
    }
}

impl ArapConfig {
    pub(crate) fn energy_report(&self) -> crate::EnergyReport {
        if self.energy_every_iteration { crate::EnergyReport::EveryIteration } else { crate::EnergyReport::Last }
    }

    pub fn validate(&self) -> Result<(), ArapError> {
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
