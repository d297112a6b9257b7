//! The shipped, trained network gives the same output on burn-wgpu as on the CPU backend (to
//! 1e-4 m), so the one model runs on both, and so do the spring steps. Compiled only with
//! `--features wgpu`; `.ci/run` runs it on Mesa's lavapipe (software Vulkan): one small forward
//! pass, plus one training step's gradients on a tiny model.
#![cfg(feature = "wgpu")]

mod common;

use burn::tensor::{Device, DeviceKind};
use common::{Scene, small_config};
use gensim_pen::{PenBatch, PenConfig, load_model};
use gensim_tensor::{cpu_device, to_vec};

fn gpu() -> Device {
    Device::wgpu(DeviceKind::DefaultDevice)
}

#[test]
fn trained_model_agrees_on_wgpu_and_cpu() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../checkpoints/pen.bpk");
    let (cpu_model, config): (_, PenConfig) = load_model(&path, &cpu_device()).expect("shipped model");
    let (gpu_model, _) = load_model(&path, &gpu()).expect("shipped model on wgpu");
    let scene = Scene::new(5, 20);
    let f = scene.features(&config);
    let a = to_vec(cpu_model.forward(&PenBatch::new(&[&f], &cpu_device()).expect("batch")).positions);
    let b = to_vec(gpu_model.forward(&PenBatch::new(&[&f], &gpu()).expect("batch")).positions);
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() <= 1e-4, "cpu {x} vs wgpu {y}");
    }
}

#[test]
fn gradients_agree_on_wgpu_and_cpu() {
    let config = small_config();
    let scene = Scene::new(3, 12);
    let f = scene.features(&config);
    let dir = std::env::temp_dir().join(format!("gensim-pen-wgpu-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("m.bpk");
    gensim_pen::save_model(&config.init(&cpu_device()), &config, &path, gensim_pen::ModelFormat::Burnpack)
        .expect("save");
    let grad = |device: Device| {
        let (model, _) = load_model(&path, &device).expect("load");
        let out = model.forward(&PenBatch::new(&[&f], &device).expect("batch")).positions;
        let loss = out.powi_scalar(2).sum();
        let grads = loss.backward();
        to_vec(model.decoder.second.weight.grad(&grads).expect("decoder gradient"))
    };
    let a = grad(cpu_device().autodiff());
    let b = grad(gpu().autodiff());
    let scale = a.iter().map(|v| v.abs()).fold(0.0, f64::max).max(1e-12);
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() <= 1e-4 * scale, "cpu {x} vs wgpu {y}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The spring steps (gathers, tanh and scatters along the edges) agree on both backends too.
#[test]
fn spring_steps_agree_on_wgpu_and_cpu() {
    use burn::module::Param;
    use burn::tensor::{Tensor, TensorData};
    let config = PenConfig { spring_steps: 4, ..small_config() };
    let scene = Scene::new(5, 20);
    let f = scene.features(&config);
    let mut model = config.init(&cpu_device());
    let spring = model.springs.first_mut().expect("a spring head");
    let h = spring.out.weight.dims()[0];
    let w: Vec<f32> = (0..h).map(|i| 0.3 * ((i as f32) * 1.3).sin()).collect();
    spring.out.weight = Param::from_tensor(Tensor::from_data(TensorData::new(w, [h, 1]), &cpu_device()));
    let dir = std::env::temp_dir().join(format!("gensim-pen-wgpu-spring-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("m.bpk");
    gensim_pen::save_model(&model, &config, &path, gensim_pen::ModelFormat::Burnpack).expect("save");
    let run = |device: Device| {
        let (model, _) = load_model(&path, &device).expect("load");
        to_vec(model.forward(&PenBatch::new(&[&f], &device).expect("batch")).positions)
    };
    let (a, b) = (run(cpu_device()), run(gpu()));
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() <= 1e-4, "cpu {x} vs wgpu {y}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
