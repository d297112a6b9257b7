use burn::tensor::{Device, Int, Tensor};
use gensim_mesh::{Topology, TriMesh, Vec3, cotan_weights, edge_areas, face_areas, interior_edges, vertex_areas};
use gensim_physics::{boundary_vertices, hinge_cos_sin, hinge_stiffness};
use gensim_scene::Fabric;

use gensim_tensor::{floats, ints, positions};

use crate::LossError;

/// One garment of a batch.
#[derive(Debug, Clone)]
pub struct GarmentSpec<'a> {
    /// The garment template (rest shape).
    pub rest: &'a TriMesh,
    pub fabric: Fabric,
    pub pins: Vec<u32>,
}

/// Constant data of a batch of garments, stacked as one disjoint graph: vertex `v` of garment `g`
/// is row `offset_g + v`. Per-element weights already hold the per-garment normalisation and
/// 1/G, so summing a term over the batch gives the mean over garments of the per-garment term.
/// Shapes: N vertices, E edges, H hinges, P pins, G garments.
#[derive(Debug, Clone)]
pub struct GarmentGraph {
    pub n_vertices: usize,
    pub n_garments: usize,
    /// First row of each garment.
    pub offsets: Vec<usize>,
    /// [N, 3] rest positions.
    pub rest: Tensor<2>,
    /// [N] m_i g / G: gravity weight per vertex (newtons).
    pub gravity_weight: Tensor<1>,
    /// [E] edge end points.
    pub edge_a: Tensor<1, Int>,
    pub edge_b: Tensor<1, Int>,
    /// [E] rest lengths (≥ 1e-9 m), fabric μ and σ, and 1/(E_g G σ²).
    pub rest_length: Tensor<1>,
    pub stretch_mean: Tensor<1>,
    pub stretch_std: Tensor<1>,
    pub restrain_weight: Tensor<1>,
    /// [4H] hinge vertices, stacked a | b | c | d: edge (a, b), opposite c (face a,b,c) and d
    /// (face b,a,d), so one gather fetches them all.
    pub hinge: Tensor<1, Int>,
    /// [H] cos and sin of the rest dihedral angles, and 2 k_h / G.
    pub hinge_rest_cos: Tensor<1>,
    pub hinge_rest_sin: Tensor<1>,
    pub bending_weight: Tensor<1>,
    /// Cotangent Laplacian as padded neighbour lists: [N·K] neighbour rows (padding points at the
    /// vertex itself with weight 0), [N, K] weights ½(cot α + cot β) (rest), [N, 1] their sums.
    pub lap_neighbours: Tensor<1, Int>,
    pub lap_weight: Tensor<2>,
    pub lap_weight_sum: Tensor<2>,
    /// K, the largest vertex degree of the batch.
    pub lap_width: usize,
    /// [N] interior_i / (4 A_i Σ_interior A G): |L x|_i² times this sums to the smoothing term.
    pub smoothing_weight: Tensor<1>,
    /// [P] pinned rows and 1/(P_g G ℓ²).
    pub pins: Tensor<1, Int>,
    pub pin_weight: Tensor<1>,
    pub n_pins: usize,
    /// [N] 1/(N_g G) (collision mean).
    pub vertex_weight: Tensor<1>,
}

/// What changes from sample to sample: where the pins should be and the closest body points.
#[derive(Debug, Clone)]
pub struct LossInputs {
    /// [P, 3] pin targets on the target body.
    pub pin_targets: Tensor<2>,
    /// [N, 3] closest body point of each vertex, and the body's outward normal there.
    pub contact_points: Tensor<2>,
    pub contact_normals: Tensor<2>,
}

impl LossInputs {
    /// From f64 data, checking the row counts against the graph.
    pub fn new(
        graph: &GarmentGraph,
        pin_targets: &[Vec3],
        points: &[Vec3],
        normals: &[Vec3],
        device: &Device,
    ) -> Result<Self, LossError> {
        for (what, expected, got) in [
            ("pin targets", graph.n_pins, pin_targets.len()),
            ("contact points", graph.n_vertices, points.len()),
            ("contact normals", graph.n_vertices, normals.len()),
        ] {
            if expected != got {
                return Err(LossError::Shape { what, expected, got });
            }
        }
        Ok(Self {
            pin_targets: positions(pin_targets, device),
            contact_points: positions(points, device),
            contact_normals: positions(normals, device),
        })
    }
}

