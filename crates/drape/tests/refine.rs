//! Test-time refinement over several garments, poses and fabrics: it lowers the physics energy
//! it minimises (more with more iterations), leaves every position finite, keeps the garment's
//! vertices out of the body as well as its start did (its projection puts back what the soft
//! collision term lets through), and rejects inputs of the wrong size.

use gensim_drape::{DrapeOptions, Stages, pin_targets, run_stages};
use gensim_mesh::BodyQuery;
use gensim_refine::{GarmentRefiner, RefineConfig, RefineMethod, refine};
use gensim_scene::{GarmentType, Scene};

mod common;
use common::score_with;

fn scene(garment: GarmentType, pose: &str, fabric: &str) -> Scene {
    common::scene(garment, pose, "random", fabric, 9)
}

#[test]
fn refinement_lowers_the_energy_and_stays_out_of_the_body() {
    for (garment, pose, fabric) in [
        (GarmentType::SkirtFlared, "walk", "silk"),
        (GarmentType::Dress, "arms-raised", "cotton"),
        (GarmentType::Pants, "sit", "leather"),
    ] {
        let scene = scene(garment, pose, fabric);
        let name = garment.name();
        let start = run_stages(&scene, &DrapeOptions::new(Stages::ARAP, None)).expect("arap").positions;
        let body = BodyQuery::new(&scene.body_target).expect("body");
        let targets = pin_targets(&scene).expect("pins");
        // The energy refinement minimises (see `refinement_weights`).
        let score = |x: &[gensim_mesh::Vec3]| score_with(&scene, x, &body, &RefineConfig::default().weights);
        let (inside0, e0) = score(&start);
        let mut reached = Vec::new();
        for method in [RefineMethod::Adam, RefineMethod::Lbfgs] {
            let mut last = e0;
            for k in [50, 300] {
                let cfg = RefineConfig { iterations: k, method, ..RefineConfig::default() };
                let x = refine(&scene, &start, &targets, &body, &cfg).expect("refine");
                let what = format!("{name}, {}, K = {k}", method.name());
                assert!(x.iter().all(|p| p.iter().all(|v| v.is_finite())), "{what}: non-finite position");
                let (inside, e) = score(&x);
                assert!(e < last, "{what}: energy {e} not below {last}");
                // Vertices may settle onto the surface from either side (the collision planes are
                // refreshed every 10 iterations): at most 0.5 % more inside; without keeping the
                // vertices in front of their planes, the sitting pants had 120 more.
                assert!(
                    inside <= inside0 + x.len() / 200,
                    "{what}: {inside} vertices inside the body, {inside0} before"
                );
                last = e;
                if k == 50 {
                    reached.push(e);
                }
            }
            assert!(
                last < 0.95 * e0,
                "{name}, {}: 300 iterations took the energy only from {e0} to {last}",
                method.name()
            );
        }
        // The preconditioned quasi-Newton steps get further than Adam's in 50 iterations.
        assert!(reached[1] < reached[0], "{name}: L-BFGS reached {}, Adam {}", reached[1], reached[0]);
    }
}

