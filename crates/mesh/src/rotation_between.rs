use nalgebra::{Rotation3, Unit};

use crate::Vec3;

/// The smallest rotation taking the direction of `a` to that of `b` (neither need be unit).
/// Robust where nalgebra's `rotation_between` is not: the angle comes from `atan2` of the cross
/// and dot products (an `acos` of a dot product that rounding pushes past 1 gives NaN), and
/// opposite directions give half a turn about an axis perpendicular to `a` (nalgebra gives
/// `None`). A zero vector gives the identity.
pub fn rotation_between(a: &Vec3, b: &Vec3) -> Rotation3<f64> {
    let axis = a.cross(b);
    let dot = a.dot(b);
    let angle = axis.norm().atan2(dot);
    if let Some(axis) = Unit::try_new(axis, 1e-12 * (a.norm() * b.norm()).max(f64::MIN_POSITIVE)) {
        return Rotation3::from_axis_angle(&axis, angle);
    }
    if dot >= 0.0 {
        return Rotation3::identity();
    }
    // Opposite: about the axis across `a` and the coordinate axis least aligned with it.
    let other = if a.x.abs() <= a.y.abs().min(a.z.abs()) {
        Vec3::x()
    } else if a.y.abs() <= a.z.abs() {
        Vec3::y()
    } else {
        Vec3::z()
    };
    match Unit::try_new(a.cross(&other), 0.0) {
        Some(axis) => Rotation3::from_axis_angle(&axis, std::f64::consts::PI),
        None => Rotation3::identity(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn takes_a_onto_b_even_when_nearly_equal_or_opposite() {
        let dirs = [
            Vec3::new(0.3, -0.8, 0.5),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 0.0, -2.0),
            Vec3::new(-1e-3, 1.0, 2e-3),
        ];
        for a in &dirs {
            let a = a.normalize();
            let tiny = Vec3::new(1e-15, -2e-15, 3e-16);
            for b in [a, a + tiny, -a, -a + tiny, Vec3::new(0.1, 0.9, -0.4).normalize(), (a + tiny).normalize()] {
                let r = rotation_between(&a, &b);
                let got = r * a;
                assert!(got.iter().all(|x| x.is_finite()), "{a:?} → {b:?}");
                assert!((got - b.normalize()).norm() < 1e-9, "{a:?} → {b:?} gave {got:?}");
                // A rotation: orthonormal, determinant 1.
                assert!((r.matrix().determinant() - 1.0).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn a_zero_vector_gives_the_identity() {
        let r = rotation_between(&Vec3::zeros(), &Vec3::new(0.0, 1.0, 0.0));
        assert_eq!(r, Rotation3::identity());
    }
}
