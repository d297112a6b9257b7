use gensim_mesh::{BodyQuery, Topology, TriMesh, Vec3, vertex_areas, vertex_normals};
use gensim_scene::Fabric;

use crate::point_sampling::{farthest_point_sampling, interpolation_weights, k_nearest};
use crate::{CoarseGraph, PenConfig, PenError};

/// The fabrics of `configs/fabrics.toml`, in the order of the one-hot node feature. Any other
/// fabric gets a zero one-hot and is described by its continuous parameters alone.
pub const FABRIC_NAMES: [&str; 4] = ["silk", "cotton", "denim", "leather"];
/// Node feature width (see [`SampleFeatures::node`]).
pub const NODE_FEATURES: usize = 28;
/// Edge feature width (see [`SampleFeatures::edge`]).
pub const EDGE_FEATURES: usize = 9;
/// Per-point input of a PointNet++ group: offset to its centre (3) and normal (3).
pub const GROUP_FEATURES: usize = 6;

/// Positions relative to the garment centroid are multiplied by this (1/0.5 m).
const POSITION_SCALE: f64 = 2.0;
/// Local offsets (body contacts, group members, edges) are in units of 5 cm.
pub(crate) const LOCAL_SCALE: f64 = 20.0;
/// Column of [`SampleFeatures::node`] that holds the pin flag.
pub const NODE_PIN_COLUMN: usize = 10;
/// Column of [`SampleFeatures::edge`] that holds the rest length (×[`LOCAL_SCALE`]).
pub const EDGE_REST_LENGTH_COLUMN: usize = 7;
const CLAMP: f64 = 4.0;

/// One garment to correct: its template, its ARAP (or LBS) positions, and the target body.
#[derive(Clone, Copy)]
pub struct PenSample<'a> {
    /// Garment template (rest shape; topology and rest lengths).
    pub rest: &'a TriMesh,
    /// Aligned positions the network corrects, one per template vertex.
    pub aligned: &'a [Vec3],
    pub pins: &'a [u32],
    pub fabric: &'a Fabric,
    /// Name in `fabrics.toml`, for the one-hot feature (None: continuous parameters only).
    pub fabric_name: Option<&'a str>,
    /// Target body and its closest-point structure.
    pub body: &'a TriMesh,
    pub body_query: &'a BodyQuery,
}

/// Everything the network reads about one sample, computed outside autodiff (f32, row-major).
/// Batches concatenate these; training computes them once per sample.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleFeatures {
    pub n_vertices: usize,
    /// [N, NODE_FEATURES]: aligned position and template position relative to their centroids
    /// (×2), aligned vertex normal, area ratio a_i/mean(a), pin flag, fabric one-hot (4), fabric
    /// parameters (ln ρ/0.3, 100μ, 100σ, ln(k/1e-5)/3), offset to the closest body point and
    /// signed distance (×20, clamped ±4), body normal there, mean strain of incident edges (×10),
    /// umbrella-Laplacian norm (×100).
    pub node: Vec<f32>,
    /// [E] edge end points (unique undirected edges, a < b).
    pub edge_a: Vec<u32>,
    pub edge_b: Vec<u32>,
    /// [E, EDGE_FEATURES]: |Δx| per axis and length now, the same at rest (×20), strain (×10).
    /// Absolute values make edge features independent of the edge's orientation, so the network
    /// is equivariant to any renumbering of the garment vertices.
    pub edge: Vec<f32>,
    /// [N] 1 / number of incident edges (≥ 1).
    pub inv_degree: Vec<f32>,
    /// [N, 3] aligned positions, and the body frame at each vertex's closest body point:
    /// outward normal n, downhill tangent t1 (gravity projected on the tangent plane; x axis where
    /// the normal is vertical), t2 = n × t1.
    pub aligned: Vec<f32>,
    pub normal: Vec<f32>,
    pub tangent1: Vec<f32>,
    pub tangent2: Vec<f32>,
    /// Closest body points and their normals in f64, for the collision and contact terms; the
    /// signed distances and faces there (for the drape pipeline's guard, which would otherwise
    /// query them again).
    pub contact_points: Vec<Vec3>,
    pub contact_normals: Vec<Vec3>,
    pub contact_signed_distance: Vec<f64>,
    pub contact_faces: Vec<u32>,
    pub garment_points: PointGroups,
    pub body_points: PointGroups,
    /// The coarse graph over the garment's centres (when the network has coarse steps).
    pub coarse: Option<CoarseGraph>,
}

