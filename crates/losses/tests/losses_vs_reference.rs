//! The tensor losses against the f64 reference (`gensim_physics::physics_terms`), their
//! gradients against finite differences, their zeros, and their stability.

use burn::tensor::{Device, Tensor};
use gensim_losses::{GarmentGraph, GarmentSpec, LossInputs, LossTerms, LossWeights, Terms, physics_losses};
use gensim_mesh::{BodyQuery, TriMesh, Vec3};
use gensim_physics::{BodyContact, EnergyInput, physics_terms};
use gensim_scene::{Fabric, FabricLibrary, GarmentType, Mannequin, build_garment, find_pins};
use gensim_tensor::{cpu_device, ndarray_device, positions, to_vec};

fn fabric(name: &str) -> Fabric {
    FabricLibrary::embedded().get(name).expect("known fabric")
}

/// A small bumpy sheet: (n+1)² vertices, interior vertices and hinges of every kind.
fn sheet(n: usize, size: f64) -> TriMesh {
    let mut pos = Vec::new();
    for i in 0..=n {
        for j in 0..=n {
            let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
            pos.push(Vec3::new(u * size, 0.01 * (7.0 * u).sin() * (5.0 * v).cos(), v * size));
        }
    }
    let mut faces = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let a = (i * (n + 1) + j) as u32;
            let (b, c, d) = (a + 1, a + (n + 1) as u32, a + (n + 2) as u32);
            faces.push([a, b, d]);
            faces.push([a, d, c]);
        }
    }
    TriMesh::new(pos, faces).expect("valid sheet")
}

struct Case {
    rest: TriMesh,
    fabric: Fabric,
    pins: Vec<u32>,
    targets: Vec<Vec3>,
    contacts: Vec<BodyContact>,
}

fn reference(c: &Case, x: &[Vec3], eps: f64) -> Terms<f64> {
    let weights = LossWeights { collision_margin_m: eps, ..LossWeights::default() };
    let input = EnergyInput { x, pins: &c.pins, pin_targets: &c.targets, contacts: &c.contacts, weights: &weights };
    physics_terms(&c.rest, &c.fabric, &input)
}

fn tensors(c: &Case, x: &[Vec3], device: &Device) -> (GarmentGraph, LossInputs, Tensor<2>) {
    let graph = GarmentGraph::new(&[GarmentSpec { rest: &c.rest, fabric: c.fabric, pins: c.pins.clone() }], device)
        .expect("graph");
    let pts: Vec<Vec3> = c.contacts.iter().map(|k| k.point).collect();
    let nrm: Vec<Vec3> = c.contacts.iter().map(|k| k.normal).collect();
    let inputs = LossInputs::new(&graph, &c.targets, &pts, &nrm, device).expect("inputs");
    (graph, inputs, positions(x, device))
}

fn values(t: &LossTerms) -> [f64; 6] {
    t.named().map(|(_, v)| to_vec(v.clone())[0])
}

fn ref_values(r: &Terms<f64>) -> [f64; 6] {
    r.named().map(|(_, v)| *v)
}

/// A sheet lying 2 mm above a flat "body" at y = −0.005 (+y normal), pinned at one corner.
fn sheet_case(name: &str) -> Case {
    let rest = sheet(6, 0.2);
    let contacts =
        rest.positions.iter().map(|p| BodyContact { point: Vec3::new(p.x, -0.005, p.z), normal: Vec3::y() }).collect();
    Case {
        rest: rest.clone(),
        fabric: fabric(name),
        pins: vec![0, 6],
        targets: vec![rest.positions[0], rest.positions[6]],
        contacts,
    }
}

fn skirt_case() -> Case {
    let m = Mannequin::standard().expect("mannequin");
    let g = build_garment(GarmentType::SkirtShort, 600, &m.shape, &m.mesh).expect("skirt");
    let q = BodyQuery::new(&m.mesh).expect("body");
    let contacts = q.closest_many(&g.mesh.positions).expect("finite").iter().map(BodyContact::from).collect();
    let pins = find_pins(GarmentType::SkirtShort, &g.mesh);
    let targets = pins.iter().map(|&p| g.mesh.positions[p as usize] + Vec3::new(0.0, 0.01, 0.0)).collect();
    Case { rest: g.mesh, fabric: fabric("denim"), pins, targets, contacts }
}

fn wobble(x: &[Vec3], amp: f64) -> Vec<Vec3> {
    x.iter()
        .enumerate()
        .map(|(i, p)| {
            let t = i as f64;
            p + Vec3::new((1.3 * t).sin(), (0.7 * t).cos(), (2.1 * t).sin()) * amp
        })
        .collect()
}

#[test]
fn tensor_terms_match_the_f64_reference_on_both_cpu_backends() {
    for device in [cpu_device(), ndarray_device()] {
        terms_match_reference(&device);
    }
}

