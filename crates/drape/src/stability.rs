use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::Instant;

use gensim_mesh::{TriMesh, Vec3};
use gensim_scene::{FabricLibrary, GarmentType, Joint, Mannequin, Pose, Scene, build_garment, mannequin_scene};
use serde::Serialize;

use crate::{DrapeError, DrapeOptions, PenRuntime, Stages, run_stages, scene_metrics};

/// One case of the stability suite.
#[derive(Debug, Clone, Serialize)]
pub struct StabilityRow {
    pub case: String,
    /// `ok` (finite output), `error: …` (a clear error), or `PANIC: …` (a bug).
    pub outcome: String,
    pub vertices: usize,
    pub ms: f64,
    pub collision_pct: Option<f64>,
    pub energy_total: Option<f64>,
    pub edge_error_mm: Option<f64>,
}

impl StabilityRow {
    pub fn is_acceptable(&self) -> bool {
        !self.outcome.starts_with("PANIC")
    }
}

/// Makes one case's scene.
type SceneMaker = Box<dyn Fn() -> Result<Scene, DrapeError>>;

/// The stability suite: extreme fabrics, poses and bodies, broken garments, a very large
/// garment and NaN input, each draped by `arap+pen+refine` (K refinement iterations). Every
/// case must give finite positions or a clear error; a panic is recorded, not propagated.
/// `quick` uses small garments and leaves out the 100k-vertex case (for the test suite).
pub fn stability_suite(pen: &PenRuntime, quick: bool, refine_iters: usize) -> Result<Vec<StabilityRow>, DrapeError> {
    let fabrics = FabricLibrary::embedded();
    let n = if quick { 1000 } else { 3000 };
    let mut cases: Vec<(String, SceneMaker)> = Vec::new();
    let fab = fabrics.clone();
    cases.push((
        "leather, x100 stiffness".into(),
        Box::new(move || {
            let mut s = scene(GarmentType::SkirtLong, n, &Pose::library("walk")?, "leather", &fab, |_| {})?;
            s.fabric.bending_stiffness_nm *= 100.0;
            s.fabric.stretch_std /= 100.0;
            Ok(s)
        }),
    ));
    let pose = Pose::from_list;
    let hip = pose(&[(Joint::LHip, [-150.0, 0.0, 0.0]), (Joint::RHip, [-150.0, 0.0, 0.0])]);
    let crossed = pose(&[(Joint::LHip, [-10.0, 0.0, -28.0]), (Joint::RHip, [10.0, 0.0, 28.0])]);
    let arms = pose(&[(Joint::LShoulder, [0.0, 0.0, -75.0]), (Joint::RShoulder, [0.0, 0.0, 75.0])]);
    for (name, kind, p) in [
        ("150 degree hip flexion", GarmentType::SkirtLong, hip),
        ("crossed legs", GarmentType::Pants, crossed),
        ("arms through the torso (self-intersecting body)", GarmentType::TShirt, arms),
    ] {
        let fab = fabrics.clone();
        cases.push((name.into(), Box::new(move || scene(kind, n, &p, "cotton", &fab, |_| {}))));
    }
    let fab = fabrics.clone();
    cases.push((
        "garment starts inside the body".into(),
        Box::new(move || {
            scene(GarmentType::TShirt, n, &Pose::library("walk")?, "cotton", &fab, |g| {
                let c = g.positions.iter().sum::<Vec3>() / g.n_vertices() as f64;
                for p in &mut g.positions {
                    p.x = c.x + 0.8 * (p.x - c.x);
                    p.z = c.z + 0.8 * (p.z - c.z);
                }
            })
        }),
    ));
    let fab = fabrics.clone();
    cases.push((
        "1e-9 m2 faces".into(),
        Box::new(move || {
            scene(GarmentType::SkirtShort, n, &Pose::library("walk")?, "silk", &fab, |g| {
                // Make every 50th face a sliver: its third corner 1e-7 m off the opposite edge.
                for f in (0..g.n_faces()).step_by(50) {
                    let [a, b, c] = g.faces[f];
                    let (pa, pb) = (g.positions[a as usize], g.positions[b as usize]);
                    let off = (pb - pa).cross(&Vec3::y()).try_normalize(1e-12).unwrap_or_else(Vec3::x) * 1e-7;
                    g.positions[c as usize] = (pa + pb) * 0.5 + off;
                }
            })
        }),
    ));
    if !quick {
        let fab = fabrics.clone();
        cases.push((
            "100k-vertex garment".into(),
            Box::new(move || scene(GarmentType::Dress, 100_000, &Pose::library("walk")?, "cotton", &fab, |_| {})),
        ));
    }
    let fab = fabrics.clone();
    cases.push((
        "NaN in the input".into(),
        Box::new(move || {
            scene(GarmentType::SkirtShort, n, &Pose::library("walk")?, "cotton", &fab, |g| {
                g.positions[7].y = f64::NAN;
            })
        }),
    ));
    let stages = Stages::parse("arap+pen+refine")?;
    let mut rows = Vec::new();
    for (name, make) in &cases {
        let t = Instant::now();
        let outcome =
            catch_unwind(AssertUnwindSafe(|| -> Result<(usize, gensim_metrics::DrapeMetrics), DrapeError> {
                let s = make()?;
                let mut opts = DrapeOptions::new(stages, Some(pen));
                opts.refine.iterations = refine_iters;
                let r = run_stages(&s, &opts)?;
                if r.positions.iter().any(|p| !p.iter().all(|v| v.is_finite())) {
                    return Err(DrapeError::Invalid("non-finite output".into()));
                }
                Ok((r.positions.len(), scene_metrics(&s, &r.positions)?))
            }));
        let ms = t.elapsed().as_secs_f64() * 1e3;
        let row = match outcome {
            Ok(Ok((v, m))) => StabilityRow {
                case: name.clone(),
                outcome: "ok".into(),
                vertices: v,
                ms,
                collision_pct: Some(m.collision_pct),
                energy_total: Some(m.energy_total),
                edge_error_mm: Some(m.edge_error_mm),
            },
            Ok(Err(e)) => row_without_metrics(name, format!("error: {e}"), ms),
            Err(p) => {
                let msg =
                    p.downcast_ref::<String>().cloned().or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()));
                row_without_metrics(name, format!("PANIC: {}", msg.unwrap_or_default()), ms)
            }
        };
        rows.push(row);
    }
    Ok(rows)
}

fn row_without_metrics(case: &str, outcome: String, ms: f64) -> StabilityRow {
    StabilityRow {
        case: case.into(),
        outcome,
        vertices: 0,
        ms,
        collision_pct: None,
        energy_total: None,
        edge_error_mm: None,
    }
}

/// A scene on the mannequin (default shape) with the garment edited by `edit` before use.
fn scene(
    kind: GarmentType,
    n: usize,
    pose: &Pose,
    fabric: &str,
    fabrics: &FabricLibrary,
    edit: impl Fn(&mut TriMesh),
) -> Result<Scene, DrapeError> {
    let m = Mannequin::standard()?;
    let mut g = build_garment(kind, n, &m.shape, &m.mesh)?;
    edit(&mut g.mesh);
    Ok(mannequin_scene(&g, &m.shape, pose, fabric, fabrics, None)?)
}
