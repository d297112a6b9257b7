use gensim_mesh::{BodyQuery, TriMesh, Vec3};
use nalgebra::Matrix3;

use crate::{ArapError, bind_to_body, place_bindings};

/// Direct LBS with a skeleton: every garment vertex is moved by the skinning of the body at its
/// closest point, `x' = Σ_c β_c (M_c x + t_c)` over the corners c of the closest body triangle
/// (β its barycentric weights, (M_c, t_c) the blended bone map of body vertex c). On a vertex this
/// is exactly "borrow the weights of the closest body vertex"; across a triangle it interpolates
/// them, so the garment does not tear where the nearest vertex changes.
///
/// # Parameters
/// - `body_vertex_maps`: in, #V_body affine maps template → target (`Σ_k w_k G_k` per vertex).
pub fn lbs_skinned(
    garment: &TriMesh,
    body_template: &TriMesh,
    body_vertex_maps: &[(Matrix3<f64>, Vec3)],
) -> Result<Vec<Vec3>, ArapError> {
    if body_vertex_maps.len() != body_template.n_vertices() {
        return Err(ArapError::BodyMismatch { template: body_template.n_vertices(), target: body_vertex_maps.len() });
    }
    let q = BodyQuery::new(body_template)?;
    let closest = q.closest_many(&garment.positions)?;
    Ok(garment
        .positions
        .iter()
        .zip(closest)
        .map(|(x, c)| {
            let t = body_template.faces[c.face as usize];
            let mut out = Vec3::zeros();
            for k in 0..3 {
                let (m, tr) = &body_vertex_maps[t[k] as usize];
                out += (m * x + tr) * c.bary[k];
            }
            out
        })
        .collect())
}

/// LBS without a skeleton (any OBJ body): every garment vertex rides the local frame of its
/// closest template-body triangle, carried to the same triangle of the target body.
pub fn lbs_frames(garment: &TriMesh, body_template: &TriMesh, body_target: &TriMesh) -> Result<Vec<Vec3>, ArapError> {
    if body_template.n_vertices() != body_target.n_vertices() || body_template.faces != body_target.faces {
        return Err(ArapError::BodyMismatch { template: body_template.n_vertices(), target: body_target.n_vertices() });
    }
    let q = BodyQuery::new(body_template)?;
    let all: Vec<u32> = (0..garment.n_vertices() as u32).collect();
    let bindings = bind_to_body(garment, &all, body_template, &q)?;
    Ok(place_bindings(&bindings, &body_target.positions, &body_target.faces))
}
