use std::path::{Path, PathBuf};

use gensim_mesh::{Topology, TriMesh, read_obj, write_obj};
use serde::{Deserialize, Serialize};

use crate::{
    Affine, BodyRepair, BodyRepairReport, Fabric, FabricLibrary, GarmentType, SceneError, SkinWeights, find_pins,
};

/// `scene.toml`: what is not geometry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneConfig {
    pub garment_type: GarmentType,
    /// A fabric of `configs/fabrics.toml`.
    pub fabric: String,
    /// Pinned garment vertices; found from the garment type when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pins: Option<Vec<u32>>,
    /// How the scene was generated (informative).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub generated_by: Option<String>,
}

/// Optional `body_skin.json`: skinning of the template body and the per-joint maps that take it
/// to the target body. Present for mannequin scenes; the LBS baseline uses it when it exists.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BodySkin {
    pub weights: SkinWeights,
    pub template_to_target: Vec<Affine>,
}

/// A scene folder: `body_template.obj`, `body_target.obj` (same topology), `garment_template.obj`,
/// `scene.toml`, optionally `body_skin.json`.
#[derive(Debug, Clone)]
pub struct Scene {
    pub config: SceneConfig,
    pub body_template: TriMesh,
    pub body_target: TriMesh,
    pub garment: TriMesh,
    pub fabric: Fabric,
    /// Resolved pins (from the config or found from the garment type).
    pub pins: Vec<u32>,
    pub skin: Option<BodySkin>,
    /// What the bodies' repair changed ([`BodyRepair`]).
    pub body_repair: BodyRepairReport,
}

pub const BODY_TEMPLATE: &str = "body_template.obj";
pub const BODY_TARGET: &str = "body_target.obj";
pub const GARMENT_TEMPLATE: &str = "garment_template.obj";
pub const SCENE_TOML: &str = "scene.toml";

/// One of a scene's three meshes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SceneMesh {
    BodyTemplate,
    BodyTarget,
    Garment,
}

impl SceneMesh {
    /// Its file in a scene folder.
    pub fn file_name(self) -> &'static str {
        match self {
            Self::BodyTemplate => BODY_TEMPLATE,
            Self::BodyTarget => BODY_TARGET,
            Self::Garment => GARMENT_TEMPLATE,
        }
    }
}
pub const BODY_SKIN: &str = "body_skin.json";

impl Scene {
    /// Assembles and checks a scene from its parts. The bodies are repaired as the template
    /// needs ([`BodyRepair`]: coincident vertices welded where the target keeps them together,
    /// faces turned outward); a target with the template's vertices and faces, as given or
    /// repaired, is accepted.
    pub fn new(
        config: SceneConfig,
        body_template: TriMesh,
        body_target: TriMesh,
        garment: TriMesh,
        fabrics: &FabricLibrary,
        skin: Option<BodySkin>,
    ) -> Result<Self, SceneError> {
        let mismatch = SceneError::TopologyMismatch {
            template: body_template.n_vertices(),
            target: body_target.n_vertices(),
            template_faces: body_template.n_faces(),
            target_faces: body_target.n_faces(),
        };
        // A weld the target does not keep (a seam that opens in its pose) is left out.
        let (repair, repaired, topo) = BodyRepair::of(&body_template, true)?;
        let (repaired, topo, body_target, body_repair) = match repair.apply(&body_target) {
            Ok(target) => (repaired, topo, target, repair.report()),
            Err(_) => {
                let (repair, repaired, topo) = BodyRepair::of(&body_template, false)?;
                (repaired, topo, repair.apply(&body_target)?, repair.report())
            }
        };
        let body_target = body_target.ok_or(mismatch)?;
        let body_template = repaired.unwrap_or(body_template);
        check_upright_metres(&body_template)?;
        check_one_body(&body_template, &topo)?;
        check_within_reach(&body_template, &body_target, &garment)?;
        let fabric = fabrics.get(&config.fabric)?;
        let pins = match &config.pins {
            Some(p) => {
                if let Some(&bad) = p.iter().find(|&&i| i as usize >= garment.n_vertices()) {
                    return Err(SceneError::Invalid(format!(
                        "pin {bad} is not a vertex of the {}-vertex garment",
                        garment.n_vertices()
                    )));
                }
                p.clone()
            }
            None => find_pins(config.garment_type, &garment),
        };
        if let Some(s) = &skin
            && (s.weights.len() != body_template.n_vertices()
                || s.weights.joints.iter().flatten().any(|&j| j as usize >= s.template_to_target.len()))
        {
            return Err(SceneError::Invalid("body_skin.json does not match the template body".into()));
        }
        Ok(Self { config, body_template, body_target, garment, fabric, pins, skin, body_repair })
    }

