//! Properties of the physics enforcing network: zero magnitude gives the aligned input back,
//! no displacement points into the body, the output follows any renumbering of the garment,
//! model files round-trip exactly, and the CPU backends agree.

mod common;

use burn::module::Param;
use burn::tensor::{Device, Tensor, TensorData};
use common::{Scene, small_config};
use gensim_mesh::{TriMesh, Vec3};
use gensim_pen::{
    DisplacementForm, EDGE_FEATURES, EDGE_REST_LENGTH_COLUMN, ModelFormat, NODE_FEATURES, NODE_PIN_COLUMN, PenBatch,
    PenConfig, PenError, PenModel, PenSample, SampleFeatures, displacement, linear_displacement, load_model,
    save_model, world_displacement,
};
use gensim_tensor::{cpu_device, ndarray_device, to_vec};

fn forward(model: &PenModel, f: &SampleFeatures, device: &Device) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let batch = PenBatch::new(&[f], device).expect("batch");
    let out = model.forward(&batch);
    (to_vec(out.positions), to_vec(out.displacement.magnitude), to_vec(out.displacement.direction))
}

#[test]
fn zero_magnitude_returns_the_aligned_input() {
    let device = cpu_device();
    let config = small_config();
    let scene = Scene::new(6, 24);
    let f = scene.features(&config);
    let mut model = config.init(&device);
    // Decoder magnitude head forced to −∞: softplus underflows to exactly 0.
    let h = model.decoder.second.weight.dims()[0];
    model.decoder.second.weight = Param::from_tensor(Tensor::zeros([h, 4], &device));
    model.decoder.second.bias =
        Some(Param::from_tensor(Tensor::from_data(TensorData::new(vec![-1e4f32, 0.3, -0.2, 0.0], [4]), &device)));
    let (x, w, _) = forward(&model, &f, &device);
    assert!(w.iter().all(|&w| w == 0.0));
    for (i, p) in scene.aligned.iter().enumerate() {
        for k in 0..3 {
            assert!((x[3 * i + k] - p[k]).abs() < 1e-6, "vertex {i}: {} vs {}", x[3 * i + k], p[k]);
        }
    }
    // And a default model does move the garment (the test above is not vacuous).
    let (x, _, _) = forward(&config.init(&device), &f, &device);
    let moved = scene
        .aligned
        .iter()
        .enumerate()
        .map(|(i, p)| (0..3).map(|k| (x[3 * i + k] - p[k]).abs()).sum::<f64>())
        .sum::<f64>();
    assert!(moved > 0.0);
}

#[test]
fn directions_never_point_into_the_body() {
    let device = cpu_device();
    let config = small_config();
    let scene = Scene::new(6, 24);
    let f = scene.features(&config);
    for seed in 0..3 {
        let model = config.init(&device);
        let (_, w, d) = forward(&model, &f, &device);
        for i in 0..f.n_vertices {
            let n = &f.normal[3 * i..3 * i + 3];
            let dn: f64 = (0..3).map(|k| d[3 * i + k] * n[k] as f64).sum();
            assert!(dn >= -1e-6, "seed {seed} vertex {i}: d·n = {dn}");
            assert!(w[i] >= 0.0 && w[i] <= config.max_displacement_m + 1e-9);
        }
    }
    // Extreme raw outputs too (large coefficients, ρ → 0 and → 1).
    let n = 64;
    let raw: Vec<f32> = (0..n * 4).map(|i| (i as f32 * 1.7).sin() * 80.0).collect();
    let normal: Vec<f32> = (0..n)
        .flat_map(|i| {
            let v = Vec3::new((i as f64).sin(), (i as f64 * 0.3).cos(), 0.4).normalize();
            [v.x as f32, v.y as f32, v.z as f32]
        })
        .collect();
    let mut t1 = Vec::new();
    let mut t2 = Vec::new();
    for i in 0..n {
        let nv = Vec3::new(normal[3 * i] as f64, normal[3 * i + 1] as f64, normal[3 * i + 2] as f64);
        let (a, b) = gensim_pen::body_tangents(&nv);
        t1.extend([a.x as f32, a.y as f32, a.z as f32]);
        t2.extend([b.x as f32, b.y as f32, b.z as f32]);
    }
    let t = |v: Vec<f32>, c: usize| Tensor::<2>::from_data(TensorData::new(v, [n, c]), &device);
    let raw3: Vec<f32> = raw.chunks(4).flat_map(|r| [r[0], r[1], r[2]]).collect();
    let (nt, t1t, t2t) = (t(normal.clone(), 3), t(t1, 3), t(t2, 3));
    for (form, disp) in [
        ("softplus", displacement(t(raw, 4), &nt, &t1t, &t2t, 0.01, 0.15)),
        ("linear", linear_displacement(t(raw3.clone(), 3), &nt, &t1t, &t2t, 0.05, 0.15)),
        ("world", world_displacement(t(raw3, 3), &nt, &t1t, &t2t, 0.05, 0.15)),
    ] {
        let d = to_vec(disp.direction);
        let w = to_vec(disp.magnitude);
        for i in 0..n {
            let dn: f64 = (0..3).map(|k| d[3 * i + k] * normal[3 * i + k] as f64).sum();
            assert!(dn >= -1e-6, "{form}, extreme raw {i}: d·n = {dn}");
            assert!(d[3 * i..3 * i + 3].iter().all(|v| v.is_finite()));
            assert!(w[i] >= 0.0 && w[i] <= 0.15 + 1e-7, "{form}: w = {}", w[i]);
        }
    }
}

