use burn::tensor::{Device, Tensor};
use gensim_losses::{GarmentGraph, GarmentSpec, LossInputs, LossTerms, LossWeights, Terms, physics_losses};
use gensim_pen::{PenBatch, PenModel};
use gensim_tensor::{positions, to_vec};
use serde::Serialize;

use crate::{TrainError, TrainSample};

/// The six term values and their weighted total `Σ γ_k L_k` (one batch, or a mean).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct TermValues {
    #[serde(flatten)]
    pub terms: Terms<f64>,
    /// Mean distance to the energy's minimiser, cm (when `[target]` is on).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target: Option<f64>,
    /// `Σ γ_k L_k + λ · target`.
    pub total: f64,
}

/// The network's batch and the losses' constant data for a set of samples.
pub struct LossBatch {
    pub pen: PenBatch,
    pub graph: GarmentGraph,
    pub inputs: LossInputs,
    /// [N, 3] the aligned (ARAP) positions.
    pub aligned: Tensor<2>,
    /// [N, 3] the energy's minimisers, when every sample has one.
    pub target: Option<Tensor<2>>,
}

/// A batch's loss: the six terms, the target term (cm, when the batch has targets) and the
/// total `Σ γ_k L_k + λ · target`, each [1].
pub struct BatchLoss {
    pub terms: LossTerms,
    pub target: Option<Tensor<1>>,
    pub total: Tensor<1>,
}

impl LossBatch {
    pub fn new(samples: &[&TrainSample], device: &Device) -> Result<Self, TrainError> {
        let feats: Vec<_> = samples.iter().map(|s| &s.features).collect();
        let pen = PenBatch::new(&feats, device)?;
        let specs: Vec<GarmentSpec<'_>> =
            samples.iter().map(|s| GarmentSpec { rest: &s.rest, fabric: s.fabric, pins: s.pins.clone() }).collect();
        let graph = GarmentGraph::new(&specs, device)?;
        let cat = |f: &dyn Fn(&TrainSample) -> &[gensim_mesh::Vec3]| -> Vec<gensim_mesh::Vec3> {
            samples.iter().flat_map(|s| f(s).iter().copied()).collect()
        };
        let inputs = LossInputs::new(
            &graph,
            &cat(&|s| &s.pin_targets),
            &cat(&|s| &s.features.contact_points),
            &cat(&|s| &s.features.contact_normals),
            device,
        )?;
        let aligned = positions(&cat(&|s| &s.aligned), device);
        let target = samples
            .iter()
            .map(|s| s.target.as_deref())
            .collect::<Option<Vec<_>>>()
            .map(|t| positions(&t.concat(), device));
        Ok(Self { pen, graph, inputs, aligned, target })
    }

    /// Loss of the network's output (`Some(model)`) or of the aligned input (`None`); the
    /// target term has weight `target_weight` (λ).
    pub fn losses(&self, model: Option<&PenModel>, weights: &LossWeights, target_weight: f64) -> BatchLoss {
        let x = match model {
            Some(m) => m.forward(&self.pen).positions,
            None => self.aligned.clone(),
        };
        let target = self.target.as_ref().map(|t| {
            let n = self.graph.n_vertices;
            // √(|d|² + ε²) with ε = 10 µm: the distance, smooth where it vanishes.
            let d = ((x.clone() - t.clone()).powi_scalar(2).sum_dim(1).reshape([n]) + 1e-10).sqrt(); // [N]
            (d * self.graph.vertex_weight.clone()).sum() * 100.0 // [1], cm
        });
        let terms = physics_losses(&self.graph, x, &self.inputs, weights);
        let mut total = terms.weighted_sum(&weights.gamma);
        if let Some(t) = &target
            && target_weight > 0.0
        {
            total = total + t.clone() * target_weight;
        }
        BatchLoss { terms, target, total }
    }
}

/// Reads the term values back (one device sync per term).
pub fn term_values(loss: &BatchLoss) -> TermValues {
    TermValues {
        terms: loss.terms.as_ref().map(first),
        target: loss.target.as_ref().map(first),
        total: first(&loss.total),
    }
}

fn first(t: &Tensor<1>) -> f64 {
    to_vec(t.clone()).first().copied().unwrap_or(f64::NAN)
}

/// Running means of term values.
#[derive(Debug, Clone, Default)]
pub struct RunningMeans {
    sums: TermValues,
    count: usize,
}

impl RunningMeans {
    pub fn add(&mut self, v: &TermValues) {
        self.sums.terms = self.sums.terms.zip(v.terms).map(|(s, x)| s + x);
        self.sums.target = match (self.sums.target, v.target) {
            (Some(s), Some(x)) => Some(s + x),
            (None, x) if self.count == 0 => x,
            _ => None,
        };
        self.sums.total += v.total;
        self.count += 1;
    }

    /// The means so far (zeros before the first value).
    pub fn means(&self) -> TermValues {
        let n = self.count.max(1) as f64;
        TermValues {
            terms: self.sums.terms.map(|s| s / n),
            target: self.sums.target.map(|s| s / n),
            total: self.sums.total / n,
        }
    }
}

/// Mean term values of the network (or the aligned input) over `samples`, in batches of
/// `batch_size`, without autodiff.
pub fn evaluate(
    model: Option<&PenModel>,
    samples: &[TrainSample],
    batch_size: usize,
    weights: &LossWeights,
    target_weight: f64,
    device: &Device,
) -> Result<TermValues, TrainError> {
    let mut means = RunningMeans::default();
    for chunk in samples.chunks(batch_size.max(1)) {
        let refs: Vec<&TrainSample> = chunk.iter().collect();
        let batch = LossBatch::new(&refs, device)?;
        means.add(&term_values(&batch.losses(model, weights, target_weight)));
    }
    Ok(means.means())
}
