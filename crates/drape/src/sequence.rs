use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;
use std::sync::mpsc::sync_channel;
use std::time::Instant;

use gensim_animation::{AnimatedMesh, MorphAnimation};
use gensim_arap::{
    ArapConfig, PreparedArap, carry_prepared, place_bindings, release_handles, run_arap_on, template_query_margin,
};
use gensim_mesh::{BodyQuery, TriMesh, Vec3, write_obj};
use gensim_metrics::{DrapeMeter, MetricContext};
use gensim_refine::GarmentRefiner;
use gensim_scene::{BodyFrames, BodyRepair, FabricLibrary, GarmentType, Scene, SceneConfig};

use crate::drape::ms;
use crate::{
    Alignment, DrapeError, DrapeOptions, FrameReport, SequenceReport, Stages, TemporalJitter, correct_and_refine,
    pin_bindings,
};

/// Where `gensim sequence` writes each frame's garment (`garment_NNNN.obj`) and generated body.
pub const FRAMES_DIR: &str = "frames";
/// The glTF binary with the body and the garment animated.
pub const ANIMATION_FILE: &str = "animation.glb";
/// Per-frame stage times and metrics, and the clip's jitter and frame rate.
pub const SEQUENCE_REPORT: &str = "report.json";
/// The contact sheet (every k-th frame in a row).
pub const CONTACT_SHEET: &str = "contact_sheet.png";

/// A body that moved farther than this (any vertex) since the previous frame is a cut: its
/// frame is draped from the template, metres.
pub const CUT_M: f64 = 0.25;
/// A warm-started frame takes one ARAP step per this much body motion (at least
/// `warm_arap_steps`), metres.
pub const WARM_STEP_M: f64 = 0.02;

/// [`SequenceOptions::restart_stretch`] by default: a p99 edge stretch this large is torn cloth,
/// beyond what any fabric holds (`docs/measurements/sequence.md`).
pub const DEFAULT_RESTART_STRETCH: f64 = 1.0;

/// A garment resting on a template body, and the bodies of a motion (the template's topology).
pub struct SequenceInput<'a> {
    pub garment: TriMesh,
    pub body_template: TriMesh,
    pub garment_type: GarmentType,
    pub fabric: String,
    /// Pinned garment vertices (`None`: found from the garment type).
    pub pins: Option<Vec<u32>>,
    pub bodies: &'a dyn BodyFrames,
}

/// How a sequence is draped.
#[derive(Debug, Clone)]
pub struct SequenceOptions<'a> {
    /// The stages and their settings, as for one drape (the first frame, and every frame when
    /// `independent`).
    pub drape: DrapeOptions<'a>,
    /// Drape every frame from the template instead of from the previous frame's drape.
    pub independent: bool,
    /// Run the network on frames warm-started from the previous one too. Off by default: there
    /// the guard kept little of its correction and the jitter was higher with it
    /// (`docs/measurements/sequence.md`); the first frame and cuts use `drape.stages`.
    pub warm_pen: bool,
    /// Refinement iterations on a frame warm-started from the previous one.
    pub warm_refine_iters: usize,
    /// Motion-aware ARAP steps that carry the previous drape to the next body.
    pub warm_arap_steps: usize,
    /// A warm frame with more than this share of its vertices inside the body (%) is draped
    /// again from the template (`None`: never).
    pub restart_inside_pct: Option<f64>,
    /// A warm frame whose 99th-percentile edge stretch |φ| exceeds this is draped again from
    /// the template, and the drape with the lower stretch kept (`None`: never). A warm frame
    /// keeps the handle release of the last frame draped from the template; once the body has
    /// moved far from that frame's pose, cloth bound to it tears (sleeves when raised arms
    /// come down).
    pub restart_stretch: Option<f64>,
    /// Every how many frames the contact sheet shows a frame (`None`: no sheet).
    pub contact_sheet_every: Option<usize>,
    /// Pixel height of the contact sheet.
    pub contact_sheet_size: usize,
}

impl<'a> SequenceOptions<'a> {
    /// The stages of a frame warm-started from the previous one: `drape.stages`, without the
    /// network unless `warm_pen`.
    pub fn warm_stages(&self) -> Stages {
        Stages { pen: self.drape.stages.pen && self.warm_pen, ..self.drape.stages }
    }

