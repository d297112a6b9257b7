//! f32 lower bounds of the distance from a point to faces, four faces at a time: what decides
//! which faces a body query tests exactly.

use rayon::prelude::*;
use wide::f32x4;

use crate::Vec3;

/// Faces bounded together (one SSE vector).
pub(crate) const LANES: usize = 4;

/// Face index of a padding lane.
const PAD: u32 = u32::MAX;

/// Four faces: centroid, radius and unit normal, each component for the four side by side
/// (cx ×4, cy ×4, cz ×4, r ×4, nx ×4, ny ×4, nz ×4), and their indices (`PAD` for padding).
#[derive(Clone, Copy)]
#[repr(C, align(16))]
struct Block {
    comp: [[f32; LANES]; 7],
    face: [u32; LANES],
}

/// The faces' bounding data in groups (a grid cell's faces, a BVH leaf's), each starting a new
/// block of four.
pub(crate) struct FaceBounds {
    blocks: Vec<Block>,
}

/// Padding: far away (a huge but finite bound), never tested (see [`FaceBounds::scan`]).
const PAD_BLOCK: Block = Block { comp: [[1e17; LANES]; 7], face: [PAD; LANES] };

/// One face's bounding data (see [`Block`]) from its corners `p` and unit normal `n`.
pub(crate) fn face_data(p: &[Vec3; 3], n: &Vec3) -> FaceData {
    let c = (p[0] + p[1] + p[2]) / 3.0;
    // The radius is padded by 10 µm so the f32 bound stays conservative.
    let r = p.iter().map(|q| (q - c).norm()).fold(0.0, f64::max) + 1e-5;
    [c.x, c.y, c.z, r, n.x, n.y, n.z].map(|v| v as f32)
}

/// A face's centroid, radius and unit normal in f32 (see [`Block`]).
pub(crate) type FaceData = [f32; 7];

impl FaceBounds {
    /// The groups of faces, group g's faces `(index, [`face_data`])` from `group(g)` (exactly
    /// `sizes[g]` of them), each group padded to whole blocks; with the first block of each group
    /// and one past the last (n_groups + 1 entries). Filled in parallel, a chunk of groups at a
    /// time.
    pub(crate) fn new<I>(sizes: &[usize], group: impl Fn(usize) -> I + Sync) -> (Self, Vec<u32>)
    where
        I: IntoIterator<Item = (u32, FaceData)>,
    {
        let mut first = Vec::with_capacity(sizes.len() + 1);
        first.push(0u32);
        for n in sizes {
            first.push(first[first.len() - 1] + n.div_ceil(LANES) as u32);
        }
        let mut blocks = vec![PAD_BLOCK; first[sizes.len()] as usize];
        // Disjoint slices of the blocks, one per chunk of groups.
        const CHUNK: usize = 512;
        let mut pieces = Vec::with_capacity(sizes.len().div_ceil(CHUNK));
        let mut rest = &mut blocks[..];
        for g0 in (0..sizes.len()).step_by(CHUNK) {
            let g1 = (g0 + CHUNK).min(sizes.len());
            let (piece, tail) = rest.split_at_mut((first[g1] - first[g0]) as usize);
            pieces.push((g0..g1, piece));
            rest = tail;
        }
        pieces.into_par_iter().for_each(|(groups, piece)| {
            let base = first[groups.start] as usize * LANES;
            for g in groups {
                let slots = first[g] as usize * LANES - base..first[g + 1] as usize * LANES - base;
                let mut n = 0;
                for (slot, (f, values)) in slots.zip(group(g)) {
                    let b = &mut piece[slot / LANES];
                    for (k, v) in values.iter().enumerate() {
                        b.comp[k][slot % LANES] = *v;
                    }
                    b.face[slot % LANES] = f;
                    n += 1;
                }
                debug_assert_eq!(n, sizes[g], "group {g} yields its size");
            }
        });
        (Self { blocks }, first)
    }

    /// Face of lane `i` (counted from the first block), `None` for padding.
    pub(crate) fn face(&self, i: usize) -> Option<usize> {
        let f = self.blocks[i / LANES].face[i % LANES];
        (f != PAD).then_some(f as usize)
    }

