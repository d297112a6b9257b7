//! An outside check of refinement: does minimising the project's physics energy bring a drape
//! closer to where a *different* cloth model settles? Each held-out scene of an evaluation
//! config is draped by `arap+pen` (the start), then refined (L-BFGS with several K, Adam), and
//! separately settled from the same start by a small XPBD simulation (Macklin et al. 2016/2019:
//! 1 constraint iteration per substep, 40 substeps a frame) that shares none of the energy's terms:
//! inextensible edges (hard distance constraints at the rest length), cross-edge bending springs
//! (compliance ℓ² / (10 B)), lumped masses (density × vertex area), the pins attached to their
//! targets, gravity, velocity damping, and the body as a hard 2 mm shell (each substep's
//! positions projected out along the closest point's normal). No smoothing term, no free
//! stretch band, no soft collision. Prints the mean vertex distance of every result to the
//! simulation's, per scene and averaged, with the mean edge strain of each (in brackets).
//!
//! `cargo run --release -p gensim-eval --example xpbd_check -- [CONFIG] [SECONDS]`
//!
//! `XPBD_SUBSTEPS=N` sets the substeps a frame (40; at 10 the simulation's own edges stretched
//! 1.6–4.8 % on the eval scenes, at 40 0.2–3.8 %: a stiffer cloth). `XPBD_VARIANTS=
//! lbfgs:100:10:0.1,adam:1000:1:1,...` replaces the rows: method, K, and the restrain and
//! smoothing weights as multiples of the training energy's, `LossWeights::default()`
//! (refinement's own, `refinement_weights`, is 10 and 1).

use gensim_drape::{DrapeOptions, PenRuntime, Stages, pin_targets};
use gensim_eval::{EvalConfig, held_out_specs};
use gensim_mesh::{BodyQuery, Topology, Vec3, interior_edges, vertex_areas};
use gensim_metrics::vertex_distance;
use gensim_refine::{RefineConfig, RefineMethod, refine};
use gensim_scene::{FabricLibrary, Scene};
use gensim_tensor::pick_device;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let config = EvalConfig::load(std::path::Path::new(args.get(1).map_or("configs/eval.toml", String::as_str)))?;
    let seconds: f64 = args.get(2).map_or(Ok(8.0), |s| s.parse())?;
    let fabrics = FabricLibrary::embedded();
    let pen = PenRuntime::shipped(&pick_device("cpu")?)?;
    let rows: Vec<(String, RefineMethod, usize, f64, f64)> = match std::env::var("XPBD_VARIANTS") {
        Ok(v) => v
            .split(',')
            .map(|r| {
                let f: Vec<&str> = r.split(':').collect();
                let field = |k: usize| f.get(k).copied().unwrap_or("");
                Ok((
                    r.to_string(),
                    RefineMethod::parse(field(0))?,
                    field(1).parse()?,
                    field(2).parse()?,
                    field(3).parse()?,
                ))
            })
            .collect::<anyhow::Result<_>>()?,
        Err(_) => vec![
            ("lbfgs K=30".into(), RefineMethod::Lbfgs, 30, 10.0, 1.0),
            ("lbfgs K=100".into(), RefineMethod::Lbfgs, 100, 10.0, 1.0),
            ("lbfgs K=300".into(), RefineMethod::Lbfgs, 300, 10.0, 1.0),
            ("lbfgs K=2000".into(), RefineMethod::Lbfgs, 2000, 10.0, 1.0),
            ("training energy lbfgs K=100".into(), RefineMethod::Lbfgs, 100, 1.0, 1.0),
            ("training energy lbfgs K=2000".into(), RefineMethod::Lbfgs, 2000, 1.0, 1.0),
            ("adam K=1000".into(), RefineMethod::Adam, 1000, 10.0, 1.0),
        ],
    };
    let topo_strain = |scene: &Scene, x: &[Vec3]| {
        gensim_metrics::edge_metrics(&Topology::new(&scene.garment), &scene.garment.positions, x).stretch_mean * 100.0
    };
    let mut sums = vec![0.0; rows.len() + 1];
    let specs = held_out_specs(&config)?;
    for spec in &specs {
        let scene = spec.scene(&fabrics)?;
        let mut opts = DrapeOptions::new(Stages::ARAP_PEN, Some(&pen));
        opts.arap = config.arap.clone();
        let start = gensim_drape::run_stages(&scene, &opts)?.positions;
        let body = BodyQuery::new(&scene.body_target)?;
        let targets = pin_targets(&scene)?;
        let (settled, speed) = xpbd_settle(&scene, &start, &targets, &body, seconds)?;
        let dist = |x: &[Vec3]| vertex_distance(x, &settled).map_or(f64::NAN, |d| d.mean_mm);
        let mut line = format!(
            "{:<70} xpbd strain {:.2}% arap+pen {:6.2} ({:.2}%)",
            spec.describe(),
            topo_strain(&scene, &settled),
            dist(&start),
            topo_strain(&scene, &start)
        );
        sums[0] += dist(&start);
        for (k, (name, method, iters, rs, ss)) in rows.iter().enumerate() {
            let training = gensim_physics::LossWeights::default();
            let gamma = gensim_physics::Terms {
                restrain: training.gamma.restrain * rs,
                smoothing: training.gamma.smoothing * ss,
                ..training.gamma
            };
            let weights = gensim_physics::LossWeights { gamma, ..training };
            let cfg = RefineConfig { iterations: *iters, method: *method, weights, ..RefineConfig::default() };
            let x = refine(&scene, &start, &targets, &body, &cfg)?;
            let d = dist(&x);
            sums[k + 1] += d;
            line.push_str(&format!("  {name} {d:6.2} ({:.2}%)", topo_strain(&scene, &x)));
        }
        println!("{line}  (simulation's fastest vertex at the end: {speed:.4} m/s)");
    }
    let n = specs.len().max(1) as f64;
    print!("mean distance to the XPBD drape, mm: arap+pen {:.2}", sums[0] / n);
    for (k, (name, ..)) in rows.iter().enumerate() {
        print!(", {name} {:.2}", sums[k + 1] / n);
    }
    println!();
    Ok(())
}

