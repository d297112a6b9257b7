use burn::tensor::{Device, Int, Tensor, TensorData};

use crate::{
    COARSE_EDGE_FEATURES, EDGE_FEATURES, GROUP_FEATURES, NODE_FEATURES, PenError, PointGroups, SampleFeatures,
};

/// A batch of samples as one disjoint graph on a device. Vertex `v` of sample `s` is row
/// `offsets[s] + v`. Shapes: N vertices, E edges, S centres, K group size, k interpolation.
#[derive(Debug, Clone)]
pub struct PenBatch {
    pub n_vertices: usize,
    pub offsets: Vec<usize>,
    /// [N, NODE_FEATURES], [E, EDGE_FEATURES], [E] end points, [N, 1] 1/degree.
    pub node: Tensor<2>,
    pub edge: Tensor<2>,
    pub edge_a: Tensor<1, Int>,
    pub edge_b: Tensor<1, Int>,
    pub inv_degree: Tensor<2>,
    /// [N, 3] aligned positions, body normal and tangents at the closest body point.
    pub aligned: Tensor<2>,
    pub normal: Tensor<2>,
    pub tangent1: Tensor<2>,
    pub tangent2: Tensor<2>,
    pub garment_points: GroupTensors,
    pub body_points: GroupTensors,
    /// The coarse graph over the garment centres (rows of `garment_points.centres`), when every
    /// sample has one.
    pub coarse: Option<CoarseTensors>,
}

/// The coarse graph of a batch. Shapes: S centres, Ec coarse edges, N vertices, k
/// interpolation neighbours (the garment encoder's).
#[derive(Debug, Clone)]
pub struct CoarseTensors {
    /// [Ec] end points (batch-global centre rows), [Ec, COARSE_EDGE_FEATURES], [S, 1] 1/degree.
    pub edge_a: Tensor<1, Int>,
    pub edge_b: Tensor<1, Int>,
    pub edge: Tensor<2>,
    pub inv_degree: Tensor<2>,
    /// [N·k] the vertex of each interpolation row and [N·k, 1] its weight in its centre's mean.
    pub pool_vertex: Tensor<1, Int>,
    pub pool_weight: Tensor<2>,
}

/// One encoder's inputs for the whole batch.
#[derive(Debug, Clone)]
pub struct GroupTensors {
    /// Total centres S and group size K.
    pub n_centres: usize,
    pub group_size: usize,
    pub interp_k: usize,
    /// [S·K, GROUP_FEATURES], [S, 3].
    pub groups: Tensor<2>,
    pub centres: Tensor<2>,
    /// [N·k] batch-global centre rows, [N, k, 1] weights.
    pub interp_index: Tensor<1, Int>,
    pub interp_weight: Tensor<3>,
}

impl PenBatch {
    pub fn new(samples: &[&SampleFeatures], device: &Device) -> Result<Self, PenError> {
        if samples.is_empty() {
            return Err(PenError::EmptyBatch);
        }
        let mut offsets = Vec::with_capacity(samples.len());
        let mut n = 0;
        let (mut node, mut edge, mut ea, mut eb, mut inv) = (vec![], vec![], vec![], vec![], vec![]);
        let (mut aligned, mut normal, mut t1, mut t2) = (vec![], vec![], vec![], vec![]);
        for s in samples {
            offsets.push(n);
            let off = n as u32;
            node.extend_from_slice(&s.node);
            edge.extend_from_slice(&s.edge);
            ea.extend(s.edge_a.iter().map(|&a| a + off));
            eb.extend(s.edge_b.iter().map(|&b| b + off));
            inv.extend_from_slice(&s.inv_degree);
            aligned.extend_from_slice(&s.aligned);
            normal.extend_from_slice(&s.normal);
            t1.extend_from_slice(&s.tangent1);
            t2.extend_from_slice(&s.tangent2);
            n += s.n_vertices;
        }
        let ne = ea.len();
        Ok(Self {
            n_vertices: n,
            node: float2(node, [n, NODE_FEATURES], device),
            edge: float2(edge, [ne, EDGE_FEATURES], device),
            edge_a: gensim_tensor::ints(&ea, device),
            edge_b: gensim_tensor::ints(&eb, device),
            inv_degree: float2(inv, [n, 1], device),
            aligned: float2(aligned, [n, 3], device),
            normal: float2(normal, [n, 3], device),
            tangent1: float2(t1, [n, 3], device),
            tangent2: float2(t2, [n, 3], device),
            garment_points: GroupTensors::new(samples.iter().map(|s| &s.garment_points), n, device)?,
            body_points: GroupTensors::new(samples.iter().map(|s| &s.body_points), n, device)?,
            coarse: CoarseTensors::new(samples, device),
            offsets,
        })
    }
}

