use gensim_mesh::Vec3;

use crate::{BodyContact, LossWeights};

/// Where the energy of a garment is evaluated: its positions, the constraints of that moment
/// and the weights.
///
/// # Fields
/// - `x`: #V garment positions.
/// - `pins`, `pin_targets`: pinned vertices and where they should be (same length).
/// - `contacts`: #V closest body points and outward normals (empty: no collision term).
/// - `weights`: γ1..γ6 and ε_coll.
#[derive(Debug, Clone, Copy)]
pub struct EnergyInput<'a> {
    pub x: &'a [Vec3],
    pub pins: &'a [u32],
    pub pin_targets: &'a [Vec3],
    pub contacts: &'a [BodyContact],
    pub weights: &'a LossWeights,
}

impl<'a> EnergyInput<'a> {
    /// The same constraints at other positions.
    pub fn at(&self, x: &'a [Vec3]) -> Self {
        Self { x, ..*self }
    }
}
