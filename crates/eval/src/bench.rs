use std::collections::BTreeMap;
use std::time::Instant;

use gensim_arap::{ArapConfig, prepare_arap, run_arap};
use gensim_mesh::{BodyQuery, Vec3, vertex_normals};
use gensim_scene::{FabricLibrary, GarmentType, Mannequin, SceneSpec, generate_scene};
use rand::{Rng, SeedableRng};
use serde::Serialize;

use gensim_drape::PenRuntime;

use crate::EvalError;

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// One row of a benchmark: medians over `runs` repetitions, milliseconds.
#[derive(Debug, Clone, Serialize)]
pub struct BenchRow {
    pub vertices: usize,
    pub runs: usize,
    pub median_ms: BTreeMap<String, f64>,
    /// The fastest of the runs, where a bench reports it: on a machine shared with other work
    /// the medians move with the other load, the fastest run much less.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub fastest_ms: BTreeMap<String, f64>,
    /// What else describes the case (handles, body size, ...).
    pub info: BTreeMap<String, f64>,
}

/// The benchmarks' scene: a long cotton skirt of `n` vertices, mannequin in the walk pose.
pub fn walk_skirt_scene(n: usize, fabrics: &FabricLibrary) -> Result<gensim_scene::Scene, EvalError> {
    let spec = SceneSpec {
        garment: GarmentType::SkirtLong,
        vertices: n,
        pose: "walk".into(),
        shape: "default".into(),
        fabric: "cotton".into(),
        seed: 0,
    };
    Ok(generate_scene(&spec, fabrics)?)
}

pub fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) }
}

/// `gensim bench arap`: long skirts of each size on the mannequin in the walk pose. Also times
/// the template body's query structure built over the whole body and over only the body near
/// the garment (what `prepare_arap` builds, [`BodyQuery::near`]).
pub fn bench_arap(sizes: &[usize], runs: usize, cfg: &ArapConfig) -> Result<Vec<BenchRow>, EvalError> {
    let fabrics = FabricLibrary::embedded();
    let mut rows = Vec::new();
    for &n in sizes {
        let scene = walk_skirt_scene(n, &fabrics)?;
        let (mut pre, mut solve, mut total) = (Vec::new(), Vec::new(), Vec::new());
        let (mut whole, mut near, mut near_faces) = (Vec::new(), Vec::new(), 0);
        let mut handles = 0;
        for _ in 0..runs.max(1) {
            let t = Instant::now();
            std::hint::black_box(BodyQuery::new(&scene.body_template)?);
            whole.push(ms(t));
            let t = Instant::now();
            let q = BodyQuery::near(
                &scene.body_template,
                &scene.garment.positions,
                gensim_arap::template_query_margin(cfg),
            )?;
            near.push(ms(t));
            near_faces = q.n_faces();
            let t0 = Instant::now();
            let prep = prepare_arap(&scene.garment, &scene.body_template, &scene.pins, cfg)?;
            let t1 = Instant::now();
            let r = run_arap(&prep, &scene.body_target, cfg)?;
            std::hint::black_box(&r.positions);
            pre.push(ms(t0) - ms(t1));
            solve.push(ms(t1));
            total.push(ms(t0));
            handles = prep.data.handles.len();
        }
        let median_ms = BTreeMap::from([
            ("precompute".to_string(), median(pre)),
            ("solve".to_string(), median(solve)),
            ("total".to_string(), median(total)),
            ("template_query_whole_body".to_string(), median(whole)),
            ("template_query_near_garment".to_string(), median(near)),
        ]);
        let info = BTreeMap::from([
            ("actual_vertices".to_string(), scene.garment.n_vertices() as f64),
            ("near_garment_faces".to_string(), near_faces as f64),
            ("body_faces".to_string(), scene.body_template.n_faces() as f64),
            ("handles".to_string(), handles as f64),
            ("n_steps".to_string(), cfg.n_steps as f64),
            ("body_vertices".to_string(), scene.body_target.n_vertices() as f64),
        ]);
        rows.push(BenchRow { vertices: n, runs: runs.max(1), median_ms, fastest_ms: BTreeMap::new(), info });
    }
    Ok(rows)
}

