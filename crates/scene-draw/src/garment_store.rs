use std::collections::HashMap;
use std::sync::Arc;

use gensim_import::{AnnyBody, AnnyMotion, Phenotype, anny_garment, shared_anny};
use gensim_mesh::TriMesh;
use gensim_scene::{GarmentTemplate, GarmentType, Mannequin, build_garment};

use crate::{BodySource, DrawError, SampleSpec};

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
    pub fn new(specs: &[SampleSpec]) -> Result<Self, DrawError> {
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

    /// The garment of a spec; `None` when the store was not built from it.
    pub fn garment(&self, spec: &SampleSpec) -> Option<Arc<GarmentTemplate>> {
        self.garments.get(&(spec.body, spec.garment, spec.vertices)).cloned()
    }

    /// Template, target and garment of a spec.
    pub fn geometry(&self, spec: &SampleSpec) -> Result<SpecGeometry, DrawError> {
        let pose = spec.pose()?.pose()?;
        let target = match (self.anny_template(), spec.body) {
            (Some(_), BodySource::Anny) => {
                let body = shared_anny()?.body(&Phenotype::of(&spec.shape()?)?)?;
                AnnyMotion::Pose(pose).apply(&body)?.0
            }
            _ => Mannequin::standard()?.body(&spec.shape()?.mannequin_shape()?, &pose)?,
        };
        let garment = self
            .garment(spec)
            .ok_or_else(|| DrawError::Invalid(format!("the garment store holds no garment for {}", spec.describe())))?;
        Ok(SpecGeometry { template: self.template_mesh(spec.body), target, garment })
    }
}
