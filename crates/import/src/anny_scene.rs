use std::path::Path;
use std::sync::OnceLock;

use gensim_mesh::{TriMesh, Vec3};
use gensim_scene::{
    Affine, BodySkin, FabricLibrary, GarmentTemplate, GarmentType, Mannequin, Pose, Scene, SceneConfig, build_garment,
};
use nalgebra::UnitQuaternion;

use crate::{
    AnnyBody, AnnyModel, Bvh, ImportError, Phenotype, anny_wheel_path, pose_on_anny, retarget_bvh, transfer_garment,
};

/// What moves the target body of an Anny scene.
#[derive(Debug, Clone)]
pub enum AnnyMotion {
    /// A scene-kit pose (library or random), applied through the joint map.
    Pose(Pose),
    /// One frame of a CMU BVH clip, retargeted.
    Bvh { clip: Box<Bvh>, frame: usize },
}

impl AnnyMotion {
    /// Reads frame `frame` of a BVH file.
    pub fn from_bvh_file(path: &Path, frame: usize) -> Result<Self, ImportError> {
        let clip = Bvh::read(path)?;
        if frame >= clip.n_frames() {
            return Err(ImportError::Invalid(format!(
                "frame {frame} is out of range: {} has {} frames",
                path.display(),
                clip.n_frames()
            )));
        }
        Ok(Self::Bvh { clip: Box::new(clip), frame })
    }

    /// Global rotations per bone and the root translation on `body`.
    pub fn on(&self, body: &AnnyBody) -> Result<(Vec<UnitQuaternion<f64>>, Vec3), ImportError> {
        match self {
            Self::Pose(p) => pose_on_anny(body, p),
            Self::Bvh { clip, frame } => retarget_bvh(body, clip, *frame),
        }
    }

    /// `body` moved by this motion, and the per-bone maps rest → posed that moved it.
    pub fn apply(&self, body: &AnnyBody) -> Result<(TriMesh, Vec<Affine>), ImportError> {
        let (global, root) = self.on(body)?;
        let transforms = body.bone_transforms(&global, &root)?;
        Ok((body.posed(&transforms)?, transforms))
    }
}

static SHARED: OnceLock<Result<AnnyModel, String>> = OnceLock::new();

/// The model from the default wheel path ([`anny_wheel_path`]), loaded once per process.
pub fn shared_anny() -> Result<&'static AnnyModel, ImportError> {
    SHARED
        .get_or_init(|| AnnyModel::load(&anny_wheel_path()).map_err(|e| e.to_string()))
        .as_ref()
        .map_err(|e| ImportError::Invalid(e.clone()))
}

/// A garment of a type and resolution fitted on the rest Anny body of `template` (fitted on the
/// rest mannequin, then carried over by [`transfer_garment`]).
pub fn anny_garment(kind: GarmentType, vertices: usize, template: &AnnyBody) -> Result<GarmentTemplate, ImportError> {
    let m = Mannequin::standard()?;
    transfer_garment(&build_garment(kind, vertices, &m.shape, &m.mesh)?, template)
}

/// A whole Anny scene from the shared model: a garment of `kind` fitted on the default
/// phenotype's rest body (the template), and the `target` phenotype moved by `motion`.
pub fn generate_anny_scene(
    kind: GarmentType,
    vertices: usize,
    target: &Phenotype,
    motion: &AnnyMotion,
    fabric: &str,
    fabrics: &FabricLibrary,
    generated_by: Option<String>,
) -> Result<Scene, ImportError> {
    let anny = shared_anny()?;
    let template = anny.body(&Phenotype::default())?;
    let target = if *target == template.phenotype { template.clone() } else { anny.body(target)? };
    let garment = anny_garment(kind, vertices, &template)?;
    anny_scene(&garment, &template, &target, motion, fabric, fabrics, generated_by)
}

/// The scene of `garment` (fitted on `template`'s rest body) with the target body `target` (same
/// topology, maybe another phenotype) moved by `motion`. The skinning for the LBS baseline is
/// included when the template and target phenotypes are the same (LBS maps poses, not shapes).
pub fn anny_scene(
    garment: &GarmentTemplate,
    template: &AnnyBody,
    target: &AnnyBody,
    motion: &AnnyMotion,
    fabric: &str,
    fabrics: &FabricLibrary,
    generated_by: Option<String>,
) -> Result<Scene, ImportError> {
    let (target_mesh, transforms) = motion.apply(target)?;
    let skin = (template.phenotype == target.phenotype)
        .then(|| BodySkin { weights: template.skin.clone(), template_to_target: transforms.clone() });
    let config = SceneConfig {
        garment_type: garment.kind,
        fabric: fabric.into(),
        pins: Some(garment.pins.clone()),
        generated_by,
    };
    Ok(Scene::new(config, template.mesh.clone(), target_mesh, garment.mesh.clone(), fabrics, skin)?)
}
