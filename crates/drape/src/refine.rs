use burn::tensor::{Device, Tensor};
use gensim_losses::{
    ActiveTerms, GarmentGraph, GarmentSpec, LossInputs, LossWeights, physics_losses_of, points, positions,
};
use gensim_mesh::{BodyQuery, Vec3};
use gensim_scene::Scene;

use crate::DrapeError;

/// Settings of test-time refinement.
#[derive(Debug, Clone, PartialEq)]
pub struct RefineConfig {
    /// K, the number of gradient iterations.
    pub iterations: usize,
    /// Adam step size (metres per iteration, roughly the largest move of one vertex).
    pub step_m: f64,
    /// The closest body points (collision and contact constants) are recomputed this often.
    pub contact_every: usize,
    pub weights: LossWeights,
}

impl Default for RefineConfig {
    fn default() -> Self {
        Self { iterations: 100, step_m: 5e-4, contact_every: 10, weights: LossWeights::default() }
    }
}

/// Test-time refinement: minimises the same physics energy the network is trained on, directly
/// over the garment positions, with Adam (β = 0.9, 0.999) for K iterations from `start`. The
/// closest body points are constants of each gradient, refreshed every `contact_every`
/// iterations. With large K this is the project's converged reference.
pub fn refine(
    scene: &Scene,
    start: &[Vec3],
    pin_targets: &[Vec3],
    body: &BodyQuery,
    cfg: &RefineConfig,
    device: &Device,
) -> Result<Vec<Vec3>, DrapeError> {
    let dev = device.clone().autodiff();
    let spec = GarmentSpec { rest: &scene.garment, fabric: scene.fabric, pins: scene.pins.clone() };
    let graph = GarmentGraph::new(&[spec], &dev).map_err(|e| DrapeError::Invalid(e.to_string()))?;
    let n = start.len();
    // Positions and Adam moments live on the plain device; each gradient is taken on the
    // autodiff one.
    let mut x = positions(start, device);
    let mut m = Tensor::<2>::zeros([n, 3], device);
    let mut v = Tensor::<2>::zeros([n, 3], device);
    let (b1, b2, eps) = (0.9f64, 0.999f64, 1e-12f64);
    let mut inputs = None;
    let mut active = ActiveTerms::ALL;
    let mut current: Vec<Vec3> = start.to_vec();
    // How far a vertex can move between contact refreshes: an Adam step moves a coordinate by at
    // most about step_m·(1 − β1)/√(1 − β2) ≈ 3.2 step_m; doubled for safety.
    let reach = 2.0 * 3.2 * 3f64.sqrt() * cfg.step_m * cfg.contact_every.max(1) as f64;
    for it in 0..cfg.iterations {
        if it % cfg.contact_every.max(1) == 0 || inputs.is_none() {
            let contacts = body.closest_many(&current)?;
            // No vertex can come within the collision margin before the next refresh: the term
            // and its gradient are exactly zero until then.
            let nearest = contacts.iter().map(|c| c.signed_distance).fold(f64::INFINITY, f64::min);
            active.collision = nearest < cfg.weights.collision_margin_m + reach;
            let pts: Vec<Vec3> = contacts.iter().map(|c| c.point).collect();
            let nrm: Vec<Vec3> = contacts.iter().map(|c| c.normal).collect();
            inputs = Some(
                LossInputs::new(&graph, pin_targets, &pts, &nrm, &dev)
                    .map_err(|e| DrapeError::Invalid(e.to_string()))?,
            );
        }
        let Some(inp) = inputs.as_ref() else { break };
        let xg = x.clone().autodiff().require_grad();
        let total = physics_losses_of(&graph, xg.clone(), inp, &cfg.weights, active).total(&cfg.weights);
        let grads = total.backward();
        let Some(g) = xg.grad(&grads) else { break };
        let g = g.inner(); // [N, 3]
        m = m * b1 + g.clone() * (1.0 - b1);
        v = v * b2 + g.powi_scalar(2) * (1.0 - b2);
        let t = (it + 1) as i32;
        let mhat = m.clone() / (1.0 - b1.powi(t));
        let vhat = v.clone() / (1.0 - b2.powi(t));
        x = x - mhat / (vhat.sqrt() + eps) * cfg.step_m;
        if (it + 1) % cfg.contact_every.max(1) == 0 {
            current = points(x.clone());
        }
    }
    let out = points(x);
    if out.iter().any(|p| !p.iter().all(|v| v.is_finite())) {
        return Err(DrapeError::Invalid("refinement diverged (non-finite positions)".into()));
    }
    Ok(out)
}
