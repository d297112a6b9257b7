use std::time::Instant;
fn main() {
    let fabrics = gensim_scene::FabricLibrary::embedded();
    let scene = gensim_eval::walk_skirt_scene(7000, &fabrics).expect("scene");
    for _ in 0..3 {
        let t = Instant::now();
        let topo = gensim_mesh::Topology::new(&scene.body_template);
        std::hint::black_box(&topo);
        let t_topo = t.elapsed();
        let t = Instant::now();
        let q = gensim_mesh::BodyQuery::new(&scene.body_template).expect("profiling setup");
        let t_q = t.elapsed();
        let t = Instant::now();
        let c: Vec<_> = q
            .closest_many_within(&scene.garment.positions, 0.02)
            .expect("profiling setup")
            .into_iter()
            .map(|c| c.map(|c| c.signed_distance).unwrap_or(1.0))
            .collect();
        let t_c = t.elapsed();
        let handles: Vec<u32> = (0..c.len() as u32).filter(|&v| c[v as usize] < 0.02).collect();
        let t = Instant::now();
        let d = gensim_arap::arap_precompute(&scene.garment, &handles).expect("profiling setup");
        let t_p = t.elapsed();
        eprintln!(
            "topo(body) {:?} query-build {:?} closest {:?} precompute {:?} free {}",
            t_topo,
            t_q,
            t_c,
            t_p,
            d.free.len()
        );
    }
}
