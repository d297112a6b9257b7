use std::collections::BTreeMap;
use std::path::Path;
use std::sync::OnceLock;
use std::time::Instant;

use gensim_arap::{ArapConfig, HandleBinding, align_releasing, bind_to_body, lbs_frames, lbs_skinned, place_bindings};
use gensim_mesh::{BodyQuery, TriMesh, Vec3, write_obj};
use gensim_metrics::{DrapeMetrics, MetricContext, drape_metrics};
use gensim_scene::{FabricLibrary, Scene};

use gensim_refine::{GarmentRefiner, RefineConfig, push_out};

use crate::{Alignment, DrapeError, DrapeInput, DrapeReport, PenGuardReport, PenRuntime, Stages, guard_correction};

/// Everything a drape needs besides its input.
#[derive(Debug, Clone)]
pub struct DrapeOptions<'a> {
    pub stages: Stages,
    pub arap: ArapConfig,
    /// The network, required when `stages.pen`.
    pub pen: Option<&'a PenRuntime>,
    /// Accept the network's correction only as far as it helps ([`guard_correction`]).
    pub pen_guard: bool,
    pub refine: RefineConfig,
    /// After refinement, move the vertices left inside the body out of it ([`push_out`]).
    pub push_out: bool,
}

impl<'a> DrapeOptions<'a> {
    pub fn new(stages: Stages, pen: Option<&'a PenRuntime>) -> Self {
        Self {
            stages,
            arap: ArapConfig::default(),
            pen,
            pen_guard: true,
            refine: RefineConfig::default(),
            push_out: true,
        }
    }
}

/// What the stages produced.
#[derive(Debug, Clone)]
pub struct StagesResult {
    pub positions: Vec<Vec3>,
    pub n_handles: usize,
    /// ARAP energy at the end of each step (ARAP only).
    pub arap_step_energies: Option<Vec<f64>>,
    /// Milliseconds per stage run (`lbs` or `arap`, `pen`, `pen_guard`, `refine`).
    pub stage_ms: BTreeMap<String, f64>,
    /// What the PEN guard did (when the network ran with it).
    pub pen_guard: Option<PenGuardReport>,
}

/// Loads the inputs, runs the stages, measures, and writes the draped garment to `out` (when
/// given). Returns the report and the draped garment.
pub fn drape(
    input: &DrapeInput,
    fabrics: &FabricLibrary,
    opts: &DrapeOptions<'_>,
    out: Option<&Path>,
) -> Result<(DrapeReport, TriMesh), DrapeError> {
    let t0 = Instant::now();
    let scene = input.load(fabrics, opts.stages.alignment == Alignment::Lbs)?;
    let mut stage_ms = BTreeMap::new();
    stage_ms.insert("load".to_string(), ms(t0));
    let (result, body) = run_stages_keeping_body(&scene, opts)?;
    stage_ms.extend(result.stage_ms);
    let draped = scene.garment.with_positions(result.positions)?;
    if let Some(path) = out {
        let t2 = Instant::now();
        write_obj(&draped, path)?;
        stage_ms.insert("write".to_string(), ms(t2));
    }
    stage_ms.insert("total".to_string(), ms(t0));
    // Metrics are not part of the timed pipeline; they reuse the stages' query of the target
    // body when there was one (the same answers as a new one, without building it again).
    let metrics = match &body {
        Some(body) => scene_metrics_on(&scene, &draped.positions, body)?,
        None => scene_metrics(&scene, &draped.positions)?,
    };
    let report = DrapeReport {
        stages: opts.stages.name(),
        stage_ms,
        n_vertices: draped.n_vertices(),
        n_handles: result.n_handles,
        metrics,
        arap_step_energies: result.arap_step_energies,
        pen_guard: result.pen_guard,
        body_repair: scene.body_repair,
    };
    Ok((report, draped))
}

/// Runs the stages on a loaded scene.
pub fn run_stages(scene: &Scene, opts: &DrapeOptions<'_>) -> Result<StagesResult, DrapeError> {
    Ok(run_stages_keeping_body(scene, opts)?.0)
}

