use gensim_mesh::{TriMesh, Vec3};

/// A 10 × 10 cm strip of 4 vertices (2 triangles) at height `z` over a 2 × 2 m body plane at
/// z = 0: (garment, body).
pub(crate) fn strip(z: f64) -> (TriMesh, TriMesh) {
    let square = |s: f64, z: f64| {
        let c = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)];
        TriMesh::new(c.iter().map(|&(x, y)| Vec3::new(s * x, s * y, z)).collect(), vec![[0, 1, 2], [1, 3, 2]])
            .expect("valid")
    };
    let mut body = square(2.0, 0.0);
    body.positions.iter_mut().for_each(|p| *p -= Vec3::new(1.0, 1.0, 0.0));
    (square(0.1, z), body)
}
