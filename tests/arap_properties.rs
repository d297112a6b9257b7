//! Properties of motion-aware ARAP and the LBS baseline over several garments and bodies.

use gensim_arap::{
    ArapConfig, ArapError, ArapState, EnergyReport, arap_precompute, arap_precompute_with, arap_solve, lbs_frames,
    prepare_arap, run_arap,
};
use gensim_mesh::{BodyQuery, Topology, TriMesh, Vec3};
use gensim_metrics::edge_metrics;
use gensim_property_tests::{garment, mannequin, tube};
use gensim_scene::{BodyShape, FabricLibrary, GarmentType, Pose, SceneSpec, find_pins, generate_scene};
use nalgebra::Rotation3;

fn rigidly(body: &TriMesh, rot: &Rotation3<f64>, t: Vec3) -> TriMesh {
    body.with_positions(body.positions.iter().map(|p| rot * p + t).collect()).expect("finite")
}

/// A 2,000-vertex long cotton skirt on the mannequin in the walk pose.
fn walking_skirt(seed: u64, fabrics: &FabricLibrary) -> gensim_scene::Scene {
    let spec = SceneSpec {
        garment: GarmentType::SkirtLong,
        vertices: 2000,
        pose: "walk".into(),
        shape: "default".into(),
        fabric: "cotton".into(),
        seed,
    };
    generate_scene(&spec, fabrics).expect("scene")
}

fn max_error(a: &[Vec3], b: &[Vec3]) -> f64 {
    a.iter().zip(b).map(|(p, q)| (p - q).norm()).fold(0.0, f64::max)
}

#[test]
fn rigid_body_motion_moves_the_garment_rigidly() {
    let m = mannequin();
    let rot = Rotation3::from_euler_angles(0.2, 0.9, -0.1);
    let t = Vec3::new(0.3, -0.1, 0.5);
    let target = rigidly(&m.mesh, &rot, t);
    let cfg = ArapConfig::default();
    for kind in [GarmentType::SkirtLong, GarmentType::TShirt, GarmentType::Pants] {
        let g = garment(kind, 1200);
        let prep = prepare_arap(&g, &m.mesh, &[], &cfg).expect("prepares");
        let out = run_arap(&prep, &target, &cfg).expect("runs");
        let expected: Vec<Vec3> = g.positions.iter().map(|p| rot * p + t).collect();
        let err = max_error(&out.positions, &expected);
        assert!(err < 1e-6, "{}: {err} m from the rigid answer", kind.name());
    }
}

#[test]
fn energy_never_increases_across_iterations() {
    let fabrics = FabricLibrary::embedded();
    // Plain ARAP: with body contact on, the solver minimises the ARAP energy plus the contact
    // pulls, so the ARAP energy alone may rise where a pull holds a vertex off the body.
    let cfg = ArapConfig {
        energy_every_iteration: true,
        iterations_per_step: 4,
        contact_weight: 0.0,
        ..ArapConfig::default()
    };
    for (kind, pose) in
        [(GarmentType::SkirtLong, "walk"), (GarmentType::TShirt, "arms-raised"), (GarmentType::Shorts, "sit")]
    {
        let spec = SceneSpec {
            garment: kind,
            vertices: 1200,
            pose: pose.into(),
            shape: "random".into(),
            fabric: "cotton".into(),
            seed: 2,
        };
        let scene = generate_scene(&spec, &fabrics).expect("scene");
        let prep = prepare_arap(&scene.garment, &scene.body_template, &scene.pins, &cfg).expect("prepares");
        let out = run_arap(&prep, &scene.body_target, &cfg).expect("runs");
        for (s, e) in out.iteration_energies.iter().enumerate() {
            for w in e.windows(2) {
                assert!(
                    w[1] <= w[0] * (1.0 + 1e-9) + 1e-15,
                    "{} step {s}: energy rose {} → {}",
                    kind.name(),
                    w[0],
                    w[1]
                );
            }
        }
    }
}

#[test]
fn a_garment_pinned_only_at_its_top_ring_converges_to_the_rigid_answer() {
    // A tube pinned at its top ring; the pins move rigidly, nothing else constrains it.
    let g = tube(0.2, 0.5, 14, 28);
    let ring: Vec<u32> = (0..g.n_vertices() as u32).filter(|&v| g.positions[v as usize].y > 0.49).collect();
    let data = arap_precompute(&g, &ring).expect("precomputes");
    let rot = Rotation3::from_euler_angles(0.5, -0.3, 0.8);
    let t = Vec3::new(0.1, 0.2, -0.3);
    let pinned: Vec<Vec3> = data.handles.iter().map(|&h| rot * g.positions[h as usize] + t).collect();
    let mut x = g.positions.clone();
    let mut state = ArapState::new(&data);
    let e = arap_solve(&data, &pinned, &mut x, &mut state, 300, EnergyReport::EveryIteration).expect("solves");
    let expected: Vec<Vec3> = g.positions.iter().map(|p| rot * p + t).collect();
    assert!(max_error(&x, &expected) < 1e-6, "{} m off", max_error(&x, &expected));
    assert!(e.last().copied().unwrap_or(1.0) < 1e-12);
}

