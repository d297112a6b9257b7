//! The prism bound: a face lies in a thin slab along its normal and, across it, inside the
//! half-spaces of its three edges. Nearly the exact distance beside a face, where the disc
//! bound lets the neighbours of the closest face through (`profile_body_query surf`: 5.3 exact
//! tests a point with the disc, 2.0 with the prism).

use wide::f32x4;

use crate::Vec3;
use crate::face_bounds::{Bound, LANES};
use crate::face_geometry::safe_normalize;

/// A unit normal n with the slab |n·x − d| ≤ h that holds the face (n, d, h), and three unit
/// directions m perpendicular to n with the face's reach o along each (m·x ≤ o on the face;
/// m, o three times). For an ordinary face n is its normal and the m are its edges' outward
/// normals in its plane; for a degenerate one, n is across its longest edge and the m are both
/// ways along that edge and one across. See [`PrismBound::lower2`].
pub(crate) struct PrismBound;

const DATA: usize = 17;

/// Absolute padding (m) of the slab and of the reaches against f32 rounding.
const ROUNDING: f64 = 1e-5;

impl Bound for PrismBound {
    type Data = [f32; DATA];
    type Comp = [[f32; LANES]; DATA];
    /// n = 0 and d = 1e17: h = 1e17 at any point.
    const PAD: Self::Comp = {
        let mut c = [[0.0; LANES]; DATA];
        c[3] = [1e17; LANES];
        c
    };

    fn data(p: &[Vec3; 3], n: &Vec3) -> Self::Data {
        let edge = |k: usize| p[(k + 1) % 3] - p[k];
        let ordinary = n.norm_squared() > 0.25;
        let longest =
            (0..3).map(edge).fold(Vec3::zeros(), |a, e| if e.norm_squared() > a.norm_squared() { e } else { a });
        let along = if longest.norm_squared() > 0.0 { longest.normalize() } else { Vec3::x() };
        let slab = if ordinary {
            *n
        } else {
            let other = if along.x.abs() < 0.6 { Vec3::x() } else { Vec3::y() };
            safe_normalize(along.cross(&other))
        };
        let sides: [Vec3; 3] = if ordinary {
            std::array::from_fn(|k| {
                let m = safe_normalize(n.cross(&edge(k)));
                if m.dot(&(p[(k + 2) % 3] - p[k])) > 0.0 { -m } else { m }
            })
        } else {
            [along, -along, slab.cross(&along)]
        };
        // Extents over the corners (valid whatever the directions: the face is their hull).
        let reach = |m: &Vec3| p.iter().map(|v| m.dot(v)).fold(f64::NEG_INFINITY, f64::max);
        let (lo, hi) = (-reach(&-slab), reach(&slab));
        let mut data = [0.0; DATA];
        for (k, v) in [slab.x, slab.y, slab.z, (lo + hi) * 0.5, (hi - lo) * 0.5 + ROUNDING].into_iter().enumerate() {
            data[k] = v as f32;
        }
        for (k, m) in sides.iter().enumerate() {
            for (j, v) in [m.x, m.y, m.z, reach(m) + ROUNDING].into_iter().enumerate() {
                data[5 + 4 * k + j] = v as f32;
            }
        }
        data
    }

    /// With p − x split along n and across it, for any point x of the face, the part along n is
    /// at least q's distance h to the slab, and the part across it at least s, q's largest
    /// excess over the three reaches (m·(q − x) ≥ m·q − o, and m is a unit vector across n):
    /// |q − x|² ≥ h² + s².
    #[inline(always)]
    fn lower2(q: [f32x4; 3], comp: &Self::Comp) -> f32x4 {
        let ld = |k: usize| f32x4::new(comp[k]);
        let dot = |k: usize| q[0] * ld(k) + q[1] * ld(k + 1) + q[2] * ld(k + 2);
        let h = ((dot(0) - ld(3)).abs() - ld(4)).fast_max(f32x4::ZERO);
        let s = (dot(5) - ld(8)).fast_max(dot(9) - ld(12)).fast_max(dot(13) - ld(16)).fast_max(f32x4::ZERO);
        h * h + s * s
    }
}