    /// Reads a scene folder.
    pub fn load(dir: &Path, fabrics: &FabricLibrary) -> Result<Self, SceneError> {
        Self::load_with(dir, fabrics, true)
    }

    /// Reads a scene folder; `body_skin.json` only when `with_skin` (only the LBS baseline
    /// reads it, and it is the largest file after the bodies).
    pub fn load_with(dir: &Path, fabrics: &FabricLibrary, with_skin: bool) -> Result<Self, SceneError> {
        let toml_path = dir.join(SCENE_TOML);
        let text =
            std::fs::read_to_string(&toml_path).map_err(|source| SceneError::Io { path: toml_path.clone(), source })?;
        let config: SceneConfig =
            toml::from_str(&text).map_err(|e| SceneError::Toml { path: toml_path, message: e.to_string() })?;
        // The four files are independent: read and parse them in parallel.
        let skin_path = dir.join(BODY_SKIN);
        let read_skin = || -> Result<Option<BodySkin>, SceneError> {
            if !with_skin || !skin_path.exists() {
                return Ok(None);
            }
            let text = std::fs::read_to_string(&skin_path)
                .map_err(|source| SceneError::Io { path: skin_path.clone(), source })?;
            serde_json::from_str(&text)
                .map(Some)
                .map_err(|e| SceneError::Toml { path: skin_path.clone(), message: e.to_string() })
        };
        let ((template, target), (garment, skin)) = rayon::join(
            || rayon::join(|| read_obj(&dir.join(BODY_TEMPLATE)), || read_obj(&dir.join(BODY_TARGET))),
            || rayon::join(|| read_obj(&dir.join(GARMENT_TEMPLATE)), read_skin),
        );
        Self::new(config, template?, target?, garment?, fabrics, skin?)
    }

    /// Writes the scene folder (creating it).
    pub fn write(&self, dir: &Path) -> Result<(), SceneError> {
        let io = |path: PathBuf| move |source| SceneError::Io { path, source };
        std::fs::create_dir_all(dir).map_err(io(dir.into()))?;
        write_obj(&self.body_template, &dir.join(BODY_TEMPLATE))?;
        write_obj(&self.body_target, &dir.join(BODY_TARGET))?;
        write_obj(&self.garment, &dir.join(GARMENT_TEMPLATE))?;
        let mut config = self.config.clone();
        config.pins = Some(self.pins.clone());
        let text = toml::to_string(&config).map_err(|e| SceneError::Invalid(e.to_string()))?;
        std::fs::write(dir.join(SCENE_TOML), text).map_err(io(dir.join(SCENE_TOML)))?;
        if let Some(skin) = &self.skin {
            let text = serde_json::to_string(skin).map_err(|e| SceneError::Invalid(e.to_string()))?;
            std::fs::write(dir.join(BODY_SKIN), text).map_err(io(dir.join(BODY_SKIN)))?;
        }
        Ok(())
    }
}

