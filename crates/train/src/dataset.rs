use std::collections::HashMap;
use std::sync::Arc;

use gensim_arap::{bind_to_body, place_bindings, prepare_arap, run_arap};
use gensim_mesh::{BodyQuery, TriMesh, Vec3};
use gensim_pen::{PenConfig, PenSample, SampleFeatures};
use gensim_scene::{
    BodyShape, Fabric, FabricLibrary, GarmentTemplate, GarmentType, Mannequin, POSE_NAMES, Pose, Scene, build_garment,
    mannequin_scene,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::{ArapCache, CacheKey, TrainConfig, TrainError};

/// Which part of the data.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Split {
    Train,
    Validation,
}

/// How one scene was drawn (for logs and reproduction).
#[derive(Debug, Clone, PartialEq)]
pub struct SampleSpec {
    pub garment: GarmentType,
    pub vertices: usize,
    pub fabric: String,
    /// A library pose name, or `random:SEED@STRENGTH`.
    pub pose: String,
    /// `default` or `random:SEED`.
    pub shape: String,
}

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
}

/// Draws the specs of a split. Train and validation use disjoint seed streams, so validation
/// bodies and random poses are unseen; its garment types are the held-out ones.
pub fn draw_specs(config: &TrainConfig, split: Split) -> Result<Vec<SampleSpec>, TrainError> {
    let d = &config.data;
    let (n, types, salt) = match split {
        Split::Train => (d.train_samples, &d.train_garments, 0x7124_1A11u64),
        Split::Validation => (d.val_samples, &d.val_garments, 0x5A11_DA7Eu64),
    };
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed ^ salt);
    let types: Vec<GarmentType> = types.iter().map(|t| GarmentType::from_name(t)).collect::<Result<_, _>>()?;
    let mut specs = Vec::with_capacity(n);
    for i in 0..n {
        let garment = types[i % types.len()];
        let vertices = d.resolutions[rng.random_range(0..d.resolutions.len())];
        let fabric = d.fabrics[rng.random_range(0..d.fabrics.len())].clone();
        let pose = if rng.random_bool(d.library_pose_share) {
            // Any library pose but the rest pose itself.
            POSE_NAMES[rng.random_range(1..POSE_NAMES.len())].to_string()
        } else {
            let [lo, hi] = d.pose_strength;
            format!("random:{}@{:.3}", rng.random::<u32>(), rng.random_range(lo.min(hi)..=hi.max(lo)))
        };
        let shape = if rng.random_bool(d.random_shape_share) {
            format!("random:{}", rng.random::<u32>())
        } else {
            "default".into()
        };
        specs.push(SampleSpec { garment, vertices, fabric, pose, shape });
    }
    Ok(specs)
}

pub fn pose_of(text: &str) -> Result<Pose, TrainError> {
    if let Some(rest) = text.strip_prefix("random:") {
        let (seed, strength) = rest.split_once('@').unwrap_or((rest, "1"));
        let bad = || TrainError::Config { path: "pose".into(), message: format!("bad pose '{text}'") };
        let seed: u64 = seed.parse().map_err(|_| bad())?;
        let strength: f64 = strength.parse().map_err(|_| bad())?;
        Ok(Pose::rest().lerp(&Pose::random(seed), strength))
    } else {
        Ok(Pose::library(text)?)
    }
}

pub fn shape_of(text: &str) -> BodyShape {
    match text.strip_prefix("random:").and_then(|s| s.parse::<u64>().ok()) {
        Some(seed) => BodyShape::random(&mut ChaCha8Rng::seed_from_u64(seed)),
        None => BodyShape::default(),
    }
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
    let m = Mannequin::standard()?;
    let template_query = BodyQuery::new(&m.mesh)?;
    let mut garments: HashMap<(GarmentType, usize), Arc<GarmentTemplate>> = HashMap::new();
    for s in specs {
        if let std::collections::hash_map::Entry::Vacant(e) = garments.entry((s.garment, s.vertices)) {
            e.insert(Arc::new(build_garment(s.garment, s.vertices, &m.shape, &m.mesh)?));
        }
    }
    let cache = ArapCache::new(&config.data.cache_dir);
    let arap_text = toml::to_string(&config.arap).unwrap_or_default();
    specs
        .par_iter()
        .map(|spec| {
            let g = &garments[&(spec.garment, spec.vertices)];
            let fabric = fabrics.get(&spec.fabric)?;
            let body = m.body(&shape_of(&spec.shape), &pose_of(&spec.pose)?)?;
            let key = CacheKey::new()
                .points(&g.mesh.positions)
                .indices(g.mesh.faces.iter().flatten().copied())
                .indices(g.pins.iter().copied())
                .points(&m.mesh.positions)
                .points(&body.positions)
                .text(&arap_text)
                .finish();
            let aligned = match cache.get(&key, g.mesh.n_vertices()) {
                Some(a) => a,
                None => {
                    let prep = prepare_arap(&g.mesh, &m.mesh, &g.pins, &config.arap)?;
                    let a = run_arap(&prep, &body, &config.arap)?.positions;
                    let _ = cache.put(&key, &a);
                    a
                }
            };
            let bindings = bind_to_body(&g.mesh, &g.pins, &m.mesh, &template_query)?;
            let pin_targets = place_bindings(&bindings, &body.positions, &body.faces);
            let query = BodyQuery::new(&body)?;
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
            })
        })
        .collect()
}

/// The scene kit's scene of a spec (template = rest mannequin, with its skinning for the LBS
/// baseline).
pub fn scene_of(spec: &SampleSpec, fabrics: &FabricLibrary) -> Result<Scene, TrainError> {
    let m = Mannequin::standard()?;
    let garment = build_garment(spec.garment, spec.vertices, &m.shape, &m.mesh)?;
    let (shape, pose) = (shape_of(&spec.shape), pose_of(&spec.pose)?);
    Ok(mannequin_scene(&garment, &shape, &pose, &spec.fabric, fabrics, Some(spec.describe()))?)
}

impl SampleSpec {
    pub fn describe(&self) -> String {
        format!("{} {}v {} pose {} shape {}", self.garment.name(), self.vertices, self.fabric, self.pose, self.shape)
    }
}