    pub fn new(drape: DrapeOptions<'a>) -> Self {
        Self {
            drape,
            independent: false,
            warm_pen: false,
            warm_refine_iters: 15,
            warm_arap_steps: 1,
            restart_inside_pct: None,
            restart_stretch: Some(DEFAULT_RESTART_STRETCH),
            contact_sheet_every: None,
            contact_sheet_size: 256,
        }
    }
}

/// Progress of a sequence.
#[derive(Debug, Clone, Copy)]
pub enum SequenceEvent {
    /// How many frames will be draped.
    Planned(usize),
    /// A frame is draped and written (its number in the clip).
    Finished(usize),
}

/// One frame's body, checked against the template and with its query built.
struct FrameBody {
    mesh: Arc<TriMesh>,
    query: Arc<BodyQuery>,
    load_ms: f64,
}

/// What passes from one frame to the next: the drape and the body it lies on.
struct Carried {
    positions: Vec<Vec3>,
    body: Arc<TriMesh>,
    query: Arc<BodyQuery>,
    /// The preparation of the last frame draped from the template, which warm frames carry.
    arap: Arc<PreparedArap>,
}

/// The frames as they are draped, for the animation, the contact sheet and the jitter.
struct Record {
    garments: Vec<Vec<[f32; 3]>>,
    bodies: Vec<Vec<[f32; 3]>>,
    jitter: Option<TemporalJitter>,
}

fn to_f32(p: &[Vec3]) -> Vec<[f32; 3]> {
    p.iter().map(|v| [v.x as f32, v.y as f32, v.z as f32]).collect()
}

/// An error and its causes on one line.
fn chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut source = e.source();
    while let Some(c) = source {
        let text = c.to_string();
        if !s.contains(&text) {
            s.push_str(": ");
            s.push_str(&text);
        }
        source = c.source();
    }
    s
}

