use gensim_mesh::{BodyQuery, TriMesh, Vec3};
use gensim_physics::{BodyContact, EnergyInput, GarmentPhysics, LossWeights};
use gensim_scene::{Fabric, Scene};

use crate::RefineError;
use crate::lbfgs::{Lbfgs, dot};
use crate::preconditioner::Preconditioner;
use crate::push_out::inside_and_outer_faces;

/// How refinement minimises the energy.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RefineMethod {
    /// Adam with the fixed step `step_m`, as in training.
    Adam,
    /// L-BFGS preconditioned by a fixed approximate Hessian
    /// ([`GarmentPhysics::hessian_triplets`] without smoothing, factored once), with a
    /// backtracking line search and no vertex moving more than `max_move_m` a step.
    Lbfgs,
}

impl RefineMethod {
    /// `adam` or `lbfgs`.
    pub fn parse(name: &str) -> Result<Self, RefineError> {
        match name {
            "adam" => Ok(Self::Adam),
            "lbfgs" => Ok(Self::Lbfgs),
            other => Err(RefineError::UnknownMethod(other.into())),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Self::Adam => "adam",
            Self::Lbfgs => "lbfgs",
        }
    }
}

/// Settings of test-time refinement.
#[derive(Debug, Clone, PartialEq)]
pub struct RefineConfig {
    /// K, the number of iterations (Adam: one gradient each; L-BFGS: one step each, its line
    /// search's rejected trials included in no count).
    pub iterations: usize,
    pub method: RefineMethod,
    /// Adam step size (metres per iteration, roughly the largest move of one vertex).
    pub step_m: f64,
    /// L-BFGS: the largest move of any vertex in one step, metres.
    pub max_move_m: f64,
    /// L-BFGS: remembered steps.
    pub memory: usize,
    /// The closest body points (collision and contact constants) are recomputed this often.
    pub contact_every: usize,
    /// Each step keeps every vertex that has been in front of its collision plane (the tangent
    /// plane at its closest body point) at a refresh at least a third of the collision margin in
    /// front of it: the energy's collision term is a soft penalty that gravity and smoothing
    /// outweigh where cloth wraps a limb. What has been inside the body since refinement began
    /// is left to that term (pushing it out at once would tear a stiff garment that the body
    /// passes through).
    pub project_out: bool,
    /// The vertices inside the body at the start (by winding number) take their collision
    /// planes from the body's outer surface, not their closest point (which can be on a part
    /// buried in another where the posed body passes through itself).
    pub outer_planes: bool,
    /// The energy's weights: [`refinement_weights`] by default, not quite the training energy's.
    pub weights: LossWeights,
}

/// The default K: as many as the default drape (refinement from ARAP) fits in the time the
/// drape took with the network and 75 iterations (`docs/measurements/refinement.md`).
pub const DEFAULT_ITERATIONS: usize = 100;

/// The weights of the energy refinement minimises: the training energy's, [`LossWeights::default`].
pub fn refinement_weights() -> LossWeights {
    LossWeights::default()
}

impl Default for RefineConfig {
    fn default() -> Self {
        Self {
            iterations: DEFAULT_ITERATIONS,
            method: RefineMethod::Lbfgs,
            step_m: 5e-4,
            max_move_m: 5e-3,
            memory: 10,
            contact_every: 10,
            project_out: true,
            outer_planes: true,
            weights: refinement_weights(),
        }
    }
}

/// Test-time refinement: minimises the physics energy the network is trained on (the six terms
/// with `cfg.weights`, in plain f64 through [`GarmentPhysics::total_and_gradient`]) directly
/// over the garment positions for K iterations from `start`, by preconditioned L-BFGS (the
/// default) or Adam; with `project_out`, no step carries a vertex from in front of its
/// collision plane to behind it. The closest body points (the collision term's planes)
/// are constants between refreshes, every `contact_every` iterations. With large K (L-BFGS
/// stops early once no step lowers the energy) this is the project's converged reference.
pub fn refine(
    scene: &Scene,
    start: &[Vec3],
    pin_targets: &[Vec3],
    body: &BodyQuery,
    cfg: &RefineConfig,
) -> Result<Vec<Vec3>, RefineError> {
    refine_garment(&scene.garment, &scene.fabric, &scene.pins, start, pin_targets, body, cfg)
}

