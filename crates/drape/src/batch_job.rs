use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::{DrapeError, DrapeInput, Stages};

/// One line of a batch manifest (JSON): a scene folder, or a garment with its two bodies.
/// Relative paths are taken from the manifest's folder. Unset options take `gensim drape`'s
/// defaults.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatchJob {
    /// A name for the job's outputs (`garments/ID.obj`); the line number when absent.
    pub id: Option<String>,
    pub scene: Option<PathBuf>,
    pub garment: Option<PathBuf>,
    pub body_template: Option<PathBuf>,
    pub body_target: Option<PathBuf>,
    /// Fabric name, with `garment` (default cotton).
    pub fabric: Option<String>,
    /// Garment type, with `garment` (default skirt-long).
    pub garment_type: Option<String>,
    /// A pins file, with `garment`.
    pub pins: Option<PathBuf>,
    /// Stages (default [`Stages::DEFAULT_NAME`]).
    pub stages: Option<String>,
    /// Refinement iterations K.
    pub refine_iters: Option<usize>,
}

impl BatchJob {
    /// Reads a manifest line.
    pub fn parse(line: &str) -> Result<Self, DrapeError> {
        serde_json::from_str(line).map_err(|e| DrapeError::Invalid(format!("not a job: {e}")))
    }

    /// The drape's inputs, paths taken from `base`.
    pub fn input(&self, base: &Path) -> Result<DrapeInput, DrapeError> {
        let at = |p: &PathBuf| base.join(p);
        match (&self.scene, &self.garment, &self.body_template, &self.body_target) {
            (Some(dir), None, None, None) => Ok(DrapeInput::SceneDir(at(dir))),
            (None, Some(garment), Some(template), Some(target)) => Ok(DrapeInput::Files {
                garment: at(garment),
                body_template: at(template),
                body_target: at(target),
                fabric: self.fabric.clone().unwrap_or_else(|| "cotton".into()),
                garment_type: gensim_scene::GarmentType::from_name(
                    self.garment_type.as_deref().unwrap_or("skirt-long"),
                )?,
                pins: self.pins.as_ref().map(at),
            }),
            _ => Err(DrapeError::Invalid(
                "a job gives either \"scene\" or \"garment\", \"body_template\" and \"body_target\"".into(),
            )),
        }
    }

    /// The job's stages.
    pub fn stages(&self) -> Result<Stages, DrapeError> {
        Stages::parse(self.stages.as_deref().unwrap_or(Stages::DEFAULT_NAME))
    }
}
