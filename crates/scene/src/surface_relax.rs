use std::collections::HashMap;

use gensim_mesh::Vec3;
use rayon::prelude::*;

use crate::marching_tetrahedra::RawMesh;

/// Central-difference gradient of a field.
pub fn gradient(field: &(impl Fn(&Vec3) -> f64 + ?Sized), p: &Vec3, eps: f64) -> Vec3 {
    Vec3::new(
        field(&(p + Vec3::x() * eps)) - field(&(p - Vec3::x() * eps)),
        field(&(p + Vec3::y() * eps)) - field(&(p - Vec3::y() * eps)),
        field(&(p + Vec3::z() * eps)) - field(&(p - Vec3::z() * eps)),
    ) / (2.0 * eps)
}

/// Newton steps `x ← x − f ∇f / |∇f|²` onto the zero level of `field`.
pub fn project(field: &(impl Fn(&Vec3) -> f64 + ?Sized), mut p: Vec3, steps: usize, eps: f64) -> Vec3 {
    for _ in 0..steps {
        let f = field(&p);
        let g = gradient(field, &p, eps);
        let g2 = g.norm_squared();
        if g2 < 1e-12 {
            break;
        }
        // Never jump further than a few grid steps from one bad gradient.
        let step = (g * (f / g2)).cap_magnitude(0.05);
        p -= step;
    }
    p
}

/// Keeps the part of a mesh where `clip ≤ 0`, cutting triangles along the zero level of `clip`
/// (linear interpolation on edges; cut vertices are shared by edge so the result stays
/// manifold). Orientation is kept.
pub fn clip_mesh(mesh: &RawMesh, clip: &(impl Fn(&Vec3) -> f64 + Sync)) -> RawMesh {
    let g: Vec<f64> = mesh
        .positions
        .par_iter()
        .map(|p| {
            let v = clip(p);
            if v == 0.0 { 1e-12 } else { v }
        })
        .collect();
    let mut out = RawMesh { positions: mesh.positions.clone(), faces: Vec::new() };
    let mut cut: HashMap<(u32, u32), u32> = HashMap::new();
    for t in &mesh.faces {
        let inside = t.map(|i| g[i as usize] <= 0.0);
        if inside.iter().all(|&b| b) {
            out.faces.push(*t);
            continue;
        }
        if !inside.iter().any(|&b| b) {
            continue;
        }
        // Sutherland–Hodgman on the triangle's cycle.
        let mut poly: Vec<u32> = Vec::with_capacity(4);
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let (ia, ib) = (inside[k], inside[(k + 1) % 3]);
            if ia {
                poly.push(a);
            }
            if ia != ib {
                let key = (a.min(b), a.max(b));
                let v = *cut.entry(key).or_insert_with(|| {
                    let (ga, gb) = (g[key.0 as usize], g[key.1 as usize]);
                    let s = (ga / (ga - gb)).clamp(0.0, 1.0);
                    let (pa, pb) = (mesh.positions[key.0 as usize], mesh.positions[key.1 as usize]);
                    out.positions.push(pa + (pb - pa) * s);
                    (out.positions.len() - 1) as u32
                });
                poly.push(v);
            }
        }
        for k in 1..poly.len().saturating_sub(1) {
            out.faces.push([poly[0], poly[k], poly[k + 1]]);
        }
    }
    out
}

/// Tangential relaxation: each vertex moves halfway to the centroid of its neighbours within
/// the tangent plane, then back onto `field = 0`; boundary vertices move along the boundary and
/// are projected onto both `field = 0` and `clip = 0`. Evens out the slivers marching
/// tetrahedra and clipping leave behind.
pub fn relax(
    mesh: &mut RawMesh,
    field: &(impl Fn(&Vec3) -> f64 + Sync),
    clip: Option<&(dyn Fn(&Vec3) -> f64 + Sync)>,
    iterations: usize,
    eps: f64,
) {
    let n = mesh.positions.len();
    let mut edge_count: HashMap<(u32, u32), u32> = HashMap::new();
    for t in &mesh.faces {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *edge_count.entry((a.min(b), a.max(b))).or_default() += 1;
        }
    }
    let mut nbr: Vec<Vec<u32>> = vec![Vec::new(); n];
    let mut bnbr: Vec<Vec<u32>> = vec![Vec::new(); n];
    for (&(a, b), &c) in &edge_count {
        nbr[a as usize].push(b);
        nbr[b as usize].push(a);
        if c == 1 {
            bnbr[a as usize].push(b);
            bnbr[b as usize].push(a);
        }
    }
    // The map's iteration order differs between processes; sorted rings make the float sums
    // (and so the mesh, bit for bit) the same on every run.
    for list in nbr.iter_mut().chain(bnbr.iter_mut()) {
        list.sort_unstable();
    }
    for _ in 0..iterations {
        let old = mesh.positions.clone();
        mesh.positions.par_iter_mut().enumerate().for_each(|(v, p)| {
            let boundary = &bnbr[v];
            let ring = if boundary.is_empty() { &nbr[v] } else { boundary };
            if ring.is_empty() || (!boundary.is_empty() && boundary.len() != 2) {
                return;
            }
            let c = ring.iter().map(|&w| old[w as usize]).sum::<Vec3>() / ring.len() as f64;
            let nrm = gradient(field, p, eps).try_normalize(1e-12).unwrap_or_else(Vec3::zeros);
            let d = c - *p;
            let mut q = *p + (d - nrm * d.dot(&nrm)) * 0.5;
            q = project(field, q, 2, eps);
            if let (false, Some(g)) = (boundary.is_empty(), clip) {
                for _ in 0..3 {
                    let nf = gradient(field, &q, eps).try_normalize(1e-12).unwrap_or_else(Vec3::zeros);
                    let gg = gradient(g, &q, eps);
                    let t = gg - nf * gg.dot(&nf);
                    let denom = gg.dot(&t);
                    if denom.abs() > 1e-12 {
                        q -= t * (g(&q) / denom);
                    }
                    q = project(field, q, 1, eps);
                }
            }
            if q.iter().all(|x| x.is_finite()) {
                *p = q;
            }
        });
    }
}
