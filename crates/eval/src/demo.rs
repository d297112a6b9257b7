use std::path::Path;

use gensim_mesh::write_obj;
use gensim_metrics::DrapeMetrics;
use gensim_scene::{FabricLibrary, GarmentType, SceneSpec, generate_scene};
use serde::Serialize;

use gensim_drape::{DrapeOptions, PenRuntime, Stages, run_stages, scene_metrics};

use crate::EvalError;

/// One garment and pipeline of the demo.
#[derive(Debug, Clone, Serialize)]
pub struct DemoGarment {
    pub garment: String,
    pub stages: String,
    pub n_vertices: usize,
    pub n_handles: usize,
    pub drape_ms: f64,
    pub metrics: DrapeMetrics,
}

impl DemoGarment {
    /// One line for a person: garment, stages, size, time and metrics.
    pub fn summary(&self) -> String {
        let m = &self.metrics;
        format!(
            "{:<10} {:<9} {} vertices, {} handles, {:.1} ms; edge error {:.2} mm, stretch p99 {:.3}, {:.2}% inside the body, energy {:.3}",
            self.garment,
            self.stages,
            self.n_vertices,
            self.n_handles,
            self.drape_ms,
            m.edge_error_mm,
            m.stretch_p99,
            m.collision_pct,
            m.energy_total
        )
    }
}

/// File-name form of a pipeline (`arap+pen` → `arap_pen`).
pub fn stages_file_name(stages: Stages) -> String {
    stages.name().replace('+', "_")
}

/// `gensim demo`: the embedded default scenes (mannequin in the walk pose, a long skirt and a
/// t-shirt, 3000 vertices each), draped by each pipeline of `stages`, written as OBJ with
/// pictures to `out_dir`. Needs no download and no file of the repository (the shipped model
/// is compiled in).
pub fn run_demo(out_dir: &Path, stages: &[Stages], pen: Option<&PenRuntime>) -> Result<Vec<DemoGarment>, EvalError> {
    std::fs::create_dir_all(out_dir)
        .map_err(|e| EvalError::Invalid(format!("cannot create {}: {e}", out_dir.display())))?;
    let fabrics = FabricLibrary::embedded();
    let mut rows = Vec::new();
    for (garment, fabric) in [(GarmentType::SkirtLong, "cotton"), (GarmentType::TShirt, "cotton")] {
        let spec = SceneSpec {
            garment,
            vertices: 3000,
            pose: "walk".into(),
            shape: "default".into(),
            fabric: fabric.into(),
            seed: 0,
        };
        let scene = generate_scene(&spec, &fabrics)?;
        let name = garment.name();
        write_obj(&scene.garment, &out_dir.join(format!("{name}_template.obj")))?;
        picture(&scene.garment, &scene.body_template, &out_dir.join(format!("{name}_template.png")))?;
        for &st in stages {
            let t = std::time::Instant::now();
            let result = run_stages(&scene, &DrapeOptions::new(st, pen))?;
            let drape_ms = t.elapsed().as_secs_f64() * 1e3;
            let draped = scene.garment.with_positions(result.positions)?;
            let metrics = scene_metrics(&scene, &draped.positions)?;
            let file = format!("{name}_{}", stages_file_name(st));
            write_obj(&draped, &out_dir.join(format!("{file}.obj")))?;
            picture(&draped, &scene.body_target, &out_dir.join(format!("{file}.png")))?;
            rows.push(DemoGarment {
                garment: name.into(),
                stages: st.name(),
                n_vertices: draped.n_vertices(),
                n_handles: result.n_handles,
                drape_ms,
                metrics,
            });
        }
        write_obj(&scene.body_target, &out_dir.join("body_walk.obj"))?;
    }
    Ok(rows)
}

/// Four views of a garment over a body.
fn picture(garment: &gensim_mesh::TriMesh, body: &gensim_mesh::TriMesh, path: &Path) -> Result<(), EvalError> {
    use gensim_render::View;
    let img = gensim_render::render_views(
        &[(garment, gensim_render::GARMENT_RGB), (body, gensim_render::BODY_RGB)],
        &[View::FRONT, View::THREE_QUARTER, View::SIDE, View::BACK],
        400,
    )
    .map_err(|e| EvalError::Invalid(e.to_string()))?;
    gensim_render::write_png(&img, path).map_err(|e| EvalError::Invalid(e.to_string()))
}