/// Drapes every frame of `input.bodies` into `out`: `frames/garment_NNNN.obj` (and
/// `frames/body_NNNN.obj` when the bodies were generated) as each frame is done, then
/// `animation.glb`, the contact sheet when asked for, and `report.json`. Frame t starts from
/// frame t−1's drape carried to its body by motion-aware ARAP (unless `opts.independent`). A
/// frame that fails stops the sequence with an error naming it; the frames written before it
/// stay, and `report.json` records them and the error.
pub fn drape_sequence(
    input: &SequenceInput<'_>,
    fabrics: &FabricLibrary,
    opts: &SequenceOptions<'_>,
    out: &Path,
    on_event: &(dyn Fn(SequenceEvent) + Sync),
) -> Result<SequenceReport, DrapeError> {
    let t0 = Instant::now();
    if opts.drape.stages.alignment != Alignment::Arap {
        return Err(DrapeError::Invalid("a sequence starts with arap (lbs has no motion to follow)".into()));
    }
    if opts.drape.stages.pen && opts.drape.pen.is_none() {
        return Err(DrapeError::Invalid("stages include pen but no model was given".into()));
    }
    if opts.warm_arap_steps == 0 {
        return Err(DrapeError::Invalid("warm ARAP steps must be at least 1".into()));
    }
    let bodies = input.bodies;
    let n = bodies.len();
    if n == 0 {
        return Err(DrapeError::Invalid("the sequence has no frames".into()));
    }
    let frames_dir = out.join(FRAMES_DIR);
    std::fs::create_dir_all(&frames_dir)
        .map_err(|e| DrapeError::Invalid(format!("cannot create {}: {e}", frames_dir.display())))?;
    on_event(SequenceEvent::Planned(n));
    let mut report = SequenceReport::new(opts, bodies, input.garment.n_vertices(), input.body_template.n_vertices());
    let mut record = Record { garments: Vec::new(), bodies: Vec::new(), jitter: None };
    // What the template body needs (a weld, faces turned outward); every frame's body gets it
    // (a frame that opens a welded seam is an error naming it).
    let (repair, _, _) = BodyRepair::of(&input.body_template, true)?;
    let result = std::thread::scope(|s| {
        // Bodies are made, checked and queried ahead, on the other core.
        let (send, receive) = sync_channel::<Result<FrameBody, DrapeError>>(1);
        let repair = &repair;
        let frames_dir = &frames_dir;
        s.spawn(move || {
            for i in 0..n {
                let body = load_body(bodies, i, repair, frames_dir);
                let failed = body.is_err();
                if send.send(body).is_err() || failed {
                    break;
                }
            }
        });
        let next_body = |i: usize| -> Result<FrameBody, DrapeError> {
            receive.recv().unwrap_or_else(|_| {
                let frame = bodies.frame_number(i);
                Err(DrapeError::Frame { frame, message: "the body was not made".into() })
            })
        };
        let first = next_body(0)?;
        let frame0 = bodies.frame_number(0);
        let at0 = |e: DrapeError| DrapeError::Frame { frame: frame0, message: chain(&e) };
        // The first frame checks the scene as one drape would.
        let config = SceneConfig {
            garment_type: input.garment_type,
            fabric: input.fabric.clone(),
            pins: input.pins.clone(),
            generated_by: None,
        };
        let base = Scene::new(
            config,
            input.body_template.clone(),
            (*first.mesh).clone(),
            input.garment.clone(),
            fabrics,
            None,
        )
        .map_err(|e| at0(e.into()))?;
        // The template body's query around the garment, for every frame's handle release, and
        // the first frame's ARAP preparation (its handles released for its body).
        let arap_cfg = &opts.drape.arap;
        let template_query =
            BodyQuery::near(&base.body_template, &base.garment.positions, template_query_margin(arap_cfg))
                .map_err(|e| at0(e.into()))?;
        let (g, body, pins) = (&base.garment, &base.body_template, &base.pins);
        let mut first_arap = Some(Arc::new(
            release_handles(g, body, pins, &first.mesh, arap_cfg, Some(&template_query)).map_err(|e| at0(e.into()))?,
        ));
        let bindings = pin_bindings(&base).map_err(at0)?;
        let meter = DrapeMeter::new(&base.garment, &base.fabric);
        let shared =
            Shared { base: &base, template_query: &template_query, pin_bindings: &bindings, meter: &meter, opts, out };
        // The draping thread's scene: the template's, its target replaced by each frame's body.
        let mut scene = base.clone();
        // Each draped frame is written and measured on its own thread while the next drapes.
        let record = &mut record;
        let (rows, failure) = std::thread::scope(|s2| {
            let (to_writer, from_drape) = sync_channel::<Draped>(2);
            let writer = s2.spawn(|| {
                let mut rows = Vec::new();
                for d in from_drape {
                    let frame = d.frame;
                    match finish_frame(&shared, record, d) {
                        Ok(row) => {
                            on_event(SequenceEvent::Finished(frame));
                            rows.push(row);
                        }
                        Err(e) => return (rows, Some(DrapeError::Frame { frame, message: chain(&e) })),
                    }
                }
                (rows, None)
            });
            let mut carried: Option<Carried> = None;
            // The garment's physics and last preconditioner, kept from frame to frame.
            let mut refiner = None;
            let mut failure = None;
            let mut body = Some(first);
            for i in 0..n {
                let frame = bodies.frame_number(i);
                let b = match body.take() {
                    Some(b) => Ok(b),
                    None => next_body(i),
                };
                let draped = b.and_then(|b| {
                    drape_frame(&shared, &mut scene, carried.as_ref(), &mut refiner, frame, b, first_arap.take())
                        .map_err(|e| DrapeError::Frame { frame, message: chain(&e) })
                });
                match draped {
                    Ok(d) => {
                        carried = Some(Carried {
                            positions: d.positions.clone(),
                            body: d.body.clone(),
                            query: d.query.clone(),
                            arap: d.arap.clone(),
                        });
                        if to_writer.send(d).is_err() {
                            break;
                        }
                    }
                    Err(e) => {
                        failure = Some(e);
                        break;
                    }
                }
            }
            drop(to_writer);
            let (rows, write_failure) = writer
                .join()
                .unwrap_or_else(|_| (Vec::new(), Some(DrapeError::Invalid("the frame writer failed".into()))));
            (rows, write_failure.or(failure))
        });
        for row in rows {
            report.push_frame(row);
        }
        match failure {
            Some(e) => Err(e),
            None => Ok(()),
        }
    });
    report.jitter_mm = record.jitter.as_ref().and_then(TemporalJitter::mean_mm);
    if let Err(e) = result {
        report.error = Some(e.to_string());
        report.finish(t0);
        report.write(out)?;
        return Err(e);
    }
    let animation = MorphAnimation {
        meshes: vec![
            AnimatedMesh {
                name: "body".into(),
                // The frames' faces, as repaired (welded, turned out).
                faces: repair.repaired_faces().to_vec(),
                frames: record.bodies,
                rgb: [0.85, 0.72, 0.62],
            },
            AnimatedMesh {
                name: "garment".into(),
                faces: input.garment.faces.clone(),
                frames: record.garments,
                rgb: [0.25, 0.45, 0.85],
            },
        ],
        frame_time_s: bodies.frame_time_s(),
    };
    animation.write_glb(&out.join(ANIMATION_FILE)).map_err(|e| DrapeError::Invalid(e.to_string()))?;
    report.animation = Some(ANIMATION_FILE.into());
    if let Some(every) = opts.contact_sheet_every {
        write_contact_sheet(&animation, every, opts.contact_sheet_size, &out.join(CONTACT_SHEET))?;
        report.contact_sheet = Some(CONTACT_SHEET.into());
    }
    report.finish(t0);
    report.write(out)?;
    Ok(report)
}