#[test]
fn a_followed_vertex_is_pulled_toward_its_target_by_its_weight() {
    let g = tube(0.2, 0.5, 14, 28);
    let ring: Vec<u32> = (0..g.n_vertices() as u32).filter(|&v| g.positions[v as usize].y > 0.49).collect();
    let bottom: Vec<u32> = (0..g.n_vertices() as u32).filter(|&v| g.positions[v as usize].y < 0.01).collect();
    let shift = Vec3::new(0.05, 0.0, 0.0);
    let gap = |w: f64| {
        let follow: Vec<(u32, f64)> = bottom.iter().map(|&v| (v, w)).collect();
        let data = arap_precompute_with(&g, &ring, &follow).expect("precomputes");
        let pinned: Vec<Vec3> = data.handles.iter().map(|&h| g.positions[h as usize]).collect();
        let mut state = ArapState::new(&data);
        state.follow_targets =
            data.follow.iter().map(|&(i, _)| g.positions[data.free[i as usize] as usize] + shift).collect();
        let mut x = g.positions.clone();
        arap_solve(&data, &pinned, &mut x, &mut state, 100, EnergyReport::None).expect("solves");
        bottom.iter().map(|&v| (x[v as usize] - (g.positions[v as usize] + shift)).norm()).fold(0.0, f64::max)
    };
    let (none, soft, hard) = (gap(0.0), gap(0.3), gap(1e6));
    assert!((none - 0.05).abs() < 1e-9, "no pull: the tube stays, {none}");
    assert!(soft < none && hard < soft, "{none} > {soft} > {hard}");
    assert!(hard < 1e-3, "a stiff pull reaches the target: {hard}");
    assert!(matches!(arap_precompute_with(&g, &ring, &[(bottom[0], f64::NAN)]), Err(ArapError::Config(_))));
}

#[test]
fn body_follow_leaves_fewer_skirt_vertices_inside_a_walking_body() {
    let fabrics = FabricLibrary::embedded();
    let (mut plain_total, mut follow_total) = (0, 0);
    for seed in 0..3 {
        let scene = walking_skirt(seed, &fabrics);
        let body = BodyQuery::new(&scene.body_target).expect("body");
        let inside = |cfg: &ArapConfig| {
            let prep = prepare_arap(&scene.garment, &scene.body_template, &scene.pins, cfg).expect("prepares");
            let x = run_arap(&prep, &scene.body_target, cfg).expect("runs").positions;
            body.closest_many(&x).expect("finite").iter().filter(|c| c.signed_distance < 0.0).count()
        };
        let off = ArapConfig { contact_weight: 0.0, ..ArapConfig::default() };
        let plain = inside(&off);
        let follow = inside(&ArapConfig { follow_weight: 0.05, follow_band_m: 0.1, ..off });
        assert!(follow <= plain, "seed {seed}: {follow} inside with body follow, {plain} without");
        plain_total += plain;
        follow_total += follow;
    }
    assert!(follow_total < plain_total, "{follow_total} vs {plain_total}");
}

#[test]
fn body_contact_leaves_fewer_vertices_inside_moving_bodies() {
    let fabrics = FabricLibrary::embedded();
    let scenes = [
        (GarmentType::SkirtLong, "walk", "default"),
        (GarmentType::SkirtFlared, "walk", "random"),
        (GarmentType::Pants, "crouch", "random"),
        (GarmentType::Shorts, "leg-raised", "default"),
        (GarmentType::TShirt, "arms-raised", "random"),
    ];
    let (mut off_total, mut on_total) = (0, 0);
    for (seed, (garment, pose, shape)) in scenes.into_iter().enumerate() {
        let spec = SceneSpec {
            garment,
            vertices: 1500,
            pose: pose.into(),
            shape: shape.into(),
            fabric: "cotton".into(),
            seed: seed as u64,
        };
        let scene = generate_scene(&spec, &fabrics).expect("scene");
        let body = BodyQuery::new(&scene.body_target).expect("body");
        let inside = |cfg: &ArapConfig| {
            let prep = prepare_arap(&scene.garment, &scene.body_template, &scene.pins, cfg).expect("prepares");
            let x = run_arap(&prep, &scene.body_target, cfg).expect("runs").positions;
            assert!(x.iter().all(|p| p.iter().all(|c| c.is_finite())));
            body.closest_many(&x).expect("finite").iter().filter(|c| c.signed_distance < 0.0).count()
        };
        let on = inside(&ArapConfig::default());
        let off = inside(&ArapConfig { contact_weight: 0.0, ..ArapConfig::default() });
        assert!(on <= off, "{garment:?} {pose}: {on} inside with body contact, {off} without");
        off_total += off;
        on_total += on;
    }
    assert!(on_total * 2 < off_total, "{on_total} inside with body contact vs {off_total} without");
}

