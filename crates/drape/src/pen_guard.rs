use gensim_mesh::{BodyQuery, ClosestPoint, Topology, Vec3};
use gensim_physics::{BodyContact, EnergyInput, GarmentPhysics, LossWeights};
use gensim_scene::Scene;
use serde::Serialize;

use crate::DrapeError;

/// Fractions of the network's correction the guard weighs, besides 0 (the alignment itself).
pub const GUARD_SCALES: [f64; 3] = [1.0, 0.5, 0.25];

/// Bisection steps of the guard: a vertex that a correction would carry into the body keeps
/// the largest fraction of it found to leave it outside, to 1/2⁵.
pub const GUARD_BISECTIONS: usize = 5;

/// Rings of neighbours over which the local candidate's correction fades to zero.
pub const GUARD_LOCAL_RINGS: usize = 2;

/// A garment vertex's closest body point: where, the outward normal there, the signed
/// distance (negative inside the body) and the face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceContact {
    pub point: Vec3,
    pub normal: Vec3,
    pub signed_distance: f64,
    pub face: u32,
}

impl From<ClosestPoint> for SurfaceContact {
    fn from(c: ClosestPoint) -> Self {
        Self { point: c.point, normal: c.normal, signed_distance: c.signed_distance, face: c.face }
    }
}

/// A candidate of the guard: how much of the network's correction it keeps, where.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum GuardCandidate {
    /// The alignment itself (none of the correction).
    Aligned,
    /// This fraction of the correction at every vertex.
    Scaled(f64),
    /// The correction at the vertices the alignment left inside the body, fading to zero over
    /// [`GUARD_LOCAL_RINGS`] rings of neighbours: the network's fix of the penetrations only.
    Local,
}

/// What the guard did to the network's correction (in `gensim drape --json`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PenGuardReport {
    /// The candidate kept.
    pub candidate: GuardCandidate,
    /// Vertices whose correction was shortened because it carried them into the body.
    pub held_vertices: usize,
    /// Vertices inside the body, at the alignment and in the result.
    pub inside_aligned: usize,
    pub inside: usize,
    /// Total physics energy (the six terms with the default weights, as `drape --json`
    /// reports it), at the alignment and of the result.
    pub energy_aligned: f64,
    pub energy: f64,
}

impl PenGuardReport {
    /// The network's correction kept whole: all of it, at every vertex.
    pub fn kept_whole(&self) -> bool {
        self.candidate == GuardCandidate::Scaled(1.0) && self.held_vertices == 0
    }
}

/// The PEN guard: keeps as much of the network's correction as helps, treating penetration of
/// the body as the harder constraint and the physics energy as the objective.
///
/// 1. *No vertex carried into the body.* The decoder already builds each displacement so that
///    it does not point into the local body surface (the closest face); a long one can still
///    end inside the body (behind a fold, in the other leg). A vertex outside the body at the
///    alignment and inside it after a correction gets the largest fraction of its displacement
///    that leaves it outside ([`GUARD_BISECTIONS`] bisection steps; fraction 0 is its aligned
///    position). Vertices inside at the alignment keep their displacement.
/// 2. *Fewest vertices inside, then least energy.* The candidates ([`GuardCandidate`]) are the
///    correction scaled by each of [`GUARD_SCALES`], the correction kept only around the
///    vertices the alignment left inside the body, each held as in 1, and the alignment itself.
///    The result is the candidate with the fewest vertices inside the body and, among those,
///    the lowest total energy (ties: the earlier candidate, in that order).
///
/// So a drape with the network never has more vertices inside the body than its alignment, and
/// never more energy unless it has fewer vertices inside; it is the network's output (scale 1)
/// whenever that is already the best candidate. Cost: one body query per candidate of the
/// vertices it moves (the alignment's closest points come with `aligned_contacts`, or one more
/// query), and five energy evaluations.
///
/// # Parameters
/// - `aligned`, `corrected`: in, #V positions (the alignment, the network's output).
/// - `pin_targets`: in, the pins' targets on the target body ([`crate::pin_targets`]).
/// - `body`: in, the target body's query.
/// - `aligned_contacts`: in, the closest body points of `aligned` when already known (the
///   network's features find them: [`crate::PenRuntime::correct_with_contacts`]); queried when
///   `None` (or of another length).
pub fn guard_correction(
    scene: &Scene,
    aligned: &[Vec3],
    corrected: &[Vec3],
    pin_targets: &[Vec3],
    body: &BodyQuery,
    aligned_contacts: Option<&[SurfaceContact]>,
) -> Result<(Vec<Vec3>, PenGuardReport), DrapeError> {
    let n = scene.garment.n_vertices();
    if aligned.len() != n || corrected.len() != n {
        return Err(DrapeError::Invalid("the guard needs one aligned and one corrected position per vertex".into()));
    }
    // One topology for the scores and the local candidate.
    let topo = Topology::new(&scene.garment);
    let physics = GarmentPhysics::with_topology(&scene.garment, &topo, &scene.fabric);
    let w = LossWeights::default();
    let score = |x: &[Vec3], cps: &[SurfaceContact]| {
        let contacts: Vec<BodyContact> = cps.iter().map(|c| BodyContact { point: c.point, normal: c.normal }).collect();
        let input = EnergyInput { x, pins: &scene.pins, pin_targets, contacts: &contacts, weights: &w };
        let energy = physics.terms(&input).weighted_sum(&w.gamma);
        (cps.iter().filter(|c| c.signed_distance < 0.0).count(), energy)
    };
    let aligned_cps: Vec<SurfaceContact> = match aligned_contacts {
        Some(c) if c.len() == n => c.to_vec(),
        _ => body.closest_many(aligned)?.into_iter().map(SurfaceContact::from).collect(),
    };
    let (inside_aligned, energy_aligned) = score(aligned, &aligned_cps);
    // Each candidate: the fraction of the correction per vertex.
    let mut candidates: Vec<(GuardCandidate, Vec<f64>)> =
        GUARD_SCALES.iter().map(|&s| (GuardCandidate::Scaled(s), vec![s; n])).collect();
    if inside_aligned > 0 {
        candidates.push((GuardCandidate::Local, local_fraction(&topo, &aligned_cps, GUARD_LOCAL_RINGS)));
    }
    // Scored one after the other: each query already runs on both cores (scoring the candidates
    // in parallel measured no faster: guard 17.2–19.1 against 16.0–18.0 ms, 9 runs twice).
    let scored: Vec<(Vec<Vec3>, PenGuardReport)> = candidates
        .into_iter()
        .map(|(candidate, fraction)| {
            let target: Vec<Vec3> =
                aligned.iter().zip(corrected).zip(&fraction).map(|((a, c), &t)| lerp(*a, *c, t)).collect();
            let (x, cps, held_vertices) = hold_outside(aligned, &aligned_cps, &target, body)?;
            let (inside, energy) = score(&x, &cps);
            Ok((x, PenGuardReport { candidate, held_vertices, inside_aligned, inside, energy_aligned, energy }))
        })
        .collect::<Result<_, DrapeError>>()?;
    let mut best: Option<(Vec<Vec3>, PenGuardReport)> = None;
    for (x, report) in scored {
        let better = best.as_ref().is_none_or(|(_, b)| (report.inside, report.energy) < (b.inside, b.energy));
        if report.energy.is_finite() && better {
            best = Some((x, report));
        }
    }
    Ok(match best {
        Some((x, b)) if (b.inside, b.energy) <= (inside_aligned, energy_aligned) => (x, b),
        _ => (
            aligned.to_vec(),
            PenGuardReport {
                candidate: GuardCandidate::Aligned,
                held_vertices: 0,
                inside_aligned,
                inside: inside_aligned,
                energy_aligned,
                energy: energy_aligned,
            },
        ),
    })
}

