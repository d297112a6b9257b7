use gensim_import::{AnnyMotion, Phenotype, generate_anny_scene};
use gensim_scene::{
    FabricLibrary, GarmentType, Mannequin, PoseDescription, Scene, ShapeDescription, build_garment, mannequin_scene,
};

use crate::DrawError;

/// One drawn scene, as text a log can hold and a run can rebuild.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleSpec {
    pub garment: GarmentType,
    pub vertices: usize,
    pub fabric: String,
    /// A pose description (`gensim_scene::body_description`).
    pub pose: String,
    /// A shape description (`gensim_scene::body_description`).
    pub shape: String,
    /// Which body: the procedural mannequin or the Anny (MakeHuman) body.
    pub body: BodySource,
}

/// The body a scene is drawn on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BodySource {
    Mannequin,
    Anny,
}

impl BodySource {
    pub fn name(self) -> &'static str {
        match self {
            Self::Mannequin => "mannequin",
            Self::Anny => "anny",
        }
    }
}

impl SampleSpec {
    pub fn describe(&self) -> String {
        format!(
            "{} {}v {} on {} pose {} shape {}",
            self.garment.name(),
            self.vertices,
            self.fabric,
            self.body.name(),
            self.pose,
            self.shape
        )
    }

    pub fn pose(&self) -> Result<PoseDescription, DrawError> {
        Ok(PoseDescription::parse(&self.pose, 0)?)
    }

    pub fn shape(&self) -> Result<ShapeDescription, DrawError> {
        Ok(ShapeDescription::parse(&self.shape, 0)?)
    }

    /// The scene kit's scene of this spec (template = the rest mannequin or the default Anny
    /// body, with the skinning for the LBS baseline where it applies).
    pub fn scene(&self, fabrics: &FabricLibrary) -> Result<Scene, DrawError> {
        let pose = self.pose()?.pose()?;
        match self.body {
            BodySource::Mannequin => {
                let m = Mannequin::standard()?;
                let garment = build_garment(self.garment, self.vertices, &m.shape, &m.mesh)?;
                let shape = self.shape()?.mannequin_shape()?;
                Ok(mannequin_scene(&garment, &shape, &pose, &self.fabric, fabrics, Some(self.describe()))?)
            }
            BodySource::Anny => Ok(generate_anny_scene(
                self.garment,
                self.vertices,
                &Phenotype::of(&self.shape()?)?,
                &AnnyMotion::Pose(pose),
                &self.fabric,
                fabrics,
                Some(self.describe()),
            )?),
        }
    }
}
