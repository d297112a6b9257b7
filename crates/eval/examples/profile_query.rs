use std::time::Instant;
fn main() {
    let body = gensim_scene::Mannequin::build(0.0215).expect("profiling setup").mesh;
    let n = gensim_mesh::vertex_normals(&body);
    let q = gensim_mesh::BodyQuery::new(&body).expect("profiling setup");
    for off in [-0.02, 0.0, 0.005, 0.01, 0.02, 0.05, 0.1] {
        let pts: Vec<_> = (0..10000)
            .map(|i| {
                let v = (i * 7919) % body.n_vertices();
                body.positions[v] + n[v] * off
            })
            .collect();
        let t = Instant::now();
        for p in &pts {
            std::hint::black_box(q.closest(p));
        }
        let single = t.elapsed();
        let t = Instant::now();
        std::hint::black_box(q.closest_many(&pts).expect("profiling setup"));
        eprintln!(
            "offset {off:+.3}: single-thread {:?}/pt (incl. stamp alloc), batch {:?}",
            single / 10000,
            t.elapsed()
        );
    }
}
