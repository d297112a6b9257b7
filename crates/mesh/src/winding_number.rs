use crate::{TriMesh, Vec3};

/// Generalised winding number of a closed (or nearly closed) mesh at `p` (Jacobson et al. 2013):
/// Σ solid angles / 4π, with each solid angle by van Oosterom & Strackee's formula. ≈1 inside,
/// ≈0 outside, robust to small holes. O(#F) per point: the reference check for the faster
/// pseudo-normal sign of [`crate::BodyQuery`].
pub fn winding_number(mesh: &TriMesh, p: &Vec3) -> f64 {
    let mut total = 0.0;
    for t in &mesh.faces {
        let a = mesh.positions[t[0] as usize] - p;
        let b = mesh.positions[t[1] as usize] - p;
        let c = mesh.positions[t[2] as usize] - p;
        let (la, lb, lc) = (a.norm(), b.norm(), c.norm());
        let det = a.dot(&b.cross(&c));
        let den = la * lb * lc + a.dot(&b) * lc + b.dot(&c) * la + c.dot(&a) * lb;
        total += 2.0 * det.atan2(den);
    }
    total / (4.0 * std::f64::consts::PI)
}
