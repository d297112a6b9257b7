use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::Instant;

use gensim_mesh::{TriMesh, Vec3};
use gensim_scene::{FabricLibrary, GarmentType, Joint, Mannequin, Pose, Scene, build_garment, mannequin_scene};
use serde::Serialize;

use gensim_drape::{DrapeOptions, PenRuntime, Stages, run_stages, scene_metrics};

use crate::EvalError;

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
    /// What the case must reach, in words.
    pub bound: String,
    /// Whether it did; `None` when it did not (the reason is `failure`).
    pub failure: Option<String>,
}

impl StabilityRow {
    /// The case reached its bound.
    pub fn passed(&self) -> bool {
        self.failure.is_none()
    }
}

/// What a case must reach.
#[derive(Debug, Clone, Copy)]
pub enum Expect {
    /// Finite output with at most this share of vertices inside the body (%) and this edge
    /// error (mm), within `max_s` seconds (a guard against hangs, far above the case's time).
    Drape { max_inside_pct: f64, max_edge_error_mm: f64, max_s: f64 },
    /// An error whose message contains this text, within `max_s` seconds.
    Error { names: &'static str, max_s: f64 },
}

impl Expect {
    fn describe(self) -> String {
        match self {
            Self::Drape { max_inside_pct, max_edge_error_mm, max_s } => {
                format!("finite, ≤ {max_inside_pct} % inside, edge error ≤ {max_edge_error_mm} mm, ≤ {max_s} s")
            }
            Self::Error { names, max_s } => format!("an error naming \"{names}\", ≤ {max_s} s"),
        }
    }

    fn max_s(self) -> f64 {
        match self {
            Self::Drape { max_s, .. } | Self::Error { max_s, .. } => max_s,
        }
    }

