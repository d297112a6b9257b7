//! Properties of the scene kit: the mannequin in every pose and several shapes, every garment
//! type, scene folders.

use gensim_mesh::{BodyQuery, Topology, Vec3, boundary_loops, face_areas, manifold_report, self_crossed_faces};
use gensim_property_tests::mannequin;
use gensim_scene::{
    BodyShape, FabricLibrary, GarmentType, Joint, POSE_NAMES, Pose, Scene, SceneSpec, build_garment, generate_scene,
};
use rand::SeedableRng;

fn shapes() -> Vec<BodyShape> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    vec![
        BodyShape::default(),
        BodyShape::random(&mut rng),
        BodyShape::random(&mut rng),
        BodyShape::default().with_girth_scale(1.3),
    ]
}

#[test]
fn mannequin_is_closed_manifold_genus_zero_in_every_pose_and_shape() {
    let m = mannequin();
    let topo = Topology::new(&m.mesh);
    let r = manifold_report(&m.mesh, &topo);
    assert!(r.is_watertight(), "{r:?}");
    assert_eq!(r.euler_characteristic, 2);
    assert_eq!(r.components, 1);
    let rest_area: f64 = face_areas(&m.mesh).iter().sum();
    for shape in shapes() {
        for name in POSE_NAMES {
            let body = m.body(&shape, &Pose::library(name).expect("known pose")).expect("poses");
            // Same connectivity, so the same (closed, genus-0) surface; check that the geometry
            // did not degenerate: finite, no collapsed faces, area within ±50% of the rest.
            assert!(body.positions.iter().all(|p| p.iter().all(|c| c.is_finite())), "{name}");
            let areas = face_areas(&body);
            assert!(areas.iter().all(|&a| a > 1e-10), "{name}: a face collapsed");
            let total: f64 = areas.iter().sum();
            assert!((0.5..1.5).contains(&(total / rest_area)), "{name}: area ratio {}", total / rest_area);
            let r2 = manifold_report(&body, &Topology::new(&body));
            assert!(r2.is_watertight() && r2.euler_characteristic == 2, "{name}");
        }
    }
}

#[test]
fn mannequin_has_human_proportions_with_separate_limbs() {
    let m = mannequin();
    let (lo, hi) = m.mesh.bounding_box();
    assert!((hi.y - lo.y - m.shape.height_m).abs() < 0.03 * m.shape.height_m, "height {}", hi.y - lo.y);
    assert!(lo.y.abs() < 0.02, "feet on the ground: lowest point {}", lo.y);
    let q = BodyQuery::new(&m.mesh).expect("body");
    let inside = |p: Vec3| q.closest(&p).signed_distance < 0.0;
    let sk = &m.skeleton;
    for j in [Joint::LKnee, Joint::LHip, Joint::LAnkle, Joint::LElbow, Joint::LWrist, Joint::Chest, Joint::Head] {
        assert!(inside(sk.joint(j) + Vec3::new(0.0, 0.01, 0.0)), "{j:?} is not inside the body");
    }
    // Legs separate: the point between the knees is outside; arms clear of the torso at the elbow.
    let knee = sk.joint(Joint::LKnee);
    assert!(!inside(Vec3::new(0.0, knee.y, knee.z)));
    let elbow = sk.joint(Joint::LElbow);
    assert!(!inside(Vec3::new(0.5 * elbow.x, elbow.y, elbow.z)) || elbow.x < 0.2);
    assert!(!inside(Vec3::new(elbow.x - 0.07, elbow.y - 0.02, elbow.z)));
}

#[test]
fn shape_parameters_change_the_body_in_the_right_direction() {
    let m = mannequin();
    let tall = BodyShape { height_m: 1.9, ..BodyShape::default() };
    let body = m.body(&tall, &Pose::rest()).expect("shape");
    let (lo, hi) = body.bounding_box();
    assert!((hi.y - lo.y) > 1.85, "taller body is {} m", hi.y - lo.y);
    let wide = m.body(&BodyShape::default().with_girth_scale(1.3), &Pose::rest()).expect("shape");
    let width = |b: &gensim_mesh::TriMesh, y: f64| {
        b.positions.iter().filter(|p| (p.y - y).abs() < 0.02 && p.x.abs() < 0.25).map(|p| p.x.abs()).fold(0.0, f64::max)
    };
    let hip_y = m.skeleton.joint(Joint::Pelvis).y;
    assert!(width(&wide, hip_y) > 1.2 * width(&m.mesh, hip_y));
}

