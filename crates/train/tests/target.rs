//! The `[target]` term: every scene's minimiser is found once, has less energy than its ARAP
//! input, and the term measures the mean distance to it; a run logs it.

mod common;

use std::path::Path;

use gensim_scene::FabricLibrary;
use gensim_scene_draw::Split;
use gensim_tensor::cpu_device;
use gensim_train::{LossBatch, TrainConfig, TrainSample, build_samples, draw_specs, term_values};

fn config(dir: &Path) -> TrainConfig {
    let smoke = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/smoke.toml");
    let mut c = TrainConfig::load(&smoke).expect("smoke config");
    c.data.cache_dir = dir.join("cache");
    c.data.train_samples = 3;
    c.target.weight = 1.0;
    c.target.refine_iters = 100;
    c
}

#[test]
fn minimisers_have_less_energy_and_the_term_is_their_distance() {
    let dir = std::env::temp_dir().join(format!("gensim-train-target-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let c = config(&dir);
    let specs = draw_specs(&c, Split::Train).expect("specs");
    let samples = build_samples(&specs, &c, &c.model, &FabricLibrary::embedded(), &|| {}).expect("samples");
    let device = cpu_device();
    let mut lower_by_half = 0;
    for s in &samples {
        let target = s.target.as_ref().expect("a target per scene");
        assert_eq!(target.len(), s.aligned.len());
        let at_target = TrainSample { aligned: target.clone(), ..s.clone() };
        let e = |s: &TrainSample| {
            let b = LossBatch::new(&[s], &device).expect("batch");
            term_values(&b.losses(None, &c.loss, 0.0))
        };
        let (arap, minimiser) = (e(s), e(&at_target));
        let (ea, em) = (arap.total, minimiser.total);
        // Lower on every scene; not always far lower: a top in an extreme random pose, its sleeve
        // through a limb, keeps collision energy at any minimiser.
        assert!(em < 0.95 * ea, "{:?}: minimiser energy {em} against ARAP's {ea}", s.spec);
        lower_by_half += usize::from(em < 0.5 * ea);
        // ε = 10 µm = 1e-3 cm at zero distance.
        assert!(minimiser.target.is_some_and(|t| t < 2e-3), "{:?}", minimiser.target);
        let expected =
            100.0 * s.aligned.iter().zip(target).map(|(a, t)| (a - t).norm()).sum::<f64>() / s.aligned.len() as f64;
        let got = arap.target.expect("term");
        assert!((got - expected).abs() <= 1e-3 * expected.max(1e-3), "target term {got} against {expected} cm");
        assert!(got > 0.0);
    }
    assert!(lower_by_half >= 1, "no minimiser has less than half its ARAP input's energy");
    // Cached: a second build finds the same minimisers without refining again.
    let again = build_samples(&specs, &c, &c.model, &FabricLibrary::embedded(), &|| {}).expect("cached");
    for (a, b) in samples.iter().zip(&again) {
        assert_eq!(a.target, b.target);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_run_with_the_target_logs_it() {
    let dir = std::env::temp_dir().join(format!("gensim-train-target-run-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let cfg = common::smoke(&dir, "run", |c| {
        c.target.weight = 1.0;
        c.target.refine_iters = 50;
    });
    let out = common::run(&cfg);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let log = std::fs::read_to_string(dir.join("run/log.jsonl")).expect("log");
    let epoch: serde_json::Value = log
        .lines()
        .filter_map(|l| serde_json::from_str(l).ok())
        .find(|v: &serde_json::Value| v["kind"] == "epoch")
        .expect("epoch line");
    for key in ["val", "val_arap", "train"] {
        assert!(epoch[key]["target"].as_f64().is_some_and(|t| t > 0.0), "{key}: {}", epoch[key]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}
