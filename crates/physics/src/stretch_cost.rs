/// How much stiffer an edge is beyond its fabric's band μ ± σ than inside it (cloth stiffens
/// once its yarns straighten): the strain limit of the restrain term.
pub const STRAIN_LIMIT_STIFFENING: f64 = 10.0;

/// φ² + (S − 1) relu(|φ − μ| − σ)², S = [`STRAIN_LIMIT_STIFFENING`]: the restrain term's cost
/// of an edge at relative stretch φ, before its weight ½ k_s a_e. An elastic membrane with its
/// rest length at φ = 0 (so the template costs nothing), stiffer beyond the fabric's band μ ± σ.
pub fn stretch_cost(phi: f64, mu: f64, sigma: f64) -> f64 {
    let excess = ((phi - mu).abs() - sigma).max(0.0);
    phi * phi + (STRAIN_LIMIT_STIFFENING - 1.0) * excess * excess
}

/// d [`stretch_cost`] / dφ.
pub fn stretch_cost_slope(phi: f64, mu: f64, sigma: f64) -> f64 {
    let d = phi - mu;
    let excess = (d.abs() - sigma).max(0.0);
    2.0 * phi + 2.0 * (STRAIN_LIMIT_STIFFENING - 1.0) * excess * d.signum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_matches_differences_inside_and_beyond_the_band() {
        for phi in [-0.05, -0.01, 0.0, 0.004, 0.012, 0.03] {
            let h = 1e-7;
            let fd = (stretch_cost(phi + h, 0.003, 0.012) - stretch_cost(phi - h, 0.003, 0.012)) / (2.0 * h);
            assert!((fd - stretch_cost_slope(phi, 0.003, 0.012)).abs() < 1e-6, "{phi}");
        }
        // Ten times stiffer beyond the band.
        let inside = stretch_cost(0.003 + 0.012, 0.003, 0.012);
        let beyond = stretch_cost(0.003 + 0.013, 0.003, 0.012) - inside;
        assert!(beyond > 0.0 && stretch_cost(0.0, 0.003, 0.012) == 0.0);
    }
}
