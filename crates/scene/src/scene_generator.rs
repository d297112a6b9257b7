use serde::{Deserialize, Serialize};

use crate::{
    BodyShape, BodySkin, FabricLibrary, GarmentTemplate, GarmentType, Mannequin, Pose, Scene, SceneConfig, SceneError,
    build_garment, parse_pose, parse_shape,
};

/// What to generate: a garment of a type and resolution on the rest mannequin (the template
/// body), and the mannequin in another shape and pose (the target body).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSpec {
    pub garment: GarmentType,
    /// Garment resolution, vertices (approximate).
    pub vertices: usize,
    /// A pose description (`crate::body_description`).
    pub pose: String,
    /// A shape description (`crate::body_description`).
    pub shape: String,
    pub fabric: String,
    pub seed: u64,
}

impl SceneSpec {
    /// The `gensim scene` command that makes this scene again: `body` is its `--body` flag
    /// (empty for the mannequin), `posed_by` what poses the target (`--pose NAME`, or a motion).
    pub fn command(&self, body: &str, posed_by: &str) -> String {
        let body = if body.is_empty() { String::new() } else { format!("{body} ") };
        format!(
            "gensim scene {body}--garment {} --vertices {} {posed_by} --shape {} --fabric {} --seed {}",
            self.garment.name(),
            self.vertices,
            self.shape,
            self.fabric,
            self.seed
        )
    }
}

/// Generates a scene: template = rest mannequin with the garment fitted on it; target = the
/// mannequin in the requested shape and pose.
pub fn generate_scene(spec: &SceneSpec, fabrics: &FabricLibrary) -> Result<Scene, SceneError> {
    let m = Mannequin::standard()?;
    let shape = parse_shape(&spec.shape, spec.seed)?;
    let pose = parse_pose(&spec.pose, spec.seed)?;
    let garment = build_garment(spec.garment, spec.vertices, &m.shape, &m.mesh)?;
    let generated_by = spec.command("", &format!("--pose {}", spec.pose));
    mannequin_scene(&garment, &shape, &pose, &spec.fabric, fabrics, Some(generated_by))
}

/// The scene of a garment fitted on the rest mannequin (the template body) and the mannequin in
/// `shape` and `pose` (the target), with its skinning for the LBS baseline.
pub fn mannequin_scene(
    garment: &GarmentTemplate,
    shape: &BodyShape,
    pose: &Pose,
    fabric: &str,
    fabrics: &FabricLibrary,
    generated_by: Option<String>,
) -> Result<Scene, SceneError> {
    let m = Mannequin::standard()?;
    let transforms = m.bone_transforms(shape, pose)?;
    let target = m.body(shape, pose)?;
    let config = SceneConfig {
        garment_type: garment.kind,
        fabric: fabric.into(),
        pins: Some(garment.pins.clone()),
        generated_by,
    };
    let skin = BodySkin { weights: m.weights.clone(), template_to_target: transforms.to_vec() };
    Scene::new(config, m.mesh.clone(), target, garment.mesh.clone(), fabrics, Some(skin))
}
