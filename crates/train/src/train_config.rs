use std::path::{Path, PathBuf};

use gensim_arap::ArapConfig;
use gensim_losses::LossWeights;
use gensim_pen::PenConfig;
use gensim_scene_draw::SceneDraw;
use serde::{Deserialize, Serialize};

use crate::TrainError;

/// A training run (`configs/train.toml`). Every field has a default; unknown keys are errors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrainConfig {
    /// Seeds the data draw, the model initialisation order and the batch shuffles.
    pub seed: u64,
    /// Where checkpoints, the log and the plot go (relative to the working directory).
    pub out_dir: PathBuf,
    /// Start from the weights of this model file (fine-tuning) instead of a fresh
    /// initialisation; its network config must equal `[model]`. Absent: fresh weights.
    pub init_model: Option<PathBuf>,
    pub data: DataConfig,
    pub optim: OptimConfig,
    /// Network sizes (see `gensim_pen::PenConfig`).
    pub model: PenConfig,
    /// γ1..γ6 and ε_coll of the physics loss.
    pub loss: LossWeights,
    /// The motion-aware ARAP that produces the network's input.
    pub arap: ArapConfig,
    /// Each scene's energy minimiser as a second target beside the six losses.
    pub target: TargetConfig,
}

/// `[target]`: the minimiser of the physics energy (`[loss]`), found for every scene by the
/// project's own refinement from its ARAP result, as a target of the network's output. No
/// simulated ground truth enters: the energy is the only source of truth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TargetConfig {
    /// Weight λ of the target term, the mean vertex distance to the minimiser in cm (a mean
    /// over each garment's vertices, then over the batch). 0: off, the six losses alone.
    pub weight: f64,
    /// L-BFGS iterations of the refinement that finds each minimiser (it stops early once no
    /// step lowers the energy).
    pub refine_iters: usize,
}

impl Default for TargetConfig {
    fn default() -> Self {
        Self { weight: 0.0, refine_iters: 300 }
    }
}

/// The dataset drawn from the scene kit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DataConfig {
    /// Training scenes and held-out scenes.
    pub train_samples: usize,
    pub val_samples: usize,
    /// Garment types of each split (the GenSim paper trains on tops and skirts only).
    pub train_garments: Vec<String>,
    pub val_garments: Vec<String>,
    /// Resolutions, fabrics and the pose, shape and body mix (`[data.draw]`).
    pub draw: SceneDraw,
    /// ARAP results are cached here, keyed by a hash of their inputs.
    pub cache_dir: PathBuf,
}

/// Adam and its schedule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OptimConfig {
    pub learning_rate: f64,
    pub epochs: usize,
    /// From this epoch (0-based) on, the learning rate is multiplied by `decay_factor`.
    pub decay_epoch: usize,
    pub decay_factor: f64,
    pub batch_size: usize,
    /// Gradient clipping: each parameter tensor's gradient norm is capped at this (0 = off).
    pub grad_clip_norm: f64,
    /// A step whose loss or gradient is NaN/Inf is skipped and logged; after this many the run
    /// stops with an error.
    pub max_bad_steps: usize,
}

impl Default for TrainConfig {
    fn default() -> Self {
        Self {
            seed: 7,
            out_dir: PathBuf::from("runs/default"),
            init_model: None,
            data: DataConfig::default(),
            optim: OptimConfig::default(),
            model: PenConfig::default(),
            loss: LossWeights::default(),
            arap: ArapConfig::default(),
            target: TargetConfig::default(),
        }
    }
}

impl Default for DataConfig {
    fn default() -> Self {
        Self {
            train_samples: 240,
            val_samples: 24,
            train_garments: ["top", "skirt-short", "skirt-long", "skirt-flared"].map(String::from).to_vec(),
            val_garments: ["pants", "shorts", "tank", "dress", "t-shirt"].map(String::from).to_vec(),
            draw: SceneDraw::default(),
            cache_dir: PathBuf::from("runs/cache/arap"),
        }
    }
}

