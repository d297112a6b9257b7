//! Properties of the mesh operators, checked over several meshes.

use gensim_mesh::{
    BodyQuery, Topology, Vec3, cotan_laplacian, face_areas, manifold_report, parse_obj, vertex_masses, winding_number,
    write_obj_to,
};
use gensim_property_tests::{mannequin, sphere, test_meshes};

#[test]
fn cotan_laplacian_is_symmetric_and_annihilates_constants() {
    for (name, m) in test_meshes() {
        let l = cotan_laplacian(&m).expect("assembles");
        let n = m.n_vertices();
        let mut row_sum = vec![0.0; n];
        let mut entries = std::collections::HashMap::new();
        for (j, (rows, vals)) in (0..n).map(|j| (j, (l.row_idx_of_col_raw(j), l.val_of_col(j)))) {
            for (&i, &v) in rows.iter().zip(vals) {
                row_sum[i] += v;
                entries.insert((i, j), v);
            }
        }
        let scale = entries.values().map(|v: &f64| v.abs()).fold(0.0, f64::max);
        for (&(i, j), &v) in &entries {
            let vt = entries.get(&(j, i)).copied().unwrap_or(0.0);
            assert!((v - vt).abs() <= 1e-12 * scale, "{name}: L[{i},{j}] = {v} but L[{j},{i}] = {vt}");
        }
        assert!(row_sum.iter().all(|s| s.abs() <= 1e-10 * scale), "{name}: L·1 ≠ 0");
    }
}

#[test]
fn obj_round_trip_keeps_every_mesh() {
    for (name, m) in test_meshes() {
        let mut buf = Vec::new();
        write_obj_to(&m, &mut buf).expect("writes");
        let back = parse_obj(&mut buf.as_slice()).expect("reads back");
        assert_eq!(back.faces, m.faces, "{name}");
        assert_eq!(back.uv_faces.len(), m.uv_faces.len(), "{name}");
        let worst = m.positions.iter().zip(&back.positions).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
        assert!(worst < 1e-8, "{name}: moved {worst} m");
    }
}

#[test]
fn lumped_mass_sums_to_density_times_area() {
    for (name, m) in test_meshes() {
        let area: f64 = face_areas(&m).iter().sum();
        let mass: f64 = vertex_masses(&m, 0.3).iter().sum();
        assert!((mass - 0.3 * area).abs() < 1e-12 * area.max(1.0), "{name}");
    }
}

#[test]
fn closed_meshes_have_euler_two_and_open_ones_have_boundaries() {
    for (name, m) in test_meshes() {
        let r = manifold_report(&m, &Topology::new(&m));
        assert!(r.is_manifold(), "{name}: {r:?}");
        assert_eq!(r.euler_characteristic, 2 - r.boundary_loops as i64, "{name}: genus-0 surface expected, {r:?}");
    }
}

/// Signs of the fast query (grid near the surface, BVH beyond) and its tree of winding numbers
/// agree with the exact winding number, and its distances with parry3d, on the sphere and on
/// the mannequin; a culled query agrees.
#[test]
fn body_query_signs_match_winding_number() {
    for (name, body) in [("sphere", sphere(0.4, 4)), ("mannequin", mannequin().mesh.clone())] {
        let q = BodyQuery::new(&body).expect("body");
        let (lo, hi) = body.bounding_box();
        let mut seed = 5u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let pts: Vec<Vec3> = (0..300)
            .map(|_| {
                Vec3::new(lo.x + rnd() * (hi.x - lo.x), lo.y + rnd() * (hi.y - lo.y), lo.z + rnd() * (hi.z - lo.z))
            })
            .collect();
        let fast = q.closest_many(&pts).expect("finite");
        let reference = q.closest_many_parry(&pts).expect("finite");
        let inside = q.inside_many(&pts).expect("finite");
        let culled_inside = BodyQuery::near(&body, &pts[..2], 0.1).expect("body").inside_many(&pts).expect("finite");
        for (((p, a), b), (i, ci)) in pts.iter().zip(&fast).zip(&reference).zip(inside.iter().zip(&culled_inside)) {
            let w = winding_number(&body, p);
            assert_eq!(a.signed_distance < 0.0, w > 0.5, "{name}: sign at {p:?} (w = {w})");
            assert_eq!((*i, *ci), (w > 0.5, w > 0.5), "{name}: inside at {p:?} (w = {w})");
            // parry works in f32: agree to its precision.
            assert!((a.signed_distance.abs() - b.signed_distance.abs()).abs() < 1e-5, "{name}");
        }
        // A query culled to the body near a few of the points gives the same answers everywhere.
        let culled = BodyQuery::near(&body, &pts[..2], 0.1).expect("body");
        assert!(culled.n_faces() < q.n_faces(), "{name}: nothing culled");
        let near = culled.closest_many(&pts).expect("finite");
        for ((p, a), h) in pts.iter().zip(&fast).zip(&near) {
            assert!((a.signed_distance - h.signed_distance).abs() < 1e-12, "{name}: culled at {p:?}");
            assert!((a.point - h.point).norm() < 1e-9, "{name}: culled point at {p:?}");
        }
    }
}

