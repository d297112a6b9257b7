//! The disc bound: a face lies in its plane within the disc around its centroid that holds its
//! corners. Cheap, and as good as a tighter one for points far from the face (the BVH's).

use wide::f32x4;

use crate::Vec3;
use crate::face_bounds::{Bound, LANES};

/// Centroid (3), radius and unit normal (3) of a face; see [`DiscBound::lower2`].
pub(crate) struct DiscBound;

const DATA: usize = 7;

impl Bound for DiscBound {
    type Data = [f32; DATA];
    type Comp = [[f32; LANES]; DATA];
    const PAD: Self::Comp = [[1e17; LANES]; DATA];

    fn data(p: &[Vec3; 3], n: &Vec3) -> Self::Data {
        let c = (p[0] + p[1] + p[2]) / 3.0;
        // The radius is padded by 10 µm so the f32 bound stays conservative.
        let r = p.iter().map(|q| (q - c).norm()).fold(0.0, f64::max) + 1e-5;
        [c.x, c.y, c.z, r, n.x, n.y, n.z].map(|v| v as f32)
    }

    /// The distance is at least √(h² + (ℓ − r)₊²) with h the distance to the plane and ℓ the
    /// in-plane distance to the centroid. The plane distance is shrunk by 10 µm (and r is
    /// padded) against f32 rounding; a degenerate face (zero normal) gets the bounding-sphere
    /// bound.
    #[inline(always)]
    fn lower2(q: [f32x4; 3], comp: &Self::Comp) -> f32x4 {
        let ld = |k: usize| f32x4::new(comp[k]);
        let (dx, dy, dz) = (q[0] - ld(0), q[1] - ld(1), q[2] - ld(2));
        let plane = (dx * ld(4) + dy * ld(5) + dz * ld(6)).abs();
        let lateral = (dx * dx + dy * dy + dz * dz - plane * plane).fast_max(f32x4::ZERO).sqrt();
        let h = (plane - f32x4::splat(1e-5)).fast_max(f32x4::ZERO);
        let l = (lateral - ld(3)).fast_max(f32x4::ZERO);
        h * h + l * l
    }
}