/// [`refine`] of a garment given by its template, fabric and pins rather than a whole scene.
pub fn refine_garment(
    garment: &TriMesh,
    fabric: &Fabric,
    pins: &[u32],
    start: &[Vec3],
    pin_targets: &[Vec3],
    body: &BodyQuery,
    cfg: &RefineConfig,
) -> Result<Vec<Vec3>, RefineError> {
    GarmentRefiner::new(garment, fabric, pins).refine(start, pin_targets, body, cfg)
}

/// One garment's refinement kept from drape to drape (the frames of a sequence): its physics
/// and the last L-BFGS preconditioner, whose assembly and analysis the next refinement reuses
/// (it factors it again at its own start: one kept as it was made the t-shirt's clip stiffer).
pub struct GarmentRefiner {
    physics: GarmentPhysics,
    pins: Vec<u32>,
    /// The preconditioner and the weights it was built with.
    preconditioner: Option<(Preconditioner, LossWeights)>,
}

impl GarmentRefiner {
    pub fn new(garment: &TriMesh, fabric: &Fabric, pins: &[u32]) -> Self {
        Self { physics: GarmentPhysics::new(garment, fabric), pins: pins.to_vec(), preconditioner: None }
    }

    /// [`refine_garment`] of this garment from `start`.
    pub fn refine(
        &mut self,
        start: &[Vec3],
        pin_targets: &[Vec3],
        body: &BodyQuery,
        cfg: &RefineConfig,
    ) -> Result<Vec<Vec3>, RefineError> {
        let n = self.physics.n_vertices();
        if start.len() != n || pin_targets.len() != self.pins.len() {
            return Err(RefineError::Invalid(format!(
                "refinement got {} positions and {} pin targets for a garment of {n} vertices and {} pins",
                start.len(),
                pin_targets.len(),
                self.pins.len()
            )));
        }
        let find_deep = || if cfg.outer_planes && cfg.iterations > 0 { deep_vertices(body, start) } else { Ok(None) };
        let out = match cfg.method {
            RefineMethod::Adam => {
                let problem = self.problem(pin_targets, body, cfg, find_deep()?);
                refine_adam(&problem, start, cfg)?
            }
            RefineMethod::Lbfgs => {
                // The preconditioner (factored on one core) and the winding test of the deep
                // vertices (on the other), side by side.
                let kept = self.preconditioner.take().filter(|(_, w)| *w == cfg.weights).map(|(p, _)| p);
                let (physics, pins, weights) = (&self.physics, &self.pins, &cfg.weights);
                let (deep, solve) = rayon::join(find_deep, || match kept {
                    // A kept one is factored again at the start (its assembly and analysis reused).
                    Some(mut p) => p.factor(physics, start, weights).map(|()| p),
                    None => Preconditioner::new(physics, start, pins, weights),
                });
                let problem = self.problem(pin_targets, body, cfg, deep?);
                let (out, solve) = refine_lbfgs(&problem, start, cfg, solve?)?;
                self.preconditioner = Some((solve, cfg.weights));
                out
            }
        };
        if out.iter().any(|p| !p.iter().all(|v| v.is_finite())) {
            return Err(RefineError::Invalid("refinement diverged (non-finite positions)".into()));
        }
        Ok(out)
    }

    /// What this garment's refinement minimises towards `pin_targets` on `body`.
    fn problem<'a>(
        &'a self,
        pin_targets: &'a [Vec3],
        body: &'a BodyQuery,
        cfg: &'a RefineConfig,
        deep: Option<(Vec<usize>, BodyQuery)>,
    ) -> Problem<'a> {
        Problem { physics: &self.physics, pins: &self.pins, pin_targets, body, weights: &cfg.weights, deep }
    }
}

/// What refinement minimises.
struct Problem<'a> {
    physics: &'a GarmentPhysics,
    pins: &'a [u32],
    pin_targets: &'a [Vec3],
    body: &'a BodyQuery,
    weights: &'a LossWeights,
    /// The vertices inside the body at the start (by winding number) and the body's outer
    /// surface near them, whose planes they get instead of their closest body point's.
    deep: Option<(Vec<usize>, BodyQuery)>,
}

/// How far from a vertex inside the body at the start its outer-surface plane may lie, metres.
const OUTER_REACH_M: f64 = 0.05;

/// The vertices of `x` inside the body by winding number and the body's outer surface within
/// [`OUTER_REACH_M`] of them (`None` when none is inside or no outer face is that near): where
/// a posed body passes through itself, the closest point of a vertex inside can lie on a part
/// buried in another, and its plane would hold the vertex inside.
fn deep_vertices(body: &BodyQuery, x: &[Vec3]) -> Result<Option<(Vec<usize>, BodyQuery)>, RefineError> {
    let (inside, faces) = inside_and_outer_faces(body, x, OUTER_REACH_M)?;
    if inside.is_empty() {
        return Ok(None);
    }
    Ok(body.part(&faces)?.map(|outer| (inside, outer)))
}