#[test]
fn arap_distorts_a_loose_long_skirt_less_than_lbs() {
    let fabrics = FabricLibrary::embedded();
    for seed in 0..3 {
        let scene = walking_skirt(seed, &fabrics);
        let topo = Topology::new(&scene.garment);
        let cfg = ArapConfig::default();
        let prep = prepare_arap(&scene.garment, &scene.body_template, &scene.pins, &cfg).expect("prepares");
        let arap = run_arap(&prep, &scene.body_target, &cfg).expect("runs");
        let lbs = lbs_frames(&scene.garment, &scene.body_template, &scene.body_target).expect("lbs");
        let e_arap = edge_metrics(&topo, &scene.garment.positions, &arap.positions);
        let e_lbs = edge_metrics(&topo, &scene.garment.positions, &lbs);
        assert!(
            e_arap.edge_error_mm < e_lbs.edge_error_mm,
            "seed {seed}: ARAP {} mm vs LBS {} mm",
            e_arap.edge_error_mm,
            e_lbs.edge_error_mm
        );
    }
}

#[test]
fn extreme_poses_shapes_and_tiny_faces_stay_finite() {
    let m = mannequin();
    let fabrics = FabricLibrary::embedded();
    let mut hip = Pose::rest();
    hip.rotations_deg.insert("l_hip".into(), [-150.0, 0.0, 0.0]);
    hip.rotations_deg.insert("r_hip".into(), [-150.0, 0.0, 0.0]);
    let cfg = ArapConfig::default();
    let g = garment(GarmentType::SkirtShort, 1500);
    let pins = find_pins(GarmentType::SkirtShort, &g);
    let prep = prepare_arap(&g, &m.mesh, &pins, &cfg).expect("prepares");
    for (what, shape, pose) in [
        ("150° hip flexion", BodyShape::default(), hip),
        ("+30% girth", BodyShape::default().with_girth_scale(1.3), Pose::library("walk").expect("pose")),
        ("-30% girth", BodyShape::default().with_girth_scale(0.7), Pose::library("crouch").expect("pose")),
    ] {
        let target = m.body(&shape, &pose).expect("body");
        let out = run_arap(&prep, &target, &cfg).expect("runs");
        assert!(out.positions.iter().all(|p| p.iter().all(|c| c.is_finite())), "{what}");
    }
    // 1e-9 m² faces: split a face of a scene garment with a vertex almost on its edge.
    let spec = SceneSpec {
        garment: GarmentType::SkirtLong,
        vertices: 1200,
        pose: "walk".into(),
        shape: "default".into(),
        fabric: "leather".into(),
        seed: 1,
    };
    let scene = generate_scene(&spec, &fabrics).expect("scene");
    let mut tiny = scene.garment.clone();
    tiny.uvs.clear();
    tiny.uv_faces.clear();
    for f in (0..tiny.n_faces()).step_by(97) {
        let [a, b, c] = tiny.faces[f];
        let (pa, pb) = (tiny.positions[a as usize], tiny.positions[b as usize]);
        let e = pb - pa;
        let off = e.cross(&Vec3::y()).normalize() * (2e-9 / e.norm()); // area ≈ 1e-9 m²
        tiny.positions.push((pa + pb) / 2.0 + off);
        let v = (tiny.positions.len() - 1) as u32;
        tiny.faces[f] = [a, v, c];
        tiny.faces.push([v, b, c]);
        tiny.faces.push([a, b, v]);
    }
    let tiny = TriMesh::new(tiny.positions, tiny.faces).expect("valid");
    let prep = prepare_arap(&tiny, &scene.body_template, &scene.pins, &cfg).expect("prepares");
    let out = run_arap(&prep, &scene.body_target, &cfg).expect("runs");
    assert!(out.positions.iter().all(|p| p.iter().all(|c| c.is_finite())), "tiny faces");
}