    /// Why a case that took `seconds` misses the bound (`None`: it meets it).
    fn check(self, outcome: &str, inside_pct: Option<f64>, edge_error_mm: Option<f64>, seconds: f64) -> Option<String> {
        if seconds > self.max_s() {
            return Some(format!("took {seconds:.1} s"));
        }
        match self {
            Self::Drape { max_inside_pct, max_edge_error_mm, .. } => match (inside_pct, edge_error_mm) {
                (Some(c), Some(e)) if c <= max_inside_pct && e <= max_edge_error_mm => None,
                (Some(c), Some(e)) => Some(format!("{c:.2} % inside, edge error {e:.3} mm")),
                _ => Some(outcome.to_string()),
            },
            Self::Error { names, .. } if outcome.starts_with("error") && outcome.contains(names) => None,
            Self::Error { .. } => Some(outcome.to_string()),
        }
    }
}

/// Makes one case's scene.
type SceneMaker = Box<dyn Fn() -> Result<Scene, EvalError>>;

/// The stability suite: extreme fabrics, poses and bodies, broken garments, a very large
/// garment and NaN input, each draped by the default drape ([`Stages::DEFAULT`], K refinement
/// iterations; `pen` is used only if those stages have the network). Every
/// case states the bound it must reach ([`Expect`]); a panic is recorded, not propagated.
/// `quick` leaves out the 100k-vertex case (for the test suite).
pub fn stability_suite(
    pen: Option<&PenRuntime>,
    quick: bool,
    refine_iters: usize,
) -> Result<Vec<StabilityRow>, EvalError> {
    let fabrics = FabricLibrary::embedded();
    // The bounds are for the default resolution, so the quick form keeps it.
    let n = 3000;
    let mut cases: Vec<(String, Expect, SceneMaker)> = Vec::new();
    // Bounds a user may expect of a drape, the same for the poses where the body passes through
    // itself (refinement takes the planes of what starts inside from the body's outer surface).
    // Each 3,000-vertex case takes about a second; 20 s is a hang guard, not a benchmark.
    let drape =
        |max_inside_pct: f64, max_edge_error_mm: f64| Expect::Drape { max_inside_pct, max_edge_error_mm, max_s: 20.0 };
    let fab = fabrics.clone();
    cases.push((
        "leather, x100 stiffness".into(),
        drape(0.5, 1.5),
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
    for (name, kind, p, expect) in [
        ("150 degree hip flexion", GarmentType::SkirtLong, hip, drape(0.5, 1.5)),
        ("crossed legs", GarmentType::Pants, crossed, drape(0.5, 1.5)),
        ("arms through the torso (self-intersecting body)", GarmentType::TShirt, arms, drape(0.5, 1.5)),
    ] {
        let fab = fabrics.clone();
        cases.push((name.into(), expect, Box::new(move || scene(kind, n, &p, "cotton", &fab, |_| {}))));
    }
    let fab = fabrics.clone();
    cases.push((
        "garment starts inside the body".into(),
        drape(0.5, 1.5),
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
        drape(0.5, 2.0),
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
    let fab = fabrics.clone();
    cases.push((
        "body wound inside out".into(),
        drape(0.5, 1.5),
        Box::new(move || {
            // Every body face reversed, as an export with inward normals has them.
            let s = scene(GarmentType::SkirtShort, n, &Pose::library("sit")?, "denim", &fab, |_| {})?;
            let inverted =
                |m: &TriMesh| TriMesh { faces: m.faces.iter().map(|f| [f[0], f[2], f[1]]).collect(), ..m.clone() };
            let (template, target) = (inverted(&s.body_template), inverted(&s.body_target));
            Ok(Scene::new(s.config.clone(), template, target, s.garment.clone(), &fab, None)?)
        }),
    ));
    if !quick {
        let fab = fabrics.clone();
        cases.push((
            "100k-vertex garment".into(),
            Expect::Drape { max_inside_pct: 0.5, max_edge_error_mm: 1.0, max_s: 300.0 },
            Box::new(move || scene(GarmentType::Dress, 100_000, &Pose::library("walk")?, "cotton", &fab, |_| {})),
        ));
    }
    let fab = fabrics.clone();
    cases.push((
        "NaN in the input".into(),
        Expect::Error { names: "non-finite coordinate", max_s: 20.0 },
        Box::new(move || {
            scene(GarmentType::SkirtShort, n, &Pose::library("walk")?, "cotton", &fab, |g| {
                g.positions[7].y = f64::NAN;
            })
        }),
    ));
    let stages = Stages::DEFAULT;
    let mut rows = Vec::new();
    for (name, expect, make) in &cases {
        let t = Instant::now();
        let outcome = catch_unwind(AssertUnwindSafe(|| -> Result<(usize, gensim_metrics::DrapeMetrics), EvalError> {
            let s = make()?;
            let mut opts = DrapeOptions::new(stages, pen);
            opts.refine.iterations = refine_iters;
            let r = run_stages(&s, &opts)?;
            if r.positions.iter().any(|p| !p.iter().all(|v| v.is_finite())) {
                return Err(EvalError::Invalid("non-finite output".into()));
            }
            Ok((r.positions.len(), scene_metrics(&s, &r.positions)?))
        }));
        let ms = t.elapsed().as_secs_f64() * 1e3;
        let mut row = match outcome {
            Ok(Ok((v, m))) => StabilityRow {
                case: name.clone(),
                outcome: "ok".into(),
                vertices: v,
                ms,
                collision_pct: Some(m.collision_pct),
                energy_total: Some(m.energy_total),
                edge_error_mm: Some(m.edge_error_mm),
                bound: String::new(),
                failure: None,
            },
            Ok(Err(e)) => row_without_metrics(name, format!("error: {e}"), ms),
            Err(p) => {
                let msg =
                    p.downcast_ref::<String>().cloned().or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()));
                row_without_metrics(name, format!("PANIC: {}", msg.unwrap_or_default()), ms)
            }
        };
        row.bound = expect.describe();
        row.failure = expect.check(&row.outcome, row.collision_pct, row.edge_error_mm, ms / 1e3);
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
        bound: String::new(),
        failure: None,
    }
}

/// K of the suite's refinement: the default drape's.
pub const STABILITY_K: usize = gensim_refine::DEFAULT_ITERATIONS;

/// `gensim eval --suite stability`: the full suite with the default drape, its table written
/// to `out_dir/stability.md`.
pub fn stability_report(pen: Option<&PenRuntime>, out_dir: &std::path::Path) -> Result<Vec<StabilityRow>, EvalError> {
    let rows = stability_suite(pen, false, STABILITY_K)?;
    std::fs::create_dir_all(out_dir).map_err(|source| EvalError::Io { path: out_dir.into(), source })?;
    let path = out_dir.join("stability.md");
    std::fs::write(&path, stability_table(&rows, STABILITY_K)).map_err(|source| EvalError::Io { path, source })?;
    Ok(rows)
}

/// The suite's table (`stability.md`): each case, its bound and whether it met it.
pub fn stability_table(rows: &[StabilityRow], refine_iters: usize) -> String {
    let mut md = format!(
        "# Stability suite\n\nEach case draped by the default drape, `{}` (K = {refine_iters}), on this machine's CPU. \
         Reproduce: `gensim eval --suite stability`.\n\n\
         | case | bound | met | outcome | vertices | ms | inside % | energy total | edge error mm |\n\
         |---|---|---|---|---:|---:|---:|---:|---:|\n",
        Stages::DEFAULT_NAME
    );
    let f = |v: Option<f64>, d: usize| v.map(|x| format!("{x:.d$}")).unwrap_or_else(|| "-".into());
    for r in rows {
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} | {:.0} | {} | {} | {} |\n",
            r.case,
            r.bound,
            if r.passed() { "yes" } else { "**no**" },
            r.outcome,
            r.vertices,
            r.ms,
            f(r.collision_pct, 2),
            f(r.energy_total, 3),
            f(r.edge_error_mm, 3)
        ));
    }
    md
}

/// A scene on the mannequin (default shape) with the garment edited by `edit` before use.
fn scene(
    kind: GarmentType,
    n: usize,
    pose: &Pose,
    fabric: &str,
    fabrics: &FabricLibrary,
    edit: impl Fn(&mut TriMesh),
) -> Result<Scene, EvalError> {
    let m = Mannequin::standard()?;
    let mut g = build_garment(kind, n, &m.shape, &m.mesh)?;
    edit(&mut g.mesh);
    Ok(mannequin_scene(&g, &m.shape, pose, fabric, fabrics, None)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_case_fails_when_it_misses_its_bound() {
        let drape = Expect::Drape { max_inside_pct: 0.5, max_edge_error_mm: 1.0, max_s: 20.0 };
        assert!(drape.check("ok", Some(0.4), Some(0.9), 1.0).is_none());
        assert!(drape.check("ok", Some(1.6), Some(0.9), 1.0).is_some(), "too much inside");
        assert!(drape.check("ok", Some(0.0), Some(1.3), 1.0).is_some(), "too much stretch");
        assert!(drape.check("ok", Some(0.0), Some(0.1), 25.0).is_some(), "too slow: a hang");
        assert!(drape.check("error: boom", None, None, 1.0).is_some(), "an error where a drape was due");
        let error = Expect::Error { names: "non-finite coordinate", max_s: 20.0 };
        assert!(error.check("error: vertex 7 has a non-finite coordinate (..)", None, None, 0.1).is_none());
        assert!(error.check("ok", Some(0.0), Some(0.1), 0.1).is_some(), "a drape where an error was due");
        assert!(error.check("PANIC: index out of bounds", None, None, 0.1).is_some());
    }
}
