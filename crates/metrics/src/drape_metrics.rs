use gensim_mesh::{BodyQuery, MeshError, Topology, TriMesh, Vec3, self_crossed_faces};
use gensim_scene::Fabric;
use serde::Serialize;

use gensim_physics::{BodyContact, EnergyInput, GarmentPhysics, LossWeights, Terms};

use crate::{CollisionMetrics, EdgeMetrics, edge_metrics};

/// The metrics object of `gensim drape --json` (keys are stable; later stages add more).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DrapeMetrics {
    /// Mean |l − l0| over edges, mm.
    pub edge_error_mm: f64,
    /// 99th percentile of |φ|.
    pub stretch_p99: f64,
    /// The smoothing term (area-weighted mean squared cot-Laplacian, m⁻²).
    pub smoothness: f64,
    /// Percentage of vertices inside the body, and the deepest penetration.
    pub collision_pct: f64,
    pub penetration_mm_max: f64,
    /// Percentage of garment faces that a garment edge sharing none of their vertices passes
    /// through: where the cloth crosses itself.
    pub self_crossed_pct: f64,
    /// Mean dihedral change, radians.
    pub bending: f64,
    /// Weighted sum of the six physics terms (default training weights), and the parts.
    pub energy_total: f64,
    pub energy: Terms<f64>,
}

/// What the physics terms need beyond the meshes.
#[derive(Debug, Clone, Copy)]
pub struct MetricContext<'a> {
    pub fabric: &'a Fabric,
    pub pins: &'a [u32],
    /// Where the pins should be on the target body.
    pub pin_targets: &'a [Vec3],
}

/// Metrics of a draped garment (`deformed`, same topology as `rest`) on a body.
pub fn drape_metrics(
    rest: &TriMesh,
    deformed: &[Vec3],
    body: &BodyQuery,
    ctx: &MetricContext<'_>,
) -> Result<DrapeMetrics, MeshError> {
    DrapeMeter::new(rest, ctx.fabric).measure(deformed, body, ctx, None)
}

/// The metrics search the body this far from each vertex (and farther only for vertices inside):
/// the collision term is zero beyond its margin, metres.
const METRIC_REACH_M: f64 = 0.05;

/// What [`drape_metrics`] needs of a garment besides its positions (its topology and physics),
/// made once to measure many drapes of it (the frames of a sequence).
pub struct DrapeMeter {
    rest: Vec<Vec3>,
    faces: Vec<[u32; 3]>,
    topology: Topology,
    physics: GarmentPhysics,
}

impl DrapeMeter {
    pub fn new(rest: &TriMesh, fabric: &Fabric) -> Self {
        let topology = Topology::new(rest);
        let physics = GarmentPhysics::with_topology(rest, &topology, fabric);
        Self { rest: rest.positions.clone(), faces: rest.faces.clone(), topology, physics }
    }

    /// The faces of `deformed` that the garment crosses itself through ([`self_crossed_faces`]).
    pub fn self_crossed(&self, deformed: &[Vec3]) -> Vec<u32> {
        self_crossed_faces(deformed, &self.faces, &self.topology.edges)
    }

    /// The edge metrics alone of `deformed` (cheap: no body query).
    pub fn edges(&self, deformed: &[Vec3]) -> EdgeMetrics {
        edge_metrics(&self.topology, &self.rest, deformed)
    }

    /// The metrics of `deformed` (`ctx.fabric` is the meter's). `inside`: the vertices inside the
    /// body by winding number at `deformed` when already known (the push out's), else found here.
    pub fn measure(
        &self,
        deformed: &[Vec3],
        body: &BodyQuery,
        ctx: &MetricContext<'_>,
        inside: Option<&[usize]>,
    ) -> Result<DrapeMetrics, MeshError> {
        let e = edge_metrics(&self.topology, &self.rest, deformed);
        // One body query serves both the collision metrics and the collision term.
        let mut closest = body.closest_many_within(deformed, METRIC_REACH_M)?;
        let inside = match inside {
            Some(list) => {
                let mut flags = vec![false; deformed.len()];
                for &i in list {
                    if let Some(f) = flags.get_mut(i) {
                        *f = true;
                    }
                }
                flags
            }
            None => body.inside_many(deformed)?,
        };
        // A vertex inside with no surface within reach: its depth needs the whole search.
        let deep: Vec<usize> = (0..deformed.len()).filter(|&i| inside[i] && closest[i].is_none()).collect();
        let found = body.closest_many(&deep.iter().map(|&i| deformed[i]).collect::<Vec<_>>())?;
        for (&i, c) in deep.iter().zip(found) {
            closest[i] = Some(c);
        }
        let depths =
            || closest.iter().zip(&inside).filter(|(_, i)| **i).filter_map(|(c, _)| c.map(|c| c.signed_distance.abs()));
        let c = CollisionMetrics {
            collision_pct: 100.0 * inside.iter().filter(|&&v| v).count() as f64 / deformed.len().max(1) as f64,
            penetration_mm_max: 1e3 * depths().fold(0.0, f64::max),
        };
        // Beyond reach (outside), a plane far below: no collision term, as against the body.
        let contacts: Vec<BodyContact> = closest
            .iter()
            .zip(deformed)
            .map(|(c, p)| match c {
                Some(c) => BodyContact::from(c),
                None => BodyContact::far_below(p),
            })
            .collect();
        let w = LossWeights::default();
        let input =
            EnergyInput { x: deformed, pins: ctx.pins, pin_targets: ctx.pin_targets, contacts: &contacts, weights: &w };
        let terms = self.physics.terms(&input);
        Ok(DrapeMetrics {
            edge_error_mm: e.edge_error_mm,
            stretch_p99: e.stretch_p99,
            smoothness: terms.smoothing,
            collision_pct: c.collision_pct,
            penetration_mm_max: c.penetration_mm_max,
            self_crossed_pct: 100.0 * self.self_crossed(deformed).len() as f64 / self.faces.len().max(1) as f64,
            bending: self.physics.mean_dihedral_change(deformed),
            energy_total: terms.weighted_sum(&w.gamma),
            energy: terms,
        })
    }
}