fn terms_match_reference(device: &Device) {
    let device = device.clone();
    let w = LossWeights::default();
    for case in [sheet_case("cotton"), sheet_case("leather"), skirt_case()] {
        for amp in [0.0, 0.002, 0.01] {
            let x = wobble(&case.rest.positions, amp);
            let (graph, inputs, xt) = tensors(&case, &x, &device);
            let got = values(&physics_losses(&graph, xt, &inputs, &w));
            let want = ref_values(&reference(&case, &x, w.collision_margin_m));
            for (k, (g, r)) in got.iter().zip(&want).enumerate() {
                let tol = 2e-3 * r.abs().max(1e-3) + 1e-6;
                assert!((g - r).abs() <= tol, "term {k} amp {amp}: tensor {g} vs reference {r}");
            }
        }
    }
}

#[test]
fn gradients_match_finite_differences_of_the_reference() {
    let device = cpu_device().autodiff();
    let w = LossWeights::default();
    let case = sheet_case("cotton");
    let x = wobble(&case.rest.positions, 0.004);
    let (graph, inputs, _) = tensors(&case, &x, &device);
    let xt = positions(&x, &device).require_grad();
    let total = physics_losses(&graph, xt.clone(), &inputs, &w).weighted_sum(&w.gamma);
    let grads = total.backward();
    let g = to_vec(xt.grad(&grads).expect("gradient"));
    let f = |x: &[Vec3]| {
        let r = reference(&case, x, w.collision_margin_m);
        r.weighted_sum(&w.gamma)
    };
    let h = 1e-6;
    let scale = g.iter().map(|v| v.abs()).fold(0.0, f64::max);
    for v in [0usize, 3, 8, 17, 24, 30, 45] {
        for k in 0..3 {
            let mut xp = x.clone();
            xp[v][k] += h;
            let mut xm = x.clone();
            xm[v][k] -= h;
            let fd = (f(&xp) - f(&xm)) / (2.0 * h);
            let ad = g[3 * v + k];
            assert!(
                (fd - ad).abs() <= 2e-2 * fd.abs().max(1e-3 * scale),
                "vertex {v} axis {k}: autodiff {ad} vs fd {fd}"
            );
        }
    }
}

#[test]
fn losses_vanish_where_they_should() {
    let device = cpu_device();
    let w = LossWeights::default();
    // The template on the template body: no stretch, no bending change, no gravity change,
    // pins on target.
    let mut case = skirt_case();
    case.targets = case.pins.iter().map(|&p| case.rest.positions[p as usize]).collect();
    let (graph, inputs, xt) = tensors(&case, &case.rest.positions.clone(), &device);
    let t = values(&physics_losses(&graph, xt, &inputs, &w));
    // Restrain in joules of f32 edge lengths: a 1 % stretch of this skirt costs about 0.05 J.
    assert!(t[0].abs() < 1e-9 && t[1].abs() < 1e-6 && t[2].abs() < 1e-9, "{t:?}");
    assert!(t[3].abs() < 1e-6 * case.fabric.bending_stiffness_nm.max(1.0), "bending {}", t[3]);
    // A vertex 1 cm outside the body costs nothing; on the surface it costs.
    let sheet = sheet_case("silk");
    let lifted: Vec<Vec3> = sheet.rest.positions.iter().map(|p| Vec3::new(p.x, -0.005 + 0.01, p.z)).collect();
    let (graph, inputs, xt) = tensors(&sheet, &lifted, &device);
    assert_eq!(values(&physics_losses(&graph, xt, &inputs, &w))[5], 0.0);
    let on: Vec<Vec3> = sheet.rest.positions.iter().map(|p| Vec3::new(p.x, -0.005, p.z)).collect();
    let (graph, inputs, xt) = tensors(&sheet, &on, &device);
    assert!((values(&physics_losses(&graph, xt, &inputs, &w))[5] - 1.0).abs() < 1e-4);
    // A flat sheet is perfectly smooth; the same sheet made bumpy is not.
    let flat: Vec<Vec3> = sheet.rest.positions.iter().map(|p| Vec3::new(p.x, 0.0, p.z)).collect();
    let flat_case = Case { rest: sheet.rest.with_positions(flat.clone()).expect("finite"), ..sheet_case("silk") };
    let (graph, inputs, xt) = tensors(&flat_case, &flat, &device);
    assert!(values(&physics_losses(&graph, xt, &inputs, &w))[4] < 1e-6);
    let (graph, inputs, xt) = tensors(&flat_case, &sheet.rest.positions, &device);
    assert!(values(&physics_losses(&graph, xt, &inputs, &w))[4] > 1e-2);
}

