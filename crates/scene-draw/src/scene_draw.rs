use gensim_scene::{GarmentType, POSE_NAMES};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::{BodySource, DrawError, SampleSpec};

/// How scenes are drawn from the scene kit: resolutions, fabrics and the pose, shape and body
/// mix (`[data.draw]` of a training config, `[draw]` of an evaluation config).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SceneDraw {
    /// Garment resolutions (vertices) drawn from.
    pub resolutions: Vec<usize>,
    /// Fabrics drawn from (names in `configs/fabrics.toml`).
    pub fabrics: Vec<String>,
    /// Share of scenes posed with a library pose; the rest get a seeded random pose.
    pub library_pose_share: f64,
    /// Random poses are blended from the rest pose by a factor drawn in this range (1 = the
    /// sampler's full spread, which reaches the joint limits).
    pub pose_strength: [f64; 2],
    /// Share of scenes with a random body shape (the rest keep the default shape).
    pub random_shape_share: f64,
    /// Share of scenes on the Anny (MakeHuman) body instead of the mannequin: template = the
    /// default Anny phenotype, target = a random adult phenotype (or the default) in the pose.
    /// Needs `scripts/fetch-assets.sh`; 0 keeps everything offline.
    pub anny_share: f64,
}

impl Default for SceneDraw {
    fn default() -> Self {
        Self {
            resolutions: vec![1000, 2000],
            fabrics: ["silk", "cotton", "denim", "leather"].map(String::from).to_vec(),
            library_pose_share: 0.3,
            pose_strength: [0.3, 0.8],
            random_shape_share: 0.7,
            anny_share: 0.0,
        }
    }
}

/// Which stream of scenes: training and validation draw from disjoint seed streams, so
/// validation bodies and random poses are unseen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Split {
    Train,
    Validation,
}

impl Split {
    fn salt(self) -> u64 {
        match self {
            Self::Train => 0x7124_1A11,
            Self::Validation => 0x5A11_DA7E,
        }
    }
}

impl SceneDraw {
    pub fn validate(&self) -> Result<(), DrawError> {
        if self.resolutions.is_empty() || self.fabrics.is_empty() {
            return Err(DrawError::Invalid("draw.resolutions and draw.fabrics must not be empty".into()));
        }
        let shares = [self.library_pose_share, self.random_shape_share, self.anny_share];
        if !shares.iter().all(|s| (0.0..=1.0).contains(s)) {
            return Err(DrawError::Invalid("draw shares must lie in [0, 1]".into()));
        }
        Ok(())
    }

    /// Draws `n` scene specs of `split` with `seed`, the garment types taken in turn.
    pub fn draw(&self, seed: u64, split: Split, n: usize, garments: &[String]) -> Result<Vec<SampleSpec>, DrawError> {
        self.validate()?;
        let types: Vec<GarmentType> = garments.iter().map(|t| GarmentType::from_name(t)).collect::<Result<_, _>>()?;
        if types.is_empty() {
            return Err(DrawError::Invalid("a draw needs at least one garment type".into()));
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ split.salt());
        let mut specs = Vec::with_capacity(n);
        for i in 0..n {
            let garment = types[i % types.len()];
            let vertices = self.resolutions[rng.random_range(0..self.resolutions.len())];
            let fabric = self.fabrics[rng.random_range(0..self.fabrics.len())].clone();
            let pose = if rng.random_bool(self.library_pose_share) {
                // Any library pose but the rest pose itself.
                POSE_NAMES[rng.random_range(1..POSE_NAMES.len())].to_string()
            } else {
                let [lo, hi] = self.pose_strength;
                format!("random:{}@{:.3}", rng.random::<u32>(), rng.random_range(lo.min(hi)..=hi.max(lo)))
            };
            let shape = if rng.random_bool(self.random_shape_share) {
                format!("random:{}", rng.random::<u32>())
            } else {
                "default".into()
            };
            // Drawn only when Anny is in the mix, so offline configs keep their scenes.
            let body = if self.anny_share > 0.0 && rng.random_bool(self.anny_share.min(1.0)) {
                BodySource::Anny
            } else {
                BodySource::Mannequin
            };
            specs.push(SampleSpec { garment, vertices, fabric, pose, shape, body });
        }
        Ok(specs)
    }
}
