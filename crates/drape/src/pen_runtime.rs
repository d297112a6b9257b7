use std::path::Path;

use burn::tensor::Device;
use gensim_mesh::{BodyQuery, Vec3};
use gensim_pen::{PenBatch, PenConfig, PenModel, PenSample, SampleFeatures, load_model, load_model_static};
use gensim_scene::Scene;
use gensim_tensor::points;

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

    /// The model at `checkpoint` (a model file, a training run folder or its checkpoint
    /// folder), or the shipped one when `None`, on the device named `device` (`cpu`, `ndarray`,
    /// `gpu`).
    pub fn open(checkpoint: Option<&Path>, device: &str) -> Result<Self, DrapeError> {
        let device = gensim_tensor::pick_device(device)?;
        match checkpoint {
            Some(path) => Self::load(&resolve_model(path)?, &device),
            None => Self::shipped(&device),
        }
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

/// A model file from a path that may also be a training run folder or its checkpoint folder
/// (whose `state.json` names the model file).
pub fn resolve_model(path: &Path) -> Result<std::path::PathBuf, DrapeError> {
    if !path.is_dir() {
        return Ok(path.to_path_buf());
    }
    for dir in [path.join("checkpoint"), path.to_path_buf()] {
        let state = dir.join("state.json");
        if state.is_file() {
            let bad = |m: String| DrapeError::Invalid(format!("{}: {m}", state.display()));
            let text = std::fs::read_to_string(&state).map_err(|e| bad(e.to_string()))?;
            let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| bad(e.to_string()))?;
            let file = v["model_file"].as_str().ok_or_else(|| bad("no model_file".into()))?;
            return Ok(dir.join(file));
        }
    }
    Err(DrapeError::Invalid(format!("{} is a folder without a checkpoint (no state.json)", path.display())))
}

/// Converts the model at `checkpoint` (a model file, a training run folder or its checkpoint
/// folder) to a model file `out` in `format`; returns its number of parameters.
pub fn export_model(checkpoint: &Path, out: &Path, format: gensim_pen::ModelFormat) -> Result<usize, DrapeError> {
    let device = gensim_tensor::cpu_device();
    let (model, config) = load_model(&resolve_model(checkpoint)?, &device)?;
    gensim_pen::save_model(&model, &config, out, format)?;
    Ok(model.n_parameters())
}