/// The template body must be a person in metres with Y up (the garment was fitted on it at
/// rest, and gravity is −Y): its largest extent within 0.2–4 m, and its height (Y extent) at
/// least half its width and depth. Catches millimetre or centimetre files and Z-up exports,
/// which would otherwise drape silently wrong.
fn check_upright_metres(body: &TriMesh) -> Result<(), SceneError> {
    let (lo, hi) = body.bounding_box();
    let e = hi - lo;
    let size = e.max();
    if !BODY_EXTENT_M.contains(&size) {
        return Err(SceneError::Invalid(format!(
            "the template body is {size:.3} units across; gensim works in metres (a body in \
             millimetres or centimetres needs scaling by 0.001 or 0.01, garment too)"
        )));
    }
    if e.y < 0.5 * e.x.max(e.z) {
        return Err(SceneError::Invalid(format!(
            "the template body is {:.2} × {:.2} × {:.2} m (x × y × z) and lies along {}; gensim \
             expects Y up (rotate a Z-up export by −90° about X, garment too)",
            e.x,
            e.y,
            e.z,
            if e.z >= e.x { "z" } else { "x" }
        )));
    }
    Ok(())
}

/// A connected piece of a body mesh at least this far across, m, and with at least
/// [`BODY_PIECE_SHARE`] of the largest piece's vertices, is a body of its own.
pub const BODY_PIECE_M: f64 = 0.5;
/// See [`BODY_PIECE_M`].
pub const BODY_PIECE_SHARE: f64 = 0.25;

/// A scene drapes one body: the template body may hold small separate pieces (eyes, teeth, a
/// separately modelled hand) but not two bodies, or a body and a large prop.
fn check_one_body(body: &TriMesh, topo: &Topology) -> Result<(), SceneError> {
    let (label, count) = gensim_mesh::connected_components(body.n_vertices(), topo);
    if count < 2 {
        return Ok(());
    }
    let mut n = vec![0usize; count];
    let mut lo = vec![gensim_mesh::Vec3::repeat(f64::INFINITY); count];
    let mut hi = vec![gensim_mesh::Vec3::repeat(f64::NEG_INFINITY); count];
    for (p, &c) in body.positions.iter().zip(&label) {
        let c = c as usize;
        n[c] += 1;
        lo[c] = lo[c].inf(p);
        hi[c] = hi[c].sup(p);
    }
    let largest = n.iter().copied().max().unwrap_or(0) as f64;
    let bodies = (0..count)
        .filter(|&c| n[c] as f64 >= BODY_PIECE_SHARE * largest && (hi[c] - lo[c]).max() >= BODY_PIECE_M)
        .count();
    if bodies > 1 {
        return Err(SceneError::OutOfRange {
            mesh: SceneMesh::BodyTemplate,
            file: SceneMesh::BodyTemplate.file_name().into(),
            reason: format!(
                "it holds {bodies} separate bodies (unconnected pieces at least {BODY_PIECE_M} m across); a scene drapes one"
            ),
        });
    }
    Ok(())
}

/// The range of a body's largest extent, m: outside it a mesh is in other units or no body.
pub const BODY_EXTENT_M: std::ops::RangeInclusive<f64> = 0.2..=4.0;
/// How far outside the template body's bounding box a garment vertex may lie, m.
pub const GARMENT_REACH_M: f64 = 2.0;
/// How far outside it a target body vertex may lie, m (a body may step away from the spot).
pub const TARGET_REACH_M: f64 = 10.0;