/// Reads or makes body `i`, checks it against the template and repairs it as the template
/// (`repair`), builds its query, and writes it to `frames_dir` when it was generated.
fn load_body(
    bodies: &dyn BodyFrames,
    i: usize,
    repair: &BodyRepair,
    frames_dir: &Path,
) -> Result<FrameBody, DrapeError> {
    let t = Instant::now();
    let frame = bodies.frame_number(i);
    let at = |e: DrapeError| DrapeError::Frame { frame, message: chain(&e) };
    let raw = bodies.body(i).map_err(|e| at(e.into()))?;
    let Some(mesh) = repair.apply(&raw).map_err(|e| at(e.into()))? else {
        return Err(at(DrapeError::Invalid(format!(
            "the body has {} vertices and {} faces, not the template's topology ({} vertices, {} faces)",
            raw.n_vertices(),
            raw.n_faces(),
            repair.n_vertices(),
            repair.n_faces()
        ))));
    };
    let query = BodyQuery::new(&mesh).map_err(|e| at(e.into()))?;
    query.prepare_far_queries();
    query.prepare_inside_queries();
    if bodies.generated() {
        write_obj(&mesh, &frames_dir.join(format!("body_{frame:04}.obj"))).map_err(|e| at(e.into()))?;
    }
    Ok(FrameBody { mesh: Arc::new(mesh), query: Arc::new(query), load_ms: ms(t) })
}

/// What every frame reuses: the template scene (its target is the first frame's body), a query
/// of the template body around the garment and the pins' bindings.
struct Shared<'a> {
    base: &'a Scene,
    template_query: &'a BodyQuery,
    pin_bindings: &'a [gensim_arap::HandleBinding],
    meter: &'a DrapeMeter,
    opts: &'a SequenceOptions<'a>,
    out: &'a Path,
}

/// A draped frame on its way to the writer.
struct Draped {
    frame: usize,
    warm: bool,
    cut: bool,
    positions: Vec<Vec3>,
    body: Arc<TriMesh>,
    query: Arc<BodyQuery>,
    /// The ARAP preparation the frame was aligned with (a warm frame: the one it carried).
    arap: Arc<PreparedArap>,
    targets: Vec<Vec3>,
    stage_ms: BTreeMap<String, f64>,
    pen_guard: Option<crate::PenGuardReport>,
    /// The vertices inside the body, when the push out found them.
    inside: Option<Vec<usize>>,
}