/// `gensim bench query`: closest point + signed distance for `points` points against a
/// mannequin of about `body_vertices` vertices, in several placements: a band 2 cm inside to 5 cm
/// outside the surface (unbounded search, grid and parry3d), within 1 cm of it along vertex
/// normals and above random points of faces (where garment handles live), and the band again
/// with the search bounded to 2 cm (what ARAP's handle selection runs); and the vertices of two
/// garments of about `points` vertices fitted on that body (`garment_t_shirt`,
/// `garment_skirt_long`: the drape's own workload, most of a skirt's vertices off the body in
/// empty cells). Also the cost of building the query structure, and of the BVH that the first
/// query far from the surface builds.
pub fn bench_query(points: usize, body_vertices: usize, runs: usize) -> Result<Vec<BenchRow>, EvalError> {
    // Vertex count goes as 1/h² at the canonical 0.025 m spacing (about 11k vertices).
    let spacing = (0.025 * (11_146.0 / body_vertices.max(1000) as f64).sqrt()).clamp(0.005, 0.05);
    let mannequin = Mannequin::build(spacing)?;
    let body = mannequin.mesh;
    let garment_size = points.clamp(*gensim_scene::VERTEX_RANGE.start(), *gensim_scene::VERTEX_RANGE.end());
    let garment = |kind| -> Result<Vec<Vec3>, EvalError> {
        Ok(gensim_scene::build_garment(kind, garment_size, &mannequin.shape, &body)?.mesh.positions)
    };
    let (t_shirt, skirt) = (garment(GarmentType::TShirt)?, garment(GarmentType::SkirtLong)?);
    let normals = vertex_normals(&body);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let mut sample = |lo: f64, hi: f64| -> Vec<Vec3> {
        (0..points)
            .map(|_| {
                let v = rng.random_range(0..body.n_vertices());
                body.positions[v] + normals[v] * rng.random_range(lo..hi)
            })
            .collect()
    };
    let band = sample(-0.02, 0.05);
    let near = sample(0.0, 0.01);
    // Within 1 cm above random points of random faces (where garment vertices sit; on vertex
    // normals, as above, several faces are equally near and all need the exact test). A
    // generator of their own, so the other placements stay as they were.
    let face_normal = gensim_mesh::face_normals(&body);
    let mut face_rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
    let on_faces: Vec<Vec3> = (0..points)
        .map(|_| {
            let f = face_rng.random_range(0..body.n_faces());
            let t = body.triangle(f);
            let (u, v): (f64, f64) = (face_rng.random(), face_rng.random());
            let (u, v) = if u + v > 1.0 { (1.0 - u, 1.0 - v) } else { (u, v) };
            t[0] + (t[1] - t[0]) * u + (t[2] - t[0]) * v + face_normal[f] * face_rng.random_range(0.0..0.01)
        })
        .collect();
    let band_moved: Vec<Vec3> = band
        .iter()
        .map(|p| {
            p + Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
                * 0.00058
        })
        .collect();
    let band_hints: Vec<u32> = BodyQuery::new(&body)?.closest_many(&band)?.iter().map(|c| c.face).collect();
    let mut t: BTreeMap<&str, Vec<f64>> = BTreeMap::new();
    for _ in 0..runs.max(1) {
        let t0 = Instant::now();
        let q = BodyQuery::new(&body)?;
        t.entry("build").or_default().push(ms(t0));
        // The first query far from the surface builds the BVH (lazily).
        let t5 = Instant::now();
        std::hint::black_box(q.closest_many(&[Vec3::new(0.0, 5.0, 0.0)])?);
        t.entry("far_bvh_build").or_default().push(ms(t5));
        let t1 = Instant::now();
        std::hint::black_box(q.closest_many(&band)?);
        t.entry("band_grid").or_default().push(ms(t1));
        let _ = q.closest_many_parry(&band[..1])?; // builds parry's BVH outside the timing
        let t2 = Instant::now();
        std::hint::black_box(q.closest_many_parry(&band)?);
        t.entry("band_parry").or_default().push(ms(t2));
        let t3 = Instant::now();
        std::hint::black_box(q.closest_many(&near)?);
        t.entry("near_grid").or_default().push(ms(t3));
        let t8 = Instant::now();
        std::hint::black_box(q.closest_many(&on_faces)?);
        t.entry("near_faces").or_default().push(ms(t8));
        let t4 = Instant::now();
        std::hint::black_box(q.closest_many_within(&band, 0.02)?);
        t.entry("band_within_2cm").or_default().push(ms(t4));
        // The same points moved 1 mm, each starting from its previous answer's face (what a
        // simulator's next query of a moving garment looks like).
        let t6 = Instant::now();
        std::hint::black_box(q.closest_many_hinted(&band_moved, &band_hints)?);
        t.entry("band_moved_hinted").or_default().push(ms(t6));
        let t7 = Instant::now();
        std::hint::black_box(q.closest_many(&band_moved)?);
        t.entry("band_moved").or_default().push(ms(t7));
        for (name, garment) in [("garment_t_shirt", &t_shirt), ("garment_skirt_long", &skirt)] {
            let t9 = Instant::now();
            std::hint::black_box(q.closest_many(garment)?);
            t.entry(name).or_default().push(ms(t9));
        }
        // Inside by winding number: the tree's build, then points near the surface.
        let t10 = Instant::now();
        q.prepare_inside_queries();
        t.entry("inside_build").or_default().push(ms(t10));
        let t11 = Instant::now();
        std::hint::black_box(q.inside_many(&on_faces)?);
        t.entry("inside_near_faces").or_default().push(ms(t11));
        let t12 = Instant::now();
        std::hint::black_box(q.inside_many(&skirt)?);
        t.entry("inside_garment_skirt_long").or_default().push(ms(t12));
    }
    Ok(vec![BenchRow {
        vertices: points,
        runs: runs.max(1),
        fastest_ms: t.iter().map(|(k, v)| (k.to_string(), v.iter().copied().fold(f64::INFINITY, f64::min))).collect(),
        median_ms: t.into_iter().map(|(k, v)| (k.to_string(), median(v))).collect(),
        info: BTreeMap::from([
            ("body_vertices".into(), body.n_vertices() as f64),
            ("body_faces".into(), body.n_faces() as f64),
            ("garment_t_shirt_vertices".into(), t_shirt.len() as f64),
            ("garment_skirt_long_vertices".into(), skirt.len() as f64),
        ]),
    }])
}