impl GarmentGraph {
    pub fn new(garments: &[GarmentSpec<'_>], device: &Device) -> Result<Self, LossError> {
        if garments.is_empty() {
            return Err(LossError::EmptyBatch);
        }
        let g_inv = 1.0 / garments.len() as f64;
        let mut rest = Vec::new();
        let mut offsets = Vec::new();
        let (mut gw, mut ea, mut eb, mut l0, mut mu, mut sigma, mut rw) =
            (vec![], vec![], vec![], vec![], vec![], vec![], vec![]);
        let mut hinge: [Vec<u32>; 4] = Default::default();
        let mut lap_rows: Vec<Vec<(u32, f64)>> = Vec::new();
        let (mut hc, mut hs, mut bw) = (vec![], vec![], vec![]);
        let (mut sw, mut pins, mut pw, mut vw) = (vec![], vec![], vec![], vec![]);
        for (gi, g) in garments.iter().enumerate() {
            g.rest.validate()?;
            let off = rest.len() as u32;
            offsets.push(rest.len());
            let m = g.rest;
            let topo = Topology::new(m);
            let areas = face_areas(m);
            let vertex_area = vertex_areas(m);
            rest.extend_from_slice(&m.positions);
            gw.extend(vertex_area.iter().map(|a| g.fabric.density_kg_m2 * a * crate::gravity::GRAVITY * g_inv));
            let s = g.fabric.stretch_std;
            let edge_area = edge_areas(&topo, &areas);
            for (&[a, b], area) in topo.edges.iter().zip(&edge_area) {
                ea.push(a + off);
                eb.push(b + off);
                l0.push((m.positions[a as usize] - m.positions[b as usize]).norm().max(1e-9));
                mu.push(g.fabric.stretch_mean);
                sigma.push(s);
                rw.push(g_inv * 0.5 * g.fabric.stretch_stiffness_n_m * area);
            }
            // Laplacian weights per unique edge, from the face corners.
            let cot = cotan_weights(m);
            let mut edge_w = vec![0.0; topo.edges.len()];
            for (f, c) in cot.cot.iter().enumerate() {
                for k in 0..3 {
                    edge_w[topo.face_edges[f][k] as usize] += 0.5 * c[k];
                }
            }
            let mut rows: Vec<Vec<(u32, f64)>> = vec![Vec::new(); m.n_vertices()];
            for (&[a, b], &w) in topo.edges.iter().zip(&edge_w) {
                rows[a as usize].push((b + off, w));
                rows[b as usize].push((a + off, w));
            }
            lap_rows.extend(rows);
            for h in interior_edges(m, &topo) {
                let [a, b] = h.edge;
                let [c, d] = h.opposite;
                for (list, v) in hinge.iter_mut().zip([a, b, c, d]) {
                    list.push(v + off);
                }
                let p = |i: u32| m.positions[i as usize];
                let (cos0, sin0) = hinge_cos_sin(p(a), p(b), p(c), p(d));
                hc.push(cos0);
                hs.push(sin0);
                let area = areas[h.faces[0] as usize] + areas[h.faces[1] as usize];
                let k = hinge_stiffness(g.fabric.bending_stiffness_nm, (p(b) - p(a)).norm_squared(), area);
                bw.push(2.0 * k * g_inv);
            }
            let boundary = boundary_vertices(m, &topo);
            let den: f64 =
                (0..m.n_vertices()).filter(|&i| !boundary[i] && vertex_area[i] > 0.0).map(|i| vertex_area[i]).sum();
            sw.extend((0..m.n_vertices()).map(|i| {
                if boundary[i] || vertex_area[i] <= 0.0 || den <= 0.0 {
                    0.0
                } else {
                    g_inv / (4.0 * vertex_area[i].max(1e-18) * den)
                }
            }));
            for &p in &g.pins {
                if p as usize >= m.n_vertices() {
                    return Err(LossError::BadPin { garment: gi, index: p, n_vertices: m.n_vertices() });
                }
                pins.push(p + off);
                pw.push(g_inv / (g.pins.len() as f64 * crate::pin::PIN_SCALE_M * crate::pin::PIN_SCALE_M));
            }
            vw.extend(std::iter::repeat_n(g_inv / m.n_vertices() as f64, m.n_vertices()));
        }
        let n_pins = pins.len();
        let lap_width = lap_rows.iter().map(Vec::len).max().unwrap_or(1).max(1);
        let mut nbr = Vec::with_capacity(lap_rows.len() * lap_width);
        let mut lap_w = Vec::with_capacity(lap_rows.len() * lap_width);
        let mut lap_sum = Vec::with_capacity(lap_rows.len());
        for (i, row) in lap_rows.iter().enumerate() {
            for k in 0..lap_width {
                let (j, w) = row.get(k).copied().unwrap_or((i as u32, 0.0));
                nbr.push(j);
                lap_w.push(w);
            }
            lap_sum.push(row.iter().map(|r| r.1).sum::<f64>());
        }
        let hinge_all: Vec<u32> = hinge.concat();
        let n_rows = lap_rows.len();
        Ok(Self {
            n_vertices: rest.len(),
            n_garments: garments.len(),
            offsets,
            rest: positions(&rest, device),
            gravity_weight: floats(&gw, device),
            edge_a: ints(&ea, device),
            edge_b: ints(&eb, device),
            rest_length: floats(&l0, device),
            stretch_mean: floats(&mu, device),
            stretch_std: floats(&sigma, device),
            restrain_weight: floats(&rw, device),
            hinge: ints(&hinge_all, device),
            hinge_rest_cos: floats(&hc, device),
            hinge_rest_sin: floats(&hs, device),
            bending_weight: floats(&bw, device),
            lap_neighbours: ints(&nbr, device),
            lap_weight: floats(&lap_w, device).reshape([n_rows, lap_width]),
            lap_weight_sum: floats(&lap_sum, device).reshape([n_rows, 1]),
            lap_width,
            smoothing_weight: floats(&sw, device),
            pins: ints(&pins, device),
            pin_weight: floats(&pw, device),
            n_pins,
            vertex_weight: floats(&vw, device),
        })
    }
}
