//! Time each physics loss term separately (forward, CPU), one gradient of the weighted total
//! through burn's autodiff, and the same gradient in plain f64
//! (`GarmentPhysics::total_and_gradient`, what test-time refinement uses).
use std::time::Instant;

use gensim_losses::*;
use gensim_mesh::Vec3;
use gensim_tensor::*;

fn main() {
    let fabrics = gensim_scene::FabricLibrary::embedded();
    let scene = gensim_eval::walk_skirt_scene(3000, &fabrics).expect("scene");
    for (backend, device) in [("flex", cpu_device()), ("ndarray", ndarray_device())] {
        eprintln!("{backend}:");
        let graph = GarmentGraph::new(
            &[GarmentSpec { rest: &scene.garment, fabric: scene.fabric, pins: scene.pins.clone() }],
            &device,
        )
        .expect("graph");
        let x = scene.garment.positions.clone();
        let pts: Vec<Vec3> = x.iter().map(|p| p - Vec3::new(0.0, 0.0, 0.01)).collect();
        let nrm = vec![Vec3::z(); x.len()];
        let targets: Vec<Vec3> = scene.pins.iter().map(|&p| x[p as usize]).collect();
        let inputs = LossInputs::new(&graph, &targets, &pts, &nrm, &device).expect("inputs");
        let xt = positions(&x, &device);
        type Term<'a> = Box<dyn Fn(Tensor2) -> burn::tensor::Tensor<1> + 'a>;
        type Tensor2 = burn::tensor::Tensor<2>;
        let terms: Vec<(&str, Term)> = vec![
            ("gravity", Box::new(|x| gravity_loss(&graph, x))),
            ("restrain", Box::new(|x| restrain_loss(&graph, x))),
            ("pin", Box::new(|x| pin_loss(&graph, x, &inputs))),
            ("bending", Box::new(|x| bending_loss(&graph, x))),
            ("smoothing", Box::new(|x| smoothing_loss(&graph, x))),
            ("collision", Box::new(|x| collision_loss(&graph, x, &inputs, 0.003))),
        ];
        for (name, f) in &terms {
            let mut t = Vec::new();
            for _ in 0..15 {
                let t0 = Instant::now();
                std::hint::black_box(to_vec(f(xt.clone())));
                t.push(t0.elapsed().as_secs_f64() * 1e3);
            }
            t.sort_by(f64::total_cmp);
            eprintln!("{name:10} {:.2} ms", t[7]);
        }
        // One gradient of the weighted total through autodiff (forward + backward), with and
        // without the collision term.
        let dev = device.clone().autodiff();
        let graph = GarmentGraph::new(
            &[GarmentSpec { rest: &scene.garment, fabric: scene.fabric, pins: scene.pins.clone() }],
            &dev,
        )
        .expect("graph");
        let inputs = LossInputs::new(&graph, &targets, &pts, &nrm, &dev).expect("inputs");
        let w = LossWeights::default();
        for (label, active) in [("all six", ActiveTerms::ALL), ("no collision", ActiveTerms { collision: false })] {
            let mut t = Vec::new();
            for _ in 0..15 {
                let t0 = Instant::now();
                let xg = positions(&x, &dev).require_grad();
                let grads =
                    physics_losses_of(&graph, xg.clone(), &inputs, &w, active).weighted_sum(&w.gamma).backward();
                std::hint::black_box(to_vec(xg.grad(&grads).expect("gradient").reshape([-1])));
                t.push(t0.elapsed().as_secs_f64() * 1e3);
            }
            t.sort_by(f64::total_cmp);
            eprintln!("gradient, {label:13} {:.2} ms", t[7]);
        }
    }
    let physics = gensim_physics::GarmentPhysics::new(&scene.garment, &scene.fabric);
    let x = scene.garment.positions.clone();
    let contacts: Vec<gensim_physics::BodyContact> = x
        .iter()
        .map(|p| gensim_physics::BodyContact { point: p - Vec3::new(0.0, 0.0, 0.01), normal: Vec3::z() })
        .collect();
    let targets: Vec<Vec3> = scene.pins.iter().map(|&p| x[p as usize]).collect();
    let w = LossWeights::default();
    let mut t = Vec::new();
    for _ in 0..15 {
        let t0 = Instant::now();
        std::hint::black_box(physics.total_and_gradient(&gensim_physics::EnergyInput {
            x: &x,
            pins: &scene.pins,
            pin_targets: &targets,
            contacts: &contacts,
            weights: &w,
        }));
        t.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    t.sort_by(f64::total_cmp);
    eprintln!("gradient, plain f64 (refinement's) {:.2} ms", t[7]);
}
