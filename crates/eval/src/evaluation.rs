use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use gensim_arap::ArapConfig;
use gensim_drape::{DrapeOptions, PenRuntime, RefineMethod, Stages, run_stages, scene_metrics};
use gensim_metrics::vertex_distance;
use gensim_render::{LinePlot, Series};
use gensim_scene::FabricLibrary;
use gensim_scene_draw::{SampleSpec, SceneDraw, Split};
use serde::{Deserialize, Serialize};

use crate::{EvalError, median};

/// `gensim eval --config configs/eval.toml`: the error-against-run-time report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EvalConfig {
    /// Seeds the scene draw (differs from training's, so bodies and poses are unseen).
    pub seed: u64,
    /// Held-out scenes and their garment types.
    pub scenes: usize,
    pub garments: Vec<String>,
    /// Resolutions, fabrics and the pose, shape and body mix (`[draw]`, as in training).
    pub draw: SceneDraw,
    /// Pipelines without refinement.
    pub methods: Vec<String>,
    /// The PEN guard on the network's correction (`gensim_drape::guard_correction`).
    pub pen_guard: bool,
    /// Pipelines of `methods` also reported without the guard (rows named `… unguarded`): the
    /// network's own output.
    pub unguarded: Vec<String>,
    /// K of the `arap+pen+refine` rows (preconditioned L-BFGS, the default refinement).
    pub refine_iters: Vec<usize>,
    /// K of the `arap+refine` rows: refinement from ARAP without the network, beside the
    /// `arap+pen+refine` rows of the same K, for what the network is worth.
    pub arap_refine_iters: Vec<usize>,
    /// K of the `arap+pen+refine adam` rows (refinement by Adam, for comparison).
    pub adam_iters: Vec<usize>,
    /// K of the converged reference (`arap+pen+refine`, L-BFGS, which stops early once no step
    /// lowers the energy), the target of `distance_mm`.
    pub reference_iters: usize,
    /// Timed repetitions of each pipeline (refinement rows with K ≥ 1000 run once).
    pub runs: usize,
    /// Model file; the shipped model when absent.
    pub checkpoint: Option<PathBuf>,
    /// Overrides the model's `output_smoothing` (passes of the displacement filter).
    pub output_smoothing: Option<usize>,
    /// Where `eval.md`, `eval.json` and `error_vs_time.png` go.
    pub out_dir: PathBuf,
    pub arap: ArapConfig,
}

impl Default for EvalConfig {
    fn default() -> Self {
        Self {
            seed: 2026,
            scenes: 10,
            garments: ["pants", "shorts", "tank", "dress", "t-shirt"].map(String::from).to_vec(),
            draw: SceneDraw { resolutions: vec![3000], ..SceneDraw::default() },
            methods: ["lbs", "arap", "lbs+pen", "arap+pen"].map(String::from).to_vec(),
            pen_guard: true,
            unguarded: vec!["arap+pen".to_string()],
            refine_iters: vec![10, 30, 75, 100, 300],
            arap_refine_iters: vec![10, 30, 100],
            adam_iters: vec![100, 1000],
            reference_iters: 2000,
            runs: 3,
            checkpoint: None,
            output_smoothing: None,
            out_dir: PathBuf::from("docs/results"),
            arap: ArapConfig::default(),
        }
    }
}

impl EvalConfig {
    /// The network this evaluation runs (`checkpoint` or the shipped model) on `device`, with
    /// `output_smoothing` applied.
    pub fn pen(&self, device: &str) -> Result<PenRuntime, EvalError> {
        let mut pen = PenRuntime::open(self.checkpoint.as_deref(), device)?;
        if let Some(k) = self.output_smoothing {
            pen.model.output_smoothing = k;
            pen.config.output_smoothing = k;
        }
        Ok(pen)
    }

    pub fn load(path: &Path) -> Result<Self, EvalError> {
        let text = std::fs::read_to_string(path).map_err(|source| EvalError::Io { path: path.into(), source })?;
        let c: Self =
            toml::from_str(&text).map_err(|e| EvalError::Config { path: path.into(), message: e.to_string() })?;
        c.draw.validate().map_err(|e| EvalError::Config { path: path.into(), message: e.to_string() })?;
        Ok(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_eval_config_parses_and_typos_fail() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/eval.toml");
        let c = EvalConfig::load(&path).expect("configs/eval.toml");
        assert_eq!(c.refine_iters, vec![10, 30, 75, 100, 300]);
        assert_eq!(c.arap_refine_iters, vec![10, 30, 100]);
        assert_eq!(c.adam_iters, vec![100, 1000]);
        assert!(toml::from_str::<EvalConfig>("scenez = 3").is_err());
    }

    #[test]
    fn unguarded_rows_must_run_the_network_and_be_listed() {
        let pen = PenRuntime::shipped(&gensim_tensor::cpu_device()).expect("shipped model");
        for unguarded in [vec!["arap".to_string()], vec!["lbs+pen".to_string()]] {
            let c = EvalConfig { methods: vec!["arap".into(), "arap+pen".into()], unguarded, ..EvalConfig::default() };
            let e = evaluate_methods(&c, &pen, &|_| {}).expect_err("rejected before any scene");
            assert!(e.to_string().contains("unguarded"), "{e}");
        }
    }
}

/// One row of the report: a pipeline's median run time and mean metrics over the scenes.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct EvalRow {
    pub method: String,
    pub median_ms: f64,
    pub edge_error_mm: f64,
    pub smoothness: f64,
    pub collision_pct: f64,
    pub energy_total: f64,
    /// Mean vertex distance to the converged reference, mm.
    pub distance_mm: f64,
    /// Share of the scenes on which the PEN guard kept the network's correction whole, %
    /// (rows with a guarded network only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub guard_whole_pct: Option<f64>,
    pub scenes: usize,
    /// The same metrics scene by scene (in `eval.json` only), so a mean can be traced to the
    /// scenes that make it.
    pub per_scene: Vec<SceneScore>,
}