/// Drapes one frame: from the previous frame's drape (`carried`) when warm, else from the
/// template with its handles released for this frame's body (`ready`: that preparation, when
/// already made).
fn drape_frame(
    sh: &Shared<'_>,
    scene: &mut Scene,
    carried: Option<&Carried>,
    refiner: &mut Option<GarmentRefiner>,
    frame: usize,
    body: FrameBody,
    ready: Option<Arc<PreparedArap>>,
) -> Result<Draped, DrapeError> {
    let t = Instant::now();
    let opts = sh.opts;
    let mut stage_ms = BTreeMap::new();
    stage_ms.insert("body".to_string(), body.load_ms);
    let FrameBody { mesh, query, .. } = body;
    scene.body_target = (*mesh).clone();
    let scene = &*scene;
    // The farthest any body vertex moved since the previous frame: a cut (a jump larger than
    // CUT_M, such as a clip's reference frame) starts again from the template.
    let motion = carried
        .map(|prev| prev.body.positions.iter().zip(&mesh.positions).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max));
    let cut = motion.is_some_and(|m| m > CUT_M);
    let warm = !opts.independent && motion.is_some() && !cut;
    let ta = Instant::now();
    let base = sh.base;
    let release = |mesh: &TriMesh| -> Result<Arc<PreparedArap>, DrapeError> {
        let (g, body, pins) = (&base.garment, &base.body_template, &base.pins);
        Ok(Arc::new(release_handles(g, body, pins, mesh, &opts.drape.arap, Some(sh.template_query))?))
    };
    let (aligned, mut arap) = match carried {
        Some(prev) if warm => {
            // One step per WARM_STEP_M of motion, as the template's drape takes n_itr steps.
            let steps = (motion.unwrap_or(0.0) / WARM_STEP_M).ceil() as usize;
            let n_steps = steps.clamp(opts.warm_arap_steps, opts.drape.arap.n_steps.max(opts.warm_arap_steps));
            // Without body contact: the previous drape lies outside its body, and refinement and
            // the push out keep it so; ARAP's contact pulls only fought refinement there.
            let cfg = ArapConfig { n_steps, contact_weight: 0.0, ..opts.drape.arap.clone() };
            // The handles and factored system of the last frame draped from the template, the
            // template's rest edges, starting from the previous drape, the handles bound where it
            // left them.
            let tp = Instant::now();
            let prep = carry_prepared(&prev.arap, &prev.positions, &prev.body, &prev.query)?;
            stage_ms.insert("arap_prepare".to_string(), ms(tp));
            (run_arap_on(&prep, &mesh, &cfg, &query)?.positions, prev.arap.clone())
        }
        _ => {
            let prep = match ready {
                Some(p) => p,
                None => release(&mesh)?,
            };
            (run_arap_on(&prep, &mesh, &opts.drape.arap, &query)?.positions, prep)
        }
    };
    stage_ms.insert("arap".to_string(), ms(ta));
    let targets = place_bindings(sh.pin_bindings, &mesh.positions, &mesh.faces);
    let (refine_cfg, warm_drape);
    let drape_opts = if warm {
        refine_cfg = crate::RefineConfig { iterations: opts.warm_refine_iters, ..opts.drape.refine.clone() };
        warm_drape = DrapeOptions { stages: opts.warm_stages(), ..opts.drape.clone() };
        &warm_drape
    } else {
        refine_cfg = opts.drape.refine.clone();
        &opts.drape
    };
    let done = correct_and_refine(scene, aligned, &query, Some(&targets), drape_opts, &refine_cfg, refiner)?;
    let (mut positions, mut pen_guard, mut inside) = (done.positions, done.pen_guard, done.inside);
    stage_ms.extend(done.stage_ms);
    let mut restarted = false;
    // Cloth carried inside the body stays there from frame to frame, and cloth bound by a stale
    // release tears: past either limit, the frame is draped again from the template, and the
    // fresh drape kept when it is better on what was past its limit.
    let stretch = |x: &[Vec3]| sh.meter.edges(x).stretch_p99;
    let warm_stretch = if warm && opts.restart_stretch.is_some() { stretch(&positions) } else { 0.0 };
    let too_stretched = opts.restart_stretch.is_some_and(|limit| warm_stretch > limit);
    if warm && (opts.restart_inside_pct.is_some() || too_stretched) {
        let tr = Instant::now();
        let n_inside = match opts.restart_inside_pct {
            Some(_) => inside_count(&query, &positions, inside.as_deref())?,
            None => 0,
        };
        let too_inside =
            opts.restart_inside_pct.is_some_and(|limit| n_inside as f64 * 100.0 > limit * positions.len() as f64);
        if too_inside || too_stretched {
            let prep = release(&mesh)?;
            let again = run_arap_on(&prep, &mesh, &opts.drape.arap, &query)?.positions;
            let fresh =
                correct_and_refine(scene, again, &query, Some(&targets), &opts.drape, &opts.drape.refine, refiner)?;
            let better_inside = || -> Result<bool, DrapeError> {
                Ok(inside_count(&query, &fresh.positions, fresh.inside.as_deref())? < n_inside)
            };
            let better = if too_stretched { stretch(&fresh.positions) < warm_stretch } else { better_inside()? };
            if better {
                (positions, pen_guard, inside, restarted) = (fresh.positions, fresh.pen_guard, fresh.inside, true);
                arap = prep;
            }
        }
        stage_ms.insert("restart".to_string(), ms(tr));
    }
    stage_ms.insert("drape".to_string(), ms(t));
    Ok(Draped {
        frame,
        warm: warm && !restarted,
        cut,
        positions,
        body: mesh,
        query,
        arap,
        targets,
        stage_ms,
        pen_guard,
        inside,
    })
}