/// Range checks at the door, each naming the mesh's file in a scene folder: the target body is
/// a body's size and near the template's spot; the garment lies within [`GARMENT_REACH_M`] of
/// the template body and its bounding box meets the body's (within 5 cm). Coordinates such as
/// 1e308 would otherwise pass as finite and only fail deep inside a stage.
fn check_within_reach(template: &TriMesh, target: &TriMesh, garment: &TriMesh) -> Result<(), SceneError> {
    let (lo, hi) = template.bounding_box();
    // Per axis, so that 1e308 does not overflow to infinity.
    let outside = |p: &gensim_mesh::Vec3| (lo - p).sup(&(p - hi)).max().max(0.0);
    let farthest = |m: &TriMesh| m.positions.iter().map(&outside).fold(0.0, f64::max);
    let err = |mesh: SceneMesh, reason: String| SceneError::OutOfRange { mesh, file: mesh.file_name().into(), reason };
    let (tlo, thi) = target.bounding_box();
    let size = (thi - tlo).max();
    if !BODY_EXTENT_M.contains(&size) {
        return Err(err(
            SceneMesh::BodyTarget,
            format!(
                "the target body is {size:.3e} units across; a body in metres is {}–{} m",
                BODY_EXTENT_M.start(),
                BODY_EXTENT_M.end()
            ),
        ));
    }
    let t = farthest(target);
    if t > TARGET_REACH_M {
        return Err(err(
            SceneMesh::BodyTarget,
            format!("a vertex of the target body is {t:.3e} m from the template body (at most {TARGET_REACH_M} m)"),
        ));
    }
    let g = farthest(garment);
    if g > GARMENT_REACH_M {
        return Err(err(
            SceneMesh::Garment,
            format!(
                "a garment vertex is {g:.3e} m from the template body (at most {GARMENT_REACH_M} m: is it in metres, on this body?)"
            ),
        ));
    }
    let (glo, ghi) = garment.bounding_box();
    let margin = 0.05;
    let apart = (0..3).any(|k| glo[k] > hi[k] + margin || ghi[k] < lo[k] - margin);
    if apart {
        return Err(err(SceneMesh::Garment, "the garment's bounding box does not meet the template body's".into()));
    }
    Ok(())
}

#[cfg(test)]
mod reach_tests {
    use super::*;
    use gensim_mesh::Vec3;

    fn body() -> TriMesh {
        crate::Mannequin::build(0.05).expect("mannequin").mesh
    }

    #[test]
    fn far_off_meshes_are_refused_naming_their_file() {
        let b = body();
        let garment = TriMesh::new(
            vec![Vec3::new(0.0, 1.0, 0.05), Vec3::new(0.1, 1.0, 0.05), Vec3::new(0.0, 1.1, 0.05)],
            vec![[0, 1, 2]],
        )
        .expect("valid");
        check_within_reach(&b, &b, &garment).expect("a garment on the body");
        let huge = garment.with_positions(vec![
            Vec3::new(1e308, 1.0, 0.05),
            Vec3::new(0.1, 1.0, 0.05),
            Vec3::new(0.0, 1.1, 0.05),
        ]);
        let e = check_within_reach(&b, &b, &huge.expect("finite")).expect_err("1e308").to_string();
        assert!(e.starts_with(GARMENT_TEMPLATE) && e.contains("1.000e308"), "{e}");
        let away = garment.with_positions(garment.positions.iter().map(|p| p + Vec3::new(1.5, 0.0, 0.0)).collect());
        let e = check_within_reach(&b, &b, &away.expect("finite")).expect_err("apart").to_string();
        assert!(e.contains("does not meet"), "{e}");
        let moved = b.with_positions(b.positions.iter().map(|p| p + Vec3::new(50.0, 0.0, 0.0)).collect());
        let e = check_within_reach(&b, &moved.expect("finite"), &garment).expect_err("far target").to_string();
        assert!(e.starts_with(BODY_TARGET), "{e}");
    }
}

#[cfg(test)]
mod one_body_tests {
    use super::*;
    use gensim_mesh::Vec3;