/// [`run_stages`], and the query of the target body the network and refinement used (`None`
/// when the stages had neither).
fn run_stages_keeping_body(
    scene: &Scene,
    opts: &DrapeOptions<'_>,
) -> Result<(StagesResult, Option<BodyQuery>), DrapeError> {
    let stages = opts.stages;
    let mut stage_ms = BTreeMap::new();
    // The target body's query structure does not depend on the alignment: build it alongside,
    // on a thread of its own (ARAP's last step may wait for it: it queries the target body).
    let needs_body = stages.pen || stages.refine;
    let cell: OnceLock<Option<BodyQuery>> = OnceLock::new();
    let (aligned, body) = std::thread::scope(|s| {
        let builder = needs_body.then(|| {
            s.spawn(|| {
                // Whatever happens, the cell gets set, so a waiting ARAP step never hangs.
                let guard = SetOnDrop(&cell);
                let t = Instant::now();
                // Loose garments have vertices far from the body: the network's features and
                // the refinement query them.
                let built = BodyQuery::new(&scene.body_target).inspect(|q| {
                    q.prepare_far_queries();
                    if stages.refine && opts.push_out {
                        q.prepare_inside_queries();
                    }
                });
                let took = ms(t);
                match built {
                    Ok(q) => {
                        let _ = guard.0.set(Some(q));
                        Ok(took)
                    }
                    Err(e) => Err(e),
                }
            })
        });
        let t = Instant::now();
        let aligned = align(scene, opts, needs_body.then_some(&cell)).map(|a| (a, ms(t)));
        let body = builder.map(|h| h.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic)));
        (aligned, body)
    });
    // The builder returned Ok only after setting the cell.
    let body = body.map(|r| r.map(|took| (cell.into_inner().flatten(), took)));
    let ((mut positions, n_handles, energies), align_ms) = aligned?;
    stage_ms.insert(stages.alignment_name().to_string(), align_ms);
    let mut guard_report = None;
    let mut kept = None;
    if let Some(body) = body {
        let (body, query_ms) = body?;
        let body = body.ok_or_else(|| DrapeError::Invalid("the target body's query was not built".into()))?;
        // Built on the other core while the alignment ran, so not part of `pen` or `refine`.
        stage_ms.insert("body_query".to_string(), query_ms);
        let found = (stages.pen && opts.pen_guard || stages.refine).then(|| pin_targets(scene)).transpose()?;
        let finished = correct_and_refine(scene, positions, &body, found.as_deref(), opts, &opts.refine, &mut None)?;
        positions = finished.positions;
        guard_report = finished.pen_guard;
        stage_ms.extend(finished.stage_ms);
        kept = Some(body);
    }
    let result = StagesResult { positions, n_handles, arap_step_energies: energies, stage_ms, pen_guard: guard_report };
    Ok((result, kept))
}

/// The stages after the alignment on `aligned` positions: the network with its guard (when
/// `opts.stages.pen`), then refinement with `refine` (when `opts.stages.refine`), against the
/// target body's `body` query; `pin_targets` (the pins placed on the target body) is needed by
/// the guard and the refinement. `refiner`: the scene garment's refinement from an earlier
/// drape of it (made here and left there when `None`).
pub fn correct_and_refine(
    scene: &Scene,
    aligned: Vec<Vec3>,
    body: &BodyQuery,
    pin_targets: Option<&[Vec3]>,
    opts: &DrapeOptions<'_>,
    refine_cfg: &RefineConfig,
    refiner: &mut Option<GarmentRefiner>,
) -> Result<Corrected, DrapeError> {
    let mut positions = aligned;
    let mut stage_ms = BTreeMap::new();
    let mut guard_report = None;
    let mut inside = None;
    let targets = || pin_targets.ok_or_else(|| DrapeError::Invalid("the pins' targets were not given".into()));
    if opts.stages.pen {
        let rt = opts.pen.ok_or_else(|| DrapeError::Invalid("stages include pen but no model was given".into()))?;
        let t = Instant::now();
        let (corrected, contacts) = rt.correct_with_contacts(scene, &positions, body)?;
        stage_ms.insert("pen".to_string(), ms(t));
        if opts.pen_guard {
            let t = Instant::now();
            let (guarded, report) = guard_correction(scene, &positions, &corrected, targets()?, body, Some(&contacts))?;
            stage_ms.insert("pen_guard".to_string(), ms(t));
            guard_report = Some(report);
            positions = guarded;
        } else {
            positions = corrected;
        }
    }
    if opts.stages.refine {
        let t = Instant::now();
        let refiner = refiner.get_or_insert_with(|| GarmentRefiner::new(&scene.garment, &scene.fabric, &scene.pins));
        positions = refiner.refine(&positions, targets()?, body, refine_cfg)?;
        stage_ms.insert("refine".to_string(), ms(t));
        if opts.push_out {
            let t = Instant::now();
            // Where refinement's projection puts a vertex: a third of the collision margin out.
            let pushed = push_out(&mut positions, body, refine_cfg.weights.collision_margin_m.max(0.0) / 3.0)?;
            inside = Some(pushed.inside_after);
            stage_ms.insert("push_out".to_string(), ms(t));
        }
    }
    Ok(Corrected { positions, pen_guard: guard_report, stage_ms, inside })
}

