use std::collections::HashMap;
use std::sync::Arc;

use gensim_arap::{bind_to_body, place_bindings, prepare_arap, run_arap};
use gensim_import::{AnnyBody, AnnyMotion, Phenotype, anny_garment, generate_anny_scene, shared_anny};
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

/// Part of every ARAP cache key: bump it when the alignment's code changes its results for the
/// same inputs and config (the key hashes only those), so stale entries are not reused.
/// "contact-1": body contact in motion-aware ARAP (2026-12-15).
const ARAP_CACHE_VERSION: &str = "contact-1";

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
    /// Which body: the procedural mannequin or the Anny (MakeHuman) body.
    pub body: BodySource,
}

/// The body a scene is drawn on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BodySource {
    Mannequin,
    Anny,
}

impl BodySource {
    pub fn name(self) -> &'static str {
        match self {
            Self::Mannequin => "mannequin",
            Self::Anny => "anny",
        }
    }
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
        // Drawn only when Anny is in the mix, so offline configs keep their scenes.
        let body = if d.anny_share > 0.0 && rng.random_bool(d.anny_share.min(1.0)) {
            BodySource::Anny
        } else {
            BodySource::Mannequin
        };
        specs.push(SampleSpec { garment, vertices, fabric, pose, shape, body });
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

/// The seed of a `random:SEED` shape string.
fn random_seed(text: &str) -> Option<u64> {
    text.strip_prefix("random:").and_then(|s| s.parse::<u64>().ok())
}

/// The Anny phenotype of a shape string: `random:SEED` draws an adult, else the default.
pub fn phenotype_of(text: &str) -> Phenotype {
    match random_seed(text) {
        Some(seed) => Phenotype::random_adult(&mut ChaCha8Rng::seed_from_u64(seed)),
        None => Phenotype::default(),
    }
}

/// Template body, target body and garment of a spec.
pub struct SpecGeometry {
    pub template: Arc<TriMesh>,
    pub target: TriMesh,
    pub garment: Arc<GarmentTemplate>,
}

/// Garments built once per (body, type, resolution), and the template bodies.
pub struct GarmentStore {
    garments: HashMap<(BodySource, GarmentType, usize), Arc<GarmentTemplate>>,
    mannequin: Arc<TriMesh>,
    anny: Option<(Arc<AnnyBody>, Arc<TriMesh>)>,
}

impl GarmentStore {
    pub fn new(specs: &[SampleSpec]) -> Result<Self, TrainError> {
        let m = Mannequin::standard()?;
        let anny = if specs.iter().any(|s| s.body == BodySource::Anny) {
            let body = shared_anny()?.body(&Phenotype::default())?;
            let mesh = Arc::new(body.mesh.clone());
            Some((Arc::new(body), mesh))
        } else {
            None
        };
        let mut garments = HashMap::new();
        for s in specs {
            if let std::collections::hash_map::Entry::Vacant(e) = garments.entry((s.body, s.garment, s.vertices)) {
                let g = match (&anny, s.body) {
                    (Some((a, _)), BodySource::Anny) => anny_garment(s.garment, s.vertices, a)?,
                    _ => build_garment(s.garment, s.vertices, &m.shape, &m.mesh)?,
                };
                e.insert(Arc::new(g));
            }
        }
        Ok(Self { garments, mannequin: Arc::new(m.mesh.clone()), anny })
    }

    /// The Anny template body (when the specs use it).
    pub fn anny_template(&self) -> Option<&AnnyBody> {
        self.anny.as_ref().map(|(b, _)| b.as_ref())
    }

    pub fn template_mesh(&self, body: BodySource) -> Arc<TriMesh> {
        match (&self.anny, body) {
            (Some((_, mesh)), BodySource::Anny) => mesh.clone(),
            _ => self.mannequin.clone(),
        }
    }

    pub fn garment(&self, spec: &SampleSpec) -> Arc<GarmentTemplate> {
        self.garments[&(spec.body, spec.garment, spec.vertices)].clone()
    }

    /// Template, target and garment of a spec.
    pub fn geometry(&self, spec: &SampleSpec) -> Result<SpecGeometry, TrainError> {
        let pose = pose_of(&spec.pose)?;
        let target = match (self.anny_template(), spec.body) {
            (Some(_), BodySource::Anny) => {
                let body = shared_anny()?.body(&phenotype_of(&spec.shape))?;
                AnnyMotion::Pose(pose).apply(&body)?.0
            }
            _ => Mannequin::standard()?.body(&shape_of(&spec.shape), &pose)?,
        };
        Ok(SpecGeometry { template: self.template_mesh(spec.body), target, garment: self.garment(spec) })
    }
}

pub fn shape_of(text: &str) -> BodyShape {
    match random_seed(text) {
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
                    let prep = prepare_arap(&g.mesh, &template, &g.pins, &config.arap)?;
                    let a = run_arap(&prep, &body, &config.arap)?.positions;
                    let _ = cache.put(&key, &a);
                    a
                }
            };
            let bindings = bind_to_body(&g.mesh, &g.pins, &template, &template_queries[&spec.body])?;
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

/// The scene kit's scene of a spec (template = the rest mannequin or the default Anny body, with
/// the skinning for the LBS baseline where it applies).
pub fn scene_of(spec: &SampleSpec, fabrics: &FabricLibrary) -> Result<Scene, TrainError> {
    let pose = pose_of(&spec.pose)?;
    match spec.body {
        BodySource::Mannequin => {
            let m = Mannequin::standard()?;
            let garment = build_garment(spec.garment, spec.vertices, &m.shape, &m.mesh)?;
            Ok(mannequin_scene(&garment, &shape_of(&spec.shape), &pose, &spec.fabric, fabrics, Some(spec.describe()))?)
        }
        BodySource::Anny => Ok(generate_anny_scene(
            spec.garment,
            spec.vertices,
            &phenotype_of(&spec.shape),
            &AnnyMotion::Pose(pose),
            &spec.fabric,
            fabrics,
            Some(spec.describe()),
        )?),
    }
}

impl SampleSpec {
    pub fn describe(&self) -> String {
        format!(
            "{} {}v {} on {} pose {} shape {}",
            self.garment.name(),
            self.vertices,
            self.fabric,
            self.body.name(),
            self.pose,
            self.shape
        )
    }
}
