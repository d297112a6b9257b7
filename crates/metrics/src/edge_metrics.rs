use gensim_mesh::{Topology, Vec3};

/// Edge-length change of a deformed garment against its rest shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeMetrics {
    /// Mean |l − l0| over unique edges, millimetres.
    pub edge_error_mm: f64,
    /// 99th percentile of |φ|, φ = (l − l0)/l0 (edges shorter than 1e-12 m are skipped for φ).
    pub stretch_p99: f64,
    /// Mean |φ|.
    pub stretch_mean: f64,
}

/// # Parameters
/// - `rest`, `deformed`: in, #V positions of the same garment.
pub fn edge_metrics(topo: &Topology, rest: &[Vec3], deformed: &[Vec3]) -> EdgeMetrics {
    let mut err = 0.0;
    let mut phi = Vec::with_capacity(topo.edges.len());
    for &[a, b] in &topo.edges {
        let l0 = (rest[a as usize] - rest[b as usize]).norm();
        let l = (deformed[a as usize] - deformed[b as usize]).norm();
        err += (l - l0).abs();
        if l0 > 1e-12 {
            phi.push(((l - l0) / l0).abs());
        }
    }
    let n = topo.edges.len().max(1) as f64;
    let stretch_mean = phi.iter().sum::<f64>() / phi.len().max(1) as f64;
    phi.sort_by(f64::total_cmp);
    let stretch_p99 = if phi.is_empty() { 0.0 } else { phi[((phi.len() - 1) as f64 * 0.99).round() as usize] };
    EdgeMetrics { edge_error_mm: 1e3 * err / n, stretch_p99, stretch_mean }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gensim_mesh::TriMesh;

    #[test]
    fn uniform_scaling_by_ten_percent() {
        let m = TriMesh::new(vec![Vec3::zeros(), Vec3::x(), Vec3::y()], vec![[0, 1, 2]]).expect("valid");
        let scaled: Vec<Vec3> = m.positions.iter().map(|p| p * 1.1).collect();
        let e = edge_metrics(&Topology::new(&m), &m.positions, &scaled);
        assert!((e.stretch_p99 - 0.1).abs() < 1e-12);
        let mean_len = (1.0 + 1.0 + 2f64.sqrt()) / 3.0;
        assert!((e.edge_error_mm - 100.0 * mean_len).abs() < 1e-9);
        let same = edge_metrics(&Topology::new(&m), &m.positions, &m.positions);
        assert_eq!(same.edge_error_mm, 0.0);
    }
}