/// Step 1 of [`guard_correction`]: `target` with every vertex that it moves from outside the
/// body (at `aligned`, closest points `aligned_cps`) to inside pulled back along its move to
/// the largest fraction found outside. Returns the positions, their closest body points and
/// how many were pulled back. Only the vertices that `target` moves are queried.
fn hold_outside(
    aligned: &[Vec3],
    aligned_cps: &[SurfaceContact],
    target: &[Vec3],
    body: &BodyQuery,
) -> Result<(Vec<Vec3>, Vec<SurfaceContact>, usize), DrapeError> {
    let moved: Vec<usize> = (0..target.len()).filter(|&i| target[i] != aligned[i]).collect();
    let mut cps = aligned_cps.to_vec();
    // A vertex's aligned closest face is a good first bound for its moved position.
    let points: Vec<Vec3> = moved.iter().map(|&i| target[i]).collect();
    let hints: Vec<u32> = moved.iter().map(|&i| aligned_cps[i].face).collect();
    for (&i, c) in moved.iter().zip(body.closest_many_hinted(&points, &hints)?) {
        cps[i] = c.into();
    }
    // (vertex, largest fraction known outside, smallest known inside)
    let mut held: Vec<(usize, f64, f64)> = moved
        .iter()
        .filter(|&&i| cps[i].signed_distance < 0.0 && aligned_cps[i].signed_distance >= 0.0)
        .map(|&i| (i, 0.0, 1.0))
        .collect();
    for &(i, ..) in &held {
        cps[i] = aligned_cps[i];
    }
    for _ in 0..GUARD_BISECTIONS {
        let probes: Vec<Vec3> = held.iter().map(|&(i, lo, hi)| lerp(aligned[i], target[i], 0.5 * (lo + hi))).collect();
        for (h, c) in held.iter_mut().zip(body.closest_many(&probes)?) {
            let mid = 0.5 * (h.1 + h.2);
            if c.signed_distance >= 0.0 {
                h.1 = mid;
                cps[h.0] = c.into();
            } else {
                h.2 = mid
            }
        }
    }
    let mut x = target.to_vec();
    for &(i, lo, _) in &held {
        x[i] = lerp(aligned[i], target[i], lo);
    }
    Ok((x, cps, held.len()))
}

/// Per vertex, the fraction of the correction of the [`GuardCandidate::Local`] candidate: 1 at
/// the vertices inside the body (`cps`: their closest points), falling by 1/(rings + 1) a ring
/// of neighbours, 0 beyond `rings` rings.
fn local_fraction(topo: &Topology, cps: &[SurfaceContact], rings: usize) -> Vec<f64> {
    let mut fraction = vec![0.0; cps.len()];
    let mut frontier: Vec<usize> = (0..cps.len()).filter(|&i| cps[i].signed_distance < 0.0).collect();
    let mut seen = vec![false; cps.len()];
    for &i in &frontier {
        seen[i] = true;
    }
    for ring in 0..=rings {
        let f = 1.0 - ring as f64 / (rings + 1) as f64;
        let mut next = Vec::new();
        for &i in &frontier {
            fraction[i] = f;
            for &j in topo.neighbours_of(i) {
                if !seen[j as usize] {
                    seen[j as usize] = true;
                    next.push(j as usize);
                }
            }
        }
        frontier = next;
    }
    fraction
}

/// `a + t (b − a)`, exactly `a` at t = 0 and exactly `b` at t = 1 (a kept correction is the
/// network's output to the bit).
fn lerp(a: Vec3, b: Vec3, t: f64) -> Vec3 {
    if t == 1.0 { b } else { a + (b - a) * t }
}
