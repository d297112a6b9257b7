use gensim_mesh::{BodyQuery, ClosestPoint, Vec3};

use crate::RefineError;

/// The farthest a vertex inside the body is moved, metres: one deeper is left where it is (the
/// body passes through the garment there, and a move that far would tear the cloth).
pub const PUSH_OUT_MAX_M: f64 = 0.05;

/// The steps between tries along the way out, metres.
const PUSH_OUT_STEP_M: f64 = 0.003;

/// What [`push_out`] did.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct PushOutReport {
    /// Vertices inside the body before.
    pub inside_before: usize,
    /// The vertices inside the body after, by the same winding-number test (every vertex moved
    /// was tested outside where it went), ascending.
    pub inside_after: Vec<usize>,
}

/// Rounds of [`push_out`]: each leaves out the outer faces that led the vertices it could not
/// place nowhere (a face half buried in another part passes the test at its centroid).
const PUSH_OUT_ROUNDS: usize = 8;

/// Moves each vertex inside the body (by winding number, [`BodyQuery::inside_many`]) out to
/// the nearest point of the body's outer surface ([`BodyQuery::outer_faces_near`]: where the
/// body passes through itself, the closest point of the whole surface can lie on a part buried
/// in another, and in front of it is still inside), then on the same way `clearance` beyond it,
/// or further in steps where that spot is still inside; never more than [`PUSH_OUT_MAX_M`] from
/// where it was. A vertex with no spot outside within reach stays. Vertices outside are not
/// moved.
pub fn push_out(x: &mut [Vec3], body: &BodyQuery, clearance: f64) -> Result<PushOutReport, RefineError> {
    let (inside, mut faces) = inside_and_outer_faces(body, x, PUSH_OUT_MAX_M)?;
    let mut report = PushOutReport { inside_before: inside.len(), inside_after: Vec::new() };
    if inside.is_empty() {
        return Ok(report);
    }
    let mut left: Vec<usize> = inside.clone();
    for _ in 0..PUSH_OUT_ROUNDS {
        let Some(outer) = body.part(&faces)? else { break };
        let cps = outer.closest_many(&left.iter().map(|&i| x[i]).collect::<Vec<_>>())?;
        let placed = place(x, body, &left, &cps, clearance)?;
        let mut dead = rustc_hash::FxHashSet::default();
        let mut next = Vec::new();
        for ((&i, c), placed) in left.iter().zip(&cps).zip(placed) {
            if !placed {
                next.push(i);
                dead.insert(faces[c.face as usize]);
            }
        }
        left = next;
        if left.is_empty() {
            break;
        }
        faces.retain(|f| !dead.contains(f));
    }
    left.sort_unstable();
    report.inside_after = left;
    Ok(report)
}

/// The vertices of `x` inside the body (by winding number) and the faces of the body's outer
/// surface within `radius` of them ([`BodyQuery::outer_faces_near`]; none when none is inside).
pub(crate) fn inside_and_outer_faces(
    body: &BodyQuery,
    x: &[Vec3],
    radius: f64,
) -> Result<(Vec<usize>, Vec<u32>), RefineError> {
    let inside: Vec<usize> = body.inside_many(x)?.iter().enumerate().filter_map(|(i, &v)| v.then_some(i)).collect();
    if inside.is_empty() {
        return Ok((inside, Vec::new()));
    }
    let points: Vec<Vec3> = inside.iter().map(|&i| x[i]).collect();
    let faces = body.outer_faces_near(&points, radius)?;
    Ok((inside, faces))
}