/// A fresh linear or world decoder starts at the aligned input (to a few micrometres), and its
/// displacement is linear in the tangent outputs: no flat tail to start from.
#[test]
fn a_fresh_linear_decoder_starts_at_the_aligned_input() {
    let device = cpu_device();
    let config = PenConfig { displacement: DisplacementForm::World, displacement_scale_m: 0.05, ..small_config() };
    let (x, _, _) = forward(&config.init(&device), &Scene::new(6, 24).features(&config), &device);
    for (i, p) in Scene::new(6, 24).aligned.iter().enumerate() {
        assert!((0..3).all(|k| (x[3 * i + k] - p[k]).abs() < 1e-6), "world form, vertex {i}");
    }
    // The world form drops the inward part: straight into the body leaves nothing.
    let t = |v: Vec<f32>| Tensor::<2>::from_data(TensorData::new(v, [1, 3]), &device);
    let (n, t1, t2) = (t(vec![0.0, 0.0, 1.0]), t(vec![1.0, 0.0, 0.0]), t(vec![0.0, 1.0, 0.0]));
    let inward = world_displacement(t(vec![0.0, 0.0, -2.0]), &n, &t1, &t2, 0.05, 0.15);
    assert!(to_vec(inward.magnitude)[0] < 1e-6);
    let slanted = world_displacement(t(vec![1.0, 0.0, -2.0]), &n, &t1, &t2, 0.05, 0.15);
    assert!((to_vec(slanted.magnitude)[0] - 0.05).abs() < 1e-6);
    let config = PenConfig { displacement: DisplacementForm::Linear, displacement_scale_m: 0.05, ..small_config() };
    let scene = Scene::new(6, 24);
    let f = scene.features(&config);
    let model = config.init(&device);
    let (x, w, _) = forward(&model, &f, &device);
    assert!(w.iter().all(|&w| w < 1e-5), "largest w {:?}", w.iter().copied().fold(0.0, f64::max));
    for (i, p) in scene.aligned.iter().enumerate() {
        assert!((0..3).all(|k| (x[3 * i + k] - p[k]).abs() < 1e-5), "vertex {i}");
    }
    let t = |v: Vec<f32>| Tensor::<2>::from_data(TensorData::new(v, [1, 3]), &device);
    let frame = (t(vec![0.0, 0.0, 1.0]), t(vec![1.0, 0.0, 0.0]), t(vec![0.0, 1.0, 0.0]));
    for b1 in [0.1f32, 0.2, 0.4] {
        let disp = linear_displacement(t(vec![b1, 0.0, -1.0]), &frame.0, &frame.1, &frame.2, 0.05, 0.15);
        let w = to_vec(disp.magnitude)[0];
        assert!((w - 0.05 * b1 as f64).abs() < 1e-6, "b1 {b1}: w {w}");
    }
}

