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

/// The `k` nearest `points` of each query, nearest first, as `queries.len() × k` indices and
/// squared distances. When there are fewer than `k` points the nearest ones repeat, so every
/// row has `k` entries (a max pool or a weighted mean is unchanged by repeats).
pub fn k_nearest(points: &[Vec3], queries: &[Vec3], k: usize) -> (Vec<u32>, Vec<f64>) {
    if points.is_empty() || k == 0 {
        return (Vec::new(), Vec::new());
    }
    let rows: Vec<Vec<(f64, u32)>> = queries
        .par_iter()
        .map(|q| {
            let mut best: Vec<(f64, u32)> = Vec::with_capacity(k + 1);
            for (i, p) in points.iter().enumerate() {
                let d = (p - q).norm_squared();
                if best.len() < k || d < best[best.len() - 1].0 {
                    let at = best.partition_point(|&(bd, bi)| bd < d || (bd == d && bi < i as u32));
                    best.insert(at, (d, i as u32));
                    best.truncate(k);
                }
            }
            let first = best.len();
            for j in first..k {
                best.push(best[j % first]);
            }
            best
        })
        .collect();
    let mut idx = Vec::with_capacity(queries.len() * k);
    let mut dist = Vec::with_capacity(queries.len() * k);
    for row in rows {
        for (d, i) in row {
            idx.push(i);
            dist.push(d);
        }
    }
    (idx, dist)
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
