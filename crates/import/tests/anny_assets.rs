//! Importer tests on the real assets. They need `scripts/fetch-assets.sh` to have run (the README
//! test command does it); without the assets they fail with that instruction, never skip.

use gensim_import::{AnnyMotion, Bvh, Phenotype, anny_garment, anny_scene, cmu_bvh_dir, shared_anny};
use gensim_mesh::{BodyQuery, Topology, Vec3, manifold_report};
use gensim_scene::{FabricLibrary, GarmentType, MIN_CLEARANCE_M, Pose, Scene};
use nalgebra::UnitQuaternion;

fn model() -> &'static gensim_import::AnnyModel {
    shared_anny().unwrap_or_else(|e| panic!("{e}"))
}

fn clip(name: &str) -> Bvh {
    let p = cmu_bvh_dir().join(name);
    let text = std::fs::read_to_string(&p)
        .unwrap_or_else(|e| panic!("{}: {e}; run scripts/fetch-assets.sh first", p.display()));
    Bvh::parse(&text, name).expect("CMU clip parses")
}

fn height(mesh: &gensim_mesh::TriMesh) -> f64 {
    let (lo, hi) = mesh.bounding_box();
    hi.y - lo.y
}

#[test]
fn base_mesh_rig_and_weights_load() {
    let m = model();
    let body = m.body(&Phenotype::default()).expect("default body");
    assert_eq!(body.mesh.n_vertices(), 13_380);
    assert_eq!(body.n_bones(), 31);
    let r = manifold_report(&body.mesh, &Topology::new(&body.mesh));
    eprintln!("anny default: height {:.3} m, {r:?}", height(&body.mesh));
    assert!(r.is_watertight(), "{r:?}");
    let (lo, _) = body.mesh.bounding_box();
    assert!(lo.y.abs() < 1e-9, "feet on the ground");
    assert!((1.5..1.9).contains(&height(&body.mesh)), "{}", height(&body.mesh));
    // Left bones on +x, the head above the hips.
    let l = body.index_of("LeftUpLeg").expect("bone");
    assert!(body.heads[l].x > 0.03);
    assert!(body.heads[body.index_of("Head").expect("bone")].y > body.heads[0].y + 0.4);
}

#[test]
fn identity_pose_reproduces_the_rest_mesh() {
    let body = model().body(&Phenotype::default()).expect("body");
    let t = body.bone_transforms(&vec![UnitQuaternion::identity(); body.n_bones()], &Vec3::zeros()).expect("t");
    let posed = body.posed(&t).expect("posed");
    let worst = posed.positions.iter().zip(&body.mesh.positions).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
    assert!(worst < 1e-6, "{worst}");
}

#[test]
fn one_rotated_forearm_moves_only_its_weighted_vertices() {
    let body = model().body(&Phenotype::default()).expect("body");
    let fore = body.index_of("LeftForeArm").expect("bone");
    let mut local = vec![UnitQuaternion::identity(); body.n_bones()];
    local[fore] = UnitQuaternion::from_axis_angle(&Vec3::x_axis(), -1.2);
    let t = body.bone_transforms(&body.globals_from_locals(&local), &Vec3::zeros()).expect("t");
    let posed = body.posed(&t).expect("posed");
    // Bones at or below the forearm.
    let mut below = vec![false; body.n_bones()];
    for b in 0..body.n_bones() {
        below[b] = b == fore || body.parents[b].is_some_and(|p| below[p]);
    }
    let mut moved = 0;
    for v in 0..posed.n_vertices() {
        let d = (posed.positions[v] - body.mesh.positions[v]).norm();
        let weighted = (0..4).any(|k| body.skin.weights[v][k] > 0.0 && below[body.skin.joints[v][k] as usize]);
        if weighted {
            moved += usize::from(d > 1e-9);
        } else {
            assert!(d < 1e-12, "vertex {v} moved {d} without forearm weight");
        }
    }
    assert!(moved > 300, "{moved} vertices moved");
}