/// One pipeline's metrics on one held-out scene.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SceneScore {
    /// The scene as drawn (garment, resolution, fabric, body, pose).
    pub scene: String,
    pub median_ms: f64,
    pub edge_error_mm: f64,
    pub collision_pct: f64,
    pub energy_total: f64,
}

/// The held-out scenes an evaluation drapes: its seed, count and pose/shape mix, drawn as the
/// training data's validation split is.
pub fn held_out_specs(config: &EvalConfig) -> Result<Vec<SampleSpec>, EvalError> {
    Ok(config.draw.draw(config.seed, Split::Validation, config.scenes.max(1), &config.garments)?)
}

/// Runs the report: every pipeline on every held-out scene.
pub fn evaluate_methods(
    config: &EvalConfig,
    pen: &PenRuntime,
    progress: &dyn Fn(&str),
) -> Result<Vec<EvalRow>, EvalError> {
    let fabrics = FabricLibrary::embedded();
    let specs = held_out_specs(config)?;
    // (row name, stages, refinement K and method, guard)
    let lbfgs = RefineMethod::Lbfgs;
    let mut methods: Vec<(String, Stages, usize, RefineMethod, bool)> = Vec::new();
    for m in &config.methods {
        methods.push((m.clone(), Stages::parse(m)?, 0, lbfgs, config.pen_guard));
    }
    for m in &config.unguarded {
        let stages = Stages::parse(m)?;
        if !config.methods.contains(m) || !stages.pen {
            return Err(EvalError::Config {
                path: "eval config".into(),
                message: format!("unguarded '{m}' must be one of methods and run the network"),
            });
        }
        methods.push((format!("{m} unguarded"), stages, 0, lbfgs, false));
    }
    let refined = Stages::parse("arap+pen+refine")?;
    let without_pen = Stages::parse("arap+refine")?;
    for &k in &config.refine_iters {
        methods.push((format!("arap+pen+refine K={k}"), refined, k, lbfgs, config.pen_guard));
    }
    for &k in &config.arap_refine_iters {
        methods.push((format!("arap+refine K={k}"), without_pen, k, lbfgs, false));
    }
    for &k in &config.adam_iters {
        methods.push((format!("arap+pen+refine adam K={k}"), refined, k, RefineMethod::Adam, config.pen_guard));
    }
    let mut per: BTreeMap<String, Vec<[f64; 6]>> = BTreeMap::new();
    // Per guarded row, on how many scenes the guard kept the network's correction whole.
    let mut whole: BTreeMap<String, usize> = BTreeMap::new();
    let names: Vec<String> = specs.iter().map(|s| s.describe()).collect();
    for (i, spec) in specs.iter().enumerate() {
        progress(&format!("scene {}/{}: {}", i + 1, specs.len(), names[i]));
        let scene = spec.scene(&fabrics)?;
        let opts = |stages: Stages, k: usize, method: RefineMethod, guard: bool| {
            let mut o = DrapeOptions::new(stages, Some(pen));
            o.arap = config.arap.clone();
            o.refine.iterations = k;
            o.refine.method = method;
            o.pen_guard = guard;
            o
        };
        let reference = run_stages(&scene, &opts(refined, config.reference_iters, lbfgs, config.pen_guard))?.positions;
        for (name, stages, k, method, guard) in &methods {
            let runs = if *k >= 1000 { 1 } else { config.runs.max(1) };
            let mut times = Vec::new();
            let mut positions = Vec::new();
            for run in 0..runs {
                let t = Instant::now();
                let result = run_stages(&scene, &opts(*stages, *k, *method, *guard))?;
                times.push(t.elapsed().as_secs_f64() * 1e3);
                if run == 0
                    && let Some(g) = result.pen_guard
                {
                    *whole.entry(name.clone()).or_default() += usize::from(g.kept_whole());
                }
                positions = result.positions;
            }
            let m = scene_metrics(&scene, &positions)?;
            let d = vertex_distance(&positions, &reference).map(|d| d.mean_mm).unwrap_or(f64::NAN);
            per.entry(name.clone()).or_default().push([
                median(times),
                m.edge_error_mm,
                m.smoothness,
                m.collision_pct,
                m.energy_total,
                d,
            ]);
        }
    }
    let mut rows = Vec::new();
    for (name, ..) in &methods {
        let v = &per[name];
        let mean = |k: usize| v.iter().map(|r| r[k]).sum::<f64>() / v.len().max(1) as f64;
        rows.push(EvalRow {
            method: name.clone(),
            median_ms: median(v.iter().map(|r| r[0]).collect()),
            edge_error_mm: mean(1),
            smoothness: mean(2),
            collision_pct: mean(3),
            energy_total: mean(4),
            distance_mm: mean(5),
            guard_whole_pct: whole.get(name).map(|&w| 100.0 * w as f64 / v.len().max(1) as f64),
            scenes: v.len(),
            per_scene: v
                .iter()
                .zip(&names)
                .map(|(r, scene)| SceneScore {
                    scene: scene.clone(),
                    median_ms: r[0],
                    edge_error_mm: r[1],
                    collision_pct: r[3],
                    energy_total: r[4],
                })
                .collect(),
        });
    }
    Ok(rows)
}

