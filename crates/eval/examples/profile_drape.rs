//! Where a fresh process spends the time of one `arap+pen` drape, stage by stage and inside the
//! stages, twice in one process (the second pass shows what is first-use cost).
//! `cargo run --release -p gensim-eval --example profile_drape -- SCENE_DIR`
use std::time::Instant;

use gensim_mesh::{BodyQuery, read_obj};
use gensim_pen::{PenBatch, PenSample, SampleFeatures};

/// The allocator of the `gensim` binary, so the figures match it.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::path::PathBuf::from(std::env::args().nth(1).ok_or("usage: profile_drape SCENE_DIR")?);
    let fabrics = gensim_scene::FabricLibrary::embedded();
    let t = Instant::now();
    let device = gensim_tensor::cpu_device();
    let rt = gensim_drape::PenRuntime::shipped(&device)?;
    println!("model load {:.1} ms", ms(t));
    for pass in 0..2 {
        let mut line = vec![format!("pass {pass}")];
        let mut lap = |name: &str, t: &mut Instant| {
            line.push(format!("{name} {:.1}", ms(*t)));
            *t = Instant::now();
        };
        let mut t = Instant::now();
        let _ = read_obj(&dir.join("body_template.obj"))?;
        lap("obj-body", &mut t);
        let _ = read_obj(&dir.join("garment_template.obj"))?;
        lap("obj-garment", &mut t);
        let _ = std::fs::read_to_string(dir.join("body_template.obj"))?;
        lap("read-body-text", &mut t);
        let scene = gensim_scene::Scene::load(&dir, &fabrics)?;
        lap("scene-load", &mut t);
        let cfg = gensim_arap::ArapConfig::default();
        let q0 = BodyQuery::new(&scene.body_template)?;
        lap("query-template", &mut t);
        drop(q0);
        let q1 = BodyQuery::near(&scene.body_template, &scene.garment.positions, 0.05)?;
        lap("query-template-near", &mut t);
        let near = q1.closest_many_within(&scene.garment.positions, 0.02)?;
        lap("handles", &mut t);
        let handles: Vec<u32> = (0..near.len() as u32).filter(|&v| near[v as usize].is_some()).collect();
        let _ = gensim_arap::arap_precompute(&scene.garment, &handles)?;
        lap("arap-precompute", &mut t);
        let prep = gensim_arap::prepare_arap(&scene.garment, &scene.body_template, &scene.pins, &cfg)?;
        lap("arap-prepare", &mut t);
        let arap = gensim_arap::run_arap(&prep, &scene.body_target, &cfg)?;
        lap("arap-run", &mut t);
        let body = BodyQuery::new(&scene.body_target)?;
        lap("query-target", &mut t);
        let _ = body.closest_many(&arap.positions)?;
        lap("closest-grid", &mut t);
        let sample = PenSample {
            rest: &scene.garment,
            aligned: &arap.positions,
            pins: &scene.pins,
            fabric: &scene.fabric,
            fabric_name: Some(&scene.config.fabric),
            body: &scene.body_target,
            body_query: &body,
        };
        let features = SampleFeatures::new(&sample, &rt.config)?;
        lap("features", &mut t);
        let batch = PenBatch::new(&[&features], &device)?;
        lap("batch", &mut t);
        let out = gensim_tensor::points(rt.model.forward(&batch).positions);
        lap("forward", &mut t);
        let draped = scene.garment.with_positions(out)?;
        gensim_mesh::write_obj(&draped, std::path::Path::new("/tmp/profile_drape.obj"))?;
        lap("write", &mut t);
        println!("{}", line.join("  "));
    }
    Ok(())
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}