#[test]
fn macro_phenotype_axes_change_the_body() {
    let m = model();
    let h = |p: Phenotype| height(&m.body(&p).expect("body").mesh);
    let short = h(Phenotype { height: 0.0, ..Default::default() });
    let tall = h(Phenotype { height: 1.0, ..Default::default() });
    let female = h(Phenotype { gender: 0.0, ..Default::default() });
    let male = h(Phenotype { gender: 1.0, ..Default::default() });
    let child = h(Phenotype { age: 0.1875, ..Default::default() });
    eprintln!("heights: short {short:.3} tall {tall:.3} female {female:.3} male {male:.3} child {child:.3}");
    assert!(tall > short + 0.2 && male > female + 0.05 && child < female - 0.2);
    // Weight: the waist (vertices 0.95–1.05 m up, near the midline) gets wider.
    let waist = |p: Phenotype| {
        let b = m.body(&p).expect("body");
        let ring: Vec<f64> = b
            .mesh
            .positions
            .iter()
            .filter(|x| (0.98..1.02).contains(&x.y) && x.x.abs() < 0.25)
            .map(|x| x.x.abs())
            .collect();
        ring.iter().cloned().fold(0.0, f64::max)
    };
    let (thin, heavy) = (
        waist(Phenotype { weight: 0.0, ..Default::default() }),
        waist(Phenotype { weight: 1.0, ..Default::default() }),
    );
    eprintln!("waist half-width: thin {thin:.3} heavy {heavy:.3}");
    assert!(heavy > thin + 0.02);
}

#[test]
fn cmu_clips_parse_and_retarget() {
    let c = clip("01_01.bvh");
    assert_eq!(c.joints.len(), 31);
    assert_eq!(c.n_frames(), 2752);
    let body = model().body(&Phenotype::default()).expect("body");
    let motion = AnnyMotion::Bvh { clip: Box::new(c), frame: 120 };
    let (g, root) = motion.on(&body).expect("retarget");
    let posed = body.posed(&body.bone_transforms(&g, &root).expect("t")).expect("posed");
    assert!(posed.positions.iter().all(|p| p.iter().all(|x| x.is_finite())));
    let moved = posed.positions.iter().zip(&body.mesh.positions).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
    let (lo, hi) = posed.bounding_box();
    eprintln!("frame 120: max vertex motion {moved:.3} m, lowest {:.3}, highest {:.3}", lo.y, hi.y);
    assert!(moved > 0.05, "the clip moves the body");
    // Retargeted, not broken: still a body standing near the floor, no bone stretched.
    assert!(lo.y.abs() < 0.2 && (1.2..2.1).contains(&(hi.y - lo.y)), "{lo} {hi}");
    // Bone directions match the clip's (for a mapped bone): the retarget's defining property.
    let c = clip("01_01.bvh");
    let (gb, _) = c.global_pose(120).expect("pose");
    for name in ["LeftUpLeg", "LeftLeg", "RightArm", "RightForeArm", "Spine1"] {
        let (b, j) = (body.index_of(name).expect("bone"), c.index_of(name).expect("joint"));
        let da = g[b] * (body.tails[b] - body.heads[b]).normalize();
        let db = gb[j] * c.rest_direction(j).expect("direction");
        assert!((da - db).norm() < 1e-6, "{name}: {da} vs {db}");
    }
}

#[test]
fn cmu_clips_retarget_onto_the_mannequin() {
    use gensim_scene::{BodyShape, Joint, Mannequin};
    let c = clip("01_01.bvh");
    let m = Mannequin::standard().expect("mannequin");
    let pose = gensim_import::retarget_bvh_on_mannequin(&m.skeleton, &c, 120, gensim_import::clip_floor(&c))
        .expect("retarget");
    let joints = m.posed_joints(&BodyShape::default(), &pose).expect("joints");
    let body = m.body(&BodyShape::default(), &pose).expect("body");
    let (lo, hi) = body.bounding_box();
    assert!(lo.y.abs() < 0.2 && (1.2..2.1).contains(&(hi.y - lo.y)), "{lo} {hi}");
    // Each mapped bone points where the clip's line between the two joints points, the hips'
    // (three children in the clip) included.
    let (gb, _) = c.global_pose(120).expect("pose");
    for (j, child) in [
        (Joint::Pelvis, Joint::Spine),
        (Joint::LHip, Joint::LKnee),
        (Joint::LKnee, Joint::LAnkle),
        (Joint::RShoulder, Joint::RElbow),
    ] {
        let b = c.index_of(gensim_import::anny_bone_of(j)).expect("joint");
        let cb = c.index_of(gensim_import::anny_bone_of(child)).expect("joint");
        let d = (joints[child.index()] - joints[j.index()]).normalize();
        let db = gb[b] * (c.rest_position(cb) - c.rest_position(b)).normalize();
        assert!((d - db).norm() < 1e-6, "{j:?}: {d} vs {db}");
    }
    // The clip's frame 0 stands upright: so does the mannequin's back (it folded over when the
    // hips were matched by their bone's own direction, which their three children set).
    let upright =
        gensim_import::retarget_bvh_on_mannequin(&m.skeleton, &c, 0, gensim_import::clip_floor(&c)).expect("retarget");
    let joints = m.posed_joints(&BodyShape::default(), &upright).expect("joints");
    let back = (joints[Joint::Spine.index()] - joints[Joint::Pelvis.index()]).normalize();
    assert!(back.y > 0.95, "{back}");
    // A clip without one of the mapped joints is refused, naming it.
    let mut missing = clip("01_01.bvh");
    if let Some(k) = missing.index_of("LeftLeg") {
        missing.joints[k].name = "LeftShin".into();
    }
    let err = gensim_import::require_cmu_joints(&missing).expect_err("refused").to_string();
    assert!(err.contains("LeftLeg"), "{err}");
}