/// Inputs of one PointNet++ encoder: S centres with K grouped points each, and for every garment
/// vertex the centres it interpolates from.
#[derive(Debug, Clone, PartialEq)]
pub struct PointGroups {
    pub n_centres: usize,
    pub group_size: usize,
    /// [S·K, GROUP_FEATURES].
    pub groups: Vec<f32>,
    /// [S, 3] centre positions relative to the garment centroid (×2).
    pub centres: Vec<f32>,
    /// [N·k] centre index per vertex (local to this sample) and [N·k] weights.
    pub interp_index: Vec<u32>,
    pub interp_weight: Vec<f32>,
    pub interp_k: usize,
}

impl SampleFeatures {
    pub fn new(s: &PenSample<'_>, config: &PenConfig) -> Result<Self, PenError> {
        let n = s.rest.n_vertices();
        if s.aligned.len() != n {
            return Err(PenError::Shape { what: "aligned positions", expected: n, got: s.aligned.len() });
        }
        if let Some(&index) = s.pins.iter().find(|&&p| p as usize >= n) {
            return Err(PenError::PinOutOfRange { index, n });
        }
        let mesh = s.rest.with_positions(s.aligned.to_vec())?;
        let normals = vertex_normals(&mesh);
        let centroid = s.aligned.iter().sum::<Vec3>() / n.max(1) as f64;
        // The PointNet++ inputs (the aligned garment, and the body near it) do not need the
        // closest body points: compute them on the other core meanwhile.
        let ((contacts, topo), (garment_points, body_near)) = rayon::join(
            || (s.body_query.closest_many(s.aligned), Topology::new(s.rest)),
            || {
                let garment =
                    PointGroups::new(s.aligned, &normals, s.aligned, &centroid, config.garment_centres, config);
                let (pts, nrm) = culled_body(s.body, s.aligned, config.body_margin_m);
                let body = (!pts.is_empty())
                    .then(|| PointGroups::new(&pts, &nrm, s.aligned, &centroid, config.body_centres, config));
                (garment, body)
            },
        );
        let contacts = contacts?;
        let rest_centroid = s.rest.positions.iter().sum::<Vec3>() / n.max(1) as f64;
        let areas = vertex_areas(s.rest);
        let mean_area = (areas.iter().sum::<f64>() / n.max(1) as f64).max(1e-16);
        let mut pinned = vec![false; n];
        for &p in s.pins {
            pinned[p as usize] = true;
        }
        let onehot: Vec<f64> = FABRIC_NAMES.iter().map(|f| f64::from(s.fabric_name == Some(*f))).collect();
        let fab = [
            (s.fabric.density_kg_m2.max(1e-6) / 0.3).ln(),
            100.0 * s.fabric.stretch_mean,
            100.0 * s.fabric.stretch_std,
            (s.fabric.bending_stiffness_nm.max(1e-12) / 1e-5).ln() / 3.0,
        ];

        // Edges, their features, per-vertex strain and umbrella Laplacian.
        let ne = topo.edges.len();
        let (mut edge_a, mut edge_b, mut edge) = (Vec::with_capacity(ne), Vec::with_capacity(ne), Vec::new());
        let mut degree = vec![0usize; n];
        let mut strain_sum = vec![0.0; n];
        let mut umbrella = vec![Vec3::zeros(); n];
        for &[a, b] in &topo.edges {
            let (ai, bi) = (a as usize, b as usize);
            let now = s.aligned[bi] - s.aligned[ai];
            let rest = s.rest.positions[bi] - s.rest.positions[ai];
            let (l, l0) = (now.norm(), rest.norm().max(1e-9));
            let strain = (l / l0 - 1.0).clamp(-1.0, 10.0);
            edge_a.push(a);
            edge_b.push(b);
            for v in [now.x.abs(), now.y.abs(), now.z.abs(), l, rest.x.abs(), rest.y.abs(), rest.z.abs(), l0] {
                edge.push(clamp(v * LOCAL_SCALE));
            }
            edge.push(clamp(10.0 * strain));
            for (v, d) in [(ai, now), (bi, -now)] {
                degree[v] += 1;
                strain_sum[v] += strain;
                umbrella[v] += d;
            }
        }
        let inv_degree: Vec<f32> = degree.iter().map(|&d| 1.0 / d.max(1) as f32).collect();

        let mut node = Vec::with_capacity(n * NODE_FEATURES);
        let (mut normal, mut tangent1, mut tangent2, mut aligned) = (vec![], vec![], vec![], vec![]);
        for i in 0..n {
            let x = s.aligned[i];
            let c = &contacts[i];
            let inv_d = 1.0 / degree[i].max(1) as f64;
            let mut f = Vec::with_capacity(NODE_FEATURES);
            f.extend(((x - centroid) * POSITION_SCALE).iter().map(|&v| clamp(v)));
            f.extend(((s.rest.positions[i] - rest_centroid) * POSITION_SCALE).iter().map(|&v| clamp(v)));
            f.extend(normals[i].iter().map(|&v| v as f32));
            f.push((areas[i] / mean_area).min(5.0) as f32);
            f.push(f32::from(pinned[i]));
            f.extend(onehot.iter().map(|&v| v as f32));
            f.extend(fab.iter().map(|&v| v as f32));
            f.extend(((c.point - x) * LOCAL_SCALE).iter().map(|&v| clamp(v)));
            f.push(clamp(c.signed_distance * LOCAL_SCALE));
            f.extend(c.normal.iter().map(|&v| v as f32));
            f.push(clamp(10.0 * strain_sum[i] * inv_d));
            f.push(clamp(100.0 * (umbrella[i] * inv_d).norm()));
            debug_assert_eq!(f.len(), NODE_FEATURES);
            node.extend(f);
            let (t1, t2) = body_tangents(&c.normal);
            for (dst, v) in [(&mut normal, c.normal), (&mut tangent1, t1), (&mut tangent2, t2), (&mut aligned, x)] {
                dst.extend(v.iter().map(|&v| v as f32));
            }
        }

        // No body vertex near the garment: its closest body points stand in.
        let body_points = match body_near {
            Some(b) => b,
            None => {
                let pts: Vec<Vec3> = contacts.iter().map(|c| c.point).collect();
                let nrm: Vec<Vec3> = contacts.iter().map(|c| c.normal).collect();
                if pts.is_empty() {
                    return Err(PenError::NoBody);
                }
                PointGroups::new(&pts, &nrm, s.aligned, &centroid, config.body_centres, config)
            }
        };
        let coarse = (config.coarse_steps > 0).then(|| CoarseGraph::new(&garment_points, config.coarse_k.max(1)));
        Ok(Self {
            coarse,
            n_vertices: n,
            node,
            edge_a,
            edge_b,
            edge,
            inv_degree,
            aligned,
            normal,
            tangent1,
            tangent2,
            contact_points: contacts.iter().map(|c| c.point).collect(),
            contact_normals: contacts.iter().map(|c| c.normal).collect(),
            contact_signed_distance: contacts.iter().map(|c| c.signed_distance).collect(),
            contact_faces: contacts.iter().map(|c| c.face).collect(),
            garment_points,
            body_points,
        })
    }
}

