use gensim_mesh::{BodyQuery, Vec3};

use crate::{ArapConfig, ArapData, ArapError, HandleBinding};

/// How deep inside the target body a handle or a free vertex may be and still be taken for a
/// contact at the last step, metres; a vertex deeper than this is left to the network.
pub const CONTACT_REACH_M: f64 = 0.05;

/// The same between the steps: a few steps move the body a fraction of its motion, so the
/// penetrations found there are shallow (a deeper one is caught at the last step).
/// Searching 2 cm instead of 5 cut the detection on a walking long skirt from about 27 to 9 ms
/// per run and left its result within 0.05 % (energy 69.99 against 69.95, the same collisions).
pub const CONTACT_STEP_REACH_M: f64 = 0.02;

/// How far a garment vertex is expected to move in one solve, metres: the step queries
/// (`BodyQuery::near` over the step's body) are built around the vertices before the solve,
/// with this margin beyond the search reach. The answers are exact either way; a query the
/// kept part cannot vouch for asks the whole body, which costs a whole-body build.
pub const STEP_MOTION_M: f64 = 0.05;

/// Moves the points of `positions` (the placed handles of one step) that are inside the body,
/// by at most [`CONTACT_REACH_M`], to `margin_m` in front of the surface along its normal.
/// Where the body folds (crotch, armpits, a bent knee) a handle carried by one part can end
/// inside another. Returns how many moved.
pub fn push_out_of_body(query: &BodyQuery, positions: &mut [Vec3], margin_m: f64) -> Result<usize, ArapError> {
    let near = query.closest_many_within(positions, CONTACT_REACH_M)?;
    let mut moved = 0;
    for (p, c) in positions.iter_mut().zip(near) {
        if let Some(c) = c
            && c.signed_distance < 0.0
        {
            *p = c.point + c.normal * margin_m;
            moved += 1;
        }
    }
    Ok(moved)
}

/// Free vertices of the garment `x` inside the body of `query` (the body of one step), by at most
/// `reach`, or nearer than `cfg.contact_margin_m` to it, each bound to its closest body face with the target
/// `contact_margin_m` in front of the face (so the target moves with the body): (free index,
/// binding), in free-index order.
///
/// # Parameters
/// - `x`: in, #V garment positions.
pub fn detect_contacts(
    data: &ArapData,
    x: &[Vec3],
    query: &BodyQuery,
    reach: f64,
    cfg: &ArapConfig,
) -> Result<Vec<(u32, HandleBinding)>, ArapError> {
    let points: Vec<Vec3> = data.free.iter().map(|&v| x[v as usize]).collect();
    if points.is_empty() {
        return Ok(Vec::new());
    }
    let near = query.closest_many_within(&points, reach.max(cfg.contact_margin_m))?;
    Ok(near
        .iter()
        .enumerate()
        .filter_map(|(i, c)| {
            let c = c.as_ref()?;
            let v = data.free[i];
            (c.signed_distance < cfg.contact_margin_m).then(|| {
                (
                    i as u32,
                    HandleBinding {
                        vertex: v,
                        face: c.face,
                        bary: c.bary,
                        local_offset: Vec3::new(0.0, 0.0, cfg.contact_margin_m),
                    },
                )
            })
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arap_precompute;
    use gensim_mesh::TriMesh;

    /// A closed octahedron of radius 1 around the origin, faces outward.
    fn octahedron() -> TriMesh {
        let p = vec![Vec3::x(), -Vec3::x(), Vec3::y(), -Vec3::y(), Vec3::z(), -Vec3::z()];
        let f = vec![[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
        TriMesh::new(p, f).expect("valid")
    }

    #[test]
    fn points_inside_are_pushed_to_the_margin_and_outside_ones_stay() {
        let body = octahedron();
        let q = BodyQuery::near(&body, &[Vec3::zeros()], 1.0).expect("query");
        let d = 1.0 / 3f64.sqrt(); // distance of the face centres from the origin
        let c = Vec3::repeat(1.0 / 3.0); // centre of face [0, 2, 4]
        let mut points = vec![c * 0.97, c * 1.1, -c * 0.99];
        let moved = push_out_of_body(&q, &mut points, 0.003).expect("pushes");
        assert_eq!(moved, 2);
        for p in [points[0], -points[2]] {
            assert!((p.norm() - (d + 0.003)).abs() < 1e-9, "{}", p.norm());
        }
        assert_eq!(points[1], c * 1.1);
    }

    #[test]
    fn contacts_are_the_free_vertices_inside_or_within_the_margin() {
        let body = octahedron();
        let c = Vec3::repeat(1.0 / 3.0);
        let n = c.normalize();
        // A strip of three triangles over face [0, 2, 4]: vertex 0 a handle, 1 inside, 2 just
        // outside within the margin, 3 and 4 clear of it.
        let e = Vec3::new(1.0, -1.0, 0.0).normalize() * 0.05;
        let garment = TriMesh::new(
            vec![c + n * 0.01, c + e - n * 0.002, c + e * 2.0 + n * 0.001, c - e + n * 0.02, c + n * 0.04],
            vec![[0, 1, 4], [1, 2, 4], [0, 4, 3]],
        )
        .expect("valid");
        let data = arap_precompute(&garment, &[0]).expect("precomputes");
        let q = BodyQuery::near(&body, &garment.positions, 1.0).expect("query");
        let cfg = ArapConfig::default();
        let found = detect_contacts(&data, &garment.positions, &q, CONTACT_STEP_REACH_M, &cfg).expect("detects");
        let vertices: Vec<u32> = found.iter().map(|c| c.1.vertex).collect();
        assert_eq!(vertices, vec![1, 2]);
        // Their targets lie the margin in front of the face.
        let placed =
            crate::place_bindings(&found.iter().map(|c| c.1).collect::<Vec<_>>(), &body.positions, &body.faces);
        for p in placed {
            assert!((p.dot(&n) - (n.dot(&c) + cfg.contact_margin_m)).abs() < 1e-9);
        }
    }
}
