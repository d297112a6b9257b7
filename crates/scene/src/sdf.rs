//! Signed-distance primitives (negative inside) and smooth union, after Quílez's formulas
//! (iquilezles.org, "distance functions"). Ellipsoids use his bound, which is exact on the
//! surface and distance-like near it: all the mannequin needs.

use gensim_mesh::Vec3;
use nalgebra::Matrix3;

/// A primitive solid of the mannequin.
#[derive(Debug, Clone, Copy)]
pub enum Primitive {
    /// Capsule whose radius goes linearly from `ra` at `a` to `rb` at `b`.
    RoundCone { a: Vec3, b: Vec3, ra: f64, rb: f64 },
    /// Ellipsoid with semi-axes `radii` along the columns of `axes` (orthonormal).
    Ellipsoid { center: Vec3, axes: Matrix3<f64>, radii: Vec3 },
}

impl Primitive {
    pub fn sdf(&self, p: &Vec3) -> f64 {
        match *self {
            Primitive::RoundCone { a, b, ra, rb } => round_cone(p, &a, &b, ra, rb),
            Primitive::Ellipsoid { center, axes, radii } => ellipsoid(&(axes.transpose() * (p - center)), &radii),
        }
    }

    /// Axis-aligned ellipsoid.
    pub fn ellipsoid(center: Vec3, radii: Vec3) -> Self {
        Primitive::Ellipsoid { center, axes: Matrix3::identity(), radii }
    }
}

/// Round cone (iq's `sdRoundCone`, single square root form).
fn round_cone(p: &Vec3, a: &Vec3, b: &Vec3, r1: f64, r2: f64) -> f64 {
    let ba = b - a;
    let l2 = ba.norm_squared();
    if l2 < 1e-18 {
        return (p - a).norm() - r1.max(r2);
    }
    let rr = r1 - r2;
    let a2 = l2 - rr * rr;
    let il2 = 1.0 / l2;
    let pa = p - a;
    let y = pa.dot(&ba);
    let z = y - l2;
    let x2 = (pa * l2 - ba * y).norm_squared();
    let y2 = y * y * l2;
    let z2 = z * z * l2;
    let k = rr.signum() * rr * rr * x2;
    if z.signum() * a2 * z2 > k {
        return (x2 + z2).sqrt() * il2 - r2;
    }
    if y.signum() * a2 * y2 < k {
        return (x2 + y2).sqrt() * il2 - r1;
    }
    ((x2 * a2 * il2).sqrt() + y * rr) * il2 - r1
}

/// Ellipsoid bound `k0 (k0 − 1) / k1` in the ellipsoid's own frame.
fn ellipsoid(q: &Vec3, r: &Vec3) -> f64 {
    let k0 = q.component_div(r).norm();
    let k1 = q.component_div(&r.component_mul(r)).norm();
    if k1 < 1e-12 {
        return -r.min();
    }
    k0 * (k0 - 1.0) / k1
}

/// Polynomial smooth minimum with blend radius `k` (metres): equals `min(a, b)` when the two
/// differ by more than `k`, and is never above it.
pub fn smin(a: f64, b: f64, k: f64) -> f64 {
    if k <= 0.0 {
        return a.min(b);
    }
    let h = (k - (a - b).abs()).max(0.0) / k;
    a.min(b) - h * h * k * 0.25
}

/// An orthonormal frame whose first column is `dir` (normalised).
pub fn frame_along(dir: &Vec3) -> Matrix3<f64> {
    let d = dir.normalize();
    let helper = if d.z.abs() < 0.9 { Vec3::z() } else { Vec3::x() };
    let u = helper.cross(&d).normalize();
    let v = d.cross(&u);
    Matrix3::from_columns(&[d, u, v])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primitives_measure_distance_near_their_surface() {
        let cone = Primitive::RoundCone { a: Vec3::zeros(), b: Vec3::new(0.0, 1.0, 0.0), ra: 0.2, rb: 0.1 };
        assert!((cone.sdf(&Vec3::new(0.0, -0.5, 0.0)) - 0.3).abs() < 1e-12);
        assert!((cone.sdf(&Vec3::new(0.0, 1.5, 0.0)) - 0.4).abs() < 1e-12);
        assert!(cone.sdf(&Vec3::new(0.0, 0.5, 0.0)) < 0.0);
        let e = Primitive::ellipsoid(Vec3::zeros(), Vec3::new(0.3, 0.2, 0.1));
        assert!(e.sdf(&Vec3::new(0.3, 0.0, 0.0)).abs() < 1e-12);
        assert!((e.sdf(&Vec3::new(0.0, 0.0, 0.2)) - 0.1).abs() < 0.02);
        assert!(e.sdf(&Vec3::zeros()) < 0.0);
        let rotated = Primitive::Ellipsoid {
            center: Vec3::zeros(),
            axes: frame_along(&Vec3::y()),
            radii: Vec3::new(0.3, 0.2, 0.1),
        };
        assert!(rotated.sdf(&Vec3::new(0.0, 0.3, 0.0)).abs() < 1e-12);
    }

    #[test]
    fn smooth_min_is_below_min_and_equal_far_apart() {
        assert_eq!(smin(0.0, 1.0, 0.1), 0.0);
        assert!(smin(0.0, 0.0, 0.1) < 0.0);
        assert!(smin(0.05, 0.06, 0.1) <= 0.05);
    }
}