/// Last looks with fresh planes after the iterations (each a query of the body).
const FINAL_PASSES: usize = 3;

/// The projection lifts a vertex by at most its clearance and this many of a step's largest
/// moves (see [`Problem::floors`]).
const MAX_LIFT_STEPS: f64 = 4.0;

impl Problem<'_> {
    /// The closest body point and outward normal of each vertex within `reach` of the body (the
    /// collision term's planes); a plane far below each other vertex ([`BodyContact::far_below`]). Searching
    /// only within reach costs a fraction of a full query for a loose garment.
    fn contacts(&self, x: &[Vec3], reach: f64) -> Result<Vec<BodyContact>, RefineError> {
        let all: Vec<usize> = (0..x.len()).collect();
        self.contacts_of(x, &all, reach)
    }

    /// [`Problem::contacts`] of the vertices `ids` only (in that order).
    fn contacts_of(&self, x: &[Vec3], ids: &[usize], reach: f64) -> Result<Vec<BodyContact>, RefineError> {
        let points: Vec<Vec3> = ids.iter().map(|&i| x[i]).collect();
        let mut near = self.body.closest_many_within(&points, reach)?;
        if let Some((deep, outer)) = &self.deep {
            // `deep` is in ascending order.
            let at: Vec<usize> = (0..ids.len()).filter(|&k| deep.binary_search(&ids[k]).is_ok()).collect();
            if !at.is_empty() {
                let deep_points: Vec<Vec3> = at.iter().map(|&k| points[k]).collect();
                for (&k, c) in at.iter().zip(outer.closest_many(&deep_points)?) {
                    near[k] = Some(c);
                }
            }
        }
        Ok(near
            .into_iter()
            .zip(&points)
            .map(|(c, p)| match c {
                Some(c) => BodyContact::from(&c),
                None => BodyContact::far_below(p),
            })
            .collect())
    }

    /// Per vertex, the least height in front of its collision plane the projection keeps: the
    /// clearance for a vertex that has been in front of its plane at this or an earlier refresh
    /// (`outside`, updated here) and is now no deeper than `max_lift` behind it; `None` for one
    /// inside the body since refinement began, or deeper than `max_lift`, which the soft
    /// collision term alone pushes out. A vertex that deep has not slid through a concave part
    /// of the body since the last refresh: its closest point has jumped to another part where
    /// the posed body intersects itself (an arm pressed into the torso), and lifting it there
    /// stretched the cloth by centimetres at every refresh, raising the energy refinement
    /// lowers.
    fn floors(
        x: &[Vec3],
        contacts: &[BodyContact],
        clearance: f64,
        max_lift: f64,
        outside: &mut [bool],
    ) -> Vec<Option<f64>> {
        x.iter()
            .zip(contacts)
            .zip(outside.iter_mut())
            .map(|((x, c), out)| {
                let height = (*x - c.point).dot(&c.normal);
                *out |= height >= 0.0;
                (*out && height >= -max_lift).then_some(clearance)
            })
            .collect()
    }

    /// The vertices resting on their floors (within 1e-9 m) whose gradient `g` (flat, 3 per
    /// vertex) points out of their planes, so that a descent step would push them in; with
    /// their planes' normals.
    fn resting(x: &[Vec3], g: &[f64], contacts: &[BodyContact], floors: &[Option<f64>]) -> Vec<(usize, Vec3)> {
        x.iter()
            .zip(contacts)
            .zip(floors)
            .zip(g.chunks_exact(3))
            .enumerate()
            .filter_map(|(i, (((x, c), floor), g))| {
                let floor = (*floor)?;
                let pushes_in = Vec3::new(g[0], g[1], g[2]).dot(&c.normal) > 0.0;
                (pushes_in && (*x - c.point).dot(&c.normal) <= floor + 1e-9).then_some((i, c.normal))
            })
            .collect()
    }

    /// Lifts each vertex below its floor onto it, along its plane's normal; returns those it
    /// lifted.
    fn project(x: &mut [Vec3], contacts: &[BodyContact], floors: &[Option<f64>]) -> Vec<usize> {
        let mut lifted = Vec::new();
        for (i, ((x, c), floor)) in x.iter_mut().zip(contacts).zip(floors).enumerate() {
            if let Some(floor) = *floor {
                let height = (*x - c.point).dot(&c.normal);
                if height < floor {
                    *x += c.normal * (floor - height);
                    lifted.push(i);
                }
            }
        }
        lifted
    }

    /// After the iterations: the planes of the last refresh miss where the body is concave (a
    /// vertex sliding along one can enter a thigh), so [`FINAL_PASSES`] looks with fresh planes
    /// put back what went in.
    fn last_looks(
        &self,
        x: &mut [Vec3],
        clearance: f64,
        max_lift: f64,
        outside: &mut [bool],
    ) -> Result<(), RefineError> {
        // A look lifts only vertices within the clearance in front of their planes or at most
        // `max_lift` behind them: the body farther away needs no search.
        let reach = max_lift + clearance;
        let mut contacts = self.contacts(x, reach)?;
        for pass in 0..FINAL_PASSES {
            let floors = Problem::floors(x, &contacts, clearance, max_lift, outside);
            let lifted = Problem::project(x, &contacts, &floors);
            // A vertex's plane depends on its position alone: only those just lifted can have
            // new ones (the others' planes, floors and heights stay as they were).
            if lifted.is_empty() || pass + 1 == FINAL_PASSES {
                break;
            }
            for (i, c) in lifted.iter().zip(self.contacts_of(x, &lifted, reach)?) {
                contacts[*i] = c;
            }
        }
        Ok(())
    }

    /// The energy alone at x (bit for bit [`Problem::energy`]'s value).
    fn value(&self, x: &[Vec3], contacts: &[BodyContact]) -> f64 {
        self.physics.total(&EnergyInput {
            x,
            pins: self.pins,
            pin_targets: self.pin_targets,
            contacts,
            weights: self.weights,
        })
    }

    /// Energy and gradient at x with the collision planes of `contacts`.
    fn energy(&self, x: &[Vec3], contacts: &[BodyContact]) -> (f64, Vec<Vec3>) {
        self.physics.total_and_gradient(&EnergyInput {
            x,
            pins: self.pins,
            pin_targets: self.pin_targets,
            contacts,
            weights: self.weights,
        })
    }
}

