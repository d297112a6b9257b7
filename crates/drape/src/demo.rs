use std::path::Path;

use gensim_arap::ArapConfig;
use gensim_mesh::write_obj;
use gensim_metrics::DrapeMetrics;
use gensim_scene::{FabricLibrary, GarmentType, SceneSpec, generate_scene};
use serde::Serialize;

use crate::{DrapeError, Stages, run_stages, scene_metrics};

/// One garment of the demo.
#[derive(Debug, Clone, Serialize)]
pub struct DemoGarment {
    pub garment: String,
    pub stages: String,
    pub n_vertices: usize,
    pub n_handles: usize,
    pub drape_ms: f64,
    pub metrics: DrapeMetrics,
}

/// `gensim demo`: the embedded default scenes (mannequin in the walk pose, a long skirt and a
/// t-shirt, 3000 vertices each), draped, written as OBJ with pictures to `out_dir`. Needs no
/// download and no file of the repository.
pub fn run_demo(out_dir: &Path, stages: Stages) -> Result<Vec<DemoGarment>, DrapeError> {
    std::fs::create_dir_all(out_dir)
        .map_err(|e| DrapeError::Invalid(format!("cannot create {}: {e}", out_dir.display())))?;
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
        let t = std::time::Instant::now();
        let (positions, n_handles, _) = run_stages(&scene, stages, &ArapConfig::default())?;
        let drape_ms = t.elapsed().as_secs_f64() * 1e3;
        let draped = scene.garment.with_positions(positions)?;
        let metrics = scene_metrics(&scene, &draped.positions)?;
        let name = garment.name();
        write_obj(&draped, &out_dir.join(format!("{name}_{}.obj", stages.name())))?;
        write_obj(&scene.garment, &out_dir.join(format!("{name}_template.obj")))?;
        rows.push(DemoGarment {
            garment: name.into(),
            stages: stages.name().into(),
            n_vertices: draped.n_vertices(),
            n_handles,
            drape_ms,
            metrics,
        });
        let pictures = [
            (format!("{name}_{}.png", stages.name()), &draped, &scene.body_target),
            (format!("{name}_template.png",), &scene.garment, &scene.body_template),
        ];
        for (file, g, b) in pictures {
            let img = gensim_render::render_views(
                &[(g, GARMENT_RGB), (b, BODY_RGB)],
                &[
                    gensim_render::View::FRONT,
                    gensim_render::View::THREE_QUARTER,
                    gensim_render::View::SIDE,
                    gensim_render::View::BACK,
                ],
                400,
            )
            .map_err(|e| DrapeError::Invalid(e.to_string()))?;
            gensim_render::write_png(&img, &out_dir.join(file)).map_err(|e| DrapeError::Invalid(e.to_string()))?;
        }
    }
    write_obj(
        &generate_scene(
            &SceneSpec {
                garment: GarmentType::SkirtLong,
                vertices: 800,
                pose: "walk".into(),
                shape: "default".into(),
                fabric: "cotton".into(),
                seed: 0,
            },
            &fabrics,
        )?
        .body_target,
        &out_dir.join("body_walk.obj"),
    )?;
    Ok(rows)
}

/// Garment colour in pictures (RGB, 0..1).
pub const GARMENT_RGB: [f64; 3] = [0.25, 0.45, 0.85];
/// Body colour in pictures.
pub const BODY_RGB: [f64; 3] = [0.85, 0.72, 0.62];
