//! Helpers shared by the drape crate's integration tests.

use gensim_drape::pin_targets;
use gensim_mesh::{BodyQuery, Vec3};
use gensim_physics::{BodyContact, EnergyInput, LossWeights, physics_terms};
use gensim_scene::{FabricLibrary, GarmentType, Scene, SceneSpec, generate_scene};

/// A scene of `garment` (1,200 vertices) on the mannequin in `pose`, in `fabric`.
pub fn scene(garment: GarmentType, pose: &str, shape: &str, fabric: &str, seed: u64) -> Scene {
    let spec =
        SceneSpec { garment, vertices: 1200, pose: pose.into(), shape: shape.into(), fabric: fabric.into(), seed };
    generate_scene(&spec, &FabricLibrary::embedded()).expect("scene")
}

/// (vertices inside the body, total energy with the metrics' weights against the closest body
/// points) of `x`.
#[allow(dead_code)] // not every test that includes this module uses both scores
pub fn score(scene: &Scene, x: &[Vec3], body: &BodyQuery) -> (usize, f64) {
    score_with(scene, x, body, &LossWeights::default())
}

/// [`score`] with the energy weighted by `w`.
pub fn score_with(scene: &Scene, x: &[Vec3], body: &BodyQuery, w: &LossWeights) -> (usize, f64) {
    let cps = body.closest_many(x).expect("finite");
    let contacts: Vec<BodyContact> = cps.iter().map(BodyContact::from).collect();
    let targets = pin_targets(scene).expect("pins");
    let input = EnergyInput { x, pins: &scene.pins, pin_targets: &targets, contacts: &contacts, weights: w };
    let e = physics_terms(&scene.garment, &scene.fabric, &input).weighted_sum(&w.gamma);
    (cps.iter().filter(|c| c.signed_distance < 0.0).count(), e)
}
