use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

use gensim_arap::{ArapConfig, bind_to_body, lbs_frames, lbs_skinned, place_bindings, prepare_arap, run_arap};
use gensim_mesh::{BodyQuery, TriMesh, Vec3, write_obj};
use gensim_metrics::{DrapeMetrics, MetricContext, drape_metrics};
use gensim_scene::{FabricLibrary, Scene};

use crate::{DrapeError, DrapeInput, DrapeReport, Stages};

/// Loads the inputs, runs the stages, measures, and writes the draped garment to `out` (when
/// given). Returns the report and the draped garment.
pub fn drape(
    input: &DrapeInput,
    fabrics: &FabricLibrary,
    stages: Stages,
    arap: &ArapConfig,
    out: Option<&Path>,
) -> Result<(DrapeReport, TriMesh), DrapeError> {
    let t0 = Instant::now();
    let scene = input.load(fabrics)?;
    let mut stage_ms = BTreeMap::new();
    stage_ms.insert("load".to_string(), ms(t0));
    let t1 = Instant::now();
    let (positions, n_handles, energies) = run_stages(&scene, stages, arap)?;
    stage_ms.insert(stages.name().to_string(), ms(t1));
    let draped = scene.garment.with_positions(positions)?;
    if let Some(path) = out {
        let t2 = Instant::now();
        write_obj(&draped, path)?;
        stage_ms.insert("write".to_string(), ms(t2));
    }
    stage_ms.insert("total".to_string(), ms(t0));
    // Metrics are not part of the timed pipeline.
    let metrics = scene_metrics(&scene, &draped.positions)?;
    let report = DrapeReport {
        stages: stages.name().into(),
        stage_ms,
        n_vertices: draped.n_vertices(),
        n_handles,
        metrics,
        arap_step_energies: energies,
    };
    Ok((report, draped))
}

/// Runs the alignment stages on a loaded scene: (positions, handle count, ARAP step energies).
pub fn run_stages(
    scene: &Scene,
    stages: Stages,
    arap: &ArapConfig,
) -> Result<(Vec<Vec3>, usize, Option<Vec<f64>>), DrapeError> {
    match stages {
        Stages::Lbs => {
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
            Ok((positions, 0, None))
        }
        Stages::Arap => {
            let prep = prepare_arap(&scene.garment, &scene.body_template, &scene.pins, arap)?;
            let result = run_arap(&prep, &scene.body_target, arap)?;
            Ok((result.positions, prep.data.handles.len(), Some(result.step_energies)))
        }
    }
}

/// Metrics of draped positions in a scene; pin targets are the pins carried by the body (their
/// binding to the template body, placed on the target body).
pub fn scene_metrics(scene: &Scene, draped: &[Vec3]) -> Result<DrapeMetrics, DrapeError> {
    let template = BodyQuery::new(&scene.body_template)?;
    let bindings = bind_to_body(&scene.garment, &scene.pins, &scene.body_template, &template)?;
    let pin_targets = place_bindings(&bindings, &scene.body_target.positions, &scene.body_target.faces);
    let body = BodyQuery::new(&scene.body_target)?;
    let ctx = MetricContext { fabric: &scene.fabric, pins: &scene.pins, pin_targets: &pin_targets };
    Ok(drape_metrics(&scene.garment, draped, &body, &ctx)?)
}

pub(crate) fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}
