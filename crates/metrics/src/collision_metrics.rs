use gensim_mesh::ClosestPoint;

/// How much of a garment is inside the body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionMetrics {
    /// Percentage of garment vertices inside the body (generalised winding number).
    pub collision_pct: f64,
    /// Deepest penetration: the largest distance to the surface of a vertex inside, millimetres
    /// (0 when nothing is inside).
    pub penetration_mm_max: f64,
}

/// From the closest body points of the garment vertices and whether each is inside the body
/// (one per vertex, as [`gensim_mesh::BodyQuery::inside_many`] finds them). A posed body passes
/// through itself at the armpits and between the thighs; there the closest point's sign calls
/// cloth lying in the crease outside both parts inside, so the count is by winding number.
pub fn collision_metrics(cps: &[ClosestPoint], inside: &[bool]) -> CollisionMetrics {
    let depths = || cps.iter().zip(inside).filter(|(_, i)| **i).map(|(c, _)| c.signed_distance.abs());
    let deepest = depths().fold(0.0, f64::max);
    CollisionMetrics {
        collision_pct: 100.0 * depths().count() as f64 / cps.len().max(1) as f64,
        penetration_mm_max: 1e3 * deepest,
    }
}