/// Test-time refinement from ARAP on the walk skirt, each method with `iterations` steps:
/// median and fastest wall time of `refine` (its own queries, preconditioner and steps; the
/// target body's query structure built outside the timing, as the pipeline builds it), the
/// energy it reaches (`energy_<method>`) and ARAP's (`energy_start`) in `info`.
pub fn bench_refine(sizes: &[usize], iterations: usize, runs: usize) -> Result<Vec<BenchRow>, EvalError> {
    use gensim_drape::{pin_targets, scene_metrics};
    use gensim_refine::{RefineConfig, RefineMethod, refine};
    let fabrics = FabricLibrary::embedded();
    let mut rows = Vec::new();
    for &n in sizes {
        let scene = walk_skirt_scene(n, &fabrics)?;
        let cfg = ArapConfig::default();
        let prep = prepare_arap(&scene.garment, &scene.body_template, &scene.pins, &cfg)?;
        let start = run_arap(&prep, &scene.body_target, &cfg)?.positions;
        let body = BodyQuery::new(&scene.body_target)?;
        let targets = pin_targets(&scene)?;
        let mut row = BenchRow {
            vertices: n,
            runs: runs.max(1),
            fastest_ms: BTreeMap::new(),
            median_ms: BTreeMap::new(),
            info: BTreeMap::from([
                ("actual_vertices".to_string(), scene.garment.n_vertices() as f64),
                ("iterations".to_string(), iterations as f64),
                ("energy_start".to_string(), scene_metrics(&scene, &start)?.energy_total),
            ]),
        };
        for method in [RefineMethod::Lbfgs, RefineMethod::Adam] {
            let rc = RefineConfig { iterations, method, ..RefineConfig::default() };
            let mut times = Vec::new();
            let mut x = start.clone();
            for _ in 0..runs.max(1) {
                let t0 = Instant::now();
                x = refine(&scene, &start, &targets, &body, &rc)?;
                times.push(ms(t0));
            }
            let name = method.name();
            row.fastest_ms.insert(name.to_string(), times.iter().copied().fold(f64::INFINITY, f64::min));
            row.median_ms.insert(name.to_string(), median(times));
            row.info.insert(format!("energy_{name}"), scene_metrics(&scene, &x)?.energy_total);
        }
        rows.push(row);
    }
    Ok(rows)
}