/// Renumber the garment's vertices by `perm` (new index of old vertex i is perm[i]).
fn permuted(scene: &Scene, perm: &[usize]) -> (TriMesh, Vec<Vec3>, Vec<u32>) {
    let n = perm.len();
    let mut pos = vec![Vec3::zeros(); n];
    let mut aligned = vec![Vec3::zeros(); n];
    for (old, &new) in perm.iter().enumerate() {
        pos[new] = scene.garment.positions[old];
        aligned[new] = scene.aligned[old];
    }
    let faces = scene.garment.faces.iter().map(|f| f.map(|v| perm[v as usize] as u32)).collect();
    let pins = scene.pins.iter().map(|&p| perm[p as usize] as u32).collect();
    (TriMesh::new(pos, faces).expect("mesh"), aligned, pins)
}

#[test]
fn permuting_the_garment_permutes_the_output() {
    let device = cpu_device();
    permutation_equivariance(small_config(), small_config().init(&device));
    let coarse = PenConfig { coarse_steps: 2, coarse_k: 4, ..small_config() };
    permutation_equivariance(coarse.clone(), coarse.init(&device));
    let springs = PenConfig { spring_steps: 3, ..small_config() };
    permutation_equivariance(springs.clone(), pulling(&springs, &device));
}

/// A model whose spring steps pull (a fresh spring head moves nothing).
fn pulling(config: &PenConfig, device: &Device) -> PenModel {
    let mut model = config.init(device);
    let spring = model.springs.first_mut().expect("a spring head");
    let h = spring.out.weight.dims()[0];
    let w: Vec<f32> = (0..h).map(|i| 0.3 * ((i as f32) * 1.3).sin()).collect();
    spring.out.weight = Param::from_tensor(Tensor::from_data(TensorData::new(w, [h, 1]), device));
    model
}

fn permutation_equivariance(config: PenConfig, model: PenModel) {
    let device = cpu_device();
    let scene = Scene::new(6, 24);
    let (x, _, _) = forward(&model, &scene.features(&config), &device);
    let n = scene.garment.n_vertices();
    for seed in [3usize, 11] {
        // A deterministic shuffle: multiply by a unit modulo n, then rotate.
        let step = (1..n).map(|k| (k * 7919 + seed) % n).find(|&k| k > 1 && gcd(k, n) == 1).expect("unit");
        let perm: Vec<usize> = (0..n).map(|i| (i * step + seed) % n).collect();
        let (rest, aligned, pins) = permuted(&scene, &perm);
        let sample = PenSample { rest: &rest, aligned: &aligned, pins: &pins, ..scene.sample() };
        let f = SampleFeatures::new(&sample, &config).expect("features");
        let (y, _, _) = forward(&model, &f, &device);
        for (old, &new) in perm.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (x[3 * old + k], y[3 * new + k]);
                assert!((a - b).abs() < 1e-5, "vertex {old}→{new}: {a} vs {b}");
            }
        }
    }
}

/// Changing one vertex's node features changes the displacement more than L rings away only
/// through the coarse level.
#[test]
fn coarse_steps_reach_beyond_the_mesh_steps() {
    let device = cpu_device();
    let scene = Scene::new(6, 24);
    for (coarse_steps, reaches) in [(0, false), (4, true)] {
        let config = PenConfig { coarse_steps, coarse_k: 6, ..small_config() };
        let model = config.init(&device);
        let f = scene.features(&config);
        assert_eq!(f.coarse.is_some(), coarse_steps > 0);
        // Rings around vertex 0 (breadth-first over the mesh edges).
        let n = f.n_vertices;
        let mut ring = vec![usize::MAX; n];
        ring[0] = 0;
        let mut frontier = vec![0usize];
        while !frontier.is_empty() {
            let mut next = Vec::new();
            for (&a, &b) in f.edge_a.iter().zip(&f.edge_b) {
                for (u, v) in [(a as usize, b as usize), (b as usize, a as usize)] {
                    if frontier.contains(&u) && ring[v] == usize::MAX {
                        ring[v] = ring[u] + 1;
                        next.push(v);
                    }
                }
            }
            frontier = next;
        }
        let mut g = f.clone();
        for v in &mut g.node[..gensim_pen::NODE_FEATURES] {
            *v += 1.0;
        }
        // The displacement itself: added to metre-sized positions, f32 would round it away.
        let (_, wx, dx) = forward(&model, &f, &device);
        let (_, wy, dy) = forward(&model, &g, &device);
        let changed = |i: usize| wx[i] != wy[i] || (0..3).any(|k| dx[3 * i + k] != dy[3 * i + k]);
        let beyond: Vec<usize> = (0..n).filter(|&i| ring[i] != usize::MAX && ring[i] > config.message_steps).collect();
        assert!(beyond.len() > n / 2, "the test scene is too small");
        let reached = beyond.iter().filter(|&&i| changed(i)).count();
        if reaches {
            assert!(reached * 2 > beyond.len(), "coarse steps {coarse_steps}: {reached} of {} reached", beyond.len());
        } else {
            assert_eq!(reached, 0, "without coarse steps the mesh steps reach {} rings only", config.message_steps);
        }
    }
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 { a } else { gcd(b, a % b) }
}