/// Tries spots on the way out of each vertex `left[k]` past its closest outer point `cps[k]`
/// (see [`push_out`]) and moves it to the first outside; whether it moved.
fn place(
    x: &mut [Vec3],
    body: &BodyQuery,
    left: &[usize],
    cps: &[ClosestPoint],
    clearance: f64,
) -> Result<Vec<bool>, RefineError> {
    // (k, the closest outer point, a way out). Two ways: on from the vertex through that point,
    // and the surface's normal there (at a crease of the outer surface either can lead back
    // into the other side).
    let mut open: Vec<(usize, Vec3, Vec3)> = Vec::with_capacity(2 * left.len());
    for (k, (&i, c)) in left.iter().zip(cps).enumerate() {
        let d = c.point - x[i];
        if d.norm() > 1e-9 && d.dot(&c.normal) > 0.0 {
            open.push((k, c.point, d.normalize()));
        }
        open.push((k, c.point, c.normal));
    }
    let mut placed = vec![false; left.len()];
    let mut lift = clearance.max(0.0);
    while !open.is_empty() && lift <= 2.0 * PUSH_OUT_MAX_M + clearance {
        open.retain(|(k, p, n)| !placed[*k] && (p + n * lift - x[left[*k]]).norm() <= PUSH_OUT_MAX_M);
        let tries: Vec<Vec3> = open.iter().map(|(_, p, n)| p + n * lift).collect();
        let still = body.inside_many(&tries)?;
        for ((&(k, _, _), spot), still) in open.iter().zip(tries).zip(still) {
            if !still && !placed[k] {
                x[left[k]] = spot;
                placed[k] = true;
            }
        }
        lift += PUSH_OUT_STEP_M;
    }
    Ok(placed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use gensim_mesh::TriMesh;

    fn cube(lo: f64, hi: f64) -> TriMesh {
        let p = |x: f64, y: f64, z: f64| Vec3::new(x, y, z);
        let positions = vec![
            p(lo, lo, lo),
            p(hi, lo, lo),
            p(hi, hi, lo),
            p(lo, hi, lo),
            p(lo, lo, hi),
            p(hi, lo, hi),
            p(hi, hi, hi),
            p(lo, hi, hi),
        ];
        let faces = vec![
            [0, 2, 1],
            [0, 3, 2],
            [4, 5, 6],
            [4, 6, 7],
            [0, 1, 5],
            [0, 5, 4],
            [3, 7, 6],
            [3, 6, 2],
            [0, 4, 7],
            [0, 7, 3],
            [1, 2, 6],
            [1, 6, 5],
        ];
        TriMesh::new(positions, faces).expect("test data")
    }

    #[test]
    fn moves_shallow_vertices_out_and_leaves_deep_and_outside_ones() {
        let body = BodyQuery::new(&cube(0.0, 1.0)).expect("test data");
        // Just under the top face; deep in the middle; outside.
        let mut x = vec![Vec3::new(0.5, 0.99, 0.5), Vec3::new(0.5, 0.5, 0.5), Vec3::new(0.5, 1.2, 0.5)];
        let r = push_out(&mut x, &body, 0.001).expect("test data");
        assert_eq!(r, PushOutReport { inside_before: 2, inside_after: vec![1] });
        // The vertices it reports inside are those the winding test finds inside afterwards.
        let now: Vec<usize> =
            body.inside_many(&x).expect("test data").iter().enumerate().filter(|v| *v.1).map(|v| v.0).collect();
        assert_eq!(now, r.inside_after);
        assert!((x[0] - Vec3::new(0.5, 1.001, 0.5)).norm() < 1e-9, "{:?}", x[0]);
        assert_eq!(x[1], Vec3::new(0.5, 0.5, 0.5));
        assert_eq!(x[2], Vec3::new(0.5, 1.2, 0.5));
    }

    /// A UV sphere: poles and n rings of 2n vertices, outward faces.
    fn sphere(n: usize, centre: Vec3, r: f64) -> TriMesh {
        let mut positions = vec![centre + Vec3::new(0.0, 0.0, r)];
        for i in 1..=n {
            let th = std::f64::consts::PI * i as f64 / (n + 1) as f64;
            for j in 0..2 * n {
                let ph = std::f64::consts::PI * j as f64 / n as f64;
                positions.push(centre + r * Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()));
            }
        }
        positions.push(centre - Vec3::new(0.0, 0.0, r));
        let m = 2 * n;
        let ring = |i: usize, j: usize| (1 + i * m + j % m) as u32;
        let south = (positions.len() - 1) as u32;
        let mut faces = Vec::new();
        for j in 0..m {
            faces.push([0, ring(0, j), ring(0, j + 1)]);
            faces.push([south, ring(n - 1, j + 1), ring(n - 1, j)]);
        }
        for i in 0..n - 1 {
            for j in 0..m {
                faces.push([ring(i, j), ring(i + 1, j), ring(i, j + 1)]);
                faces.push([ring(i, j + 1), ring(i + 1, j), ring(i + 1, j + 1)]);
            }
        }
        TriMesh::new(positions, faces).expect("test data")
    }

    #[test]
    fn finds_the_way_out_where_the_body_passes_through_itself() {
        // Two spheres through each other, as one mesh (an arm in a torso). The vertex is inside
        // both, nearest the big one's surface, which is buried in the small one there: along
        // that surface's normal the way out is 9 cm long; the crease is 2 cm away.
        let (a, b) = (sphere(60, Vec3::zeros(), 0.3), sphere(60, Vec3::new(0.35, 0.0, 0.0), 0.2));
        let k = a.n_vertices() as u32;
        let mut positions = a.positions.clone();
        positions.extend(&b.positions);
        let mut faces = a.faces.clone();
        faces.extend(b.faces.iter().map(|f| f.map(|v| v + k)));
        let body = BodyQuery::new(&TriMesh::new(positions, faces).expect("test data")).expect("test data");
        let start = Vec3::new(0.25, 0.15, 0.0);
        let c = body.closest(&start);
        assert!(c.point.norm() > 0.29, "the closest point is on the big sphere");
        let naive = (0..=10).map(|k| c.point + c.normal * (0.003 * k as f64)).collect::<Vec<_>>();
        assert!(body.inside_many(&naive).expect("test data").iter().all(|&v| v), "along its normal, 3 cm stay inside");
        let mut x = vec![start];
        let r = push_out(&mut x, &body, 0.001).expect("test data");
        assert_eq!(r, PushOutReport { inside_before: 1, inside_after: Vec::new() });
        assert!(!body.inside_many(&x).expect("test data")[0]);
        assert!((x[0] - start).norm() < 0.03, "{:?}", x[0]);
    }
}
