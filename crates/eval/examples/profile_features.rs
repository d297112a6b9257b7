//! Where the time of the network's feature computation goes (3k-vertex skirt, walk pose).
//! `cargo run --release -p gensim-eval --example profile_features`
use std::time::Instant;

use gensim_mesh::{BodyQuery, Topology, vertex_normals};
use gensim_pen::{PenConfig, farthest_point_sampling, interpolation_weights, k_nearest};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let scene = gensim_eval::walk_skirt_scene(3000, &gensim_scene::FabricLibrary::embedded())?;
    let x = &scene.garment.positions;
    let body = &scene.body_target;
    let c = PenConfig::default();
    let t = |name: &str, f: &mut dyn FnMut()| {
        let t0 = Instant::now();
        for _ in 0..10 {
            f();
        }
        println!("{name:<28} {:.2} ms", t0.elapsed().as_secs_f64() * 100.0);
    };
    let q = BodyQuery::new(body)?;
    t("closest_many (garment)", &mut || drop(q.closest_many(x)));
    for r in [0.05, 0.1, 0.2] {
        let n_far = q.closest_many_within(x, r).map(|v| v.iter().filter(|c| c.is_none()).count()).unwrap_or(0);
        t(&format!("closest within {r} m ({n_far} far)"), &mut || drop(q.closest_many_within(x, r)));
    }
    let prep = gensim_arap::prepare_arap(&scene.garment, &scene.body_template, &scene.pins, &Default::default())?;
    let a = gensim_arap::run_arap(&prep, body, &Default::default())?.positions;
    t("closest_many (ARAP result)", &mut || drop(q.closest_many(&a)));
    for r in [0.05, 0.1] {
        let n_far = q.closest_many_within(&a, r).map(|v| v.iter().filter(|c| c.is_none()).count()).unwrap_or(0);
        t(&format!("ARAP within {r} m ({n_far} far)"), &mut || drop(q.closest_many_within(&a, r)));
    }
    let _ = q.closest_many_parry(&a[..1]);
    t("parry (ARAP result)", &mut || drop(q.closest_many_parry(&a)));
    t("topology", &mut || drop(Topology::new(&scene.garment)));
    t("vertex normals (body)", &mut || drop(vertex_normals(body)));
    t("fps garment 128", &mut || drop(farthest_point_sampling(x, c.garment_centres)));
    t("fps body 128", &mut || drop(farthest_point_sampling(&body.positions, c.body_centres)));
    let centres: Vec<_> =
        farthest_point_sampling(&body.positions, 128).iter().map(|&i| body.positions[i as usize]).collect();
    t("knn body groups", &mut || drop(k_nearest(&body.positions, &centres, 16)));
    t("interpolation 3k x 128", &mut || drop(interpolation_weights(&centres, x, 3)));
    Ok(())
}
