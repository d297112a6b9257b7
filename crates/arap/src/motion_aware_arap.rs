use std::sync::OnceLock;

use gensim_mesh::{BodyQuery, TriMesh, Vec3};
use nalgebra::UnitQuaternion;

use crate::{
    ArapConfig, ArapData, ArapError, ArapState, CONTACT_REACH_M, CONTACT_STEP_REACH_M, EnergyReport, HandleBinding,
    STEP_MOTION_M, arap_precompute_with, arap_solve, bind_to_body_reusing, detect_contacts, holding_handles, kabsch,
    place_bindings, push_out_of_body,
};

/// A garment prepared for motion-aware ARAP against one template body: handle bindings and the
/// factored system. Reused for any number of target bodies of the template's topology.
pub struct PreparedArap {
    pub data: ArapData,
    pub bindings: Vec<HandleBinding>,
    /// Bindings of the body-follow vertices, in the order of `data.follow`.
    pub follow_bindings: Vec<HandleBinding>,
    pub template_positions: Vec<Vec3>,
    pub body_faces: Vec<[u32; 3]>,
    /// Where ARAP starts: the garment template, or the drape a warm frame carries on.
    pub garment_rest: Vec<Vec3>,
}

/// What the alignment produced.
#[derive(Debug, Clone)]
pub struct ArapResult {
    /// #V garment positions on the target body.
    pub positions: Vec<Vec3>,
    /// ARAP energy at the end of each step (empty when the body did not move).
    pub step_energies: Vec<f64>,
    /// Energy after every iteration of every step.
    pub iteration_energies: Vec<Vec<f64>>,
}

/// Extra contact solves at the last step (each one detects the contacts again).
const FINAL_CONTACT_ROUNDS: usize = 2;

/// Places the contact bindings on the body of this step and hands them to the solver.
fn set_contacts(
    data: &ArapData,
    state: &mut ArapState,
    contacts: &[(u32, HandleBinding)],
    body_t: &TriMesh,
    cfg: &ArapConfig,
) -> Result<(), ArapError> {
    let bindings: Vec<HandleBinding> = contacts.iter().map(|c| c.1).collect();
    let targets = place_bindings(&bindings, &body_t.positions, &body_t.faces);
    let list = contacts.iter().zip(targets).map(|(c, t)| (c.0, cfg.contact_weight, t)).collect();
    state.set_contacts(data, list)
}

/// Margin beyond the handle threshold of the culled template-body query.
const BIND_MARGIN_M: f64 = 0.03;

/// How far beyond the garment's bounding box [`prepare_arap`]'s template-body query keeps the
/// body: past the handle threshold and the body-follow band, so handle, follow and pin bindings
/// stay local (answers are exact either way; see `BodyQuery::near`).
pub fn template_query_margin(cfg: &ArapConfig) -> f64 {
    (cfg.handle_threshold_m + cfg.active_follow_band()).max(cfg.handle_threshold_m + BIND_MARGIN_M)
}

/// A garment whose nearest vertex is farther than this from the template body is refused as
/// not dressed on it, metres.
pub const NOT_ON_BODY_M: f64 = 0.1;

/// Finds the handles (vertices within `cfg.handle_threshold_m` of the template body, plus
/// `pins`), binds them to the body and factors the ARAP system.
pub fn prepare_arap(
    garment: &TriMesh,
    body_template: &TriMesh,
    pins: &[u32],
    cfg: &ArapConfig,
) -> Result<PreparedArap, ArapError> {
    prepare_arap_inner(garment, body_template, pins, cfg, None, None)
}

/// [`prepare_arap`] with the handles given instead of found (besides `pins`): a garment carried
/// on from an earlier drape keeps its template's handles, where finding them again would bind
/// cloth that a limb touches to that limb.
/// `body_query`, when given, is a query of `body_template` already built (answers are exact
/// either way).
pub fn prepare_arap_with_handles(
    garment: &TriMesh,
    body_template: &TriMesh,
    body_query: Option<&BodyQuery>,
    handles: &[u32],
    pins: &[u32],
    cfg: &ArapConfig,
) -> Result<PreparedArap, ArapError> {
    prepare_arap_inner(garment, body_template, pins, cfg, Some(handles), body_query)
}