#[test]
fn every_garment_type_is_a_clean_open_surface_outside_the_rest_body() {
    let m = mannequin();
    let q = BodyQuery::new(&m.mesh).expect("body");
    for kind in GarmentType::ALL {
        let g = build_garment(kind, 2000, &m.shape, &m.mesh).expect("builds");
        let topo = Topology::new(&g.mesh);
        let r = manifold_report(&g.mesh, &topo);
        let loops = boundary_loops(&g.mesh, &topo).len();
        let expected_loops = match kind {
            GarmentType::SkirtShort | GarmentType::SkirtLong | GarmentType::SkirtFlared => 2,
            GarmentType::Pants | GarmentType::Shorts => 3,
            GarmentType::Top | GarmentType::TShirt | GarmentType::Tank | GarmentType::Dress => 4,
        };
        assert!(r.is_manifold(), "{}: {r:?}", kind.name());
        assert_eq!(r.components, 1, "{}", kind.name());
        assert_eq!(loops, expected_loops, "{}: openings", kind.name());
        assert_eq!(r.euler_characteristic, 2 - loops as i64, "{}: genus 0 expected", kind.name());
        let closest = q.closest_many(&g.mesh.positions).expect("finite");
        let min_gap = closest.iter().map(|c| c.signed_distance).fold(f64::INFINITY, f64::min);
        assert!(min_gap > 0.0, "{} penetrates the rest body by {} m", kind.name(), -min_gap);
        assert!(!g.pins.is_empty() && g.pins.len() < g.mesh.n_vertices() / 3, "{}: {} pins", kind.name(), g.pins.len());
        assert_eq!(g.mesh.uv_faces.len(), g.mesh.n_faces(), "{}: UVs", kind.name());
        assert!(face_areas(&g.mesh).iter().all(|&a| a > 0.0), "{}: zero-area face", kind.name());
        // The relaxation onto the iso-surface folds a few faces in the crotch of the pants and
        // shorts at coarse resolutions (docs/measurements/reference.md): bounded there.
        let crossed = self_crossed_faces(&g.mesh.positions, &g.mesh.faces, &topo.edges);
        let bound = if matches!(kind, GarmentType::Pants | GarmentType::Shorts) { g.mesh.n_faces() / 400 } else { 0 };
        assert!(crossed.len() <= bound, "{} crosses itself through {} faces", kind.name(), crossed.len());
    }
}

#[test]
fn resolution_knob_hits_its_target() {
    let m = mannequin();
    for (kind, n) in [(GarmentType::SkirtLong, 1000), (GarmentType::TShirt, 3000), (GarmentType::Pants, 10_000)] {
        let g = build_garment(kind, n, &m.shape, &m.mesh).expect("builds");
        let ratio = g.mesh.n_vertices() as f64 / n as f64;
        assert!((0.75..1.33).contains(&ratio), "{}: asked {n}, got {}", kind.name(), g.mesh.n_vertices());
    }
    assert!(build_garment(GarmentType::Top, 10, &m.shape, &m.mesh).is_err());
}

#[test]
fn scenes_for_every_type_and_pose_round_trip_through_folders() {
    let fabrics = FabricLibrary::embedded();
    let dir = std::env::temp_dir().join(format!("gensim-scene-test-{}", std::process::id()));
    let mut cases: Vec<(GarmentType, &str)> = GarmentType::ALL.iter().map(|&g| (g, "walk")).collect();
    cases.extend(POSE_NAMES.iter().map(|&p| (GarmentType::SkirtShort, p)));
    for (i, (garment, pose)) in cases.into_iter().enumerate() {
        let spec = SceneSpec {
            garment,
            vertices: 800,
            pose: pose.into(),
            shape: "random".into(),
            fabric: "denim".into(),
            seed: i as u64,
        };
        let scene = generate_scene(&spec, &fabrics).expect("generates");
        let sub = dir.join(format!("s{i}"));
        scene.write(&sub).expect("writes");
        let back = Scene::load(&sub, &fabrics).expect("loads");
        assert_eq!(back.garment.faces, scene.garment.faces);
        assert_eq!(back.pins, scene.pins);
        assert_eq!(back.config.garment_type, garment);
        assert!(back.skin.is_some());
        assert_eq!(back.body_target.faces, back.body_template.faces);
    }
    // Broken folders give errors, not panics.
    let sub = dir.join("s0");
    std::fs::write(sub.join("scene.toml"), "garment_type = \"skirt-long\"\nfabric = \"denim\"\ncolour = 1\n")
        .expect("write");
    assert!(Scene::load(&sub, &fabrics).is_err(), "unknown key accepted");
    std::fs::write(sub.join("scene.toml"), "garment_type = \"skirt-long\"\nfabric = \"tweed\"\n").expect("write");
    assert!(Scene::load(&sub, &fabrics).is_err(), "unknown fabric accepted");
    std::fs::write(sub.join("scene.toml"), "garment_type = \"skirt-long\"\nfabric = \"denim\"\npins = [99999999]\n")
        .expect("write");
    assert!(Scene::load(&sub, &fabrics).is_err(), "out-of-range pin accepted");
    std::fs::write(sub.join("scene.toml"), "garment_type = \"skirt-long\"\nfabric = \"denim\"\n").expect("write");
    std::fs::copy(sub.join("garment_template.obj"), sub.join("body_target.obj")).expect("copy");
    assert!(Scene::load(&sub, &fabrics).is_err(), "mismatched bodies accepted");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn garment_and_body_builds_are_bit_identical_run_to_run() {
    // Each build uses fresh hash maps (randomly seeded per map), so any dependence of the
    // float sums on map order shows up as a difference here; the ARAP cache keys need bits.
    let m = mannequin();
    let a = build_garment(GarmentType::Top, 1000, &m.shape, &m.mesh).expect("garment");
    let b = build_garment(GarmentType::Top, 1000, &m.shape, &m.mesh).expect("garment");
    assert_eq!(a.mesh.positions, b.mesh.positions);
    assert_eq!(a.mesh.faces, b.mesh.faces);
    let c = gensim_scene::Mannequin::build(0.05).expect("coarse mannequin");
    let d = gensim_scene::Mannequin::build(0.05).expect("coarse mannequin");
    assert_eq!(c.mesh.positions, d.mesh.positions);
}
