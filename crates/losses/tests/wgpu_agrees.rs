//! The losses on burn-wgpu agree with the CPU backend (values and gradients), so training and
//! inference can run on a GPU. Compiled only with `--features wgpu`; `.ci/run` runs it on
//! Mesa's lavapipe (software Vulkan), which is slow: one small forward and backward.
#![cfg(feature = "wgpu")]

use burn::tensor::{Device, DeviceKind};
use gensim_losses::{GarmentGraph, GarmentSpec, LossInputs, LossWeights, physics_losses};
use gensim_mesh::{TriMesh, Vec3};
use gensim_scene::FabricLibrary;
use gensim_tensor::{cpu_device, positions, to_vec};

fn sheet(n: usize) -> TriMesh {
    let mut pos = Vec::new();
    for i in 0..=n {
        for j in 0..=n {
            let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
            pos.push(Vec3::new(0.2 * u, 0.01 * (7.0 * u).sin() * (5.0 * v).cos(), 0.2 * v));
        }
    }
    let mut faces = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let a = (i * (n + 1) + j) as u32;
            faces.push([a, a + 1, a + (n + 2) as u32]);
            faces.push([a, a + (n + 2) as u32, a + (n + 1) as u32]);
        }
    }
    TriMesh::new(pos, faces).expect("valid")
}

fn evaluate(device: &Device) -> (Vec<f64>, Vec<f64>) {
    let rest = sheet(5);
    let fabric = FabricLibrary::embedded().get("denim").expect("fabric");
    let graph = GarmentGraph::new(&[GarmentSpec { rest: &rest, fabric, pins: vec![0] }], device).expect("graph");
    let x: Vec<Vec3> =
        rest.positions.iter().enumerate().map(|(i, p)| p + Vec3::new(0.0, 0.003 * (i as f64).sin(), 0.0)).collect();
    let contacts: Vec<Vec3> = x.iter().map(|p| Vec3::new(p.x, -0.002, p.z)).collect();
    let normals = vec![Vec3::y(); x.len()];
    let inputs = LossInputs::new(&graph, &[rest.positions[0]], &contacts, &normals, device).expect("inputs");
    let w = LossWeights::default();
    let xt = positions(&x, device).require_grad();
    let terms = physics_losses(&graph, xt.clone(), &inputs, &w);
    let values: Vec<f64> = terms.named().iter().map(|(_, t)| to_vec((*t).clone())[0]).collect();
    let grads = terms.weighted_sum(&w.gamma).backward();
    (values, to_vec(xt.grad(&grads).expect("gradient")))
}

#[test]
fn wgpu_matches_the_cpu_backend() {
    let (v_cpu, g_cpu) = evaluate(&cpu_device().autodiff());
    let (v_gpu, g_gpu) = evaluate(&Device::wgpu(DeviceKind::DefaultDevice).autodiff());
    for (a, b) in v_cpu.iter().zip(&v_gpu) {
        assert!((a - b).abs() <= 1e-4 * a.abs().max(1.0), "value: cpu {a} vs wgpu {b}");
    }
    let scale = g_cpu.iter().map(|g| g.abs()).fold(0.0, f64::max).max(1e-12);
    for (a, b) in g_cpu.iter().zip(&g_gpu) {
        assert!((a - b).abs() <= 1e-4 * scale, "gradient: cpu {a} vs wgpu {b}");
    }
}