/// `prep` (a garment prepared on the template) carried on to the garment at `positions` lying on
/// `body` (an earlier drape and its body, `query` its query): the same handles, factored system
/// and rest edges ([`ArapData::starting_at`]), starting from the drape, the handles and followed
/// vertices bound to `body` where the drape left them. What a sequence's warm frame starts
/// from; nothing is factored.
pub fn carry_prepared(
    prep: &PreparedArap,
    positions: &[Vec3],
    body: &TriMesh,
    query: &BodyQuery,
) -> Result<PreparedArap, ArapError> {
    if body.n_vertices() != prep.template_positions.len() || body.faces != prep.body_faces {
        return Err(ArapError::BodyMismatch { template: prep.template_positions.len(), target: body.n_vertices() });
    }
    let data = prep.data.starting_at(positions)?;
    let garment =
        TriMesh { positions: positions.to_vec(), faces: data.faces.clone(), uvs: Vec::new(), uv_faces: Vec::new() };
    let bindings = bind_to_body_reusing(&garment, &data.handles, body, query, &[])?;
    let follow_vertices: Vec<u32> = data.follow.iter().map(|&(i, _)| data.free[i as usize]).collect();
    let follow_bindings = bind_to_body_reusing(&garment, &follow_vertices, body, query, &[])?;
    Ok(PreparedArap {
        data,
        bindings,
        follow_bindings,
        template_positions: body.positions.clone(),
        body_faces: body.faces.clone(),
        garment_rest: garment.positions,
    })
}

/// `given`, or a query of `body_template` around `garment` within [`template_query_margin`]
/// built into `own`.
fn template_query_or_own<'a>(
    given: Option<&'a BodyQuery>,
    own: &'a mut Option<BodyQuery>,
    body_template: &TriMesh,
    garment: &TriMesh,
    cfg: &ArapConfig,
) -> Result<&'a BodyQuery, ArapError> {
    match given {
        Some(q) => Ok(q),
        None => Ok(own.insert(BodyQuery::near(body_template, &garment.positions, template_query_margin(cfg))?)),
    }
}