    /// Calls `visit(face)` on each face of `blocks` whose lower bound of the squared distance to
    /// `q` is at most `limit`, in order; `visit` returns the limit as it then is. With
    /// `lowest_first`, each chunk of [`CHUNK_BLOCKS`] blocks visits its face of smallest bound
    /// first (the first of equals; a grid cell's faces are one chunk but in the largest cells).
    ///
    /// A chunk's bounds are all computed before any of its faces is visited: free of branches,
    /// so they overlap in the pipeline, and one loop over the chunk's candidates replaces a
    /// branch per block (what that gained: docs/measurements/body-query.md).
    #[inline]
    pub(crate) fn scan(
        &self,
        q: [f32; 3],
        blocks: std::ops::Range<usize>,
        mut limit: f32,
        lowest_first: bool,
        mut visit: impl FnMut(usize) -> f32,
    ) {
        let q = [f32x4::splat(q[0]), f32x4::splat(q[1]), f32x4::splat(q[2])];
        for chunk in self.blocks[blocks].chunks(CHUNK_BLOCKS) {
            // The bounds, and the lanes within the limit (block i's in bits 4i..4i + 4).
            let mut lb = [f32x4::ZERO; CHUNK_BLOCKS];
            let mut mask = 0u32;
            let splat = f32x4::splat(limit);
            for (i, (l, b)) in lb.iter_mut().zip(chunk).enumerate() {
                *l = lower_bounds2(q, &b.comp);
                mask |= l.simd_le(splat).to_bitmask() << (i * LANES);
            }
            let lb = &lb[..chunk.len()];
            let within = |limit: f32| {
                let limit = f32x4::splat(limit);
                lb.iter().enumerate().fold(0u32, |m, (i, l)| m | (l.simd_le(limit).to_bitmask() << (i * LANES)))
            };
            let face = |k: usize| chunk[k / LANES].face[k % LANES];
            if lowest_first && mask != 0 {
                // The lowest bound of the chunk (a padding lane's is never below a face's), found
                // without a branch on the data, then its first lane.
                let low = lb.iter().fold(f32x4::splat(f32::INFINITY), |m, &l| m.fast_min(l)).to_array();
                let low = f32x4::splat(low[0].min(low[1]).min(low[2].min(low[3])));
                let first =
                    lb.iter().enumerate().fold(0u32, |m, (i, l)| m | (l.simd_eq(low).to_bitmask() << (i * LANES)));
                let k = first.trailing_zeros() as usize;
                if face(k) != PAD {
                    limit = visit(face(k) as usize);
                }
                // The others against the limit as it now is: most drop out here, in one step.
                mask &= within(limit) & !(1u32 << k);
            }
            while mask != 0 {
                let k = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                // The limit may have shrunk since the chunk was bounded.
                if lb[k / LANES].to_array()[k % LANES] <= limit && face(k) != PAD {
                    limit = visit(face(k) as usize);
                }
            }
        }
    }
}

/// Blocks bounded together by [`FaceBounds::scan`]: a grid cell holds three or four. 8 measured
/// fewer instructions than 16 (whose larger buffer of bounds is zeroed at every scan) and
/// fewer mispredicted branches than 4.
const CHUNK_BLOCKS: usize = 8;

/// Faces bounded together by [`FaceBounds::scan`].
pub(crate) const CHUNK_FACES: usize = CHUNK_BLOCKS * LANES;

