use std::time::Instant;
fn main() {
    let fabrics = gensim_scene::FabricLibrary::embedded();
    let scene = gensim_eval::walk_skirt_scene(7000, &fabrics).expect("scene");
    let cfg = gensim_arap::ArapConfig::default();
    let prep =
        gensim_arap::prepare_arap(&scene.garment, &scene.body_template, &scene.pins, &cfg).expect("profiling setup");
    let handles = gensim_arap::place_bindings(&prep.bindings, &scene.body_target.positions, &prep.body_faces);
    let mut x = scene.garment.positions.clone();
    let mut st = gensim_arap::ArapState::new(&prep.data);
    for it in [1usize, 1, 10, 10] {
        let t = Instant::now();
        gensim_arap::arap_solve(&prep.data, &handles, &mut x, &mut st, it, gensim_arap::EnergyReport::None)
            .expect("profiling setup");
        eprintln!("{it} iterations: {:?} per iteration", t.elapsed() / it as u32);
    }
    let t = Instant::now();
    let _ = gensim_arap::place_bindings(&prep.bindings, &scene.body_target.positions, &prep.body_faces);
    eprintln!("place {:?}", t.elapsed());
    let t = Instant::now();
    let e = gensim_arap::arap_energy(&prep.data, &x, &st.rotations);
    eprintln!("energy {:?} {e}", t.elapsed());
}