fn prepare_arap_inner(
    garment: &TriMesh,
    body_template: &TriMesh,
    pins: &[u32],
    cfg: &ArapConfig,
    given: Option<&[u32]>,
    body_query: Option<&BodyQuery>,
) -> Result<PreparedArap, ArapError> {
    cfg.validate()?;
    garment.validate()?;
    // Only the body near the garment is searched (exact: answers beyond the box fall back to
    // the whole body); a margin past the handle threshold keeps the pins' bindings local too.
    let reach = cfg.handle_threshold_m + cfg.active_follow_band();
    let mut own = None;
    let query = template_query_or_own(body_query, &mut own, body_template, garment, cfg)?;
    // Handles: vertices within the threshold of the surface, inside or out (vertices deeper
    // inside than the threshold stay free; ARAP does not resolve collisions). Given handles
    // without a follow band need only their own closest points (found when binding them).
    let near = if given.is_some() && cfg.active_follow_band() <= 0.0 {
        Vec::new()
    } else {
        query.closest_many_within(&garment.positions, reach)?
    };
    let mut handles: Vec<u32> = match given {
        Some(h) => h.to_vec(),
        None => (0..garment.n_vertices() as u32)
            .filter(|&v| {
                near[v as usize].is_some_and(|c| {
                    c.signed_distance.abs() <= cfg.handle_threshold_m && c.signed_distance < cfg.handle_threshold_m
                })
            })
            .collect(),
    };
    for &p in pins.iter().chain(given.unwrap_or(&[])) {
        if p as usize >= garment.n_vertices() {
            return Err(ArapError::BadHandle { index: p, n_vertices: garment.n_vertices() });
        }
    }
    // A garment farther than NOT_ON_BODY_M from the template body everywhere was not fitted on
    // it (wrong units, axes, offset or body): pins alone would carry it through the air. Nearer
    // than that (a thick or loose garment), pins alone may hold it.
    if handles.is_empty() {
        let nearest_m = query
            .closest_many(&garment.positions)?
            .iter()
            .map(|c| c.signed_distance.abs())
            .fold(f64::INFINITY, f64::min);
        if nearest_m > NOT_ON_BODY_M {
            return Err(ArapError::NotOnBody { limit_m: NOT_ON_BODY_M, nearest_m });
        }
        if pins.is_empty() {
            return Err(ArapError::NoHandles { threshold_m: cfg.handle_threshold_m });
        }
    }
    handles.extend_from_slice(pins);
    handles.sort_unstable();
    handles.dedup();
    // Body follow: free vertices in a band beyond the threshold are pulled softly toward where
    // the body carries them, the pull fading linearly across the band.
    let follow: Vec<(u32, f64)> = if cfg.active_follow_band() > 0.0 {
        (0..garment.n_vertices() as u32)
            .filter_map(|v| {
                let d = near.get(v as usize).copied().flatten()?.signed_distance;
                let s = 1.0 - (d - cfg.handle_threshold_m) / cfg.active_follow_band();
                (d >= cfg.handle_threshold_m && s > 0.0).then_some((v, cfg.follow_weight * s.min(1.0)))
            })
            .collect()
    } else {
        Vec::new()
    };
    let data = arap_precompute_with(garment, &handles, &follow)?;
    // The handles and the followed vertices are within reach: their closest points are known.
    let bindings = bind_to_body_reusing(garment, &data.handles, body_template, query, &near)?;
    let follow_vertices: Vec<u32> = data.follow.iter().map(|&(i, _)| data.free[i as usize]).collect();
    let follow_bindings = bind_to_body_reusing(garment, &follow_vertices, body_template, query, &near)?;
    Ok(PreparedArap {
        data,
        bindings,
        follow_bindings,
        template_positions: body_template.positions.clone(),
        body_faces: body_template.faces.clone(),
        garment_rest: garment.positions.clone(),
    })
}

/// Moves the garment from the template body to `body_target` in `cfg.n_steps` steps (GenSim's
/// motion-aware ARAP). First the best rigid motion (R, T) of the whole body is taken out
/// (Kabsch over all body vertices) and applied to the garment: linear blending cannot carry a
/// rotation without shrinking, and ARAP converges slowly out of such a distortion. Then at step s
/// the body is the blend at t = s/n_steps between the rigidly moved template and the target,
/// the handles are placed on it, and ARAP carries the rest of the garment, warm-started from
/// step s−1. A rigidly moved body therefore moves the garment exactly rigidly.
pub fn run_arap(prep: &PreparedArap, body_target: &TriMesh, cfg: &ArapConfig) -> Result<ArapResult, ArapError> {
    run_arap_with(prep, body_target, cfg, None)
}

/// [`run_arap`] that, with body contact on, takes its last step's body query from
/// `target_query`: a query of `body_target` being built elsewhere (on another thread, for the
/// stages after ARAP); the last step waits until the cell is set, and builds its own query when
/// it holds `None`. Answers are exact either way, so the result is the same.
pub fn run_arap_with(
    prep: &PreparedArap,
    body_target: &TriMesh,
    cfg: &ArapConfig,
    target_query: Option<&OnceLock<Option<BodyQuery>>>,
) -> Result<ArapResult, ArapError> {
    run_arap_inner(prep, body_target, cfg, cfg.energy_report(), &|| target_query.and_then(|c| c.wait().as_ref()))
        .map(|(r, _)| r)
}

/// Motion-aware ARAP with handle release, from the template: [`release_handles`], then that
/// preparation aligned with `cfg`'s body contact ([`run_arap_with`], `target_query` as there).
/// Returns the preparation and its alignment.
pub fn align_releasing(
    garment: &TriMesh,
    body_template: &TriMesh,
    pins: &[u32],
    body_target: &TriMesh,
    cfg: &ArapConfig,
    target_query: Option<&OnceLock<Option<BodyQuery>>>,
) -> Result<(PreparedArap, ArapResult), ArapError> {
    let prep = release_handles(garment, body_template, pins, body_target, cfg, None)?;
    let result = run_arap_with(&prep, body_target, cfg, target_query)?;
    Ok((prep, result))
}

