use gensim_arap::{HandleBinding, bind_to_body, place_bindings};
use gensim_mesh::{BodyQuery, TriMesh, Vec3};

use crate::DrapeError;

/// Temporal jitter of a draped sequence: the mean, over vertices and inner frames, of the norm
/// of the second difference r(t+1) − 2 r(t) + r(t−1) of each garment vertex's position r
/// relative to where the body carries it (its binding to the first frame's body, placed on each
/// frame's body). A garment that moves with the body has none; flicker between frames shows.
/// A cut (the body jumps) is no motion: the bindings start again there, and no second
/// difference spans it.
pub struct TemporalJitter {
    bindings: Vec<HandleBinding>,
    /// r of the last two frames.
    previous: Vec<Vec<Vec3>>,
    sum_m: f64,
    terms: usize,
}

impl TemporalJitter {
    /// Binds every vertex of the first frame's drape (`garment` at `draped`) to its body.
    pub fn new(garment: &TriMesh, draped: &[Vec3], body: &TriMesh, query: &BodyQuery) -> Result<Self, DrapeError> {
        let at_first = garment.with_positions(draped.to_vec())?;
        let all: Vec<u32> = (0..garment.n_vertices() as u32).collect();
        let bindings = bind_to_body(&at_first, &all, body, query)?;
        Ok(Self { bindings, previous: Vec::new(), sum_m: 0.0, terms: 0 })
    }

    /// Starts again at a cut: binds every vertex of this frame's drape to its body, which
    /// [`push`](Self::push) then adds as the first frame after the cut.
    pub fn cut(
        &mut self,
        garment: &TriMesh,
        draped: &[Vec3],
        body: &TriMesh,
        query: &BodyQuery,
    ) -> Result<(), DrapeError> {
        let fresh = Self::new(garment, draped, body, query)?;
        self.bindings = fresh.bindings;
        self.previous.clear();
        Ok(())
    }

    /// Adds the next frame: the draped positions and the body they lie on. Returns this frame's
    /// term (the second difference centred on the frame before), mm, from the third frame on.
    pub fn push(&mut self, draped: &[Vec3], body: &TriMesh) -> Option<f64> {
        let carried = place_bindings(&self.bindings, &body.positions, &body.faces);
        let r: Vec<Vec3> = draped.iter().zip(&carried).map(|(x, c)| x - c).collect();
        let mut term = None;
        if let [a, b] = self.previous.as_slice() {
            let s: f64 = a.iter().zip(b).zip(&r).map(|((a, b), c)| (c - b * 2.0 + a).norm()).sum();
            let mean = s / r.len().max(1) as f64;
            self.sum_m += mean;
            self.terms += 1;
            term = Some(mean * 1e3);
        }
        if self.previous.len() == 2 {
            self.previous.remove(0);
        }
        self.previous.push(r);
        term
    }

    /// The jitter so far, mm; `None` before three frames.
    pub fn mean_mm(&self) -> Option<f64> {
        (self.terms > 0).then(|| self.sum_m / self.terms as f64 * 1e3)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plate(shift: f64) -> TriMesh {
        let p = |x: f64, z: f64| Vec3::new(x + shift, 1.0, z);
        TriMesh::new(vec![p(0.0, 0.0), p(1.0, 0.0), p(0.0, 1.0), p(1.0, 1.0)], vec![[0, 2, 1], [1, 2, 3]])
            .expect("mesh")
    }

    /// A plate body, a triangle of cloth 5 cm above it, and the plate's query.
    fn patch_over_plate() -> (TriMesh, TriMesh, BodyQuery) {
        let body = plate(0.0);
        let garment = TriMesh::new(
            vec![Vec3::new(0.3, 1.05, 0.3), Vec3::new(0.6, 1.05, 0.3), Vec3::new(0.3, 1.05, 0.6)],
            vec![[0, 2, 1]],
        )
        .expect("garment");
        let query = BodyQuery::new(&body).expect("query");
        (body, garment, query)
    }

    #[test]
    fn moving_with_the_body_is_no_jitter_and_flicker_is() {
        let (body, garment, query) = patch_over_plate();
        let mut j = TemporalJitter::new(&garment, &garment.positions, &body, &query).expect("jitter");
        for t in 0..5 {
            let shift = 0.1 * t as f64 * t as f64;
            let moved: Vec<Vec3> = garment.positions.iter().map(|p| p + Vec3::x() * shift).collect();
            j.push(&moved, &plate(shift));
        }
        assert!(j.mean_mm().expect("frames") < 1e-9, "{:?}", j.mean_mm());
        let mut j = TemporalJitter::new(&garment, &garment.positions, &body, &query).expect("jitter");
        for t in 0..5 {
            let up = if t % 2 == 0 { 0.0 } else { 0.001 };
            let moved: Vec<Vec3> = garment.positions.iter().map(|p| p + Vec3::y() * up).collect();
            j.push(&moved, &body);
        }
        // Second differences of a 1 mm up-and-down: 2 mm every inner frame.
        assert!((j.mean_mm().expect("frames") - 2.0).abs() < 1e-9);
    }

    #[test]
    fn no_second_difference_spans_a_cut() {
        let (body, garment, query) = patch_over_plate();
        let mut j = TemporalJitter::new(&garment, &garment.positions, &body, &query).expect("jitter");
        let lifted = |up: f64| -> Vec<Vec3> { garment.positions.iter().map(|p| p + Vec3::y() * up).collect() };
        assert_eq!(j.push(&lifted(0.0), &body), None);
        assert_eq!(j.push(&lifted(0.0), &body), None);
        assert_eq!(j.push(&lifted(0.0), &body), Some(0.0));
        // The garment jumps 0.5 m up off the body: a cut. Still frames after it add nothing.
        j.cut(&garment, &lifted(0.5), &body, &query).expect("cut");
        for _ in 0..3 {
            j.push(&lifted(0.5), &body);
        }
        assert!(j.mean_mm().expect("frames") < 1e-9, "{:?}", j.mean_mm());
        // Without the cut the jump is two terms of 500 mm.
        let mut k = TemporalJitter::new(&garment, &garment.positions, &body, &query).expect("jitter");
        let terms: Vec<Option<f64>> = [0.0, 0.0, 0.5, 0.5].iter().map(|&up| k.push(&lifted(up), &body)).collect();
        assert!(
            (terms[2].expect("term") - 500.0).abs() < 1e-6 && (terms[3].expect("term") - 500.0).abs() < 1e-6,
            "{terms:?}"
        );
    }
}