/// The report's table (`eval.md`): one row per pipeline, with how it was measured.
pub fn eval_table(rows: &[EvalRow], config: &EvalConfig, command: &str) -> String {
    let mut md = format!(
        "# Error against run time\n\n{} held-out scenes (garment types {}; unseen body shapes and poses), \
         {} vertices. Run time: median over scenes of each scene's median of {} runs (one run for K ≥ 1000), \
         whole pipeline (ARAP or LBS, network, refinement), this machine's CPU. Metrics: means over scenes. \
         `distance_mm`: mean vertex distance to the converged reference, `arap+pen+refine` (L-BFGS) with K = {} \
         (it stops early once no step lowers the energy). Refinement rows without `adam`: L-BFGS. \
         `guard whole %`: scenes on which the PEN guard kept the network's correction whole.\n\nReproduce: `{command}`\n\n",
        rows.first().map(|r| r.scenes).unwrap_or(0),
        config.garments.join(", "),
        config.draw.resolutions.iter().map(|r| r.to_string()).collect::<Vec<_>>().join("/"),
        config.runs,
        config.reference_iters,
    );
    md.push_str(
        "| method | median ms | edge error mm | smoothness | collision % | energy total | distance to converged mm | guard whole % |\n",
    );
    md.push_str("|---|---:|---:|---:|---:|---:|---:|---:|\n");
    for r in rows {
        let whole = r.guard_whole_pct.map_or("".to_string(), |w| format!("{w:.0}"));
        md.push_str(&format!(
            "| {} | {:.1} | {:.3} | {:.1} | {:.2} | {:.3} | {:.2} | {whole} |\n",
            r.method, r.median_ms, r.edge_error_mm, r.smoothness, r.collision_pct, r.energy_total, r.distance_mm
        ));
    }
    md
}

/// The error-against-run-time plot: one point per pipeline, each in its own colour and marker.
pub fn error_vs_time_plot(rows: &[EvalRow]) -> LinePlot {
    LinePlot {
        title: "Error against run time (held-out scenes)".into(),
        x_label: "median run time, ms (log)".into(),
        y_label: "distance to converged, mm (log)".into(),
        log_x: true,
        log_y: true,
        series: rows
            .iter()
            .enumerate()
            .map(|(i, r)| Series::styled(i, r.method.clone(), vec![(r.median_ms, r.distance_mm.max(1e-3))], false))
            .collect(),
    }
}

/// The rows of an `eval.json` written by [`write_report`].
pub fn read_rows(path: &Path) -> Result<Vec<EvalRow>, EvalError> {
    let text = std::fs::read_to_string(path).map_err(|source| EvalError::Io { path: path.into(), source })?;
    serde_json::from_str(&text).map_err(|e| EvalError::Config { path: path.into(), message: e.to_string() })
}

/// Writes `eval.md`, `eval.json` and `error_vs_time.png` into `dir`.
pub fn write_report(rows: &[EvalRow], config: &EvalConfig, command: &str, dir: &Path) -> Result<(), EvalError> {
    std::fs::create_dir_all(dir).map_err(|source| EvalError::Io { path: dir.into(), source })?;
    let io = |path: PathBuf| move |source| EvalError::Io { path: path.clone(), source };
    std::fs::write(dir.join("eval.md"), eval_table(rows, config, command)).map_err(io(dir.join("eval.md")))?;
    let json = serde_json::to_string_pretty(rows).unwrap_or_default();
    std::fs::write(dir.join("eval.json"), json).map_err(io(dir.join("eval.json")))?;
    Ok(error_vs_time_plot(rows).write_png(&dir.join("error_vs_time.png"), 1000, 600)?)
}
