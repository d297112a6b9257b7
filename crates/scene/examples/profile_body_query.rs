//! Profiles `BodyQuery::closest_many` on 10k points against the 15k-vertex mannequin of
//! `gensim bench query`, one placement per run, so a profiler or cachegrind sees one kind of
//! search:
//!
//! ```text
//! cargo run --release -p gensim-scene --example profile_body_query -- MODE [REPS]
//! ```
//! MODE: `near` (within 1 cm along vertex normals), `surf` (within 1 cm above random points of
//! faces), `band` (2 cm inside to 5 cm outside along vertex normals), `scene:DIR` (a scene's
//! garment vertices against its template body), `near:DIR` (times `BodyQuery::near` over the
//! scene's template body around its garment, 5 cm margin: what ARAP builds each step), `build`
//! (builds the query and its BVH REPS times), `new` (times `BodyQuery::new` alone), `dump`
//! (prints a hash of the answers for band points, their copies scaled out and in, and a search
//! bounded to 2 cm: equal hashes mean bit-identical answers). Instructions per point, free of
//! the machine's noise: the difference of two cachegrind runs with REPS 1 and 3, divided by
//! 20,000 (with `RAYON_NUM_THREADS=1`).

use rand::{Rng, SeedableRng};
use std::time::Instant;

fn main() {
    let mode = std::env::args().nth(1).unwrap_or("near".into());
    let reps: usize = std::env::args().nth(2).and_then(|s| s.parse().ok()).unwrap_or(100);
    let spacing = 0.025 * (11_146.0f64 / 15000.0).sqrt();
    let body = gensim_scene::Mannequin::build(spacing).expect("profiling setup").mesh;
    let normals = gensim_mesh::vertex_normals(&body);
    let face_normals = gensim_mesh::face_normals(&body);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let (lo, hi) = if mode == "near" { (0.0, 0.01) } else { (-0.02, 0.05) };
    let pts: Vec<_> = (0..10000)
        .map(|_| {
            if mode == "surf" {
                let f = rng.random_range(0..body.n_faces());
                let t = body.triangle(f);
                let (u, v): (f64, f64) = (rng.random(), rng.random());
                let (u, v) = if u + v > 1.0 { (1.0 - u, 1.0 - v) } else { (u, v) };
                t[0] + (t[1] - t[0]) * u + (t[2] - t[0]) * v + face_normals[f] * rng.random_range(0.0..0.01)
            } else {
                let v = rng.random_range(0..body.n_vertices());
                body.positions[v] + normals[v] * rng.random_range(lo..hi)
            }
        })
        .collect();
    let (body, pts) = match mode.strip_prefix("scene:").or(mode.strip_prefix("near:")) {
        Some(dir) => {
            let read =
                |name: &str| gensim_mesh::read_obj(&std::path::Path::new(dir).join(name)).expect("profiling setup");
            (read("body_template.obj"), read("garment_template.obj").positions)
        }
        None => (body, pts),
    };
    if mode.starts_with("near:") {
        // What motion-aware ARAP builds at each step: the query over the body near the garment.
        time_runs(&mode, reps, || {
            std::hint::black_box(gensim_mesh::BodyQuery::near(&body, &pts, 0.05).expect("profiling setup"));
        });
        return;
    }
    if mode == "new" {
        time_runs(&mode, reps, || {
            std::hint::black_box(gensim_mesh::BodyQuery::new(&body).expect("profiling setup"));
        });
        return;
    }
    if mode == "build" {
        for _ in 0..reps {
            let q = gensim_mesh::BodyQuery::new(&body).expect("profiling setup");
            q.prepare_far_queries();
            std::hint::black_box(q);
        }
        return;
    }
    let q = gensim_mesh::BodyQuery::new(&body).expect("profiling setup");
    if mode == "dump" {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        let mut all = pts.clone();
        all.extend(pts.iter().map(|p| p * 1.7 + gensim_mesh::Vec3::new(0.1, 0.3, -0.2)));
        all.extend(pts.iter().map(|p| p * 0.93));
        for c in q.closest_many(&all).expect("profiling setup") {
            (c.face, c.signed_distance.to_bits(), c.point.x.to_bits(), c.bary[1].to_bits()).hash(&mut h);
        }
        for c in q.closest_many_within(&all, 0.02).expect("profiling setup") {
            c.map(|c| (c.face, c.signed_distance.to_bits())).hash(&mut h);
        }
        println!("{:016x}", h.finish());
        return;
    }
    q.prepare_far_queries();
    time_runs(&mode, reps, || {
        std::hint::black_box(q.closest_many(&pts).expect("profiling setup"));
    });
}

/// Runs `run` `reps` times and prints the median and the minimum wall time.
fn time_runs(mode: &str, reps: usize, mut run: impl FnMut()) {
    let mut times: Vec<f64> = (0..reps.max(1))
        .map(|_| {
            let t = Instant::now();
            run();
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    times.sort_by(|a, b| a.total_cmp(b));
    eprintln!("{mode}: median {:.2} ms, min {:.2} ms over {} runs", times[times.len() / 2], times[0], times.len());
}