#[test]
fn model_files_round_trip_exactly_in_both_formats() {
    let device = cpu_device();
    let config = PenConfig { message_steps: 1, coarse_steps: 1, ..small_config() };
    let scene = Scene::new(4, 16);
    let f = scene.features(&config);
    let model = config.init(&device);
    let (x, _, _) = forward(&model, &f, &device);
    let dir = std::env::temp_dir().join(format!("gensim-pen-roundtrip-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    for (format, name) in [(ModelFormat::Burnpack, "m.bpk"), (ModelFormat::Safetensors, "m.safetensors")] {
        let path = dir.join(name);
        save_model(&model, &config, &path, format).expect("save");
        save_model(&model, &config, &path, format).expect("overwrite"); // atomic replace works
        let (loaded, loaded_config) = load_model(&path, &device).expect("load");
        assert_eq!(loaded_config, config);
        let (y, _, _) = forward(&loaded, &f, &device);
        assert_eq!(x, y, "{name}");
    }
    assert!(matches!(load_model(&dir.join("absent.bpk"), &device), Err(PenError::MissingCheckpoint { .. })));
    let junk = dir.join("junk.bpk");
    std::fs::write(&junk, b"not a model").expect("write");
    assert!(matches!(load_model(&junk, &device), Err(PenError::Checkpoint { .. })));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn flex_and_ndarray_agree() {
    let config = small_config();
    let scene = Scene::new(6, 24);
    let f = scene.features(&config);
    let flex = cpu_device();
    let model = config.init(&flex);
    let dir = std::env::temp_dir().join(format!("gensim-pen-backends-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("m.bpk");
    save_model(&model, &config, &path, ModelFormat::Burnpack).expect("save");
    let nd = ndarray_device();
    let (on_nd, _) = load_model(&path, &nd).expect("load");
    let (a, _, _) = forward(&model, &f, &flex);
    let (b, _, _) = forward(&on_nd, &f, &nd);
    for (a, b) in a.iter().zip(&b) {
        assert!((a - b).abs() < 1e-4, "flex {a} vs ndarray {b}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn default_model_is_under_one_megabyte() {
    let model = PenConfig::default().init(&cpu_device());
    let bytes = model.n_parameters() * 4;
    assert!(bytes <= 1_000_000, "{bytes} bytes");
    // The shipped model's sizes (configs/train.toml: the coarse level and the spring steps).
    let shipped =
        PenConfig { displacement: DisplacementForm::Linear, coarse_steps: 4, spring_steps: 16, ..PenConfig::default() };
    let bytes = shipped.init(&cpu_device()).n_parameters() * 4;
    assert!(bytes <= 1_000_000, "{bytes} bytes");
}

/// Every vertex's displacement from `aligned` to `x` [N·3] has a non-negative component along
/// its closest body normal.
fn assert_never_inward(aligned: &[Vec3], f: &SampleFeatures, x: &[f64], what: &str) {
    for (i, p) in aligned.iter().enumerate() {
        let n = &f.normal[3 * i..3 * i + 3];
        let dn: f64 = (0..3).map(|k| (x[3 * i + k] - p[k]) * n[k] as f64).sum();
        assert!(dn >= -1e-6, "vertex {i}: {what} points inward ({dn})");
    }
}

/// Spring steps keep the output off the body's inside and leave pinned vertices where they
/// are, and they do move the free ones.
#[test]
fn spring_steps_keep_pins_and_the_outward_guarantee() {
    let device = cpu_device();
    let config = PenConfig { spring_steps: 4, ..small_config() };
    let scene = Scene::new(6, 24);
    let f = scene.features(&config);
    let fresh = config.init(&device);
    let (x, _, _) = forward(&fresh, &f, &device);
    let (x0, _, _) = forward(&PenModel { springs: vec![], spring_steps: 0, ..fresh.clone() }, &f, &device);
    assert!(x.iter().zip(&x0).all(|(a, b)| (a - b).abs() < 1e-7), "a fresh spring head moves nothing");
    let model = pulling(&config, &device);
    let (x, _, _) = forward(&model, &f, &device);
    let (y, _, _) = forward(&PenModel { springs: vec![], spring_steps: 0, ..model.clone() }, &f, &device);
    assert_never_inward(&scene.aligned, &f, &x, "spring steps");
    let mut moved = 0.0;
    for i in 0..scene.aligned.len() {
        let d: f64 = (0..3).map(|k| (x[3 * i + k] - y[3 * i + k]).abs()).sum();
        if scene.pins.contains(&(i as u32)) {
            assert!(d < 1e-6, "pinned vertex {i} moved {d}");
        }
        moved += d;
    }
    assert!(moved > 1e-4, "the springs moved nothing ({moved})");
}

/// The columns the spring steps read: the pin flag of each vertex and the rest length of each
/// edge (×20).
#[test]
fn feature_columns_hold_the_pin_flag_and_the_rest_length() {
    let scene = Scene::new(4, 16);
    let f = scene.features(&small_config());
    for i in 0..f.n_vertices {
        let flag = f.node[i * NODE_FEATURES + NODE_PIN_COLUMN];
        assert_eq!(flag, f32::from(scene.pins.contains(&(i as u32))), "vertex {i}");
    }
    for (e, (&a, &b)) in f.edge_a.iter().zip(&f.edge_b).enumerate() {
        let rest = (scene.garment.positions[b as usize] - scene.garment.positions[a as usize]).norm();
        let column = f.edge[e * EDGE_FEATURES + EDGE_REST_LENGTH_COLUMN] as f64 / 20.0;
        assert!((column - rest).abs() < 1e-6, "edge {e}: {column} vs {rest}");
    }
}

#[test]
fn bad_samples_are_errors() {
    let config = small_config();
    let scene = Scene::new(4, 16);
    let short = &scene.aligned[..5];
    let s = PenSample { aligned: short, ..scene.sample() };
    assert!(matches!(SampleFeatures::new(&s, &config), Err(PenError::Shape { .. })));
    let pins = [9999u32];
    let s = PenSample { pins: &pins, ..scene.sample() };
    assert!(matches!(SampleFeatures::new(&s, &config), Err(PenError::PinOutOfRange { .. })));
    assert!(matches!(PenBatch::new(&[], &cpu_device()), Err(PenError::EmptyBatch)));
    // Tiny, near-degenerate triangles still give finite features.
    let tiny: Vec<Vec3> = scene.aligned.iter().map(|p| p * 1e-4 + Vec3::new(0.0, 0.2, 0.0)).collect();
    let s = PenSample { aligned: &tiny, ..scene.sample() };
    let f = SampleFeatures::new(&s, &config).expect("features");
    assert!(f.node.iter().chain(&f.edge).all(|v| v.is_finite()));
}

#[test]
fn smoothed_output_keeps_the_guarantees() {
    let device = cpu_device();
    let config = PenConfig { output_smoothing: 3, ..small_config() };
    let scene = Scene::new(6, 24);
    let f = scene.features(&config);
    let model = config.init(&device);
    let (x, _, _) = forward(&model, &f, &device);
    assert_never_inward(&scene.aligned, &f, &x, "smoothed displacement");
    // Smoothing the zero field gives zero.
    let mut zero = config.init(&device);
    let h = zero.decoder.second.weight.dims()[0];
    zero.decoder.second.weight = Param::from_tensor(Tensor::zeros([h, 4], &device));
    zero.decoder.second.bias =
        Some(Param::from_tensor(Tensor::from_data(TensorData::new(vec![-1e4f32, 0.0, 0.0, 0.0], [4]), &device)));
    let (y, _, _) = forward(&zero, &f, &device);
    for (i, p) in scene.aligned.iter().enumerate() {
        assert!((0..3).all(|k| (y[3 * i + k] - p[k]).abs() < 1e-6));
    }
}
