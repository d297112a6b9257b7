use gensim_losses::LossWeights;
use gensim_mesh::{BodyQuery, Vec3};
use gensim_metrics::{BodyContact, GarmentPhysics};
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
    /// After each step, a vertex behind its collision plane (the tangent plane at its closest
    /// body point, as of the last refresh) or less than a third of the collision margin in front
    /// of it is put there: the energy's collision term is a soft penalty that gravity and
    /// smoothing outweigh where cloth wraps a limb.
    pub project_out: bool,
    pub weights: LossWeights,
}

impl Default for RefineConfig {
    fn default() -> Self {
        Self { iterations: 100, step_m: 5e-4, contact_every: 10, project_out: true, weights: LossWeights::default() }
    }
}

/// Test-time refinement: minimises the physics energy the network is trained on (the six terms
/// with `cfg.weights`, in plain f64 through [`GarmentPhysics::total_and_gradient`]) directly
/// over the garment positions for K iterations from `start`, with Adam; with `project_out`,
/// each step puts the vertices that crossed their collision plane back onto it. The closest
/// body points (the collision term's planes) are constants between refreshes, every
/// `contact_every` iterations. With large K this is the project's converged reference.
pub fn refine(
    scene: &Scene,
    start: &[Vec3],
    pin_targets: &[Vec3],
    body: &BodyQuery,
    cfg: &RefineConfig,
) -> Result<Vec<Vec3>, DrapeError> {
    if start.len() != scene.garment.n_vertices() || pin_targets.len() != scene.pins.len() {
        return Err(DrapeError::Invalid(format!(
            "refinement got {} positions and {} pin targets for a garment of {} vertices and {} pins",
            start.len(),
            pin_targets.len(),
            scene.garment.n_vertices(),
            scene.pins.len()
        )));
    }
    let physics = GarmentPhysics::new(&scene.garment, &scene.fabric);
    let problem = Problem { physics: &physics, pins: &scene.pins, pin_targets, body, weights: &cfg.weights };
    let out = refine_adam(&problem, start, cfg)?;
    if out.iter().any(|p| !p.iter().all(|v| v.is_finite())) {
        return Err(DrapeError::Invalid("refinement diverged (non-finite positions)".into()));
    }
    Ok(out)
}

/// What refinement minimises.
struct Problem<'a> {
    physics: &'a GarmentPhysics,
    pins: &'a [u32],
    pin_targets: &'a [Vec3],
    body: &'a BodyQuery,
    weights: &'a LossWeights,
}

/// How far below a vertex the collision plane of a vertex beyond reach lies: no move before the
/// next refresh brings it within the margin, so its collision term stays zero, as it would
/// against its closest body point.
const FAR_PLANE_M: f64 = 1e3;

impl Problem<'_> {
    /// The closest body point and outward normal of each vertex within `reach` of the body (the
    /// collision term's planes); a plane [`FAR_PLANE_M`] below each other vertex. Searching
    /// only within reach costs a fraction of a full query for a loose garment.
    fn contacts(&self, x: &[Vec3], reach: f64) -> Result<Vec<BodyContact>, DrapeError> {
        let near = self.body.closest_many_within(x, reach)?;
        Ok(near
            .into_iter()
            .zip(x)
            .map(|(c, p)| match c {
                Some(c) => BodyContact { point: c.point, normal: c.normal },
                None => BodyContact { point: p - Vec3::y() * FAR_PLANE_M, normal: Vec3::y() },
            })
            .collect())
    }

    /// Energy and gradient at x with the collision planes of `contacts`.
    fn energy(&self, x: &[Vec3], contacts: &[BodyContact]) -> (f64, Vec<Vec3>) {
        self.physics.total_and_gradient(x, self.pins, self.pin_targets, contacts, self.weights)
    }
}

/// Adam (β = 0.9, 0.999) with the fixed step `step_m`, per coordinate, as in training.
fn refine_adam(problem: &Problem<'_>, start: &[Vec3], cfg: &RefineConfig) -> Result<Vec<Vec3>, DrapeError> {
    let (b1, b2, eps) = (0.9f64, 0.999f64, 1e-12f64);
    let mut x = start.to_vec();
    let mut m = vec![Vec3::zeros(); x.len()];
    let mut v = vec![Vec3::zeros(); x.len()];
    let every = cfg.contact_every.max(1);
    // An Adam step moves a coordinate by at most about step_m·(1 − β1)/√(1 − β2) ≈ 3.2 step_m;
    // a vertex by √3 times that. Doubled for safety, over the iterations between refreshes, plus
    // the collision margin.
    let reach = 2.0 * 3.2 * 3f64.sqrt() * cfg.step_m.abs() * every as f64 + problem.weights.collision_margin_m.max(0.0);
    // Where the projection puts a vertex: a third of the collision margin in front of its plane
    // (on the plane itself a vertex lies inside the body wherever the surface is concave).
    let clearance = problem.weights.collision_margin_m.max(0.0) / 3.0;
    let mut contacts = Vec::new();
    for it in 0..cfg.iterations {
        if it % every == 0 {
            contacts = problem.contacts(&x, reach)?;
        }
        let (_, g) = problem.energy(&x, &contacts);
        let t = (it + 1) as i32;
        let (c1, c2) = (1.0 - b1.powi(t), 1.0 - b2.powi(t));
        for (((x, g), (m, v)), c) in x.iter_mut().zip(&g).zip(m.iter_mut().zip(v.iter_mut())).zip(&contacts) {
            *m = *m * b1 + g * (1.0 - b1);
            *v = *v * b2 + g.component_mul(g) * (1.0 - b2);
            for k in 0..3 {
                x[k] -= cfg.step_m * (m[k] / c1) / ((v[k] / c2).sqrt() + eps);
            }
            if cfg.project_out {
                let height = (*x - c.point).dot(&c.normal);
                if height < clearance {
                    *x += c.normal * (clearance - height);
                }
            }
        }
    }
    Ok(x)
}
