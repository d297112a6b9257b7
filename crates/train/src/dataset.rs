use std::collections::HashMap;
use std::sync::Arc;

use gensim_arap::{align_releasing, bind_to_body, place_bindings};
use gensim_mesh::{BodyQuery, TriMesh, Vec3};
use gensim_pen::{PenConfig, PenSample, SampleFeatures};
use gensim_refine::{RefineConfig, refine_garment};
use gensim_scene::{Fabric, FabricLibrary};
use gensim_scene_draw::{BodySource, GarmentStore, SampleSpec, SpecGeometry, Split};
use rayon::prelude::*;

use crate::{ArapCache, CacheKey, TrainConfig, TrainError};

/// Part of every ARAP cache key: bump it when the alignment's code changes its results for the
/// same inputs and config (the key hashes only those), so stale entries are not reused.
/// "contact-1": body contact in motion-aware ARAP (2026-12-15); "release-2": release rounds
/// after the first settle the previous probe (2026-12-21).
const ARAP_CACHE_VERSION: &str = "release-2";
/// Part of every minimiser's cache key, beside its ARAP key, the energy's weights and K.
/// "minimiser-2": bending at the reference simulator's strength (2026-12-21).
const MINIMISER_CACHE_VERSION: &str = "minimiser-2";

/// One training or validation scene, with everything the network and the losses need.
#[derive(Debug, Clone)]
pub struct TrainSample {
    pub spec: SampleSpec,
    pub rest: Arc<TriMesh>,
    pub pins: Vec<u32>,
    pub fabric: Fabric,
    /// ARAP positions (the network's input).
    pub aligned: Vec<Vec3>,
    /// Pins carried by the body onto the target body.
    pub pin_targets: Vec<Vec3>,
    pub features: SampleFeatures,
    /// The energy's minimiser reached by refinement from `aligned` (when `[target]` is on).
    pub target: Option<Vec<Vec3>>,
}

/// Draws the specs of a split: the training garments for training, the held-out types for
/// validation, each from its own seed stream.
pub fn draw_specs(config: &TrainConfig, split: Split) -> Result<Vec<SampleSpec>, TrainError> {
    let d = &config.data;
    let (n, types) = match split {
        Split::Train => (d.train_samples, &d.train_garments),
        Split::Validation => (d.val_samples, &d.val_garments),
    };
    Ok(d.draw.draw(config.seed, split, n, types)?)
}

/// Builds the scenes of `specs`: garments (built once per type and resolution), target bodies,
/// ARAP results (through the disk cache) and network features. Runs in parallel.
pub fn build_samples(
    specs: &[SampleSpec],
    config: &TrainConfig,
    pen: &PenConfig,
    fabrics: &FabricLibrary,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<TrainSample>, TrainError> {
    let store = GarmentStore::new(specs)?;
    let mut template_queries = HashMap::new();
    for body in [BodySource::Mannequin, BodySource::Anny] {
        if specs.iter().any(|s| s.body == body) {
            template_queries.insert(body, BodyQuery::new(&store.template_mesh(body))?);
        }
    }
    let cache = ArapCache::new(&config.data.cache_dir);
    let arap_text = toml::to_string(&config.arap).unwrap_or_default();
    specs
        .par_iter()
        .map(|spec| {
            let SpecGeometry { template, target: body, garment: g } = store.geometry(spec)?;
            let fabric = fabrics.get(&spec.fabric)?;
            let key = CacheKey::new()
                .points(&g.mesh.positions)
                .indices(g.mesh.faces.iter().flatten().copied())
                .indices(g.pins.iter().copied())
                .points(&template.positions)
                .points(&body.positions)
                .text(&arap_text)
                .text(ARAP_CACHE_VERSION)
                .finish();
            let aligned = match cache.get(&key, g.mesh.n_vertices()) {
                Some(a) => a,
                None => {
                    let a = align_releasing(&g.mesh, &template, &g.pins, &body, &config.arap, None)?.1.positions;
                    let _ = cache.put(&key, &a);
                    a
                }
            };
            let bindings = bind_to_body(&g.mesh, &g.pins, &template, &template_queries[&spec.body])?;
            let pin_targets = place_bindings(&bindings, &body.positions, &body.faces);
            let query = BodyQuery::new(&body)?;
            let target = (config.target.weight > 0.0)
                .then(|| {
                    // Refinement queries loose cloth far from the body.
                    query.prepare_far_queries();
                    let key = CacheKey::new()
                        .text(&key)
                        .text(MINIMISER_CACHE_VERSION)
                        .text(&toml::to_string(&config.loss).unwrap_or_default())
                        .indices([config.target.refine_iters as u32])
                        .finish();
                    if let Some(t) = cache.get(&key, g.mesh.n_vertices()) {
                        return Ok::<_, TrainError>(t);
                    }
                    let cfg = RefineConfig {
                        iterations: config.target.refine_iters,
                        weights: config.loss,
                        ..RefineConfig::default()
                    };
                    let t = refine_garment(&g.mesh, &fabric, &g.pins, &aligned, &pin_targets, &query, &cfg)?;
                    let _ = cache.put(&key, &t);
                    Ok(t)
                })
                .transpose()?;
            let sample = PenSample {
                rest: &g.mesh,
                aligned: &aligned,
                pins: &g.pins,
                fabric: &fabric,
                fabric_name: Some(&spec.fabric),
                body: &body,
                body_query: &query,
            };
            let features = SampleFeatures::new(&sample, pen)?;
            progress();
            Ok(TrainSample {
                spec: spec.clone(),
                rest: Arc::new(g.mesh.clone()),
                pins: g.pins.clone(),
                fabric,
                aligned,
                pin_targets,
                features,
                target,
            })
        })
        .collect()
}
