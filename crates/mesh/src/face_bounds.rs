//! f32 lower bounds of the distance from a point to faces, four faces at a time: what decides
//! which faces a body query tests exactly.

use wide::f32x4;

use crate::Vec3;

/// Faces bounded together (one SSE vector).
pub(crate) const LANES: usize = 4;

/// Face index of a padding lane.
const PAD: u32 = u32::MAX;

/// A kind of lower bound of the distance from a point to a face, from some f32 values per face
/// (relative to the origin of the query's f32 copies).
pub(crate) trait Bound {
    /// One face's values.
    type Data: AsRef<[f32]> + Copy;
    /// Four faces' values, each value for the four side by side: `[[f32; LANES]; N]`.
    type Comp: Copy + AsMut<[[f32; LANES]]>;
    /// The values of a padding lane: a huge but finite bound.
    const PAD: Self::Comp;
    /// The values for a face with corners `p` and unit normal `n` (zero for a degenerate face).
    fn data(p: &[Vec3; 3], n: &Vec3) -> Self::Data;
    /// Lower bounds of the squared distances from `q` to four faces.
    fn lower2(q: [f32x4; 3], comp: &Self::Comp) -> f32x4;
}

/// Four faces' bounding values and their indices (`PAD` for padding).
#[repr(C, align(16))]
struct Block<B: Bound> {
    comp: B::Comp,
    face: [u32; LANES],
}

impl<B: Bound> Clone for Block<B> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<B: Bound> Copy for Block<B> {}

/// The faces' bounding data in groups (a grid cell's faces, a BVH leaf's), each starting a new
/// block of four.
pub(crate) struct FaceBounds<B: Bound> {
    blocks: Vec<Block<B>>,
}

impl<B: Bound> FaceBounds<B> {
    /// The groups of faces `(index, [`Bound::data`])`, each padded to whole blocks; with the
    /// first block of each group and one past the last (n_groups + 1 entries). `sizes`: the
    /// groups' face counts (to allocate once).
    pub(crate) fn new<G>(groups: impl ExactSizeIterator<Item = G>, sizes: &[usize]) -> (Self, Vec<u32>)
    where
        G: IntoIterator<Item = (u32, B::Data)>,
    {
        // Padding: far away (a huge but finite bound), never tested (see `scan`).
        let pad = Block::<B> { comp: B::PAD, face: [PAD; LANES] };
        let mut blocks = Vec::with_capacity(sizes.iter().map(|n| n.div_ceil(LANES)).sum());
        let mut first = Vec::with_capacity(groups.len() + 1);
        first.push(0u32);
        for group in groups {
            let mut lane = LANES;
            for (f, values) in group {
                if lane == LANES {
                    blocks.push(pad);
                    lane = 0;
                }
                let b = blocks.last_mut().expect("a block was pushed");
                for (k, v) in values.as_ref().iter().enumerate() {
                    b.comp.as_mut()[k][lane] = *v;
                }
                b.face[lane] = f;
                lane += 1;
            }
            first.push(blocks.len() as u32);
        }
        (Self { blocks }, first)
    }

    /// Face of lane `i` (counted from the first block), `None` for padding.
    pub(crate) fn face(&self, i: usize) -> Option<usize> {
        let f = self.blocks[i / LANES].face[i % LANES];
        (f != PAD).then_some(f as usize)
    }

    /// The face of `blocks` with the smallest lower bound of its squared distance to `q` (the
    /// first of equals) if that bound is at most `limit`.
    #[inline]
    pub(crate) fn lowest(&self, q: [f32; 3], blocks: std::ops::Range<usize>, limit: f32) -> Option<usize> {
        let q = [f32x4::splat(q[0]), f32x4::splat(q[1]), f32x4::splat(q[2])];
        let (mut best, mut face) = (limit.next_up(), PAD);
        for b in &self.blocks[blocks] {
            let lb = B::lower2(q, &b.comp);
            if lb.simd_lt(f32x4::splat(best)).to_bitmask() == 0 {
                continue;
            }
            for (lane, &l) in lb.to_array().iter().enumerate() {
                if l < best && b.face[lane] != PAD {
                    (best, face) = (l, b.face[lane]);
                }
            }
        }
        (face != PAD).then_some(face as usize)
    }