impl Default for OptimConfig {
    fn default() -> Self {
        Self {
            learning_rate: 1e-4,
            epochs: 30,
            decay_epoch: 20,
            decay_factor: 0.1,
            batch_size: 12,
            grad_clip_norm: 1.0,
            max_bad_steps: 20,
        }
    }
}

impl OptimConfig {
    /// The learning rate of an epoch (0-based).
    pub fn learning_rate_at(&self, epoch: usize) -> f64 {
        if epoch >= self.decay_epoch { self.learning_rate * self.decay_factor } else { self.learning_rate }
    }
}

impl TrainConfig {
    pub fn load(path: &Path) -> Result<Self, TrainError> {
        let text = std::fs::read_to_string(path).map_err(|source| TrainError::Io { path: path.into(), source })?;
        Self::parse(&text, path)
    }

    pub fn parse(text: &str, path: &Path) -> Result<Self, TrainError> {
        let c: Self =
            toml::from_str(text).map_err(|e| TrainError::Config { path: path.into(), message: e.to_string() })?;
        c.validate().map_err(|message| TrainError::Config { path: path.into(), message })?;
        Ok(c)
    }

    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    fn validate(&self) -> Result<(), String> {
        let d = &self.data;
        if d.train_samples == 0 || d.val_samples == 0 {
            return Err("data.train_samples and data.val_samples must be at least 1".into());
        }
        if d.train_garments.is_empty() || d.val_garments.is_empty() {
            return Err("data.train_garments and data.val_garments must not be empty".into());
        }
        d.draw.validate().map_err(|e| e.to_string())?;
        for g in d.train_garments.iter().chain(&d.val_garments) {
            gensim_scene::GarmentType::from_name(g).map_err(|e| e.to_string())?;
        }
        let o = &self.optim;
        if o.batch_size == 0 || o.epochs == 0 {
            return Err("optim.batch_size and optim.epochs must be at least 1".into());
        }
        if !(o.learning_rate > 0.0 && o.learning_rate.is_finite()) {
            return Err("optim.learning_rate must be positive".into());
        }
        self.arap.validate().map_err(|e| e.to_string())?;
        let t = &self.target;
        if !(0.0..=1e9).contains(&t.weight) || (t.weight > 0.0 && t.refine_iters == 0) {
            return Err(format!(
                "target.weight = {} must be in 0..=1e9, and target.refine_iters at least 1 when it is on",
                t.weight
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_configs_parse() {
        for name in [
            "train.toml",
            "smoke.toml",
            "train-smooth.toml",
            "train-anny.toml",
            "train-follow.toml",
            "train-spring.toml",
        ] {
            let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs").join(name);
            TrainConfig::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }

    #[test]
    fn unknown_keys_and_bad_values_are_errors() {
        let p = Path::new("t.toml");
        let e = TrainConfig::parse("[optim]\nlearning_rat = 1.0", p).expect_err("typo");
        assert!(e.to_string().contains("learning_rat"), "{e}");
        assert!(TrainConfig::parse("[optim]\nbatch_size = 0", p).is_err());
        assert!(TrainConfig::parse("[target]\nweight = -1.0", p).is_err());
        assert!(TrainConfig::parse("[target]\nweight = nan", p).is_err());
        assert!(TrainConfig::parse("[target]\nweight = 1.0\nrefine_iters = 0", p).is_err());
        assert!(TrainConfig::parse("[data]\ntrain_garments = [\"cape\"]", p).is_err());
        assert_eq!(TrainConfig::parse("", p).expect("defaults"), TrainConfig::default());
    }

    #[test]
    fn learning_rate_drops_at_the_decay_epoch() {
        let o = OptimConfig::default();
        assert_eq!(o.learning_rate_at(19), 1e-4);
        assert!((o.learning_rate_at(20) - 1e-5).abs() < 1e-18);
    }
}
