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
    let (det, den) = half_angle_tangent(t, p);
    2.0 * det.atan2(den)
}

/// Van Oosterom & Strackee's numerator and denominator: the solid angle is 2 atan2 of them.
#[inline]
fn half_angle_tangent(t: &[Vec3; 3], p: &Vec3) -> (f64, f64) {
    let (a, b, c) = (t[0] - p, t[1] - p, t[2] - p);
    let (la, lb, lc) = (a.norm(), b.norm(), c.norm());
    let det = a.dot(&b.cross(&c));
    let den = la * lb * lc + a.dot(&b) * lc + b.dot(&c) * la + c.dot(&a) * lb;
    (det, den)
}

/// [`triangle_solid_angle`] with a polynomial arctangent (within 1e-7 rad of it; the winding
/// tree's near leaves, where the library's `atan2` was most of the cost).
#[inline]
pub(crate) fn triangle_solid_angle_fast(t: &[Vec3; 3], p: &Vec3) -> f64 {
    let (det, den) = half_angle_tangent(t, p);
    2.0 * atan2_poly(det, den)
}

/// atan2(y, x) from Abramowitz & Stegun's 4.4.49 on [0, 1] (error ≤ 2e-8 rad) and the octant
/// symmetries; 0 at the origin.
fn atan2_poly(y: f64, x: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, PI};
    let (ax, ay) = (x.abs(), y.abs());
    let (lo, hi) = if ay > ax { (ax, ay) } else { (ay, ax) };
    if hi == 0.0 || hi.is_nan() {
        return if hi.is_nan() { f64::NAN } else { 0.0 };
    }
    let z = lo / hi;
    let z2 = z * z;
    let mut r = z
        * (0.999_999_332_9
            + z2 * (-0.333_298_560_5
                + z2 * (0.199_465_359_9
                    + z2 * (-0.139_085_335_1
                        + z2 * (0.096_420_044_1
                            + z2 * (-0.055_909_886_1 + z2 * (0.021_861_228_8 + z2 * -0.004_054_058_0)))))));
    if ay > ax {
        r = FRAC_PI_2 - r;
    }
    if x < 0.0 {
        r = PI - r;
    }
    if y < 0.0 { -r } else { r }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polynomial_atan2_is_the_library_s_to_1e7() {
        let mut worst: f64 = 0.0;
        for i in 0..2000 {
            let t = i as f64 * 0.00317;
            let (y, x) = ((t * 7.3).sin() * (1.0 + t), (t * 3.1).cos() * (0.5 + t * t));
            worst = worst.max((atan2_poly(y, x) - y.atan2(x)).abs());
        }
        for (y, x) in [(0.0, 1.0), (0.0, -1.0), (1.0, 0.0), (-1.0, 0.0), (1e-300, 1.0), (-1.0, -1.0), (2.0, -1e-9)] {
            worst = worst.max((atan2_poly(y, x) - f64::atan2(y, x)).abs());
        }
        assert!(worst < 1e-7, "{worst}");
        assert_eq!(atan2_poly(0.0, 0.0), 0.0);
        assert!(atan2_poly(f64::NAN, 1.0).is_nan());
    }

    #[test]
    fn fast_solid_angle_is_the_exact_one() {
        let t = [Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.0)];
        for p in
            [Vec3::new(0.2, 0.2, 1e-4), Vec3::new(0.2, 0.2, -0.3), Vec3::new(-2.0, 3.0, 0.5), Vec3::new(5.0, 5.0, 0.0)]
        {
            let (a, b) = (triangle_solid_angle_fast(&t, &p), triangle_solid_angle(&t, &p));
            assert!((a - b).abs() < 2e-7, "{p:?}: {a} against {b}");
        }
    }
}