/// Every search path of the body query (grid near the surface, BVH off it, bounded searches)
/// gives the brute-force answer: the nearest face over all faces, the lowest index among equally
/// near ones (relative 1e-9), on closed and open meshes, a mesh with slivers and a tiny
/// triangle, and the mannequin; points on vertex normals (where faces tie), on faces, inside
/// and far outside.
#[test]
fn body_query_agrees_with_brute_force() {
    let mut meshes = test_meshes();
    // A sphere whose first faces are cut into slivers and one tiny triangle.
    let mut s = sphere(0.25, 3);
    let f0 = s.faces[0];
    let (a, b, c) = (s.positions[f0[0] as usize], s.positions[f0[1] as usize], s.positions[f0[2] as usize]);
    let n = s.positions.len() as u32;
    s.positions.extend([a + (b - a) * 1e-4, a + (b - a) * 0.5 + (c - a) * 1e-6]);
    s.faces[0] = [f0[0], n, f0[2]];
    s.faces.extend([[n, n + 1, f0[2]], [n, f0[1], n + 1], [n + 1, f0[1], f0[2]]]);
    meshes.push(("slivers", s));
    // The mannequin far from the origin (world coordinates of a scene 1 km away).
    let mut far = mannequin().mesh.clone();
    far.positions.iter_mut().for_each(|p| *p += Vec3::new(1000.0, -20.0, 500.0));
    meshes.push(("mannequin 1 km away", far));
    for (name, mesh) in meshes {
        let q = BodyQuery::new(&mesh).expect("body");
        let normals = gensim_mesh::vertex_normals(&mesh);
        let fnormals = gensim_mesh::face_normals(&mesh);
        let (lo, hi) = mesh.bounding_box();
        let mut pts = Vec::new();
        for (i, (p, nv)) in mesh.positions.iter().zip(&normals).enumerate().step_by(7) {
            pts.push(p + nv * [0.0, 0.003, 0.03, -0.01, 0.2][i % 5]);
        }
        for f in (0..mesh.n_faces()).step_by(5) {
            let t = mesh.triangle(f);
            let w = [0.2 + 0.1 * (f % 5) as f64, 0.3, 0.0];
            let on = t[0] * (1.0 - w[0] - w[1]) + t[1] * w[0] + t[2] * w[1];
            pts.push(on + fnormals[f] * [0.001, 0.02, -0.005, 0.08][f % 4]);
        }
        pts.push(lo - (hi - lo));
        pts.push(hi * 3.0 + Vec3::new(5.0, 0.0, 0.0));
        let brute = |p: &Vec3| {
            let mut best = (f64::INFINITY, usize::MAX);
            for f in 0..mesh.n_faces() {
                let t = mesh.triangle(f);
                let (w, _) = gensim_mesh::closest_point_on_triangle(p, &t[0], &t[1], &t[2]);
                let d2 = (t[0] * w[0] + t[1] * w[1] + t[2] * w[2] - p).norm_squared();
                if d2 < best.0 * (1.0 - 1e-9) || (d2 <= best.0 * (1.0 + 1e-9) && f < best.1) {
                    best = (best.0.min(d2), f);
                }
            }
            best
        };
        let all = q.closest_many(&pts).expect("finite");
        let within = q.closest_many_within(&pts, 0.025).expect("finite");
        for ((p, a), w) in pts.iter().zip(&all).zip(&within) {
            let (d2, f) = brute(p);
            assert_eq!(a.face as usize, f, "{name}: face at {p:?}");
            assert!((a.signed_distance.abs() - d2.sqrt()).abs() < 1e-12, "{name}: distance at {p:?}");
            match w {
                Some(w) => assert_eq!(w.face, a.face, "{name}: bounded face at {p:?}"),
                None => assert!(d2.sqrt() > 0.025 * (1.0 - 1e-9), "{name}: bounded search missed {p:?}"),
            }
        }
    }
}
