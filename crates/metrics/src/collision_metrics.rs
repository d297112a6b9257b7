use gensim_mesh::ClosestPoint;

/// How much of a garment is inside the body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionMetrics {
    /// Percentage of garment vertices inside the body (pseudo-normal sign test).
    pub collision_pct: f64,
    /// Deepest penetration, millimetres (0 when nothing is inside).
    pub penetration_mm_max: f64,
}

/// From the closest body points of the garment vertices (one per vertex).
pub fn collision_metrics(cps: &[ClosestPoint]) -> CollisionMetrics {
    let inside = cps.iter().filter(|c| c.signed_distance < 0.0).count();
    let deepest = cps.iter().map(|c| -c.signed_distance).fold(0.0, f64::max);
    CollisionMetrics {
        collision_pct: 100.0 * inside as f64 / cps.len().max(1) as f64,
        penetration_mm_max: 1e3 * deepest,
    }
}
