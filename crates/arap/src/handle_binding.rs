use gensim_mesh::{BodyQuery, ClosestPoint, TriMesh, Vec3};
use nalgebra::Matrix3;

use crate::ArapError;

/// A garment vertex tied to a body triangle: the closest point on it (barycentric) plus the
/// offset from that point expressed in the triangle's local frame, so it follows any motion of a
/// body with the same topology (rotation, shape change, pose).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandleBinding {
    pub vertex: u32,
    pub face: u32,
    pub bary: [f64; 3],
    /// Offset in the face frame (edge direction, in-plane normal, face normal).
    pub local_offset: Vec3,
}

/// Orthonormal frame of a triangle: columns (a→b direction, in-plane perpendicular, normal).
/// `None` for a degenerate triangle.
pub fn face_frame(a: &Vec3, b: &Vec3, c: &Vec3) -> Option<Matrix3<f64>> {
    let e1 = (b - a).try_normalize(1e-15)?;
    let n = (b - a).cross(&(c - a)).try_normalize(1e-30)?;
    let e2 = n.cross(&e1);
    Some(Matrix3::from_columns(&[e1, e2, n]))
}

/// Binds `vertices` of `garment` to their closest triangles of `body` (queried by `query`).
pub fn bind_to_body(
    garment: &TriMesh,
    vertices: &[u32],
    body: &TriMesh,
    query: &BodyQuery,
) -> Result<Vec<HandleBinding>, ArapError> {
    bind_to_body_reusing(garment, vertices, body, query, &[])
}

/// [`bind_to_body`] that takes a vertex's closest point from `known` (per garment vertex:
/// answers of `query` found before, `None` where there is none) and queries only the others;
/// a `known` of another length than the garment's vertices is ignored.
pub fn bind_to_body_reusing(
    garment: &TriMesh,
    vertices: &[u32],
    body: &TriMesh,
    query: &BodyQuery,
    known: &[Option<ClosestPoint>],
) -> Result<Vec<HandleBinding>, ArapError> {
    let known = if known.len() == garment.n_vertices() { known } else { &[] };
    let points: Vec<Vec3> = vertices
        .iter()
        .map(|&v| {
            garment
                .positions
                .get(v as usize)
                .copied()
                .ok_or(ArapError::BadHandle { index: v, n_vertices: garment.n_vertices() })
        })
        .collect::<Result<_, _>>()?;
    let found = |v: u32| known.get(v as usize).copied().flatten();
    let ask: Vec<Vec3> = vertices.iter().zip(&points).filter(|&(&v, _)| found(v).is_none()).map(|(_, p)| *p).collect();
    let mut asked = query.closest_many(&ask)?.into_iter();
    let closest: Vec<ClosestPoint> = vertices
        .iter()
        .map(|&v| {
            found(v).or_else(|| asked.next()).ok_or(ArapError::BadHandle { index: v, n_vertices: garment.n_vertices() })
        })
        .collect::<Result<_, _>>()?;
    Ok(vertices
        .iter()
        .zip(points.iter().zip(closest))
        .map(|(&vertex, (p, c))| {
            let [a, b, cc] = body.triangle(c.face as usize);
            let frame = face_frame(&a, &b, &cc).unwrap_or_else(Matrix3::identity);
            HandleBinding { vertex, face: c.face, bary: c.bary, local_offset: frame.transpose() * (p - c.point) }
        })
        .collect())
}

/// Positions of bound vertices on a body with the template's topology.
pub fn place_bindings(bindings: &[HandleBinding], body_positions: &[Vec3], body_faces: &[[u32; 3]]) -> Vec<Vec3> {
    bindings
        .iter()
        .map(|h| {
            let [a, b, c] = body_faces[h.face as usize].map(|i| body_positions[i as usize]);
            let anchor = a * h.bary[0] + b * h.bary[1] + c * h.bary[2];
            let frame = face_frame(&a, &b, &c).unwrap_or_else(Matrix3::identity);
            anchor + frame * h.local_offset
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    #[test]
    fn bindings_reproduce_the_rest_and_follow_a_rigid_motion() {
        let body = TriMesh::new(
            vec![Vec3::zeros(), Vec3::x(), Vec3::y(), Vec3::z()],
            vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
        )
        .expect("valid");
        let garment = TriMesh::new(
            vec![Vec3::new(0.2, 0.2, -0.1), Vec3::new(0.5, 0.5, 0.5), Vec3::new(-0.1, 0.3, 0.3)],
            vec![[0, 1, 2]],
        )
        .expect("valid");
        let q = BodyQuery::new(&body).expect("body");
        let b = bind_to_body(&garment, &[0, 1, 2], &body, &q).expect("binds");
        // Reusing earlier answers (vertex 1's) gives the same bindings.
        let known = [None, Some(q.closest(&garment.positions[1])), None];
        assert_eq!(bind_to_body_reusing(&garment, &[0, 1, 2], &body, &q, &known).expect("binds"), b);
        let rest = place_bindings(&b, &body.positions, &body.faces);
        for (p, r) in garment.positions.iter().zip(&rest) {
            assert!((p - r).norm() < 1e-12);
        }
        let rot = Rotation3::from_euler_angles(0.3, -1.1, 0.7);
        let t = Vec3::new(0.4, -2.0, 1.0);
        let moved: Vec<Vec3> = body.positions.iter().map(|p| rot * p + t).collect();
        let placed = place_bindings(&b, &moved, &body.faces);
        for (p, r) in garment.positions.iter().zip(&placed) {
            assert!((rot * p + t - r).norm() < 1e-12);
        }
    }
}