/// Lower bounds of the squared distances from q to four faces: each face lies in its plane
/// within the disc of radius r around its centroid, so the distance is at least √(h² + (ℓ − r)₊²)
/// with h the distance to the plane and ℓ the in-plane distance to the centroid. The plane
/// distance is shrunk by 10 µm (and r is padded) against f32 rounding; a degenerate face (zero
/// normal) gets the bounding-sphere bound.
#[inline(always)]
fn lower_bounds2(q: [f32x4; 3], comp: &[[f32; LANES]; 7]) -> f32x4 {
    let ld = |k: usize| f32x4::new(comp[k]);
    let (dx, dy, dz) = (q[0] - ld(0), q[1] - ld(1), q[2] - ld(2));
    let plane = (dx * ld(4) + dy * ld(5) + dz * ld(6)).abs();
    let lateral = (dx * dx + dy * dy + dz * dz - plane * plane).fast_max(f32x4::ZERO).sqrt();
    let h = (plane - f32x4::splat(1e-5)).fast_max(f32x4::ZERO);
    let l = (lateral - ld(3)).fast_max(f32x4::ZERO);
    h * h + l * l
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lower_bounds_never_exceed_the_distance() {
        // Ordinary, sliver and degenerate (zero-area) triangles, points all around them.
        let tris = [
            [Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.02, 0.0, 0.0), Vec3::new(0.0, 0.02, 0.0)],
            [Vec3::new(0.3, 1.2, -0.1), Vec3::new(0.31, 1.2, -0.1), Vec3::new(0.6, 1.2001, -0.1)],
            [Vec3::new(0.1, 0.1, 0.1), Vec3::new(0.1, 0.1, 0.1), Vec3::new(0.12, 0.1, 0.1)],
        ];
        let faces: Vec<(u32, FaceData)> = tris
            .iter()
            .enumerate()
            .map(|(f, t)| {
                (f as u32, face_data(t, &crate::face_geometry::safe_normalize((t[1] - t[0]).cross(&(t[2] - t[0])))))
            })
            .collect();
        // Two groups: faces 0, 1 and face 2, so face 2 starts the second block.
        let groups = [&faces[..2], &faces[2..]];
        let (bounds, first) = FaceBounds::new(&[2, 1], |g| groups[g].iter().copied());
        assert_eq!(first, [0, 1, 2]);
        assert_eq!((bounds.face(1), bounds.face(2), bounds.face(4)), (Some(1), None, Some(2)));
        let mut useful = 0;
        for i in 0..3000 {
            let u = i as f64;
            let f = i % 3;
            let t = &tris[f];
            let p = t[0]
                + Vec3::new((u * 0.37).sin(), (u * 0.71).cos(), (u * 1.13).sin())
                    * (0.001 + 0.1 * (u * 0.05).sin().abs());
            let d2 = crate::body_query::triangle_distance2(&p, t);
            // With the limit at the exact distance (plus the search's 1e-5), every face
            // within it is visited: the bound never exceeds the distance.
            let limit = (d2 * (1.0 + 1e-5) + 1e-12) as f32;
            let mut seen = Vec::new();
            bounds.scan([p.x as f32, p.y as f32, p.z as f32], 0..2, limit, false, |face| {
                seen.push(face);
                limit
            });
            assert!(seen.contains(&f), "face {f} point {i}: not visited within its distance");
            // Never a padding lane.
            assert!(seen.iter().all(|&g| g < tris.len()));
            // And on the ordinary triangle it is a useful bound: at half the squared distance
            // most points do not visit it.
            if f == 0 {
                let mut hit = false;
                bounds.scan([p.x as f32, p.y as f32, p.z as f32], 0..1, (0.5 * d2) as f32, false, |g| {
                    hit |= g == 0;
                    0.5 * d2 as f32
                });
                useful += usize::from(!hit);
            }
        }
        assert!(useful > 750, "only {useful} of 1000 points bounded usefully");
    }

    #[test]
    fn scan_visits_every_face_within_the_limit_across_chunks() {
        // 70 small faces in one group: 18 blocks, so three chunks, the last one padded.
        let faces: Vec<(u32, FaceData)> = (0..70u32)
            .map(|f| {
                let t = f as f64;
                let c = Vec3::new((t * 0.61).sin(), (t * 0.37).cos(), (t * 0.23).sin()) * 0.2;
                let n = crate::face_geometry::safe_normalize(Vec3::new((t * 1.7).cos(), 1.0, (t * 0.9).sin()));
                let tri = [c, c + Vec3::new(0.01, 0.0, 0.0), c + Vec3::new(0.0, 0.0, 0.01)];
                (f, face_data(&tri, &n))
            })
            .collect();
        let (bounds, first) = FaceBounds::new(&[faces.len()], |_| faces.iter().copied());
        assert_eq!(first, [0, 18]);
        // Each face's bound alone (a group of its own).
        let alone = |f: usize, q: [f32; 3]| {
            let (one, _) = FaceBounds::new(&[1], |_| std::iter::once(faces[f]));
            lower_bounds2(q.map(f32x4::splat), &one.blocks[0].comp).to_array()[0]
        };
        for i in 0..40 {
            let t = i as f32;
            let q = [(t * 0.3).sin() * 0.25, (t * 0.7).cos() * 0.25, (t * 0.11).sin() * 0.25];
            let lbs: Vec<f32> = (0..faces.len()).map(|f| alone(f, q)).collect();
            let mut sorted = lbs.clone();
            sorted.sort_by(f32::total_cmp);
            let limit = sorted[sorted.len() / 3];
            let expected: Vec<usize> = (0..faces.len()).filter(|&f| lbs[f] <= limit).collect();
            for lowest_first in [false, true] {
                let mut seen = Vec::new();
                bounds.scan(q, 0..18, limit, lowest_first, |f| {
                    seen.push(f);
                    limit
                });
                if lowest_first {
                    // The first chunk's (faces 0..32) lowest bound comes first.
                    let low = (0..32).filter(|&f| lbs[f] <= limit).min_by(|&a, &b| lbs[a].total_cmp(&lbs[b]));
                    assert_eq!(seen.first().copied(), low, "point {i}");
                }
                seen.sort_unstable();
                assert_eq!(seen, expected, "point {i}, lowest first {lowest_first}");
            }
        }
    }
}
