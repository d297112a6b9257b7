use gensim_mesh::TriMesh;

use crate::{GarmentType, PinRegion};

/// Height of the pinned band below the garment's top, metres.
pub const PIN_BAND_M: f64 = 0.025;

/// Pinned vertices of a garment, from its type: the band within [`PIN_BAND_M`] of its highest
/// point. On a skirt, pants or shorts that band is the waistband ring; on a top, tank or dress it
/// is the strip over the shoulders. The garment must be in its rest placement (y up).
pub fn find_pins(kind: GarmentType, garment: &TriMesh) -> Vec<u32> {
    let top = garment.positions.iter().map(|p| p.y).fold(f64::NEG_INFINITY, f64::max);
    let band = match kind.pin_region() {
        PinRegion::Waistband => PIN_BAND_M,
        PinRegion::ShoulderStrip => PIN_BAND_M + 0.01,
    };
    (0..garment.n_vertices() as u32).filter(|&v| garment.positions[v as usize].y >= top - band).collect()
}