/// Settles the garment from `start` for `seconds` of simulated time (60 frames a second, 10
/// substeps a frame); returns the positions and the fastest vertex's speed at the end.
fn xpbd_settle(
    scene: &Scene,
    start: &[Vec3],
    pin_targets: &[Vec3],
    body: &BodyQuery,
    seconds: f64,
) -> anyhow::Result<(Vec<Vec3>, f64)> {
    let mesh = &scene.garment;
    let topo = Topology::new(mesh);
    let rest = &mesh.positions;
    let n = start.len();
    let area = vertex_areas(mesh);
    let mut inv_mass: Vec<f64> = area.iter().map(|a| 1.0 / (scene.fabric.density_kg_m2 * a.max(1e-12))).collect();
    for &p in &scene.pins {
        inv_mass[p as usize] = 0.0;
    }
    let edges: Vec<(usize, usize, f64)> = topo
        .edges
        .iter()
        .map(|&[a, b]| (a as usize, b as usize, (rest[a as usize] - rest[b as usize]).norm()))
        .collect();
    let bends: Vec<(usize, usize, f64, f64)> = interior_edges(mesh, &topo)
        .iter()
        .map(|h| {
            let [c, d] = h.opposite.map(|v| v as usize);
            let l = (rest[c] - rest[d]).norm();
            let e = (rest[h.edge[0] as usize] - rest[h.edge[1] as usize]).norm_squared();
            (c, d, l, e / (10.0 * scene.fabric.bending_stiffness_nm))
        })
        .collect();
    let substeps: usize = std::env::var("XPBD_SUBSTEPS").ok().and_then(|s| s.parse().ok()).unwrap_or(40);
    let frames = (seconds * 60.0).round() as usize;
    let h = 1.0 / 60.0 / substeps as f64;
    // Velocity damping of 0.995 per substep at 10 substeps a frame (about e^−3 a second), the
    // same per second whatever the substep count.
    let (shell, damping) = (0.002, 0.995f64.powf(10.0 / substeps as f64));
    let mut x = start.to_vec();
    for (&p, t) in scene.pins.iter().zip(pin_targets) {
        x[p as usize] = *t;
    }
    let mut v = vec![Vec3::zeros(); n];
    let gravity = Vec3::new(0.0, -9.81, 0.0);
    for _ in 0..frames * substeps {
        let mut p: Vec<Vec3> =
            (0..n).map(|i| if inv_mass[i] > 0.0 { x[i] + (v[i] + gravity * h) * h } else { x[i] }).collect();
        let mut distance = |a: usize, b: usize, l0: f64, compliance: f64| {
            let (wa, wb) = (inv_mass[a], inv_mass[b]);
            let d = p[a] - p[b];
            let l = d.norm();
            let w = wa + wb + compliance / (h * h);
            if l > 1e-12 && w > 0.0 {
                let corr = d / l * ((l - l0) / w);
                p[a] -= corr * wa;
                p[b] += corr * wb;
            }
        };
        for &(a, b, l0) in &edges {
            distance(a, b, l0, 0.0);
        }
        for &(c, d, l0, compliance) in &bends {
            distance(c, d, l0, compliance);
        }
        for (c, q) in body.closest_many(&p)?.iter().zip(p.iter_mut()) {
            let height = (*q - c.point).dot(&c.normal);
            if height < shell {
                *q += c.normal * (shell - height);
            }
        }
        for i in 0..n {
            if inv_mass[i] > 0.0 {
                v[i] = (p[i] - x[i]) / h * damping;
                x[i] = p[i];
            }
        }
    }
    let speed = v.iter().map(|v| v.norm()).fold(0.0, f64::max);
    Ok((x, speed))
}
