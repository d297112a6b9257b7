use std::collections::HashMap;
use std::path::Path;
use std::sync::{Arc, Mutex};

use gensim_mesh::{TriMesh, Vec3};
use gensim_scene::SkinWeights;
use serde_json::Value;

use crate::{AnnyBody, AnnyRig, ImportError, MakeHumanTarget, Phenotype, WheelArchive};

const DATA: &str = "anny/data/mpfb2";
/// The rig whose bone names match the CMU motion-capture BVH files.
pub const ANNY_RIG: &str = "cmu_mb";
/// MakeHuman's units are decimetres.
const DM_TO_M: f64 = 0.1;

/// The Anny / MakeHuman body model read from the `anny` wheel: the hm08 base mesh (body group
/// only, quads split into triangles), the `cmu_mb` rig and its skinning weights, and the macro
/// shape targets, read on demand and cached.
pub struct AnnyModel {
    /// Every base-mesh vertex (body and helpers, whose joint cubes anchor the rig), decimetres.
    base: Vec<Vec3>,
    n_body: usize,
    faces: Vec<[u32; 3]>,
    groups: HashMap<String, Vec<(usize, usize)>>,
    pub rig: AnnyRig,
    skin: SkinWeights,
    wheel: Mutex<WheelArchive>,
    targets: Mutex<HashMap<String, Arc<MakeHumanTarget>>>,
}

fn parse_groups(json: &str, file: &str) -> Result<HashMap<String, Vec<(usize, usize)>>, ImportError> {
    let root: Value = serde_json::from_str(json).map_err(|e| ImportError::parse(file, e.line(), e.to_string()))?;
    let obj = root.as_object().ok_or_else(|| ImportError::parse(file, 1, "expected an object"))?;
    let mut out = HashMap::new();
    for (name, ranges) in obj {
        let Some(ranges) = ranges.as_array() else { continue };
        let mut rs = Vec::new();
        for r in ranges {
            let pair = r.as_array().filter(|p| p.len() == 2);
            let (Some(lo), Some(hi)) = (pair.and_then(|p| p[0].as_u64()), pair.and_then(|p| p[1].as_u64())) else {
                return Err(ImportError::Invalid(format!("{file}: group {name}: bad range")));
            };
            rs.push((lo as usize, hi as usize));
        }
        out.insert(name.clone(), rs);
    }
    Ok(out)
}

fn parse_weights(json: &str, file: &str, rig: &AnnyRig, n_body: usize) -> Result<SkinWeights, ImportError> {
    let root: Value = serde_json::from_str(json).map_err(|e| ImportError::parse(file, e.line(), e.to_string()))?;
    let w = root.get("weights").and_then(Value::as_object).ok_or_else(|| ImportError::parse(file, 1, "no weights"))?;
    let mut rows = vec![vec![0.0; rig.bones.len()]; n_body];
    for (bone, list) in w {
        let b = rig
            .index_of(bone)
            .ok_or_else(|| ImportError::Invalid(format!("{file}: weights for unknown bone {bone}")))?;
        for e in list.as_array().into_iter().flatten() {
            let (Some(v), Some(x)) = (e.get(0).and_then(Value::as_u64), e.get(1).and_then(Value::as_f64)) else {
                return Err(ImportError::Invalid(format!("{file}: bone {bone}: bad weight entry")));
            };
            if (v as usize) < n_body && x.is_finite() && x > 0.0 {
                rows[v as usize][b] += x;
            }
        }
    }
    if let Some(v) = rows.iter().position(|r| r.iter().sum::<f64>() <= 0.0) {
        return Err(ImportError::Invalid(format!("{file}: body vertex {v} has no skinning weight")));
    }
    Ok(SkinWeights::from_dense(&rows))
}

impl AnnyModel {
    /// Reads the model from the wheel at `wheel` (see `scripts/fetch-assets.sh`).
    pub fn load(wheel: &Path) -> Result<Self, ImportError> {
        let mut z = WheelArchive::open(wheel)?;
        let obj_name = format!("{DATA}/3dobjs/base.obj");
        // The mesh crate's OBJ reader (vertex order kept, polygons fanned into triangles).
        let obj = gensim_mesh::parse_obj(&mut z.read_text(&obj_name)?.as_bytes())?;
        let base = obj.positions;
        let groups_name = format!("{DATA}/mesh_metadata/basemesh_vertex_groups.json");
        let groups = parse_groups(&z.read_text(&groups_name)?, &groups_name)?;
        let n_body = match groups.get("body").map(Vec::as_slice) {
            Some([(0, hi)]) if *hi < base.len() => hi + 1,
            other => {
                return Err(ImportError::Invalid(format!("base mesh body group is not one leading range: {other:?}")));
            }
        };
        // Body faces only (the helpers: eyes, teeth, joint cubes... come after the body).
        let faces: Vec<[u32; 3]> = obj.faces.into_iter().filter(|t| t.iter().all(|&v| (v as usize) < n_body)).collect();
        let rig_name = format!("{DATA}/rigs/standard/rig.{ANNY_RIG}.json");
        let rig = AnnyRig::parse(&z.read_text(&rig_name)?, &rig_name)?;
        let weights_name = format!("{DATA}/rigs/standard/weights.{ANNY_RIG}.json");
        let skin = parse_weights(&z.read_text(&weights_name)?, &weights_name, &rig, n_body)?;
        Ok(Self { base, n_body, faces, groups, rig, skin, wheel: Mutex::new(z), targets: Mutex::new(HashMap::new()) })
    }

    pub fn n_body_vertices(&self) -> usize {
        self.n_body
    }

    fn target(&self, name: &str) -> Result<Arc<MakeHumanTarget>, ImportError> {
        if let Some(t) =
            self.targets.lock().map_err(|_| ImportError::Invalid("target cache poisoned".into()))?.get(name)
        {
            return Ok(t.clone());
        }
        let entry = format!("{DATA}/targets/macrodetails/{name}");
        let text =
            self.wheel.lock().map_err(|_| ImportError::Invalid("wheel lock poisoned".into()))?.read_text(&entry)?;
        let t = Arc::new(MakeHumanTarget::parse(&text, &entry, self.base.len())?);
        self.targets
            .lock()
            .map_err(|_| ImportError::Invalid("target cache poisoned".into()))?
            .insert(name.into(), t.clone());
        Ok(t)
    }

    /// The rest (A-pose) body of a phenotype, in metres, y up, facing +z, feet on y = 0, with its
    /// rig placed on the shaped mesh.
    pub fn body(&self, phenotype: &Phenotype) -> Result<AnnyBody, ImportError> {
        let mut p = self.base.clone();
        for (name, w) in phenotype.target_weights()? {
            self.target(&name)?.apply(&mut p, w);
        }
        let (heads, tails) = self.rig.place(&p, &self.groups)?;
        let floor = p[..self.n_body].iter().map(|x| x.y).fold(f64::INFINITY, f64::min);
        let to_m = |x: &Vec3| Vec3::new(x.x, x.y - floor, x.z) * DM_TO_M;
        let mesh = TriMesh::new(p[..self.n_body].iter().map(to_m).collect(), self.faces.clone())?;
        Ok(AnnyBody {
            mesh,
            bone_names: self.rig.bones.iter().map(|b| b.name.clone()).collect(),
            parents: self.rig.bones.iter().map(|b| b.parent).collect(),
            heads: heads.iter().map(to_m).collect(),
            tails: tails.iter().map(to_m).collect(),
            skin: self.skin.clone(),
            phenotype: *phenotype,
        })
    }
}