    /// Calls `visit(face)` on each face of `blocks` whose lower bound of the squared distance to
    /// `q` is at most `limit`, in order; `visit` returns the limit as it then is.
    #[inline]
    pub(crate) fn scan(
        &self,
        q: [f32; 3],
        blocks: std::ops::Range<usize>,
        mut limit: f32,
        mut visit: impl FnMut(usize) -> f32,
    ) {
        let q = [f32x4::splat(q[0]), f32x4::splat(q[1]), f32x4::splat(q[2])];
        for b in &self.blocks[blocks] {
            let lb = B::lower2(q, &b.comp);
            let mut mask = lb.simd_le(f32x4::splat(limit)).to_bitmask();
            if mask == 0 {
                continue;
            }
            let lb = lb.to_array();
            while mask != 0 {
                let lane = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                // The limit may have shrunk since the block was bounded.
                if b.face[lane] != PAD && lb[lane] <= limit {
                    limit = visit(b.face[lane] as usize);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::disc_bound::DiscBound;
    use crate::prism_bound::PrismBound;

    /// Checks that bound `B` never exceeds the distance (ordinary, sliver and degenerate faces,
    /// points all around them, up to 5 times the ordinary face's size away); returns how many
    /// of 1000 points above the ordinary face and beside it (up to a third of its size out, up
    /// to half its size off its plane) have a bound above `tight` times their squared distance.
    fn check<B: Bound>(tight: f64) -> usize {
        let tris = [
            [Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.02, 0.0, 0.0), Vec3::new(0.0, 0.02, 0.0)],
            [Vec3::new(0.3, 1.2, -0.1), Vec3::new(0.31, 1.2, -0.1), Vec3::new(0.6, 1.2001, -0.1)],
            [Vec3::new(0.1, 0.1, 0.1), Vec3::new(0.1, 0.1, 0.1), Vec3::new(0.12, 0.1, 0.1)],
            [Vec3::new(-0.2, 0.4, 0.3); 3],
        ];
        let faces: Vec<(u32, B::Data)> = tris
            .iter()
            .enumerate()
            .map(|(f, t)| {
                (f as u32, B::data(t, &crate::face_geometry::safe_normalize((t[1] - t[0]).cross(&(t[2] - t[0])))))
            })
            .collect();
        // Two groups: faces 0, 1 and faces 2, 3, so face 2 starts the second block.
        let (bounds, first) = FaceBounds::<B>::new(
            [&faces[..2], &faces[2..]].into_iter().map(|g| g.iter().map(|(f, d)| (*f, *d))),
            &[2, 2],
        );
        assert_eq!(first, [0, 1, 2]);
        assert_eq!((bounds.face(1), bounds.face(2), bounds.face(4), bounds.face(5)), (Some(1), None, Some(2), Some(3)));
        let f32s = |p: &Vec3| [p.x as f32, p.y as f32, p.z as f32];
        for i in 0..4000 {
            let u = i as f64;
            let f = i % 4;
            let t = &tris[f];
            let p = t[0]
                + Vec3::new((u * 0.37).sin(), (u * 0.71).cos(), (u * 1.13).sin())
                    * (0.001 + 0.1 * (u * 0.05).sin().abs());
            let d2 = crate::body_query::triangle_distance2(&p, t);
            // With the limit at the exact distance (plus the search's 1e-5), every face
            // within it is visited: the bound never exceeds the distance.
            let limit = (d2 * (1.0 + 1e-5) + 1e-12) as f32;
            let mut seen = Vec::new();
            bounds.scan(f32s(&p), 0..2, limit, |face| {
                seen.push(face);
                limit
            });
            assert!(seen.contains(&f), "face {f} point {i}: not visited within its distance");
            // Never a padding lane.
            assert!(seen.iter().all(|&g| g < tris.len()));
        }
        let t = &tris[0];
        (0..1000)
            .filter(|&i| {
                let u = i as f64;
                let (a, b, h) =
                    ((u * 0.37).sin() * 0.65 + 0.35, (u * 0.71).cos() * 0.65 + 0.35, (u * 1.13).sin() * 0.01);
                let p = t[0] + (t[1] - t[0]) * a + (t[2] - t[0]) * b + Vec3::z() * h;
                let d2 = crate::body_query::triangle_distance2(&p, t);
                let mut hit = false;
                bounds.scan(f32s(&p), 0..1, (tight * d2) as f32, |g| {
                    hit |= g == 0;
                    (tight * d2) as f32
                });
                !hit
            })
            .count()
    }

    #[test]
    fn lower_bounds_never_exceed_the_distance() {
        // And they are useful near the ordinary face: the disc's bound is above half the squared
        // distance for most points (700 of 1000 when written), the prism's above 90 % of it for
        // nearly all (946), where the disc's is for 292.
        let disc = check::<DiscBound>(0.5);
        assert!(disc > 600, "disc: only {disc} of 1000 points bounded usefully");
        let prism = check::<PrismBound>(0.9);
        assert!(prism > 900, "prism: only {prism} of 1000 points bounded tightly");
    }
}
