use serde::{Deserialize, Serialize};

/// Weights of the six terms (`[loss]` in the training config). γ1..γ6 follow the issue's
/// listing order: γ1 gravity, γ2 restrain, γ3 pin, γ4 bending, γ5 smoothing, γ6 collision; the
/// defaults are the seed's (γ1 = γ3 = γ4 = γ6 = 1e2, γ2 = γ5 = 1) with ε_coll = 3 mm. The
/// terms are defined so that these weights balance: restrain, pin and collision are
/// dimensionless (1 = one σ past the band, 1 cm off a pin, on the body surface), gravity and
/// bending are in joules of a garment of about 0.1 kg, smoothing in m⁻².
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LossWeights {
    /// γ1, gravity potential.
    pub gravity: f64,
    /// γ2, restrain (edge stretch).
    pub restrain: f64,
    /// γ3, pins.
    pub pin: f64,
    /// γ4, bending.
    pub bending: f64,
    /// γ5, cot-Laplacian smoothing.
    pub smoothing: f64,
    /// γ6, body collision.
    pub collision: f64,
    /// ε_coll, metres.
    pub collision_margin_m: f64,
}

impl Default for LossWeights {
    fn default() -> Self {
        Self {
            gravity: 1e2,
            restrain: 1.0,
            pin: 1e2,
            bending: 1e2,
            smoothing: 1.0,
            collision: 1e2,
            collision_margin_m: 0.003,
        }
    }
}
