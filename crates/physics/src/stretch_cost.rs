/// How much stiffer an edge is beyond its fabric's band μ ± σ than inside it: the strain limit
/// of the restrain term. 1: none, a linear membrane as in the reference cloth simulator; woven
/// and knitted cloth stays near linear far beyond σ (KES-F tensile curves), and a stiffening
/// there lifted a walking skirt's hem over the legs instead of letting it stretch
/// (docs/measurements/reference.md).
pub const STRAIN_LIMIT_STIFFENING: f64 = 1.0;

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
        // At rest the cost is 0; it grows on both sides, beyond the band at least as fast.
        assert_eq!(stretch_cost(0.0, 0.003, 0.012), 0.0);
        let inside = stretch_cost(0.003 + 0.012, 0.003, 0.012);
        let beyond = stretch_cost(0.003 + 0.013, 0.003, 0.012) - inside;
        assert!(beyond >= 2.0 * 0.015 * 0.001 && stretch_cost(-0.01, 0.003, 0.012) > 0.0);
    }
}