impl CoarseTensors {
    fn new(samples: &[&SampleFeatures], device: &Device) -> Option<Self> {
        let (mut ea, mut eb, mut edge, mut inv, mut pv, mut pw) = (vec![], vec![], vec![], vec![], vec![], vec![]);
        let (mut s_total, mut n_total) = (0u32, 0u32);
        for s in samples {
            let c = s.coarse.as_ref()?;
            ea.extend(c.edge_a.iter().map(|&a| a + s_total));
            eb.extend(c.edge_b.iter().map(|&b| b + s_total));
            edge.extend_from_slice(&c.edge);
            inv.extend_from_slice(&c.inv_degree);
            let k = s.garment_points.interp_k as u32;
            pv.extend((0..c.pool_weight.len() as u32).map(|r| n_total + r / k));
            pw.extend_from_slice(&c.pool_weight);
            s_total += c.n_nodes as u32;
            n_total += s.n_vertices as u32;
        }
        let (ne, rows, s) = (ea.len(), pw.len(), s_total as usize);
        Some(Self {
            edge_a: gensim_tensor::ints(&ea, device),
            edge_b: gensim_tensor::ints(&eb, device),
            edge: float2(edge, [ne, COARSE_EDGE_FEATURES], device),
            inv_degree: float2(inv, [s, 1], device),
            pool_vertex: gensim_tensor::ints(&pv, device),
            pool_weight: float2(pw, [rows, 1], device),
        })
    }
}

impl GroupTensors {
    /// Feature propagation: each vertex's inverse-distance mean of its k centres' rows.
    /// Shapes: `centres` [S, C] → gathered [N, k, C] → [N, C].
    pub fn interpolate(&self, centres: Tensor<2>) -> Tensor<2> {
        let [n, c] = [self.interp_weight.dims()[0], centres.dims()[1]];
        let gathered = centres.select(0, self.interp_index.clone()).reshape([n, self.interp_k, c]); // [N, k, C]
        (gathered * self.interp_weight.clone()).sum_dim(1).reshape([n, c])
    }

    fn new<'a>(parts: impl Iterator<Item = &'a PointGroups>, n: usize, device: &Device) -> Result<Self, PenError> {
        let parts: Vec<&PointGroups> = parts.collect();
        let (k, ik) = (parts[0].group_size, parts[0].interp_k);
        let (mut groups, mut centres, mut idx, mut w) = (vec![], vec![], vec![], vec![]);
        let mut s_total = 0u32;
        for p in &parts {
            if p.group_size != k || p.interp_k != ik {
                return Err(PenError::Shape { what: "group size of a batched sample", expected: k, got: p.group_size });
            }
            groups.extend_from_slice(&p.groups);
            centres.extend_from_slice(&p.centres);
            idx.extend(p.interp_index.iter().map(|&i| i + s_total));
            w.extend_from_slice(&p.interp_weight);
            s_total += p.n_centres as u32;
        }
        let s = s_total as usize;
        if idx.len() != n * ik {
            return Err(PenError::Shape { what: "interpolation rows", expected: n * ik, got: idx.len() });
        }
        Ok(Self {
            n_centres: s,
            group_size: k,
            interp_k: ik,
            groups: float2(groups, [s * k, GROUP_FEATURES], device),
            centres: float2(centres, [s, 3], device),
            interp_index: gensim_tensor::ints(&idx, device),
            interp_weight: Tensor::from_data(TensorData::new(w, [n, ik, 1]), device),
        })
    }
}

fn float2(v: Vec<f32>, shape: [usize; 2], device: &Device) -> Tensor<2> {
    Tensor::from_data(TensorData::new(v, shape), device)
}