/// The garment prepared for `body_target` with handle release: finds the handles
/// ([`prepare_arap`]), then up to `cfg.release_rounds` times aligns without body contact (a
/// probe: the first over the whole motion, later ones settled on the target from the previous
/// probe), lets go of the handles whose edges that stretched or compressed beyond
/// `cfg.release_strain` ([`holding_handles`]) and prepares again without them. `pins` always
/// hold, and a garment whose every handle would go keeps them all. `template_query`, when
/// given, is a query of `body_template` around the garment within [`template_query_margin`]
/// (answers are exact either way; a sequence builds it once for all its frames).
pub fn release_handles(
    garment: &TriMesh,
    body_template: &TriMesh,
    pins: &[u32],
    body_target: &TriMesh,
    cfg: &ArapConfig,
    template_query: Option<&BodyQuery>,
) -> Result<PreparedArap, ArapError> {
    cfg.validate()?;
    let mut own = None;
    let query = template_query_or_own(template_query, &mut own, body_template, garment, cfg)?;
    let mut prep = prepare_arap_inner(garment, body_template, pins, cfg, None, Some(query))?;
    let probe_cfg = ArapConfig { contact_weight: 0.0, ..cfg.clone() };
    // The previous round's probe (positions, rotations), where later rounds start.
    let mut warm: Option<(Vec<Vec3>, Vec<UnitQuaternion<f64>>)> = None;
    for _ in 0..cfg.release_rounds {
        let (positions, rotations) = match warm.take() {
            None => {
                // A probe's energies are never read: none are evaluated.
                let (probe, rotations) = run_arap_inner(&prep, body_target, &probe_cfg, EnergyReport::None, &|| None)?;
                if probe.step_energies.is_empty() {
                    break; // the body did not move
                }
                (probe.positions, rotations)
            }
            Some((x, rotations)) => settle_on_target(&prep, body_target, x, rotations, cfg)?,
        };
        let kept = holding_handles(&prep, &positions, pins, cfg.release_strain);
        if kept.len() == prep.data.handles.len() || kept.is_empty() {
            break;
        }
        prep = prepare_arap_inner(garment, body_template, pins, cfg, Some(&kept), Some(query))?;
        warm = Some((positions, rotations));
    }
    Ok(prep)
}

/// [`run_arap`] whose last step queries `body_query`, a query of `body_target` already built.
pub fn run_arap_on(
    prep: &PreparedArap,
    body_target: &TriMesh,
    cfg: &ArapConfig,
    body_query: &BodyQuery,
) -> Result<ArapResult, ArapError> {
    run_arap_inner(prep, body_target, cfg, cfg.energy_report(), &|| Some(body_query)).map(|(r, _)| r)
}