#[test]
fn refinement_of_a_stiff_fabric_with_tiny_steps_stays_finite_and_zero_iterations_change_nothing() {
    let scene = scene(GarmentType::Top, "crouch", "leather");
    let start = run_stages(&scene, &DrapeOptions::new(Stages::LBS, None)).expect("lbs").positions;
    let body = BodyQuery::new(&scene.body_target).expect("body");
    let targets = pin_targets(&scene).expect("pins");
    let none = refine(&scene, &start, &targets, &body, &RefineConfig { iterations: 0, ..RefineConfig::default() })
        .expect("refine");
    assert_eq!(none, start);
    let cfg = RefineConfig {
        iterations: 40,
        method: RefineMethod::Adam,
        step_m: 1e-9,
        contact_every: 1,
        project_out: false,
        ..RefineConfig::default()
    };
    let x = refine(&scene, &start, &targets, &body, &cfg).expect("refine");
    let moved = x.iter().zip(&start).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
    assert!(moved.is_finite() && moved < 1e-6, "a 1 nm step moved a vertex {moved} m");
    // Keeping the vertices in front of their planes, the same tiny steps carry none of LBS's
    // outside vertices into the body (and, by design, leave those inside to the soft term).
    let was_inside: Vec<bool> =
        body.closest_many(&start).expect("finite").iter().map(|c| c.signed_distance < 0.0).collect();
    let x = refine(&scene, &start, &targets, &body, &RefineConfig { project_out: true, ..cfg }).expect("refine");
    let now_inside = body.closest_many(&x).expect("finite");
    let carried = (0..x.len()).filter(|&i| !was_inside[i] && now_inside[i].signed_distance < 0.0).count();
    assert!(was_inside.iter().filter(|&&b| b).count() > 20 && carried == 0, "{carried} vertices carried into the body");
    // L-BFGS on the same stiff fabric from the same LBS start: finite, lower energy, no vertex
    // moved more than its step bound allows.
    let cfg = RefineConfig { iterations: 40, contact_every: 1, ..RefineConfig::default() };
    let x = refine(&scene, &start, &targets, &body, &cfg).expect("refine");
    assert!(x.iter().all(|p| p.iter().all(|v| v.is_finite())));
    let score = |x: &[gensim_mesh::Vec3]| score_with(&scene, x, &body, &cfg.weights).1;
    assert!(score(&x) < score(&start));
    let moved = x.iter().zip(&start).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
    assert!(moved <= 40.0 * cfg.max_move_m + 0.01, "a vertex moved {moved} m in 40 steps");
}

#[test]
fn refinement_rejects_inputs_of_the_wrong_size() {
    let scene = scene(GarmentType::SkirtShort, "a-pose", "denim");
    let body = BodyQuery::new(&scene.body_target).expect("body");
    let targets = pin_targets(&scene).expect("pins");
    let start = scene.garment.positions.clone();
    let cfg = RefineConfig::default();
    assert!(refine(&scene, &start[1..], &targets, &body, &cfg).is_err());
    assert!(refine(&scene, &start, &targets[1..], &body, &cfg).is_err());
}

#[test]
fn a_kept_preconditioner_refines_the_next_drape_of_the_garment() {
    // Two poses in a row, as two frames of a sequence: the second refinement starts from the
    // first one's preconditioner and still lowers its own start's energy, as a fresh one does.
    let first = scene(GarmentType::SkirtLong, "walk", "cotton");
    let mut refiner = GarmentRefiner::new(&first.garment, &first.fabric, &first.pins);
    let cfg = RefineConfig { iterations: 30, ..RefineConfig::default() };
    for pose in ["walk", "sit"] {
        let scene = scene(GarmentType::SkirtLong, pose, "cotton");
        let start = run_stages(&scene, &DrapeOptions::new(Stages::ARAP, None)).expect("arap").positions;
        let body = BodyQuery::new(&scene.body_target).expect("body");
        let targets = pin_targets(&scene).expect("pins");
        let score = |x: &[gensim_mesh::Vec3]| score_with(&scene, x, &body, &cfg.weights).1;
        let kept = refiner.refine(&start, &targets, &body, &cfg).expect("refine");
        let fresh = refine(&scene, &start, &targets, &body, &cfg).expect("refine");
        let (e0, ek, ef) = (score(&start), score(&kept), score(&fresh));
        assert!(kept.iter().all(|p| p.iter().all(|v| v.is_finite())), "{pose}: non-finite position");
        assert!(ek < 0.9 * e0, "{pose}: energy {e0} -> {ek} with the kept preconditioner");
        assert!(ek < 2.0 * ef, "{pose}: energy {ek} with the kept preconditioner, {ef} with a fresh one");
    }
    // Another garment's positions are refused.
    let other = scene(GarmentType::Tank, "walk", "cotton");
    let body = BodyQuery::new(&other.body_target).expect("body");
    let targets = pin_targets(&other).expect("pins");
    assert!(refiner.refine(&other.garment.positions, &targets, &body, &cfg).is_err());
}
