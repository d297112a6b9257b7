//! The PEN guard over several garments and bodies: whatever correction it is given, the
//! result has no vertex inside the body that the alignment had outside, never more vertices
//! inside than the alignment, and more energy only with fewer vertices inside; a correction
//! that only helps is kept whole.

use gensim_drape::{DrapeOptions, GuardCandidate, Stages, guard_correction, pin_targets, run_stages};
use gensim_mesh::{BodyQuery, Vec3};
use gensim_scene::{GarmentType, Scene};

mod common;
use common::{scene, score};

fn scenes() -> Vec<Scene> {
    [
        (GarmentType::SkirtLong, "walk", "cotton"),
        (GarmentType::Shorts, "crouch", "denim"),
        (GarmentType::TShirt, "arms-raised", "leather"),
    ]
    .into_iter()
    .map(|(garment, pose, fabric)| scene(garment, pose, "default", fabric, 5))
    .collect()
}

#[test]
fn guard_never_carries_vertices_into_the_body_and_keeps_what_helps() {
    for scene in scenes() {
        let name = scene.config.garment_type.name();
        let aligned = run_stages(&scene, &DrapeOptions::new(Stages::ARAP, None)).expect("arap").positions;
        let body = BodyQuery::new(&scene.body_target).expect("body");
        let targets = pin_targets(&scene).expect("pins");
        let cps = body.closest_many(&aligned).expect("finite");
        let (inside_aligned, energy_aligned) = score(&scene, &aligned, &body);

        // A harmful correction: every vertex moved 1.5× its way to the closest body point
        // (past the surface: most end inside the body).
        let harmful: Vec<Vec3> = aligned.iter().zip(&cps).map(|(a, c)| a + (c.point - a) * 1.5).collect();
        assert!(score(&scene, &harmful, &body).0 > inside_aligned + 100, "{name}: the test correction must push in");
        let (x, report) = guard_correction(&scene, &aligned, &harmful, &targets, &body, None).expect("guard");
        let after = body.closest_many(&x).expect("finite");
        for i in 0..x.len() {
            assert!(
                cps[i].signed_distance < 0.0 || after[i].signed_distance >= 0.0,
                "{name}: vertex {i} carried into the body"
            );
        }
        let (inside, energy) = score(&scene, &x, &body);
        assert_eq!((inside, energy), (report.inside, report.energy), "{name}: the report is the result's");
        assert!(inside <= inside_aligned, "{name}");
        assert!(energy <= energy_aligned || inside < inside_aligned, "{name}: {energy} > {energy_aligned}");

        // A helpful correction: the vertices the alignment left inside moved 2 mm outside their
        // closest face, nothing else moved.
        let helpful: Vec<Vec3> = aligned
            .iter()
            .zip(&cps)
            .map(|(a, c)| if c.signed_distance < 0.0 { c.point + c.normal * 0.002 } else { *a })
            .collect();
        let (x, report) = guard_correction(&scene, &aligned, &helpful, &targets, &body, None).expect("guard");
        let (inside_helpful, _) = score(&scene, &helpful, &body);
        if inside_aligned > 0 {
            assert!(inside_helpful < inside_aligned, "{name}");
            assert!(report.inside <= inside_helpful, "{name}: {} > {inside_helpful}", report.inside);
        }

        // No correction: the alignment comes back unchanged.
        let (x0, report) = guard_correction(&scene, &aligned, &aligned, &targets, &body, None).expect("guard");
        assert!(x0 == aligned, "{name}: no correction changes nothing");
        assert_eq!((report.inside, report.energy), (inside_aligned, energy_aligned), "{name}");
        assert!(x.iter().all(|p| p.iter().all(|v| v.is_finite())));
    }
}

#[test]
fn a_correction_that_only_helps_is_kept_whole() {
    use rand::{Rng, SeedableRng};
    let scene = scene(GarmentType::Tank, "a-pose", "default", "cotton", 5);
    let body = BodyQuery::new(&scene.body_target).expect("body");
    let targets = pin_targets(&scene).expect("pins");
    // The template on its own body (nothing inside, nothing stretched), shaken by 1.5 mm: the
    // correction back to the template only helps.
    let good = scene.garment.positions.clone();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let shaken: Vec<Vec3> = good.iter().map(|p| p + Vec3::from_fn(|_, _| rng.random_range(-0.0015..0.0015))).collect();
    let (inside_g, energy_g) = score(&scene, &good, &body);
    let (_, energy_s) = score(&scene, &shaken, &body);
    assert!(inside_g == 0 && energy_g < energy_s, "the test correction must help: {energy_g} vs {energy_s}");
    let (x, report) = guard_correction(&scene, &shaken, &good, &targets, &body, None).expect("guard");
    assert_eq!(report.candidate, GuardCandidate::Scaled(1.0), "{report:?}");
    assert_eq!(report.held_vertices, 0);
    assert!(x == good, "the kept correction is the network's output exactly");
}

#[test]
fn guard_rejects_mismatched_positions() {
    let scene = &scenes()[0];
    let body = BodyQuery::new(&scene.body_target).expect("body");
    let p = scene.garment.positions.clone();
    assert!(guard_correction(scene, &p, &p[1..], &[], &body, None).is_err());
}

#[test]
fn the_networks_contacts_give_the_guard_the_same_answer() {
    let scene = &scenes()[1];
    let pen = gensim_drape::PenRuntime::shipped(&gensim_tensor::cpu_device()).expect("shipped model");
    let aligned = run_stages(scene, &DrapeOptions::new(Stages::ARAP, None)).expect("arap").positions;
    let body = BodyQuery::new(&scene.body_target).expect("body");
    let targets = pin_targets(scene).expect("pins");
    let (corrected, contacts) = pen.correct_with_contacts(scene, &aligned, &body).expect("network");
    let with = guard_correction(scene, &aligned, &corrected, &targets, &body, Some(&contacts)).expect("guard");
    let without = guard_correction(scene, &aligned, &corrected, &targets, &body, None).expect("guard");
    assert!(with.0 == without.0 && with.1 == without.1, "{:?} vs {:?}", with.1, without.1);
}