#[test]
fn anny_scenes_have_garments_outside_the_body_and_round_trip() {
    let m = model();
    let fabrics = FabricLibrary::embedded();
    let template = m.body(&Phenotype::default()).expect("body");
    for kind in [GarmentType::SkirtLong, GarmentType::TShirt, GarmentType::Pants] {
        let g = anny_garment(kind, 2000, &template).expect("garment");
        let q = BodyQuery::new(&template.mesh).expect("query");
        let worst = q
            .closest_many(&g.mesh.positions)
            .expect("closest")
            .iter()
            .map(|c| c.signed_distance)
            .fold(f64::INFINITY, f64::min);
        eprintln!(
            "{}: {} vertices, {} pins, min clearance {worst:.4} m",
            kind.name(),
            g.mesh.n_vertices(),
            g.pins.len()
        );
        assert!(worst > 0.5 * MIN_CLEARANCE_M, "{}: {worst}", kind.name());
        assert!(!g.pins.is_empty());
    }
    let g = anny_garment(GarmentType::SkirtLong, 2000, &template).expect("garment");
    let target = m.body(&Phenotype { weight: 0.8, ..Default::default() }).expect("body");
    let walk = AnnyMotion::Pose(Pose::library("walk").expect("pose"));
    let scene = anny_scene(&g, &template, &target, &walk, "cotton", &fabrics, None).expect("scene");
    assert!(scene.skin.is_none(), "shape change: no LBS skin");
    let dir = std::env::temp_dir().join(format!("gensim-anny-scene-{}", std::process::id()));
    scene.write(&dir).expect("write");
    let back = Scene::load(&dir, &fabrics).expect("load");
    assert_eq!(back.body_target.n_vertices(), 13_380);
    assert_eq!(back.garment.n_vertices(), g.mesh.n_vertices());
    std::fs::remove_dir_all(&dir).ok();
    let same = anny_scene(&g, &template, &template, &walk, "cotton", &fabrics, None).expect("scene");
    assert!(same.skin.is_some());
}

#[test]
fn posed_anny_bodies_keep_the_mesh_properties() {
    let m = model();
    for (p, pose) in
        [(Phenotype::default(), "crouch"), (Phenotype { gender: 1.0, weight: 0.9, ..Default::default() }, "walk")]
    {
        let body = m.body(&p).expect("body");
        let (g, t) = gensim_import::pose_on_anny(&body, &Pose::library(pose).expect("pose")).expect("pose on anny");
        let mesh = body.posed(&body.bone_transforms(&g, &t).expect("t")).expect("posed");
        assert_eq!(mesh.faces, body.mesh.faces, "same topology");
        let r = manifold_report(&mesh, &Topology::new(&mesh));
        assert!(r.non_manifold_edges == 0 && r.boundary_loops == 0 && r.euler_characteristic == 2, "{pose}: {r:?}");
        let l = gensim_mesh::cotan_laplacian(&mesh).expect("assembles");
        let n = mesh.n_vertices();
        let mut row_sum = vec![0.0; n];
        let mut entries = std::collections::HashMap::new();
        for j in 0..n {
            for (&i, &v) in l.row_idx_of_col_raw(j).iter().zip(l.val_of_col(j)) {
                row_sum[i] += v;
                entries.insert((i, j), v);
            }
        }
        let scale = entries.values().map(|v: &f64| v.abs()).fold(0.0, f64::max);
        for (&(i, j), &v) in &entries {
            let vt = entries.get(&(j, i)).copied().unwrap_or(0.0);
            assert!((v - vt).abs() <= 1e-12 * scale, "{pose}: L[{i},{j}] = {v}, L[{j},{i}] = {vt}");
        }
        assert!(row_sum.iter().all(|s| s.abs() <= 1e-10 * scale), "{pose}: L·1 ≠ 0");
    }
}