/// What [`correct_and_refine`] produced.
#[derive(Debug, Clone)]
pub struct Corrected {
    pub positions: Vec<Vec3>,
    pub pen_guard: Option<PenGuardReport>,
    /// Milliseconds of `pen`, `pen_guard`, `refine` and `push_out` (those that ran).
    pub stage_ms: BTreeMap<String, f64>,
    /// The vertices of `positions` inside the body by winding number, when the push out ran
    /// (it tests them).
    pub inside: Option<Vec<usize>>,
}

/// The alignment stage: (positions, number of handles, ARAP step energies).
type Aligned = (Vec<Vec3>, usize, Option<Vec<f64>>);

/// Sets a query cell to `None` when dropped unless it was set (the builder thread's guard).
struct SetOnDrop<'a>(&'a OnceLock<Option<BodyQuery>>);

impl Drop for SetOnDrop<'_> {
    fn drop(&mut self) {
        let _ = self.0.set(None);
    }
}

/// `target_query`: the target body's query when another thread is building it (ARAP's last
/// step uses it).
fn align(
    scene: &Scene,
    opts: &DrapeOptions<'_>,
    target_query: Option<&OnceLock<Option<BodyQuery>>>,
) -> Result<Aligned, DrapeError> {
    Ok(match opts.stages.alignment {
        Alignment::Lbs => {
            let positions = match &scene.skin {
                Some(skin) => {
                    let maps: Vec<_> = (0..scene.body_template.n_vertices())
                        .map(|v| {
                            let a = skin.weights.blended_map(v, &skin.template_to_target);
                            (a.m, a.t)
                        })
                        .collect();
                    lbs_skinned(&scene.garment, &scene.body_template, &maps)?
                }
                None => lbs_frames(&scene.garment, &scene.body_template, &scene.body_target)?,
            };
            (positions, 0, None)
        }
        Alignment::Arap => {
            let (prep, result) = align_releasing(
                &scene.garment,
                &scene.body_template,
                &scene.pins,
                &scene.body_target,
                &opts.arap,
                target_query,
            )?;
            (result.positions, prep.data.handles.len(), Some(result.step_energies))
        }
    })
}

/// The pins carried by the body: each pin's binding to the template body, placed on the target.
pub fn pin_targets(scene: &Scene) -> Result<Vec<Vec3>, DrapeError> {
    let bindings = pin_bindings(scene)?;
    Ok(place_bindings(&bindings, &scene.body_target.positions, &scene.body_target.faces))
}

/// Each pin's binding to the template body (placed on a target body by `place_bindings`).
pub fn pin_bindings(scene: &Scene) -> Result<Vec<HandleBinding>, DrapeError> {
    if scene.pins.is_empty() {
        return Ok(Vec::new());
    }
    let pins: Vec<Vec3> = scene.pins.iter().filter_map(|&p| scene.garment.positions.get(p as usize).copied()).collect();
    // Only the body near the pins is searched (exact; see `BodyQuery::near`).
    let template = BodyQuery::near(&scene.body_template, &pins, 0.05)?;
    Ok(bind_to_body(&scene.garment, &scene.pins, &scene.body_template, &template)?)
}

/// Metrics of draped positions in a scene; pin targets as in [`pin_targets`].
pub fn scene_metrics(scene: &Scene, draped: &[Vec3]) -> Result<DrapeMetrics, DrapeError> {
    scene_metrics_on(scene, draped, &BodyQuery::new(&scene.body_target)?)
}

/// [`scene_metrics`] with a query of the scene's target body already built.
fn scene_metrics_on(scene: &Scene, draped: &[Vec3], body: &BodyQuery) -> Result<DrapeMetrics, DrapeError> {
    let pin_targets = pin_targets(scene)?;
    let ctx = MetricContext { fabric: &scene.fabric, pins: &scene.pins, pin_targets: &pin_targets };
    Ok(drape_metrics(&scene.garment, draped, body, &ctx)?)
}

pub(crate) fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}
