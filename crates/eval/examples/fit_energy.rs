//! Fits refinement to the outside reference: drapes each scene of a reference set
//! (`tools/reference/`, the simulator's `reference.obj` beside each scene) from one `arap+pen`
//! start with several refinement variants, and prints each variant's mean vertex error and
//! chamfer distance to the simulator's rest state, its mean refinement time and the largest
//! share of vertices inside the body.
//!
//! `cargo run --release -p gensim-eval --example fit_energy -- SET_DIR VARIANT...`
//!
//! A variant is `K` or `K:key=value,...`, keys `gravity restrain pin bending smoothing collision`
//! (multiples of `LossWeights::default()`'s γ) and `margin` (ε_coll in metres).

use std::path::Path;
use std::time::Instant;

use gensim_drape::{DrapeOptions, PenRuntime, Stages, pin_targets, run_stages};
use gensim_mesh::{BodyQuery, TriMesh, Vec3, read_obj};
use gensim_physics::LossWeights;
use gensim_refine::{RefineConfig, refine};
use gensim_scene::{FabricLibrary, Scene};
use gensim_tensor::pick_device;

fn variant(spec: &str) -> anyhow::Result<(RefineConfig, f64)> {
    let (k, rest) = spec.split_once(':').unwrap_or((spec, ""));
    let mut w = LossWeights::default();
    let mut stick = 0.0;
    for kv in rest.split(',').filter(|s| !s.is_empty()) {
        let (key, value) = kv.split_once('=').ok_or_else(|| anyhow::anyhow!("{kv}: key=value"))?;
        let value: f64 = value.parse()?;
        if key == "stick" {
            stick = value;
        } else if key == "margin" {
            w.collision_margin_m = value;
        } else {
            *w.gamma.get_mut(key).ok_or_else(|| anyhow::anyhow!("unknown key {key}"))? *= value;
        }
    }
    Ok((RefineConfig { iterations: k.parse()?, weights: w, ..RefineConfig::default() }, stick))
}

/// (mean vertex error, symmetric chamfer), mm, of `x` against the reference (`to_reference`:
/// its query, built once per scene).
fn scores(x: &[Vec3], reference: &TriMesh, to_reference: &BodyQuery) -> anyhow::Result<(f64, f64)> {
    let err = x.iter().zip(&reference.positions).map(|(a, b)| (a - b).norm()).sum::<f64>() / x.len() as f64;
    let mean_gap = |from: &[Vec3], q: &BodyQuery| -> anyhow::Result<f64> {
        Ok(q.closest_many(from)?.iter().zip(from).map(|(c, p)| (c.point - p).norm()).sum::<f64>() / from.len() as f64)
    };
    let to_drape = BodyQuery::new(&reference.with_positions(x.to_vec())?)?;
    let chamfer = 0.5 * (mean_gap(x, to_reference)? + mean_gap(&reference.positions, &to_drape)?);
    Ok((1e3 * err, 1e3 * chamfer))
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let set = Path::new(args.get(1).ok_or_else(|| anyhow::anyhow!("usage: fit_energy SET_DIR VARIANT..."))?);
    let variants: Vec<(String, (RefineConfig, f64))> =
        args[2..].iter().map(|s| Ok((s.clone(), variant(s)?))).collect::<anyhow::Result<_>>()?;
    let fabrics = FabricLibrary::embedded();
    let pen = PenRuntime::shipped(&pick_device("cpu")?)?;
    let mut dirs: Vec<_> = std::fs::read_dir(set)?.filter_map(|e| e.ok().map(|e| e.path())).collect();
    dirs.retain(|d| d.join("reference.obj").is_file());
    dirs.sort();
    let mut sums = vec![(0.0, 0.0, 0.0); variants.len() + 1];
    let mut worst = vec![0.0f64; variants.len()];
    for dir in &dirs {
        let scene = Scene::load(dir, &fabrics)?;
        let reference = read_obj(&dir.join("reference.obj"))?;
        let to_reference = BodyQuery::new(&reference)?;
        let start = run_stages(&scene, &DrapeOptions::new(Stages::ARAP_PEN, Some(&pen)))?.positions;
        let body = BodyQuery::new(&scene.body_target)?;
        let targets = pin_targets(&scene)?;
        let (e, c) = scores(&start, &reference, &to_reference)?;
        let name = dir.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
        let mut line = format!("{name:<28} arap+pen {e:5.1}/{c:4.1}");
        sums[0].0 += e;
        sums[0].1 += c;
        for (k, (label, (cfg, stick))) in variants.iter().enumerate() {
            let t = Instant::now();
            let x = if *stick > 0.0 {
                // Experiment: vertices within 6 mm of the body at the start held there softly.
                let near = body.closest_many(&start)?;
                let mut sc = scene.clone();
                let mut tg = targets.clone();
                for (i, c) in near.iter().enumerate() {
                    if (c.point - start[i]).norm() < 0.006 && !scene.pins.contains(&(i as u32)) {
                        sc.pins.push(i as u32);
                        tg.push(start[i]);
                    }
                }
                let mut cfg = cfg.clone();
                cfg.weights.gamma.pin *= *stick * sc.pins.len() as f64 / scene.pins.len().max(1) as f64;
                refine(&sc, &start, &tg, &body, &cfg)?
            } else {
                refine(&scene, &start, &targets, &body, cfg)?
            };
            let ms = t.elapsed().as_secs_f64() * 1e3;
            let (e, c) = scores(&x, &reference, &to_reference)?;
            let inside =
                gensim_metrics::collision_metrics(&body.closest_many(&x)?, &body.inside_many(&x)?).collision_pct;
            sums[k + 1].0 += e;
            sums[k + 1].1 += c;
            sums[k + 1].2 += ms;
            worst[k] = f64::max(worst[k], inside);
            line.push_str(&format!("  {label} {e:5.1}/{c:4.1}/{inside:.2}%"));
        }
        println!("{line}");
    }
    let n = dirs.len().max(1) as f64;
    println!("mean over {} scenes (vertex error / chamfer, mm; refine ms; worst inside %):", dirs.len());
    println!("  arap+pen {:.2} / {:.2}", sums[0].0 / n, sums[0].1 / n);
    for (k, (label, _)) in variants.iter().enumerate() {
        println!(
            "  {label} {:.2} / {:.2}  {:.0} ms  {:.2} %",
            sums[k + 1].0 / n,
            sums[k + 1].1 / n,
            sums[k + 1].2 / n,
            worst[k]
        );
    }
    Ok(())
}