/// `gensim bench losses`: forward evaluation of the six physics losses for long skirts of each
/// size in one batch on the CPU, on burn's flex (the default) and ndarray backends, with the
/// walk-pose ARAP result as positions.
/// `setup` is building the constant graph (once per garment in training).
pub fn bench_losses(sizes: &[usize], runs: usize) -> Result<Vec<BenchRow>, EvalError> {
    use gensim_losses::{GarmentGraph, GarmentSpec, LossInputs, LossWeights, physics_losses};
    use gensim_tensor::{positions, to_vec};
    let fabrics = FabricLibrary::embedded();
    let weights = LossWeights::default();
    let mut rows = Vec::new();
    for (backend, device) in [("flex", gensim_tensor::cpu_device()), ("ndarray", gensim_tensor::ndarray_device())] {
        for &n in sizes {
            let scene = walk_skirt_scene(n, &fabrics)?;
            let cfg = ArapConfig::default();
            let prep = prepare_arap(&scene.garment, &scene.body_template, &scene.pins, &cfg)?;
            let x = run_arap(&prep, &scene.body_target, &cfg)?.positions;
            let body = BodyQuery::new(&scene.body_target)?;
            let contacts = body.closest_many(&x)?;
            let pts: Vec<Vec3> = contacts.iter().map(|c| c.point).collect();
            let nrm: Vec<Vec3> = contacts.iter().map(|c| c.normal).collect();
            let targets: Vec<Vec3> = scene.pins.iter().map(|&p| x[p as usize]).collect();
            let (mut setup, mut forward) = (Vec::new(), Vec::new());
            for _ in 0..runs.max(1) {
                let t0 = Instant::now();
                let graph = GarmentGraph::new(
                    &[GarmentSpec { rest: &scene.garment, fabric: scene.fabric, pins: scene.pins.clone() }],
                    &device,
                )
                .map_err(|e| EvalError::Invalid(e.to_string()))?;
                let inputs = LossInputs::new(&graph, &targets, &pts, &nrm, &device)
                    .map_err(|e| EvalError::Invalid(e.to_string()))?;
                let xt = positions(&x, &device);
                setup.push(ms(t0));
                let t1 = Instant::now();
                let total = physics_losses(&graph, xt, &inputs, &weights).weighted_sum(&weights.gamma);
                std::hint::black_box(to_vec(total));
                forward.push(ms(t1));
            }
            rows.push(BenchRow {
                vertices: n,
                runs: runs.max(1),
                fastest_ms: BTreeMap::new(),
                median_ms: BTreeMap::from([
                    ("setup".to_string(), median(setup)),
                    ("forward".to_string(), median(forward)),
                ]),
                info: BTreeMap::from([
                    ("actual_vertices".to_string(), scene.garment.n_vertices() as f64),
                    (format!("backend_{backend}"), 1.0),
                ]),
            });
        }
    }
    Ok(rows)
}

/// `gensim bench pen`: the network on a long skirt of each size (ARAP result of the walk pose)
/// on a mannequin built with about `body_vertices` vertices. Medians of:
/// `features` (closest body points, node/edge features, sampling and grouping, in Rust),
/// `batch` (upload to the device), `encode` (the network's geometry, node and edge encoders),
/// `forward` (the whole network, encoders included), `total` (features + batch + forward + read
/// back), `query_build` (the target body's closest-point structure with its far-point BVH,
/// built once per body), and `features_whole_body` (features without culling the body to the
/// garment's neighbourhood).
pub fn bench_pen(
    sizes: &[usize],
    body_vertices: usize,
    runs: usize,
    pen: &PenRuntime,
) -> Result<Vec<BenchRow>, EvalError> {
    use gensim_pen::{PenBatch, PenSample, SampleFeatures};
    let spacing = (0.025 * (11_146.0 / body_vertices.max(1000) as f64).sqrt()).clamp(0.005, 0.05);
    let m = Mannequin::build(spacing)?;
    let target = m.body(&m.shape, &gensim_scene::Pose::library("walk")?)?;
    let fabric = FabricLibrary::embedded().get("cotton")?;
    let cfg = ArapConfig::default();
    let mut rows = Vec::new();
    for &n in sizes {
        let g = gensim_scene::build_garment(GarmentType::SkirtLong, n, &m.shape, &m.mesh)?;
        let prep = prepare_arap(&g.mesh, &m.mesh, &g.pins, &cfg)?;
        let aligned = run_arap(&prep, &target, &cfg)?.positions;
        let mut t: BTreeMap<&str, Vec<f64>> = BTreeMap::new();
        for _ in 0..runs.max(1) {
            let t0 = Instant::now();
            let body = BodyQuery::new(&target)?;
            // As the drape pipeline does (alongside ARAP): otherwise the first far query of
            // the features would build the BVH inside their timing.
            body.prepare_far_queries();
            t.entry("query_build").or_default().push(ms(t0));
            let t1 = Instant::now();
            let sample = PenSample {
                rest: &g.mesh,
                aligned: &aligned,
                pins: &g.pins,
                fabric: &fabric,
                fabric_name: Some("cotton"),
                body: &target,
                body_query: &body,
            };
            let f = SampleFeatures::new(&sample, &pen.config)?;
            let features_ms = ms(t1);
            // What body culling saves: the same features with the whole body encoded.
            let whole = gensim_pen::PenConfig { body_margin_m: 1e3, ..pen.config.clone() };
            let t5 = Instant::now();
            std::hint::black_box(SampleFeatures::new(&sample, &whole)?);
            t.entry("features_whole_body").or_default().push(ms(t5));
            let t2 = Instant::now();
            let batch = PenBatch::new(&[&f], &pen.device)?;
            let batch_ms = ms(t2);
            let t3 = Instant::now();
            let (nodes, edges) = pen.model.encode(&batch);
            std::hint::black_box((gensim_tensor::to_vec(nodes), gensim_tensor::to_vec(edges)));
            t.entry("encode").or_default().push(ms(t3));
            let t4 = Instant::now();
            let out = gensim_tensor::to_vec(pen.model.forward(&batch).positions);
            std::hint::black_box(out);
            let forward_ms = ms(t4);
            t.entry("features").or_default().push(features_ms);
            t.entry("batch").or_default().push(batch_ms);
            t.entry("forward").or_default().push(forward_ms);
            t.entry("total").or_default().push(features_ms + batch_ms + forward_ms);
        }
        rows.push(BenchRow {
            vertices: n,
            runs: runs.max(1),
            fastest_ms: BTreeMap::new(),
            median_ms: t.into_iter().map(|(k, v)| (k.to_string(), median(v))).collect(),
            info: BTreeMap::from([
                ("actual_vertices".into(), g.mesh.n_vertices() as f64),
                ("body_vertices".into(), target.n_vertices() as f64),
                ("parameters".into(), pen.model.n_parameters() as f64),
            ]),
        });
    }
    Ok(rows)
}

