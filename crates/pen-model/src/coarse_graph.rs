use crate::PointGroups;
use crate::point_sampling::k_nearest;

/// Coarse edge feature width: |Δ| per axis and length between two centres.
pub const COARSE_EDGE_FEATURES: usize = 4;

/// Centre offsets (stored ×2 per metre) are scaled to units of 5 cm.
const COARSE_SCALE: f64 = 10.0;

/// The coarse level of the network's graph: the garment encoder's farthest-point centres, each
/// joined to its `k` nearest centres, so that a few message-passing steps reach across the
/// whole garment. Vertices pool into the centres they interpolate from and read back through
/// the same weights.
#[derive(Debug, Clone, PartialEq)]
pub struct CoarseGraph {
    pub n_nodes: usize,
    /// [Ec] unique undirected edges between centres (a < b).
    pub edge_a: Vec<u32>,
    pub edge_b: Vec<u32>,
    /// [Ec, COARSE_EDGE_FEATURES].
    pub edge: Vec<f32>,
    /// [S] 1 / number of incident edges (≥ 1).
    pub inv_degree: Vec<f32>,
    /// [N·k] weight of vertex v in the mean of centre c, for each interpolation row (v, c) of
    /// the garment encoder: w_vc / Σ_v' w_v'c.
    pub pool_weight: Vec<f32>,
}

impl CoarseGraph {
    /// The coarse graph over `garment`'s centres with `k` neighbours each.
    pub fn new(garment: &PointGroups, k: usize) -> Self {
        let s = garment.n_centres;
        let centres: Vec<gensim_mesh::Vec3> =
            garment.centres.chunks(3).map(|c| gensim_mesh::Vec3::new(c[0] as f64, c[1] as f64, c[2] as f64)).collect();
        // k + 1: each centre's nearest is itself.
        let kk = (k + 1).min(s);
        let (nearest, _) = k_nearest(&centres, &centres, kk);
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        for (row, chunk) in nearest.chunks(kk.max(1)).enumerate() {
            for &j in chunk {
                let i = row as u32;
                if j != i {
                    pairs.push((i.min(j), i.max(j)));
                }
            }
        }
        pairs.sort_unstable();
        pairs.dedup();
        let mut degree = vec![0usize; s];
        let (mut edge_a, mut edge_b, mut edge) = (Vec::new(), Vec::new(), Vec::new());
        for &(a, b) in &pairs {
            let d = (centres[b as usize] - centres[a as usize]) * COARSE_SCALE;
            edge_a.push(a);
            edge_b.push(b);
            for v in [d.x.abs(), d.y.abs(), d.z.abs(), d.norm()] {
                edge.push(v.min(4.0) as f32);
            }
            degree[a as usize] += 1;
            degree[b as usize] += 1;
        }
        let mut column = vec![0.0f64; s];
        for (&c, &w) in garment.interp_index.iter().zip(&garment.interp_weight) {
            column[c as usize] += w as f64;
        }
        let pool_weight = garment
            .interp_index
            .iter()
            .zip(&garment.interp_weight)
            .map(|(&c, &w)| (w as f64 / column[c as usize].max(1e-12)) as f32)
            .collect();
        Self {
            n_nodes: s,
            edge_a,
            edge_b,
            edge,
            inv_degree: degree.iter().map(|&d| 1.0 / d.max(1) as f32).collect(),
            pool_weight,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn groups(n_centres: usize) -> PointGroups {
        // Centres on a line, every vertex interpolating from its two nearest centres.
        let centres: Vec<f32> = (0..n_centres).flat_map(|i| [i as f32 * 0.1, 0.0, 0.0]).collect();
        let n = 2 * n_centres;
        let mut interp_index = Vec::new();
        let mut interp_weight = Vec::new();
        for v in 0..n {
            let c = (v / 2).min(n_centres - 2) as u32;
            interp_index.extend([c, c + 1]);
            interp_weight.extend([0.75f32, 0.25]);
        }
        PointGroups {
            n_centres,
            group_size: 1,
            groups: vec![0.0; 6 * n_centres],
            centres,
            interp_index,
            interp_weight,
            interp_k: 2,
        }
    }

    #[test]
    fn edges_are_unique_and_pool_weights_average() {
        let g = groups(6);
        let c = CoarseGraph::new(&g, 2);
        assert_eq!(c.n_nodes, 6);
        let mut pairs: Vec<_> = c.edge_a.iter().zip(&c.edge_b).collect();
        assert!(pairs.iter().all(|(a, b)| a < b));
        let before = pairs.len();
        pairs.dedup();
        assert_eq!(pairs.len(), before);
        assert_eq!(c.edge.len(), before * COARSE_EDGE_FEATURES);
        // Each centre's pool weights sum to one.
        let mut sums = vec![0.0f32; 6];
        for (&i, &w) in g.interp_index.iter().zip(&c.pool_weight) {
            sums[i as usize] += w;
        }
        for s in sums.iter().filter(|&&s| s > 0.0) {
            assert!((s - 1.0).abs() < 1e-5, "{sums:?}");
        }
        // Neighbours on a line at 0.1 (stored) apart: length feature 1 for adjacent centres.
        assert!((c.edge[3] - 1.0).abs() < 1e-5);
    }
}
