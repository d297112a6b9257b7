use std::path::Path;

use burn::tensor::Device;
use serde::{Deserialize, Serialize};

use crate::{DisplacementForm, PenError, PenModel};

/// Sizes of the physics enforcing network. Every field has a default; unknown keys are an
/// error. The defaults give about 110k parameters (≈ 0.45 MB in f32, under GenSim's 1 MB).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PenConfig {
    /// Width of the node and edge latents (the GenSim paper's: 64).
    pub latent: usize,
    /// Message-passing steps L.
    pub message_steps: usize,
    /// Channels of each PointNet++ encoder's per-vertex output.
    pub point_features: usize,
    /// Set-abstraction centres sampled (farthest point) from the garment and from the body.
    pub garment_centres: usize,
    pub body_centres: usize,
    /// Points grouped around each centre (k nearest).
    pub group_size: usize,
    /// Centres each vertex interpolates from (feature propagation).
    pub interpolation_k: usize,
    /// Body vertices farther than this outside the garment's bounding box are culled (m).
    pub body_margin_m: f64,
    /// Scale s of the magnitude w = s·softplus(raw − 4) (m); the shift starts training near
    /// the ARAP input (w ≈ 0.018 s at raw = 0).
    pub displacement_scale_m: f64,
    /// Upper clamp of w (m), so no input can throw a vertex far away.
    pub max_displacement_m: f64,
    /// Low-pass filter of the displacement field: this many passes of averaging each vertex's
    /// displacement with its 1-ring, then the inward normal component removed again (0 = the
    /// decoder's displacement as is).
    pub output_smoothing: usize,
    /// Message-passing steps on the coarse graph of the garment encoder's centres
    /// ([`crate::CoarseGraph`]), between the encoders and the L steps on the mesh (0 = none).
    pub coarse_steps: usize,
    /// Neighbours of each centre in the coarse graph.
    pub coarse_k: usize,
    /// How the decoder's outputs become the displacement (`softplus` or `linear`).
    pub displacement: DisplacementForm,
    /// Learnt relaxation steps along the edges after the decoder ([`crate::SpringHead`]; 0 =
    /// none).
    pub spring_steps: usize,
    /// Hidden width of each spring step's coefficient.
    pub spring_hidden: usize,
}

impl Default for PenConfig {
    fn default() -> Self {
        Self {
            latent: 64,
            message_steps: 3,
            point_features: 32,
            garment_centres: 128,
            body_centres: 128,
            group_size: 16,
            interpolation_k: 3,
            body_margin_m: 0.08,
            displacement_scale_m: 0.01,
            max_displacement_m: 0.15,
            output_smoothing: 0,
            coarse_steps: 0,
            coarse_k: 6,
            displacement: DisplacementForm::Softplus,
            spring_steps: 0,
            spring_hidden: 32,
        }
    }
}

impl PenConfig {
    /// A freshly initialised model on `device`.
    pub fn init(&self, device: &Device) -> PenModel {
        PenModel::new(self, device)
    }

    pub fn parse(text: &str, path: &Path) -> Result<Self, PenError> {
        toml::from_str(text).map_err(|e| PenError::Config { path: path.into(), message: e.to_string() })
    }

    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_and_rejects_unknown_keys() {
        let c = PenConfig { message_steps: 5, ..PenConfig::default() };
        assert_eq!(PenConfig::parse(&c.to_toml(), Path::new("x")).expect("parse"), c);
        assert_eq!(PenConfig::parse("", Path::new("x")).expect("defaults"), PenConfig::default());
        let err = PenConfig::parse("latnet = 3", Path::new("pen.toml")).expect_err("typo");
        assert!(err.to_string().contains("latnet"), "{err}");
    }
}
