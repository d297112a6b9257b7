use std::path::Path;

use burn::tensor::Device;
use gensim_losses::points;
use gensim_mesh::{BodyQuery, Vec3};
use gensim_pen::{PenBatch, PenConfig, PenModel, PenSample, SampleFeatures, load_model, load_model_static};
use gensim_scene::Scene;

use crate::{DrapeError, SurfaceContact};

/// The shipped model (`checkpoints/pen.bpk`, trained by the `train` binary), compiled in so a
/// binary runs with no file at hand, and its config.
/// Aligned, because the CPU backend reads the tensors in place as f32 (a plain
/// `include_bytes!` is only byte-aligned).
static SHIPPED_MODEL: Aligned<{ include_bytes!("../../../checkpoints/pen.bpk").len() }> =
    Aligned(*include_bytes!("../../../checkpoints/pen.bpk"));

#[repr(C, align(256))]
struct Aligned<const N: usize>([u8; N]);
const SHIPPED_CONFIG: &str = include_str!("../../../checkpoints/pen.toml");

/// A loaded network on a device.
#[derive(Debug, Clone)]
pub struct PenRuntime {
    pub model: PenModel,
    pub config: PenConfig,
    pub device: Device,
}

impl PenRuntime {
    /// The model shipped in `checkpoints/`.
    pub fn shipped(device: &Device) -> Result<Self, DrapeError> {
        let config = PenConfig::parse(SHIPPED_CONFIG, Path::new("checkpoints/pen.toml"))?;
        let model = load_model_static(&SHIPPED_MODEL.0, &config, device)?;
        Ok(Self { model, config, device: device.clone() })
    }

    /// A model file written by `train` or `gensim export` (burnpack or safetensors).
    pub fn load(path: &Path, device: &Device) -> Result<Self, DrapeError> {
        let (model, config) = load_model(path, device)?;
        Ok(Self { model, config, device: device.clone() })
    }

    /// Corrects `aligned` (one position per garment vertex) on the scene's target body.
    pub fn correct(&self, scene: &Scene, aligned: &[Vec3], body: &BodyQuery) -> Result<Vec<Vec3>, DrapeError> {
        Ok(self.correct_with_contacts(scene, aligned, body)?.0)
    }

    /// [`PenRuntime::correct`], and the closest body points of `aligned` that the network's
    /// features found (one per vertex).
    pub fn correct_with_contacts(
        &self,
        scene: &Scene,
        aligned: &[Vec3],
        body: &BodyQuery,
    ) -> Result<(Vec<Vec3>, Vec<SurfaceContact>), DrapeError> {
        let sample = PenSample {
            rest: &scene.garment,
            aligned,
            pins: &scene.pins,
            fabric: &scene.fabric,
            fabric_name: Some(&scene.config.fabric),
            body: &scene.body_target,
            body_query: body,
        };
        let features = SampleFeatures::new(&sample, &self.config)?;
        let batch = PenBatch::new(&[&features], &self.device)?;
        let corrected = points(self.model.forward(&batch).positions);
        if corrected.len() != aligned.len() || corrected.iter().any(|p| !p.iter().all(|v| v.is_finite())) {
            return Err(DrapeError::Invalid("the network returned non-finite positions".into()));
        }
        let contacts = (0..features.n_vertices)
            .map(|i| SurfaceContact {
                point: features.contact_points[i],
                normal: features.contact_normals[i],
                signed_distance: features.contact_signed_distance[i],
                face: features.contact_faces[i],
            })
            .collect();
        Ok((corrected, contacts))
    }
}