/// Garment vertices inside the body (by winding number, as the metrics count them): `known`'s
/// length when the push out found them.
fn inside_count(query: &BodyQuery, positions: &[Vec3], known: Option<&[usize]>) -> Result<usize, DrapeError> {
    if let Some(known) = known {
        return Ok(known.len());
    }
    Ok(query.inside_many(positions)?.iter().filter(|&&v| v).count())
}

/// Writes a draped frame, measures it and records it for the animation and the jitter.
fn finish_frame(sh: &Shared<'_>, record: &mut Record, d: Draped) -> Result<FrameReport, DrapeError> {
    let base = sh.base;
    let mut stage_ms = d.stage_ms;
    let tw = Instant::now();
    let draped = base.garment.with_positions(d.positions)?;
    write_obj(&draped, &sh.out.join(FRAMES_DIR).join(format!("garment_{:04}.obj", d.frame)))?;
    stage_ms.insert("write".to_string(), ms(tw));
    let tm = Instant::now();
    let ctx = MetricContext { fabric: &base.fabric, pins: &base.pins, pin_targets: &d.targets };
    let metrics = sh.meter.measure(&draped.positions, &d.query, &ctx, d.inside.as_deref())?;
    match record.jitter.as_mut() {
        None => record.jitter = Some(TemporalJitter::new(&base.garment, &draped.positions, &d.body, &d.query)?),
        Some(j) if d.cut => j.cut(&base.garment, &draped.positions, &d.body, &d.query)?,
        Some(_) => {}
    }
    let jitter_mm = record.jitter.as_mut().and_then(|j| j.push(&draped.positions, &d.body));
    record.garments.push(to_f32(&draped.positions));
    record.bodies.push(to_f32(&d.body.positions));
    stage_ms.insert("metrics".to_string(), ms(tm));
    Ok(FrameReport { frame: d.frame, warm: d.warm, cut: d.cut, jitter_mm, stage_ms, metrics, pen_guard: d.pen_guard })
}

/// Every `every`-th frame of `animation` in a row, from the front.
fn write_contact_sheet(animation: &MorphAnimation, every: usize, size: usize, path: &Path) -> Result<(), DrapeError> {
    let every = every.max(1);
    let mesh_at = |m: &AnimatedMesh, k: usize, faces: &[[u32; 3]]| {
        let positions = m.frames[k].iter().map(|p| Vec3::new(p[0] as f64, p[1] as f64, p[2] as f64)).collect();
        TriMesh { positions, faces: faces.to_vec(), uvs: Vec::new(), uv_faces: Vec::new() }
    };
    let n = animation.n_frames();
    let meshes: Vec<(TriMesh, TriMesh)> = (0..n)
        .step_by(every)
        .map(|k| {
            (
                mesh_at(&animation.meshes[1], k, &animation.meshes[1].faces),
                mesh_at(&animation.meshes[0], k, &animation.meshes[0].faces),
            )
        })
        .collect();
    let tiles: Vec<Vec<(&TriMesh, [f64; 3])>> =
        meshes.iter().map(|(g, b)| vec![(g, gensim_render::GARMENT_RGB), (b, gensim_render::BODY_RGB)]).collect();
    let img = gensim_render::render_sheet(&tiles, &gensim_render::View::FRONT, size)
        .map_err(|e| DrapeError::Invalid(e.to_string()))?;
    gensim_render::write_png(&img, path).map_err(|e| DrapeError::Invalid(e.to_string()))
}
