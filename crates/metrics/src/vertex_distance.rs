use gensim_mesh::Vec3;
use serde::Serialize;

/// Distance of a drape to a reference drape of the same garment (same vertex order).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct VertexDistance {
    pub mean_mm: f64,
    pub p95_mm: f64,
}

/// Mean and 95th percentile of |a_i − b_i| in millimetres; `None` when the vertex counts differ
/// or there are no vertices.
pub fn vertex_distance(a: &[Vec3], b: &[Vec3]) -> Option<VertexDistance> {
    if a.len() != b.len() || a.is_empty() {
        return None;
    }
    let mut d: Vec<f64> = a.iter().zip(b).map(|(p, q)| 1e3 * (p - q).norm()).collect();
    let mean_mm = d.iter().sum::<f64>() / d.len() as f64;
    d.sort_by(f64::total_cmp);
    let p95_mm = d[((d.len() - 1) as f64 * 0.95).round() as usize];
    Some(VertexDistance { mean_mm, p95_mm })
}

#[test]
fn distances_of_a_shifted_copy() {
    let a: Vec<Vec3> = (0..100).map(|i| Vec3::new(i as f64, 0.0, 0.0)).collect();
    let b: Vec<Vec3> =
        a.iter().enumerate().map(|(i, p)| p + Vec3::new(0.0, if i < 90 { 0.001 } else { 0.01 }, 0.0)).collect();
    let d = vertex_distance(&a, &b).expect("same size");
    assert!((d.mean_mm - 1.9).abs() < 1e-9);
    assert!((d.p95_mm - 10.0).abs() < 1e-9);
    assert!(vertex_distance(&a, &b[..5]).is_none());
}