#[test]
fn disconnected_pieces_without_handles_are_carried_rigidly() {
    let m = mannequin();
    let g = garment(GarmentType::SkirtShort, 1000);
    // Add a small separate patch 30 cm in front of the body: no handle can reach it.
    let mut pos = g.positions.clone();
    let base = pos.len() as u32;
    pos.extend([Vec3::new(0.0, 1.0, 0.45), Vec3::new(0.05, 1.0, 0.45), Vec3::new(0.0, 1.05, 0.45)]);
    let mut faces = g.faces.clone();
    faces.push([base, base + 1, base + 2]);
    let g2 = TriMesh::new(pos, faces).expect("valid");
    let cfg = ArapConfig::default();
    let prep = prepare_arap(&g2, &m.mesh, &[], &cfg).expect("prepares");
    assert_eq!(prep.data.rigid_groups.len(), 1);
    let rot = Rotation3::from_euler_angles(0.0, 0.6, 0.0);
    let out = run_arap(&prep, &rigidly(&m.mesh, &rot, Vec3::zeros()), &cfg).expect("runs");
    let patch: Vec<Vec3> = (base..base + 3).map(|v| out.positions[v as usize]).collect();
    let expected: Vec<Vec3> = (base..base + 3).map(|v| rot * g2.positions[v as usize]).collect();
    assert!(max_error(&patch, &expected) < 1e-3, "patch {} m off", max_error(&patch, &expected));
}

#[test]
fn unusable_inputs_are_clear_errors() {
    let m = mannequin();
    let g = garment(GarmentType::SkirtShort, 800);
    // Garment 5 m from the body (more than NOT_ON_BODY_M): not on it, with or without pins
    // (which alone would carry it through the air), and the error says how far it is.
    let far = g.with_positions(g.positions.iter().map(|p| p + Vec3::new(5.0, 0.0, 0.0)).collect()).expect("finite");
    for pins in [vec![], vec![0, 1, 2]] {
        match prepare_arap(&far, &m.mesh, &pins, &ArapConfig::default()) {
            Err(ArapError::NotOnBody { nearest_m, .. }) => assert!(nearest_m > 4.0 && nearest_m < 6.0, "{nearest_m}"),
            other => panic!("expected NotOnBody, got {:?}", other.map(|_| ())),
        }
    }
    // A patch 5 cm in front of the chest: beyond the handle threshold but not off the body, so
    // pins alone may hold it; without pins there are no handles.
    let front = m
        .mesh
        .positions
        .iter()
        .filter(|p| (1.2..1.4).contains(&p.y))
        .copied()
        .max_by(|a, b| a.z.total_cmp(&b.z))
        .expect("chest vertices");
    let c = front + Vec3::new(0.0, 0.0, 0.05);
    let patch = gensim_mesh::TriMesh::new(
        vec![c, c + Vec3::new(0.01, 0.0, 0.0), c + Vec3::new(0.0, 0.01, 0.0)],
        vec![[0, 1, 2]],
    )
    .expect("patch");
    assert!(prepare_arap(&patch, &m.mesh, &[0], &ArapConfig::default()).is_ok());
    assert!(matches!(prepare_arap(&patch, &m.mesh, &[], &ArapConfig::default()), Err(ArapError::NoHandles { .. })));
    assert!(matches!(
        prepare_arap(&g, &m.mesh, &[1_000_000], &ArapConfig::default()),
        Err(ArapError::BadHandle { .. })
    ));
    let prep = prepare_arap(&g, &m.mesh, &[], &ArapConfig::default()).expect("prepares");
    assert!(matches!(run_arap(&prep, &g, &ArapConfig::default()), Err(ArapError::BodyMismatch { .. })));
    let bad = ArapConfig { n_steps: 0, ..ArapConfig::default() };
    assert!(matches!(prepare_arap(&g, &m.mesh, &[], &bad), Err(ArapError::Config(_))));
    // A body that does not move leaves the garment where it is, without solving.
    let still = run_arap(&prep, &m.mesh, &ArapConfig::default()).expect("runs");
    assert!(still.step_energies.is_empty());
    assert_eq!(still.positions, g.positions);
}

#[test]
fn shipped_arap_config_is_the_default() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../configs/arap.toml"))
        .expect("configs/arap.toml");
    let cfg: ArapConfig = toml::from_str(&text).expect("parses");
    assert_eq!(cfg, ArapConfig::default());
    assert!(toml::from_str::<ArapConfig>("n_stepz = 3").is_err());
}