/// `gensim bench sequence`: medians over whole runs of a sequence. `median_ms`: the run
/// (`sequence`), one frame of it (`frame`), and each stage's mean over the frames; `info`:
/// frames, frames per second (median), jitter and the worst frame's share inside the body.
pub fn sequence_bench_row(reports: &[gensim_drape::SequenceReport]) -> BenchRow {
    let mut median_ms = BTreeMap::new();
    let mut fastest_ms = BTreeMap::new();
    let runs: Vec<f64> = reports.iter().map(|r| r.seconds * 1e3).collect();
    median_ms.insert("sequence".to_string(), median(runs.clone()));
    fastest_ms.insert("sequence".to_string(), runs.iter().copied().fold(f64::INFINITY, f64::min));
    let frames = reports.first().map_or(0, |r| r.frames_done);
    median_ms.insert("frame".to_string(), median(runs.iter().map(|s| s / frames.max(1) as f64).collect()));
    let mut stages: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    for r in reports {
        let mut sum: BTreeMap<String, f64> = BTreeMap::new();
        for f in &r.frames {
            for (k, v) in &f.stage_ms {
                *sum.entry(k.clone()).or_default() += v;
            }
        }
        for (k, v) in sum {
            stages.entry(format!("mean_{k}")).or_default().push(v / r.frames.len().max(1) as f64);
        }
    }
    for (k, v) in stages {
        median_ms.insert(k, median(v));
    }
    let mut info = BTreeMap::new();
    info.insert("frames".to_string(), frames as f64);
    info.insert("frames_per_second".to_string(), median(reports.iter().map(|r| r.frames_per_second).collect()));
    if let Some(j) = reports.first().and_then(|r| r.jitter_mm) {
        info.insert("jitter_mm".to_string(), j);
    }
    info.insert("max_collision_pct".to_string(), reports.iter().map(|r| r.max_collision_pct).fold(0.0, f64::max));
    BenchRow { vertices: reports.first().map_or(0, |r| r.n_vertices), runs: reports.len(), median_ms, fastest_ms, info }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn query_bench_reports_a_fastest_run_no_slower_than_the_median() {
        let rows = bench_query(300, 1000, 3).expect("bench");
        let row = &rows[0];
        assert_eq!(row.runs, 3);
        assert!(row.median_ms.contains_key("near_grid") && row.median_ms.contains_key("build"));
        assert!(row.median_ms.contains_key("garment_t_shirt") && row.median_ms.contains_key("garment_skirt_long"));
        assert!(row.info["garment_t_shirt_vertices"] > 100.0);
        assert_eq!(row.fastest_ms.keys().collect::<Vec<_>>(), row.median_ms.keys().collect::<Vec<_>>());
        for (k, &m) in &row.median_ms {
            let f = row.fastest_ms[k];
            assert!(f.is_finite() && f >= 0.0 && f <= m, "{k}: fastest {f} ms, median {m} ms");
        }
    }
}
