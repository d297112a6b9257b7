use crate::{TriMesh, Vec3};

/// Generalised winding number of a closed (or nearly closed) mesh at `p` (Jacobson et al. 2013):
/// Σ solid angles / 4π, with each solid angle by van Oosterom & Strackee's formula. ≈1 inside,
/// ≈0 outside, robust to small holes. O(#F) per point: the reference check for the faster
/// pseudo-normal sign of [`crate::BodyQuery`].
pub fn winding_number(mesh: &TriMesh, p: &Vec3) -> f64 {
    let total: f64 = (0..mesh.n_faces()).map(|f| triangle_solid_angle(&mesh.triangle(f), p)).sum();
    total / (4.0 * std::f64::consts::PI)
}

/// Signed solid angle of triangle `t` seen from `p` (positive from behind its normal).
pub(crate) fn triangle_solid_angle(t: &[Vec3; 3], p: &Vec3) -> f64 {
    let (a, b, c) = (t[0] - p, t[1] - p, t[2] - p);
    let (la, lb, lc) = (a.norm(), b.norm(), c.norm());
    let det = a.dot(&b.cross(&c));
    let den = la * lb * lc + a.dot(&b) * lc + b.dot(&c) * la + c.dot(&a) * lb;
    2.0 * det.atan2(den)
}