impl PointGroups {
    /// Groups of `points` around `count` farthest-point centres, interpolated onto `queries`.
    fn new(points: &[Vec3], normals: &[Vec3], queries: &[Vec3], origin: &Vec3, count: usize, c: &PenConfig) -> Self {
        let centre_idx = farthest_point_sampling(points, count.max(1));
        let centre_pts: Vec<Vec3> = centre_idx.iter().map(|&i| points[i as usize]).collect();
        let k = c.group_size.max(1);
        let (members, _) = k_nearest(points, &centre_pts, k);
        let mut groups = Vec::with_capacity(members.len() * GROUP_FEATURES);
        for (g, &m) in members.iter().enumerate() {
            let centre = centre_pts[g / k];
            let (p, nrm) = (points[m as usize], normals[m as usize]);
            groups.extend(((p - centre) * LOCAL_SCALE).iter().map(|&v| clamp(v)));
            groups.extend(nrm.iter().map(|&v| v as f32));
        }
        let centres = centre_pts
            .iter()
            .flat_map(|p| ((p - origin) * POSITION_SCALE).iter().map(|&v| clamp(v)).collect::<Vec<_>>())
            .collect();
        let ik = c.interpolation_k.clamp(1, centre_pts.len());
        let (interp_index, w) = interpolation_weights(&centre_pts, queries, ik);
        Self {
            n_centres: centre_pts.len(),
            group_size: k,
            groups,
            centres,
            interp_index,
            interp_weight: w.iter().map(|&v| v as f32).collect(),
            interp_k: ik,
        }
    }
}

