use std::path::PathBuf;

use gensim_import::{AnnyMotion, Phenotype, generate_anny_scene};
use gensim_scene::{FabricLibrary, PoseDescription, Scene, SceneSpec, ShapeDescription, generate_scene};

use crate::{BodySource, DrawError};

/// A scene asked for by name (`gensim scene`): a garment type and resolution on the mannequin
/// or Anny, a target pose or a BVH frame, a target shape, a fabric and the seed a bare `random`
/// takes.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneRequest {
    pub body: BodySource,
    /// Garment, resolution, pose and shape descriptions, fabric and seed (the pose is ignored
    /// when `motion` is given).
    pub spec: SceneSpec,
    /// A BVH clip with CMU joint names and the 0-based frame to pose Anny in.
    pub motion: Option<(PathBuf, usize)>,
}

impl BodySource {
    /// `mannequin` or `anny`.
    pub fn from_name(name: &str) -> Result<Self, DrawError> {
        match name {
            "mannequin" => Ok(Self::Mannequin),
            "anny" => Ok(Self::Anny),
            other => Err(DrawError::Invalid(format!("unknown body '{other}' (known: mannequin, anny)"))),
        }
    }
}

impl SceneRequest {
    /// Builds the scene; its `generated_by` is the command that makes it again.
    pub fn build(&self, fabrics: &FabricLibrary) -> Result<Scene, DrawError> {
        // Parse both descriptions first, so a typo is reported before any geometry is built.
        let spec = &self.spec;
        let pose = PoseDescription::parse(&spec.pose, spec.seed)?;
        let shape = ShapeDescription::parse(&spec.shape, spec.seed)?;
        match self.body {
            BodySource::Mannequin => {
                if self.motion.is_some() {
                    return Err(DrawError::Invalid(
                        "--motion needs --body anny (the mannequin takes library or random poses)".into(),
                    ));
                }
                Ok(generate_scene(spec, fabrics)?)
            }
            BodySource::Anny => {
                let (motion, posed_by) = match &self.motion {
                    Some((path, frame)) => (
                        AnnyMotion::from_bvh_file(path, *frame)?,
                        format!("--motion {} --frame {frame}", path.display()),
                    ),
                    None => (AnnyMotion::Pose(pose.pose()?), format!("--pose {}", spec.pose)),
                };
                let generated_by = spec.command("--body anny", &posed_by);
                Ok(generate_anny_scene(
                    spec.garment,
                    spec.vertices,
                    &Phenotype::of(&shape)?,
                    &motion,
                    &spec.fabric,
                    fabrics,
                    Some(generated_by),
                )?)
            }
        }
    }
}
