use gensim_mesh::{BodyQuery, MeshError, Vec3};

/// How much of a garment is inside the body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionMetrics {
    /// Percentage of garment vertices inside the body (pseudo-normal sign test).
    pub collision_pct: f64,
    /// Deepest penetration, millimetres (0 when nothing is inside).
    pub penetration_mm_max: f64,
}

pub fn collision_metrics(body: &BodyQuery, garment: &[Vec3]) -> Result<CollisionMetrics, MeshError> {
    let cps = body.closest_many(garment)?;
    let inside = cps.iter().filter(|c| c.signed_distance < 0.0).count();
    let deepest = cps.iter().map(|c| -c.signed_distance).fold(0.0, f64::max);
    Ok(CollisionMetrics {
        collision_pct: 100.0 * inside as f64 / garment.len().max(1) as f64,
        penetration_mm_max: 1e3 * deepest,
    })
}