/// Body vertices (with normals) inside the garment's bounding box grown by `margin` (maybe
/// none).
fn culled_body(body: &TriMesh, garment: &[Vec3], margin: f64) -> (Vec<Vec3>, Vec<Vec3>) {
    let (lo, hi) = gensim_mesh::bounding_box(garment);
    let m = Vec3::repeat(margin.max(0.0));
    let (lo, hi) = (lo - m, hi + m);
    let normals = vertex_normals(body);
    let mut pts = Vec::new();
    let mut nrm = Vec::new();
    for (p, n) in body.positions.iter().zip(&normals) {
        if (0..3).all(|k| p[k] >= lo[k] && p[k] <= hi[k]) {
            pts.push(*p);
            nrm.push(*n);
        }
    }
    (pts, nrm)
}

/// Tangent frame of the body at a point with outward normal `n`: t1 points downhill (gravity
/// projected onto the tangent plane), t2 = n × t1. Where the normal is (nearly) vertical the x
/// axis is projected instead, blended smoothly so the frame has no jump.
pub fn body_tangents(n: &Vec3) -> (Vec3, Vec3) {
    let down = Vec3::new(0.0, -1.0, 0.0);
    let g = down - n * n.dot(&down);
    let x = Vec3::x() - n * n.x;
    // Blend weight: 1 where the downhill direction is well defined (|g| ≥ 0.2).
    let s = (g.norm() / 0.2).min(1.0);
    let mut t = g * s + x * (1.0 - s);
    if t.norm_squared() < 1e-12 {
        t = Vec3::z() - n * n.z;
    }
    let t1 = t.normalize();
    (t1, n.cross(&t1))
}

fn clamp(v: f64) -> f32 {
    if v.is_finite() { v.clamp(-CLAMP, CLAMP) as f32 } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn body_frame_is_orthonormal_everywhere() {
        for n in [
            Vec3::y(),
            -Vec3::y(),
            Vec3::x(),
            Vec3::new(0.1, 0.99, 0.0).normalize(),
            Vec3::new(1.0, -1.0, 2.0).normalize(),
        ] {
            let (t1, t2) = body_tangents(&n);
            assert!(t1.dot(&n).abs() < 1e-12 && t2.dot(&n).abs() < 1e-12 && t1.dot(&t2).abs() < 1e-12);
            assert!((t1.norm() - 1.0).abs() < 1e-12 && (t2.norm() - 1.0).abs() < 1e-12);
        }
        // On a vertical wall t1 is straight down.
        let (t1, _) = body_tangents(&Vec3::z());
        assert!((t1 - Vec3::new(0.0, -1.0, 0.0)).norm() < 1e-12);
    }
}
