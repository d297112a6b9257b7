use crate::Vec3;

/// Which feature of a triangle a closest point lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TriangleFeature {
    /// Corner k.
    Vertex(u8),
    /// Edge opposite corner k (between corners k+1 and k+2).
    Edge(u8),
    Face,
}

/// Closest point on triangle (a, b, c) to p: (barycentric weights of a, b, c; feature).
/// Ericson, *Real-Time Collision Detection*, §5.1.5; degenerate triangles fall back to the
/// closest of their edges, so the weights are always finite and sum to 1.
pub fn closest_point_on_triangle(p: &Vec3, a: &Vec3, b: &Vec3, c: &Vec3) -> ([f64; 3], TriangleFeature) {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(&ap);
    let d2 = ac.dot(&ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return ([1.0, 0.0, 0.0], TriangleFeature::Vertex(0));
    }
    let bp = p - b;
    let d3 = ab.dot(&bp);
    let d4 = ac.dot(&bp);
    if d3 >= 0.0 && d4 <= d3 {
        return ([0.0, 1.0, 0.0], TriangleFeature::Vertex(1));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        if !v.is_finite() {
            return degenerate(p, a, b, c);
        }
        return ([1.0 - v, v, 0.0], TriangleFeature::Edge(2));
    }
    let cp = p - c;
    let d5 = ab.dot(&cp);
    let d6 = ac.dot(&cp);
    if d6 >= 0.0 && d5 <= d6 {
        return ([0.0, 0.0, 1.0], TriangleFeature::Vertex(2));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        if !w.is_finite() {
            return degenerate(p, a, b, c);
        }
        return ([1.0 - w, 0.0, w], TriangleFeature::Edge(1));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        if !w.is_finite() {
            return degenerate(p, a, b, c);
        }
        return ([0.0, 1.0 - w, w], TriangleFeature::Edge(0));
    }
    let denom = va + vb + vc;
    if !denom.is_finite() || denom.abs() <= 1e-300 {
        return degenerate(p, a, b, c);
    }
    let v = vb / denom;
    let w = vc / denom;
    if !(v.is_finite() && w.is_finite()) {
        return degenerate(p, a, b, c);
    }
    ([1.0 - v - w, v, w], TriangleFeature::Face)
}

/// Closest point over the three edges of a (near-)degenerate triangle.
fn degenerate(p: &Vec3, a: &Vec3, b: &Vec3, c: &Vec3) -> ([f64; 3], TriangleFeature) {
    let seg = |x: &Vec3, y: &Vec3| {
        let d = y - x;
        let l2 = d.norm_squared();
        let t = if l2 > 1e-300 { ((p - x).dot(&d) / l2).clamp(0.0, 1.0) } else { 0.0 };
        (t, (x + d * t - p).norm_squared())
    };
    let (t_ab, d_ab) = seg(a, b);
    let (t_bc, d_bc) = seg(b, c);
    let (t_ca, d_ca) = seg(c, a);
    if d_ab <= d_bc && d_ab <= d_ca {
        ([1.0 - t_ab, t_ab, 0.0], TriangleFeature::Edge(2))
    } else if d_bc <= d_ca {
        ([0.0, 1.0 - t_bc, t_bc], TriangleFeature::Edge(0))
    } else {
        ([t_ca, 0.0, 1.0 - t_ca], TriangleFeature::Edge(1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(w: [f64; 3], a: &Vec3, b: &Vec3, c: &Vec3) -> Vec3 {
        a * w[0] + b * w[1] + c * w[2]
    }

    #[test]
    fn matches_brute_force_sampling() {
        let (a, b, c) = (Vec3::new(0.1, 0.0, 0.0), Vec3::new(1.0, 0.2, 0.1), Vec3::new(0.3, 0.9, -0.2));
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 3.0 - 1.5
        };
        for _ in 0..200 {
            let p = Vec3::new(rnd(), rnd(), rnd());
            let (w, _) = closest_point_on_triangle(&p, &a, &b, &c);
            let d = (point(w, &a, &b, &c) - p).norm();
            let mut best = f64::INFINITY;
            for i in 0..=60 {
                for j in 0..=(60 - i) {
                    let (u, v) = (i as f64 / 60.0, j as f64 / 60.0);
                    best = best.min((point([1.0 - u - v, u, v], &a, &b, &c) - p).norm());
                }
            }
            assert!(d <= best + 1e-12, "closest {d} worse than sampled {best}");
            assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn degenerate_triangle_is_finite() {
        let a = Vec3::zeros();
        let (w, _) = closest_point_on_triangle(&Vec3::new(0.5, 1.0, 0.0), &a, &a, &Vec3::x());
        assert!(w.iter().all(|x| x.is_finite()));
        let (w, _) = closest_point_on_triangle(&Vec3::new(0.5, 1.0, 0.0), &a, &(Vec3::x() * 1e-12), &Vec3::x());
        assert!(w.iter().all(|x| x.is_finite()));
    }
}
