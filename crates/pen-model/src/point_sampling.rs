//! Index computations of the PointNet++ encoders (farthest point sampling, k-nearest grouping,
//! inverse-distance interpolation weights). Plain Rust outside autodiff: they choose which rows
//! the network reads, and carry no gradient.

use gensim_mesh::Vec3;
use rayon::prelude::*;

/// Farthest point sampling: `count` indices into `points` (all of them when there are fewer).
/// Starts at the point farthest from the centroid, so the result does not depend on the order
/// of the points (up to exact distance ties).
pub fn farthest_point_sampling(points: &[Vec3], count: usize) -> Vec<u32> {
    let n = points.len();
    if n == 0 || count == 0 {
        return Vec::new();
    }
    if count >= n {
        return (0..n as u32).collect();
    }
    let centroid = points.iter().sum::<Vec3>() / n as f64;
    let mut current = argmax(points.iter().map(|p| (p - centroid).norm_squared()));
    let mut nearest = vec![f64::INFINITY; n];
    let mut chosen = Vec::with_capacity(count);
    for _ in 0..count {
        chosen.push(current as u32);
        let c = points[current];
        for (d, p) in nearest.iter_mut().zip(points) {
            *d = d.min((p - c).norm_squared());
        }
        current = argmax(nearest.iter().copied());
    }
    chosen
}

fn argmax(values: impl Iterator<Item = f64>) -> usize {
    let mut best = (0, f64::NEG_INFINITY);
    for (i, v) in values.enumerate() {
        if v > best.1 {
            best = (i, v);
        }
    }
    best.0
}

/// The `k` nearest `points` of each query, nearest first (equal distances by index), as
/// `queries.len() × k` indices and squared distances. When there are fewer than `k` points the
/// nearest ones repeat, so every row has `k` entries (a max pool or a weighted mean is
/// unchanged by repeats). Searched through a grid of the points ([`PointGrid`]); the answers
/// are those of comparing every pair, bit for bit.
pub fn k_nearest(points: &[Vec3], queries: &[Vec3], k: usize) -> (Vec<u32>, Vec<f64>) {
    if points.is_empty() || k == 0 {
        return (Vec::new(), Vec::new());
    }
    let grid = PointGrid::new(points, k);
    let rows: Vec<Vec<(f64, u32)>> = queries.par_iter().map(|q| pad(grid.nearest(points, q, k), k)).collect();
    flatten(rows)
}

/// [`k_nearest`] by comparing every pair (the reference).
#[cfg(test)]
fn k_nearest_brute(points: &[Vec3], queries: &[Vec3], k: usize) -> (Vec<u32>, Vec<f64>) {
    if points.is_empty() || k == 0 {
        return (Vec::new(), Vec::new());
    }
    let rows: Vec<Vec<(f64, u32)>> = queries
        .par_iter()
        .map(|q| {
            let mut best = Vec::with_capacity(k + 1);
            for (i, p) in points.iter().enumerate() {
                offer(&mut best, k, (p - q).norm_squared(), i as u32);
            }
            pad(best, k)
        })
        .collect();
    flatten(rows)
}

/// Keeps `best` the `k` smallest (distance, index) pairs seen, in order.
fn offer(best: &mut Vec<(f64, u32)>, k: usize, d: f64, i: u32) {
    if best.len() < k || (d, i) < best[best.len() - 1] {
        let at = best.partition_point(|&(bd, bi)| bd < d || (bd == d && bi < i));
        best.insert(at, (d, i));
        best.truncate(k);
    }
}

/// Repeats a short row's entries until it has `k`.
fn pad(mut best: Vec<(f64, u32)>, k: usize) -> Vec<(f64, u32)> {
    let first = best.len();
    for j in first..k {
        best.push(best[j % first]);
    }
    best
}

fn flatten(rows: Vec<Vec<(f64, u32)>>) -> (Vec<u32>, Vec<f64>) {
    rows.into_iter().flatten().map(|(d, i)| (i, d)).unzip()
}