/// Adam (β = 0.9, 0.999) with the fixed step `step_m`, per coordinate, as in training.
fn refine_adam(problem: &Problem<'_>, start: &[Vec3], cfg: &RefineConfig) -> Result<Vec<Vec3>, RefineError> {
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
    let max_lift = clearance + MAX_LIFT_STEPS * 3.2 * 3f64.sqrt() * cfg.step_m.abs();
    let (mut contacts, mut floors) = (Vec::new(), Vec::new());
    let mut outside = vec![false; start.len()];
    for it in 0..cfg.iterations {
        if it % every == 0 {
            contacts = problem.contacts(&x, reach)?;
            floors = Problem::floors(&x, &contacts, clearance, max_lift, &mut outside);
        }
        let (_, g) = problem.energy(&x, &contacts);
        let t = (it + 1) as i32;
        let (c1, c2) = (1.0 - b1.powi(t), 1.0 - b2.powi(t));
        for ((x, g), (m, v)) in x.iter_mut().zip(&g).zip(m.iter_mut().zip(v.iter_mut())) {
            *m = *m * b1 + g * (1.0 - b1);
            *v = *v * b2 + g.component_mul(g) * (1.0 - b2);
            for k in 0..3 {
                x[k] -= cfg.step_m * (m[k] / c1) / ((v[k] / c2).sqrt() + eps);
            }
        }
        if cfg.project_out {
            Problem::project(&mut x, &contacts, &floors);
        }
    }
    if cfg.project_out && cfg.iterations > 0 {
        problem.last_looks(&mut x, clearance, max_lift, &mut outside)?;
    }
    Ok(x)
}