/// `target_query` gives the target body's query when there is one (waiting for it if need be).
/// Also returns the per-vertex rotations of the last local step; `report` says which energies
/// the result records.
pub(crate) fn run_arap_inner<'q>(
    prep: &PreparedArap,
    body_target: &TriMesh,
    cfg: &ArapConfig,
    report: EnergyReport,
    target_query: &dyn Fn() -> Option<&'q BodyQuery>,
) -> Result<(ArapResult, Vec<UnitQuaternion<f64>>), ArapError> {
    cfg.validate()?;
    if body_target.n_vertices() != prep.template_positions.len() || body_target.faces != prep.body_faces {
        return Err(ArapError::BodyMismatch {
            template: prep.template_positions.len(),
            target: body_target.n_vertices(),
        });
    }
    let mut x = prep.garment_rest.clone();
    let still = body_target.positions.iter().zip(&prep.template_positions).all(|(a, b)| (a - b).norm() < 1e-12);
    if still {
        // The body does not move: the garment stays where it is, nothing to solve.
        let result = ArapResult { positions: x, step_energies: Vec::new(), iteration_energies: Vec::new() };
        return Ok((result, vec![UnitQuaternion::identity(); prep.garment_rest.len()]));
    }
    let pairs: Vec<(Vec3, Vec3)> =
        prep.template_positions.iter().copied().zip(body_target.positions.iter().copied()).collect();
    let (rot, shift) = kabsch(&pairs);
    let start: Vec<Vec3> = prep.template_positions.iter().map(|p| rot * p + shift).collect();
    for p in x.iter_mut() {
        *p = rot * *p + shift;
    }
    let mut state = ArapState::new(&prep.data);
    let q = UnitQuaternion::from_matrix(&rot);
    state.rotations.iter_mut().for_each(|r| *r = q);
    let mut step_energies = Vec::with_capacity(cfg.n_steps);
    let mut iteration_energies = Vec::with_capacity(cfg.n_steps);
    // The body of each step (the template's faces, cloned once).
    let mut body_t =
        TriMesh { positions: start.clone(), faces: prep.body_faces.clone(), uvs: Vec::new(), uv_faces: Vec::new() };
    // Body contact: vertices found at or inside the body after a step's solve are held in
    // front of it from the next step on; at the last step the handles are pushed out of the
    // body first, and extra solves resolve what the last one left in contact.
    let mut contacts: Vec<(u32, HandleBinding)> = Vec::new();
    let contact_on = cfg.contact_weight > 0.0;
    let fail_at = |s: usize| {
        move |e| match e {
            ArapError::NonFinite { .. } => ArapError::NonFinite { step: s },
            other => other,
        }
    };
    for s in 1..=cfg.n_steps {
        let t = s as f64 / cfg.n_steps as f64;
        let last = s == cfg.n_steps;
        if last && contact_on {
            // Exactly the target body: its query may come from elsewhere.
            body_t.positions.copy_from_slice(&body_target.positions);
        } else {
            for ((b, a), z) in body_t.positions.iter_mut().zip(&start).zip(&body_target.positions) {
                *b = a + (z - a) * t;
            }
        }
        let mut handles = place_bindings(&prep.bindings, &body_t.positions, &prep.body_faces);
        state.follow_targets = place_bindings(&prep.follow_bindings, &body_t.positions, &prep.body_faces);
        let own_query;
        let final_query: Option<&BodyQuery> = if contact_on && last {
            let query = match target_query() {
                Some(q) => q,
                None => {
                    let around: Vec<Vec3> = x.iter().chain(&handles).copied().collect();
                    own_query = BodyQuery::near(&body_t, &around, CONTACT_REACH_M + STEP_MOTION_M)?;
                    &own_query
                }
            };
            push_out_of_body(query, &mut handles, cfg.contact_margin_m)?;
            Some(query)
        } else {
            None
        };
        if contact_on {
            set_contacts(&prep.data, &mut state, &contacts, &body_t, cfg)?;
        }
        let iterations = cfg.iterations_per_step + if last { cfg.final_iterations } else { 0 };
        // Between the steps, every `contact_every_steps` steps, this step's body is queried for
        // the free vertices after the solve (shallow penetrations only); the query is built
        // while the solve runs, around the free vertices before it (a margin for their motion).
        let detect_here = contact_on && !last && s % cfg.contact_every_steps == 0;
        let before: Vec<Vec3> =
            if detect_here { prep.data.free.iter().map(|&v| x[v as usize]).collect() } else { Vec::new() };
        let (solved, step_query_built) = rayon::join(
            || arap_solve(&prep.data, &handles, &mut x, &mut state, iterations, report),
            || detect_here.then(|| BodyQuery::near(&body_t, &before, CONTACT_STEP_REACH_M + STEP_MOTION_M)),
        );
        let mut e = solved.map_err(fail_at(s))?;
        if let Some(query) = final_query {
            contacts = detect_contacts(&prep.data, &x, query, CONTACT_REACH_M, cfg)?;
            for _ in 0..FINAL_CONTACT_ROUNDS {
                if contacts.is_empty() {
                    break;
                }
                set_contacts(&prep.data, &mut state, &contacts, &body_t, cfg)?;
                e.extend(
                    arap_solve(&prep.data, &handles, &mut x, &mut state, cfg.iterations_per_step, report)
                        .map_err(fail_at(s))?,
                );
                let known: std::collections::HashSet<u32> = contacts.iter().map(|c| c.0).collect();
                let fresh: Vec<(u32, HandleBinding)> = detect_contacts(&prep.data, &x, query, CONTACT_REACH_M, cfg)?
                    .into_iter()
                    .filter(|c| !known.contains(&c.0))
                    .collect();
                if fresh.is_empty() {
                    break;
                }
                contacts.extend(fresh);
                contacts.sort_by_key(|c| c.0);
            }
        } else if let Some(query) = step_query_built {
            contacts = detect_contacts(&prep.data, &x, &query?, CONTACT_STEP_REACH_M, cfg)?;
        }
        step_energies.push(e.last().copied().unwrap_or(0.0));
        iteration_energies.push(e);
    }
    Ok((ArapResult { positions: x, step_energies, iteration_energies }, state.rotations))
}