    #[test]
    fn two_bodies_in_one_file_are_refused_and_small_pieces_are_not() {
        let body = crate::Mannequin::build(0.05).expect("mannequin").mesh;
        let one = |m: &TriMesh| check_one_body(m, &Topology::new(m));
        assert!(one(&body).is_ok());
        let joined = |other: &TriMesh, shift: Vec3| {
            let n = body.n_vertices() as u32;
            let mut positions = body.positions.clone();
            positions.extend(other.positions.iter().map(|p| p + shift));
            let mut faces = body.faces.clone();
            faces.extend(other.faces.iter().map(|f| [f[0] + n, f[1] + n, f[2] + n]));
            TriMesh::new(positions, faces).expect("valid")
        };
        let two = joined(&body, Vec3::new(1.0, 0.0, 0.0));
        let e = one(&two).expect_err("two bodies").to_string();
        assert!(e.contains("body_template.obj") && e.contains("2 separate bodies"), "{e}");
        let eye = TriMesh::new(
            vec![Vec3::zeros(), Vec3::new(0.02, 0.0, 0.0), Vec3::new(0.0, 0.02, 0.0), Vec3::new(0.0, 0.0, 0.02)],
            vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
        )
        .expect("valid");
        assert!(one(&joined(&eye, Vec3::new(0.03, 1.6, 0.08))).is_ok());
    }
}

#[cfg(test)]
mod upright_tests {
    use super::*;
    use crate::Mannequin;

    #[test]
    fn millimetres_and_z_up_bodies_are_refused() {
        let body = Mannequin::build(0.05).expect("mannequin").mesh;
        assert!(check_upright_metres(&body).is_ok());
        let scaled = |k: f64| body.with_positions(body.positions.iter().map(|p| p * k).collect()).expect("finite");
        for k in [1000.0, 100.0, 0.05] {
            let e = check_upright_metres(&scaled(k)).expect_err("wrong units");
            assert!(e.to_string().contains("metres"), "{e}");
        }
        let z_up = body.with_positions(body.positions.iter().map(|p| gensim_mesh::Vec3::new(p.x, -p.z, p.y)).collect());
        let e = check_upright_metres(&z_up.expect("finite")).expect_err("Z up");
        assert!(e.to_string().contains("Y up"), "{e}");
    }
}

#[cfg(test)]
mod orientation_tests {
    use super::*;
    use crate::{SceneSpec, generate_scene};

    #[test]
    fn inverted_or_patchy_bodies_are_turned_outward_for_both_poses() {
        let fabrics = FabricLibrary::embedded();
        let spec = SceneSpec {
            garment: GarmentType::SkirtShort,
            vertices: 400,
            pose: "walk".into(),
            shape: "default".into(),
            fabric: "cotton".into(),
            seed: 1,
        };
        let scene = generate_scene(&spec, &fabrics).expect("scene");
        let rebuild = |template: TriMesh, target: TriMesh| {
            Scene::new(scene.config.clone(), template, target, scene.garment.clone(), &fabrics, None)
        };
        let mut inverted = scene.body_template.faces.clone();
        inverted.iter_mut().for_each(|f| f.swap(0, 2));
        let mut patchy = scene.body_template.faces.clone();
        patchy.iter_mut().step_by(3).for_each(|f| f.swap(0, 1));
        let with = |m: &TriMesh, faces: &[[u32; 3]]| TriMesh { faces: faces.to_vec(), ..m.clone() };
        for faces in [&inverted, &patchy] {
            let (template, target) = (with(&scene.body_template, faces), with(&scene.body_target, faces));
            // The target with the faces as given, or as already turned.
            for target in [target, scene.body_target.clone()] {
                let s = rebuild(template.clone(), target).expect("accepted");
                assert!(s.body_repair.turned_faces > 0 && s.body_repair.welded_vertices == 0);
                // The same faces as the scene kit's (outward) up to where each winding starts.
                for (a, b) in s.body_template.faces.iter().zip(&scene.body_template.faces) {
                    assert!(gensim_mesh::same_winding(*a, *b), "{a:?} against {b:?}");
                }
                assert_eq!(s.body_target.faces, s.body_template.faces);
            }
        }
        // Another topology is still refused.
        let mut other = scene.body_target.clone();
        other.faces.swap(0, 1);
        assert!(matches!(rebuild(scene.body_template.clone(), other), Err(SceneError::TopologyMismatch { .. })));
    }
}
