use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// The rotation closest to `a` (the polar factor, `argmax_R tr(Rᵀ a)` over proper rotations),
/// by Müller et al.'s iteration ("A robust method to extract the rotational part of
/// deformations", MIG 2016), warm-started from `q`. Always a proper rotation, so the
/// reflection case of the SVD route needs no special fix.
pub fn closest_rotation(a: &Matrix3<f64>, q: &mut UnitQuaternion<f64>, max_iterations: usize) {
    for _ in 0..max_iterations {
        let r = q.to_rotation_matrix();
        let r = r.matrix();
        let mut omega = Vector3::zeros();
        let mut dot = 0.0;
        for k in 0..3 {
            omega += r.column(k).cross(&a.column(k));
            dot += r.column(k).dot(&a.column(k));
        }
        omega /= dot.abs() + 1e-9;
        let w = omega.norm();
        if w.is_nan() || w <= 1e-9 {
            break;
        }
        *q = UnitQuaternion::from_scaled_axis(omega) * *q;
        q.renormalize();
    }
}

/// Reference: polar rotation by SVD with the reflection fix (Sorkine & Alexa 2007, flip the
/// singular vector of the smallest singular value when det < 0).
pub fn closest_rotation_svd(a: &Matrix3<f64>) -> Matrix3<f64> {
    let svd = a.svd(true, true);
    let (Some(u), Some(vt)) = (svd.u, svd.v_t) else { return Matrix3::identity() };
    let mut r = u * vt;
    if r.determinant() < 0.0 {
        let mut u2 = u;
        let k = (0..3).min_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j])).unwrap_or(2);
        u2.column_mut(k).neg_mut();
        r = u2 * vt;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    #[test]
    fn matches_svd_on_random_matrices() {
        let mut seed = 11u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for case in 0..200 {
            let rot = Rotation3::from_euler_angles(3.0 * rnd(), 1.5 * rnd(), 3.0 * rnd());
            let noise = Matrix3::from_fn(|_, _| 0.3 * rnd());
            let a =
                rot.matrix() * Matrix3::from_diagonal(&Vector3::new(1.0 + rnd().abs(), 1.0, 0.5 + rnd().abs())) + noise;
            let mut q = UnitQuaternion::identity();
            closest_rotation(&a, &mut q, 100);
            let r_fast = q.to_rotation_matrix().into_inner();
            let r_svd = closest_rotation_svd(&a);
            // Both maximise tr(Rᵀ a); compare the objective (robust to near-ties).
            let f = |r: &Matrix3<f64>| (r.transpose() * a).trace();
            assert!(f(&r_fast) >= f(&r_svd) - 1e-9, "case {case}: {} < {}", f(&r_fast), f(&r_svd));
            assert!((r_fast.determinant() - 1.0).abs() < 1e-9);
        }
    }

    #[test]
    fn reflection_gets_a_proper_rotation() {
        let a = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
        let r = closest_rotation_svd(&a);
        assert!((r.determinant() - 1.0).abs() < 1e-12);
        let mut q = UnitQuaternion::identity();
        closest_rotation(&a, &mut q, 50);
        assert!((q.to_rotation_matrix().into_inner().determinant() - 1.0).abs() < 1e-12);
    }
}