/// L-BFGS with H0 = (H + δI)⁻¹, H the approximate Hessian at the start (a
/// [`Preconditioner`]). Each step tries the quasi-Newton step with each vertex's move bounded
/// by `max_move_m` (or, when that is no descent direction, the whole step shortened to it), and
/// halves it until the energy decreases enough (Armijo, c = 1e-4). After 12 halvings the memory
/// is cleared and the step tried again from H0 alone; when that fails too, H is factored again
/// at the current positions (once per stall), and when even that fails the energy is converged
/// to its rounding and refinement stops. With `project_out` the search is projected: each
/// trial's vertices below their floors ([`Problem::floors`]) are lifted onto them, and the
/// lifted step must lower the energy (the vertices are lifted at each refresh too, the one
/// place the energy may rise).
/// `solve`: the preconditioner factored at `start`; returns the result and the preconditioner
/// it ended with.
fn refine_lbfgs(
    problem: &Problem<'_>,
    start: &[Vec3],
    cfg: &RefineConfig,
    mut solve: Preconditioner,
) -> Result<(Vec<Vec3>, Preconditioner), RefineError> {
    let max_move = if cfg.max_move_m.is_finite() && cfg.max_move_m > 0.0 { cfg.max_move_m } else { 5e-3 };
    let every = cfg.contact_every.max(1);
    // No step moves a vertex more than max_move: one farther than this cannot come within the
    // margin before the next refresh.
    let reach = max_move * every as f64 + problem.weights.collision_margin_m.max(0.0);
    let clearance = problem.weights.collision_margin_m.max(0.0) / 3.0;
    let max_lift = clearance + MAX_LIFT_STEPS * max_move;
    // Whether the preconditioner was built at the current positions (after a stall it is built
    // again there once before refinement gives up).
    let mut fresh = true;
    let flat = |p: &[Vec3]| p.iter().flat_map(|p| [p.x, p.y, p.z]).collect::<Vec<f64>>();
    let mut x = start.to_vec();
    let mut memory = Lbfgs::new(cfg.memory);
    let (mut contacts, mut floors) = (Vec::new(), Vec::new());
    let mut outside = vec![false; start.len()];
    let (mut f, mut g) = (0.0, Vec::new());
    for it in 0..cfg.iterations {
        if it % every == 0 {
            contacts = problem.contacts(&x, reach)?;
            floors = Problem::floors(&x, &contacts, clearance, max_lift, &mut outside);
            if cfg.project_out {
                Problem::project(&mut x, &contacts, &floors);
            }
            let (fx, gx) = problem.energy(&x, &contacts);
            (f, g) = (fx, flat(&gx));
        }
        // A vertex resting on its floor that the gradient pushes into it moves along its plane:
        // the direction is taken for the gradient with those normal parts removed, and has them
        // removed too (P d for P g, P the projection per vertex: still a descent direction,
        // its slope −(Pg)ᵀ B (Pg) for the positive definite L-BFGS operator B). Without it the
        // projection undid part of every step, and the search failed at every length where a
        // stiff stretch term pulled cloth against a leg.
        let resting = if cfg.project_out { Problem::resting(&x, &g, &contacts, &floors) } else { Vec::new() };
        let pg = along_planes(&g, &resting);
        let mut d = along_planes(&memory.direction(&pg, |q| solve.solve(q)), &resting);
        let mut slope = dot(&g, &d);
        // (Written out for NaN: a NaN slope is no descent direction either.)
        if slope.is_nan() || slope >= 0.0 {
            memory.clear();
            d = along_planes(&solve.solve(&pg).iter().map(|v| -v).collect::<Vec<_>>(), &resting);
            slope = dot(&g, &d);
            if slope.is_nan() || slope >= 0.0 {
                break;
            }
        }
        let largest = d.chunks_exact(3).map(|c| (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt()).fold(0.0, f64::max);
        if !(largest > 0.0 && largest.is_finite()) {
            break;
        }
        // Each vertex's move bounded by itself, so that a few stiff vertices (slivers, a
        // garment far from its rest shape) do not shorten every other vertex's step; the
        // whole direction scaled instead when the bounded one is no descent direction.
        let bounded: Vec<f64> = d
            .chunks_exact(3)
            .flat_map(|c| {
                let len = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
                let k = if len > max_move { max_move / len } else { 1.0 };
                [c[0] * k, c[1] * k, c[2] * k]
            })
            .collect();
        let bounded_slope = dot(&g, &bounded);
        let mut t = if bounded_slope < 0.0 {
            (d, slope) = (bounded, bounded_slope);
            1.0
        } else {
            1.0f64.min(max_move / largest)
        };
        let mut accepted = None;
        for trial in 0..12 {
            let mut xn: Vec<Vec3> =
                x.iter().zip(d.chunks_exact(3)).map(|(p, d)| p + Vec3::new(d[0], d[1], d[2]) * t).collect();
            // A projected search: the step taken is the projected one, and it must lower the
            // energy enough along itself (never raise it).
            let along = if cfg.project_out {
                Problem::project(&mut xn, &contacts, &floors);
                xn.iter()
                    .zip(&x)
                    .zip(g.chunks_exact(3))
                    .map(|((a, b), g)| (a - b).dot(&Vec3::new(g[0], g[1], g[2])))
                    .sum()
            } else {
                t * slope
            };
            // The first, full-length trial: its value alone decides, and the gradient is taken
            // only if it passes (taking both at once measured no faster).
            let enough = |fnew: f64| fnew <= f + 1e-4 * along.min(0.0);
            if trial == 0 {
                if enough(problem.value(&xn, &contacts)) {
                    let (fnew, gnew) = problem.energy(&xn, &contacts);
                    accepted = Some((xn, fnew, gnew));
                    break;
                }
            } else {
                let (fnew, gnew) = problem.energy(&xn, &contacts);
                if enough(fnew) {
                    accepted = Some((xn, fnew, gnew));
                    break;
                }
            }
            t *= 0.5;
        }
        let Some((xn, fnew, gnew)) = accepted else {
            if !memory.is_empty() {
                memory.clear();
            } else if !fresh {
                // The curvature moved away from the start's (a fold, a face nearly collapsed):
                // the approximate Hessian again, here.
                solve.factor(problem.physics, &x, problem.weights)?;
                fresh = true;
            } else {
                break;
            }
            continue;
        };
        fresh = false;
        let gnew = flat(&gnew);
        let s = xn.iter().zip(&x).flat_map(|(a, b)| <[f64; 3]>::from(a - b)).collect();
        let y = gnew.iter().zip(&g).map(|(a, b)| a - b).collect();
        memory.remember(s, y);
        (x, f, g) = (xn, fnew, gnew);
    }
    if cfg.project_out && cfg.iterations > 0 {
        problem.last_looks(&mut x, clearance, max_lift, &mut outside)?;
    }
    Ok((x, solve))
}

/// `v` (flat, 3 per vertex) with the part along each listed vertex's normal removed.
fn along_planes(v: &[f64], planes: &[(usize, Vec3)]) -> Vec<f64> {
    let mut out = v.to_vec();
    for &(i, n) in planes {
        let c = &mut out[3 * i..3 * i + 3];
        let into = c[0] * n.x + c[1] * n.y + c[2] * n.z;
        for (c, n) in c.iter_mut().zip([n.x, n.y, n.z]) {
            *c -= into * n;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floors_hold_what_has_been_outside_unless_it_is_deeper_than_a_lift() {
        let up = Vec3::new(0.0, 1.0, 0.0);
        let contacts = vec![BodyContact { point: Vec3::zeros(), normal: up }; 4];
        // In front; just behind after being in front; far behind after being in front (its
        // closest point jumped to another part); behind since the start.
        let x = vec![up * 0.002, up * -0.003, up * -0.05, up * -0.003];
        let mut outside = vec![false, true, true, false];
        let floors = Problem::floors(&x, &contacts, 0.001, 0.02, &mut outside);
        assert_eq!(floors, vec![Some(0.001), Some(0.001), None, None]);
        assert_eq!(outside, vec![true, true, true, false]);
        let mut lifted = x.clone();
        Problem::project(&mut lifted, &contacts, &floors);
        assert_eq!(lifted[1], up * 0.001);
        assert_eq!((lifted[2], lifted[3]), (x[2], x[3]));
    }

    #[test]
    fn resting_vertices_pushed_in_lose_their_normal_part_only() {
        let n = Vec3::new(0.0, 1.0, 0.0);
        let contacts = vec![BodyContact { point: Vec3::zeros(), normal: n }; 3];
        let floors = vec![Some(0.001), Some(0.001), None];
        // Vertex 0 rests on its floor and the gradient pushes it in; vertex 1 rests but the
        // gradient lifts it; vertex 2 has no floor.
        let x = vec![Vec3::new(0.0, 0.001, 0.0), Vec3::new(1.0, 0.001, 0.0), Vec3::new(2.0, -0.5, 0.0)];
        let g = vec![0.3, 2.0, -0.1, 0.0, -1.0, 0.0, 0.0, 5.0, 0.0];
        let resting = Problem::resting(&x, &g, &contacts, &floors);
        assert_eq!(resting.iter().map(|r| r.0).collect::<Vec<_>>(), vec![0]);
        let pg = along_planes(&g, &resting);
        assert_eq!(pg, vec![0.3, 0.0, -0.1, 0.0, -1.0, 0.0, 0.0, 5.0, 0.0]);
        // A descent direction for P g stays one for g.
        let d: Vec<f64> = pg.iter().map(|v| -v).collect();
        assert!(dot(&g, &along_planes(&d, &resting)) < 0.0);
    }
}