/// Points bucketed in a uniform grid over their bounding box (about `k` to a cell where they
/// fill it), searched ring by ring of cells outwards from a query's.
struct PointGrid {
    lo: Vec3,
    cell: f64,
    dims: [usize; 3],
    /// CSR over cells (x fastest): cell c holds `items[start[c]..start[c + 1]]`.
    start: Vec<u32>,
    items: Vec<u32>,
}

/// Cells along the widest axis at most.
const GRID_MAX_DIM: usize = 64;

impl PointGrid {
    fn new(points: &[Vec3], k: usize) -> Self {
        let (lo, hi) = gensim_mesh::bounding_box(points);
        let extent = (hi - lo).map(|e| e.max(1e-9));
        // Cloud points lie on surfaces: size cells as if the points covered the two widest
        // sides of the box, about k to a cell.
        let mut sides = [extent.x, extent.y, extent.z];
        sides.sort_by(f64::total_cmp);
        let area = sides[1] * sides[2];
        let cells_wanted = (points.len() as f64 / k.max(1) as f64).max(1.0);
        let cell = (area / cells_wanted).sqrt().max(sides[2] / GRID_MAX_DIM as f64);
        let dims = [0, 1, 2].map(|a| ((extent[a] / cell).floor() as usize + 1).min(GRID_MAX_DIM));
        let mut grid = Self { lo, cell, dims, start: vec![0; dims[0] * dims[1] * dims[2] + 1], items: Vec::new() };
        let cell_of: Vec<usize> = points.iter().map(|p| grid.index(grid.home(p))).collect();
        for &c in &cell_of {
            grid.start[c + 1] += 1;
        }
        for c in 0..grid.start.len() - 1 {
            grid.start[c + 1] += grid.start[c];
        }
        let mut fill = grid.start.clone();
        grid.items = vec![0; points.len()];
        for (i, &c) in cell_of.iter().enumerate() {
            grid.items[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        grid
    }

    /// The cell holding `p` (clamped to the grid).
    fn home(&self, p: &Vec3) -> [usize; 3] {
        [0, 1, 2].map(|a| (((p[a] - self.lo[a]) / self.cell).floor().max(0.0) as usize).min(self.dims[a] - 1))
    }

    fn index(&self, c: [usize; 3]) -> usize {
        c[0] + self.dims[0] * (c[1] + self.dims[1] * c[2])
    }

    /// The `k` nearest of `points` (this grid's points) to `q`, nearest first.
    fn nearest(&self, points: &[Vec3], q: &Vec3, k: usize) -> Vec<(f64, u32)> {
        let home = self.home(q);
        let mut best = Vec::with_capacity(k + 1);
        for r in 0.. {
            let lo = home.map(|h| h.saturating_sub(r));
            let hi = [0, 1, 2].map(|a| (home[a] + r).min(self.dims[a] - 1));
            for z in lo[2]..=hi[2] {
                for y in lo[1]..=hi[1] {
                    for x in lo[0]..=hi[0] {
                        let ring = [x, y, z].iter().zip(&home).map(|(&c, &h)| c.abs_diff(h)).max() == Some(r);
                        if !ring {
                            continue;
                        }
                        let c = self.index([x, y, z]);
                        for &i in &self.items[self.start[c] as usize..self.start[c + 1] as usize] {
                            offer(&mut best, k, (points[i as usize] - q).norm_squared(), i);
                        }
                    }
                }
            }
            // Every point not yet seen lies outside the box of cells searched: at least as far
            // as its nearest side that is not the grid's own.
            let mut bound = f64::INFINITY;
            for a in 0..3 {
                if lo[a] > 0 {
                    bound = bound.min(q[a] - (self.lo[a] + lo[a] as f64 * self.cell));
                }
                if hi[a] + 1 < self.dims[a] {
                    bound = bound.min(self.lo[a] + (hi[a] + 1) as f64 * self.cell - q[a]);
                }
            }
            if bound == f64::INFINITY {
                break;
            }
            if best.len() == k && bound > 0.0 && bound * bound > best[k - 1].0 {
                break;
            }
        }
        best
    }
}

/// Inverse-distance weights of PointNet++'s feature propagation: for each query, its `k`
/// nearest centres and weights w_j = (1/(d_j² + δ)) / Σ 1/(d² + δ), δ = 1e-8 m² so a query
/// on a centre gets (almost) all the weight and no division by zero occurs.
pub fn interpolation_weights(centres: &[Vec3], queries: &[Vec3], k: usize) -> (Vec<u32>, Vec<f64>) {
    let (idx, d2) = k_nearest(centres, queries, k);
    let mut w = Vec::with_capacity(d2.len());
    for row in d2.chunks(k.max(1)) {
        let inv: Vec<f64> = row.iter().map(|d| 1.0 / (d + 1e-8)).collect();
        let s: f64 = inv.iter().sum();
        w.extend(inv.iter().map(|x| x / s));
    }
    (idx, w)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(n: usize) -> Vec<Vec3> {
        (0..n).map(|i| Vec3::new(i as f64 * 0.1, 0.0, 0.0)).collect()
    }

    #[test]
    fn fps_spreads_points_out() {
        let pts = line(11);
        let s = farthest_point_sampling(&pts, 3);
        let mut xs: Vec<i64> = s.iter().map(|&i| i as i64).collect();
        xs.sort();
        // Ends first (both are farthest from the centroid), then the middle.
        assert_eq!(xs, vec![0, 5, 10]);
        assert_eq!(farthest_point_sampling(&pts, 50).len(), 11);
        assert!(farthest_point_sampling(&[], 4).is_empty());
    }

    #[test]
    fn knn_is_sorted_and_padded() {
        let pts = line(5);
        let (idx, d) = k_nearest(&pts, &[Vec3::new(0.21, 0.0, 0.0)], 3);
        assert_eq!(idx, vec![2, 3, 1]);
        assert!(d[0] <= d[1] && d[1] <= d[2]);
        let (idx, _) = k_nearest(&pts[..2], &[Vec3::zeros()], 4);
        assert_eq!(idx, vec![0, 1, 0, 1]);
    }

    #[test]
    fn grid_search_gives_every_pair_s_answer() {
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        // A cloud on a cylinder (a surface, as the encoders see), a few repeats, and queries
        // on it, off it and far outside its box.
        let mut pts: Vec<Vec3> = (0..3000)
            .map(|_| {
                let (t, y) = (rnd() * std::f64::consts::TAU, rnd());
                Vec3::new(0.2 * t.cos(), y, 0.2 * t.sin())
            })
            .collect();
        pts.extend_from_slice(&pts[..20].to_vec());
        let queries: Vec<Vec3> =
            (0..200).map(|_| Vec3::new(rnd() - 0.5, 1.6 * rnd() - 0.3, rnd() - 0.5) * 1.5).collect();
        for k in [1, 3, 16, 40] {
            assert_eq!(k_nearest(&pts, &queries, k), k_nearest_brute(&pts, &queries, k), "k = {k}");
        }
        assert_eq!(k_nearest(&pts[..5], &queries, 8), k_nearest_brute(&pts[..5], &queries, 8));
        let same = vec![Vec3::new(0.1, 0.2, 0.3); 10];
        assert_eq!(k_nearest(&same, &queries[..3], 4), k_nearest_brute(&same, &queries[..3], 4));
    }

    #[test]
    fn interpolation_weights_sum_to_one_and_favour_the_nearest() {
        let centres = line(4);
        let (idx, w) = interpolation_weights(&centres, &[Vec3::new(0.1, 0.0, 0.0), Vec3::new(0.13, 0.0, 0.0)], 3);
        assert_eq!(idx[0], 1);
        assert!(w[0] > 0.999);
        for row in w.chunks(3) {
            assert!((row.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        }
        assert!(w[3] > w[4]);
    }
}
