use std::path::{Path, PathBuf};

use gensim_mesh::{TriMesh, read_obj};
use gensim_scene::{FabricLibrary, GarmentType, Scene, SceneConfig, SceneError, SceneMesh};

use crate::DrapeError;

/// Where a drape's inputs come from.
#[derive(Debug, Clone)]
// Made once per drape and read once, so the size of the in-memory variant does not matter.
#[allow(clippy::large_enum_variant)]
pub enum DrapeInput {
    /// A scene folder (see the scene kit).
    SceneDir(PathBuf),
    /// Loose files: garment, template body, target body, fabric, optional type and pins file.
    Files {
        garment: PathBuf,
        body_template: PathBuf,
        body_target: PathBuf,
        fabric: String,
        garment_type: GarmentType,
        pins: Option<PathBuf>,
    },
    /// Meshes in memory: garment (resting on the template body), template body, target body
    /// (same topology as the template), fabric, type and pins (`None`: from the type).
    Meshes {
        garment: TriMesh,
        body_template: TriMesh,
        body_target: TriMesh,
        fabric: String,
        garment_type: GarmentType,
        pins: Option<Vec<u32>>,
    },
}

impl DrapeInput {
    /// Loads the scene; a scene folder's skinning weights only when `with_skin`.
    pub fn load(&self, fabrics: &FabricLibrary, with_skin: bool) -> Result<Scene, DrapeError> {
        match self {
            DrapeInput::SceneDir(dir) => Ok(Scene::load_with(dir, fabrics, with_skin)?),
            DrapeInput::Files { garment, body_template, body_target, fabric, garment_type, pins } => {
                let pins = pins.as_deref().map(read_pins).transpose()?;
                let config =
                    SceneConfig { garment_type: *garment_type, fabric: fabric.clone(), pins, generated_by: None };
                // The three files are independent: parse them in parallel.
                let garment_path = garment;
                let ((template, target), garment) = rayon::join(
                    || rayon::join(|| read_obj(body_template), || read_obj(body_target)),
                    || read_obj(garment_path),
                );
                // Range errors name the user's own files, not a scene folder's names.
                Scene::new(config, template?, target?, garment?, fabrics, None).map_err(|e| match e {
                    SceneError::OutOfRange { mesh, reason, .. } => {
                        let file = match mesh {
                            SceneMesh::BodyTemplate => body_template,
                            SceneMesh::BodyTarget => body_target,
                            SceneMesh::Garment => garment_path,
                        };
                        DrapeError::Scene(SceneError::OutOfRange { mesh, file: file.clone(), reason })
                    }
                    other => DrapeError::Scene(other),
                })
            }
            DrapeInput::Meshes { garment, body_template, body_target, fabric, garment_type, pins } => {
                let config = SceneConfig {
                    garment_type: *garment_type,
                    fabric: fabric.clone(),
                    pins: pins.clone(),
                    generated_by: None,
                };
                Ok(Scene::new(config, body_template.clone(), body_target.clone(), garment.clone(), fabrics, None)?)
            }
        }
    }
}

/// A pins file: one garment vertex index per line; blank lines and `#` comments are skipped.
pub fn read_pins(path: &Path) -> Result<Vec<u32>, DrapeError> {
    let err = |message: String| DrapeError::Pins { path: path.display().to_string(), message };
    let text = std::fs::read_to_string(path).map_err(|e| err(e.to_string()))?;
    let mut pins = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        pins.push(line.parse::<u32>().map_err(|_| err(format!("line {}: '{line}' is not a vertex index", n + 1)))?);
    }
    Ok(pins)
}