/// ARAP without body contact at the target body only, from `x` and `rotations` (a probe of
/// an earlier handle set): `cfg.iterations_per_step + cfg.final_iterations` iterations, a
/// fraction of a probe's path through every step. Returns the positions and rotations.
pub(crate) fn settle_on_target(
    prep: &PreparedArap,
    body_target: &TriMesh,
    mut x: Vec<Vec3>,
    rotations: Vec<UnitQuaternion<f64>>,
    cfg: &ArapConfig,
) -> Result<(Vec<Vec3>, Vec<UnitQuaternion<f64>>), ArapError> {
    let mut state = ArapState::new(&prep.data);
    state.rotations = rotations;
    state.follow_targets = place_bindings(&prep.follow_bindings, &body_target.positions, &prep.body_faces);
    let handles = place_bindings(&prep.bindings, &body_target.positions, &prep.body_faces);
    let iterations = cfg.iterations_per_step + cfg.final_iterations;
    arap_solve(&prep.data, &handles, &mut x, &mut state, iterations, EnergyReport::None).map_err(|e| match e {
        ArapError::NonFinite { .. } => ArapError::NonFinite { step: cfg.n_steps },
        other => other,
    })?;
    Ok((x, state.rotations))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A drape carried on to the next frame does not hand its stretch on: ARAP from a stretched
    /// drape, on the next body, brings the cloth back to the template's edge lengths (the strip
    /// held by its pin alone, far from the body: nothing follows the skin).
    #[test]
    fn a_carried_drape_sheds_its_stretch() {
        let (g, body) = crate::test_strip::strip(0.3);
        let cfg = ArapConfig { contact_weight: 0.0, ..ArapConfig::default() };
        let prep = prepare_arap_with_handles(&g, &body, None, &[0], &[0], &cfg).expect("prepares");
        // A drape with vertex 3 pulled 3 cm out: edges 1-3 and 2-3 stretched by 30 % and 21 %.
        let mut drape = g.positions.clone();
        drape[3] += Vec3::new(0.03, 0.0, 0.0);
        let query = BodyQuery::new(&body).expect("query");
        let carried = carry_prepared(&prep, &drape, &body, &query).expect("carries");
        // The next frame's body: moved 1 cm (a still body leaves the garment where it is).
        let mut moved = body.clone();
        moved.positions.iter_mut().for_each(|p| p.x += 0.01);
        let moved_query = BodyQuery::new(&moved).expect("query");
        let next = run_arap_on(&carried, &moved, &cfg, &moved_query).expect("runs").positions;
        let worst = g.faces.iter().flat_map(|t| (0..3).map(move |k| (t[k] as usize, t[(k + 1) % 3] as usize)));
        let strain = worst
            .map(|(a, b)| ((next[a] - next[b]).norm() / (g.positions[a] - g.positions[b]).norm() - 1.0).abs())
            .fold(0.0, f64::max);
        assert!(strain < 0.01, "the carried drape kept {:.1} % stretch", 100.0 * strain);
    }
}