#[test]
fn losses_and_gradients_stay_finite_on_degenerate_input() {
    let device = cpu_device().autodiff();
    let w = LossWeights::default();
    let mut leather = fabric("leather");
    leather.stretch_std /= 10.0;
    let base = sheet_case("cotton");
    let mut cases: Vec<(&str, Case, Vec<Vec3>)> = Vec::new();
    // Zero-length and 1e-9 m edges: collapse vertex 8 onto 9, put vertex 15 1e-9 m from 16.
    let mut x = base.rest.positions.clone();
    x[8] = x[9];
    x[15] = x[16] + Vec3::new(1e-9, 0.0, 0.0);
    cases.push(("collapsed edges", sheet_case("cotton"), x));
    // Rest mesh with 1e-9 m edges too.
    let mut tiny = base.rest.clone();
    tiny.positions[15] = tiny.positions[16] + Vec3::new(1e-9, 0.0, 0.0);
    let tiny_x = tiny.positions.clone();
    cases.push(("tiny rest edges", Case { rest: tiny, ..sheet_case("cotton") }, tiny_x));
    // Folded flat (θ ≈ π): mirror half of the sheet onto the other.
    let folded: Vec<Vec3> = base
        .rest
        .positions
        .iter()
        .map(|p| if p.x > 0.1 { Vec3::new(0.2 - p.x, p.y + 1e-7, p.z) } else { *p })
        .collect();
    cases.push(("folded", sheet_case("cotton"), folded));
    // Stiff leather with σ/10, and a 1e4× displacement.
    let huge: Vec<Vec3> = base.rest.positions.iter().map(|p| p * 1e4).collect();
    cases.push(("1e4x", Case { fabric: leather, ..sheet_case("leather") }, huge));
    for (what, case, x) in cases {
        let (graph, inputs, _) = tensors(&case, &x, &device);
        let xt = positions(&x, &device).require_grad();
        let terms = physics_losses(&graph, xt.clone(), &inputs, &w);
        let vals = values(&terms);
        assert!(vals.iter().all(|v| v.is_finite()), "{what}: {vals:?}");
        let grads = terms.weighted_sum(&w.gamma).backward();
        let g = to_vec(xt.grad(&grads).expect("gradient"));
        assert!(g.iter().all(|v| v.is_finite()), "{what}: non-finite gradient");
    }
}

#[test]
fn a_batch_is_the_mean_of_its_garments() {
    let device = cpu_device();
    let w = LossWeights::default();
    let (a, b) = (sheet_case("cotton"), skirt_case());
    let (xa, xb) = (wobble(&a.rest.positions, 0.003), wobble(&b.rest.positions, 0.003));
    let single = |c: &Case, x: &[Vec3]| {
        let (g, i, t) = tensors(c, x, &device);
        values(&physics_losses(&g, t, &i, &w))
    };
    let (va, vb) = (single(&a, &xa), single(&b, &xb));
    let graph = GarmentGraph::new(
        &[
            GarmentSpec { rest: &a.rest, fabric: a.fabric, pins: a.pins.clone() },
            GarmentSpec { rest: &b.rest, fabric: b.fabric, pins: b.pins.clone() },
        ],
        &device,
    )
    .expect("batch");
    let cat = |u: &[Vec3], v: &[Vec3]| u.iter().chain(v).copied().collect::<Vec<_>>();
    let pts = cat(
        &a.contacts.iter().map(|c| c.point).collect::<Vec<_>>(),
        &b.contacts.iter().map(|c| c.point).collect::<Vec<_>>(),
    );
    let nrm = cat(
        &a.contacts.iter().map(|c| c.normal).collect::<Vec<_>>(),
        &b.contacts.iter().map(|c| c.normal).collect::<Vec<_>>(),
    );
    let inputs = LossInputs::new(&graph, &cat(&a.targets, &b.targets), &pts, &nrm, &device).expect("inputs");
    let vab = values(&physics_losses(&graph, positions(&cat(&xa, &xb), &device), &inputs, &w));
    for k in 0..6 {
        let mean = 0.5 * (va[k] + vb[k]);
        assert!((vab[k] - mean).abs() <= 1e-3 * mean.abs().max(1e-6), "term {k}: batch {} vs mean {mean}", vab[k]);
    }
}

/// Leaving the collision term out changes nothing when no vertex is within the margin, and is
/// visible when one is (so the switch does what it says).
#[test]
fn skipping_the_collision_term_is_exact_only_where_it_has_nothing_to_act_on() {
    let device = cpu_device();
    let c = sheet_case("cotton");
    let w = LossWeights::default();
    let skip = gensim_losses::ActiveTerms { collision: false };
    // 2 mm above the body plane is inside the 3 mm margin; 5 cm above is not.
    for (lift, expect_equal) in [(0.05, true), (0.0, false)] {
        let x: Vec<Vec3> = c.rest.positions.iter().map(|p| p + Vec3::new(0.0, lift, 0.0)).collect();
        let (graph, inputs, xt) = tensors(&c, &x, &device);
        let all = to_vec(physics_losses(&graph, xt.clone(), &inputs, &w).weighted_sum(&w.gamma))[0];
        let some = to_vec(gensim_losses::physics_losses_of(&graph, xt, &inputs, &w, skip).weighted_sum(&w.gamma))[0];
        assert_eq!(all == some, expect_equal, "lift {lift}: {all} vs {some}");
    }
}
