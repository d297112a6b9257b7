use gensim_mesh::{Topology, TriMesh, Vec3, orient_outward, same_winding};
use rustc_hash::FxHashMap;

use crate::SceneError;

/// How far apart, m, the target body may put vertices that coincide on the template and are
/// welded there (a seam split in the file, skinned alike).
pub const WELD_TOLERANCE_M: f64 = 1e-4;

/// What [`BodyRepair`] changed in a scene's bodies (both zero for the scene kit's).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct BodyRepairReport {
    /// Vertices merged into another at the same place.
    pub welded_vertices: usize,
    /// Faces whose winding was reversed.
    pub turned_faces: usize,
}

impl BodyRepairReport {
    /// Nothing was changed.
    pub fn is_none(&self) -> bool {
        *self == Self::default()
    }
}

/// What a body needs before the body queries can trust it, found on the template body and
/// applied to every body of its topology (the target, a sequence's frames): vertices at exactly
/// the same place welded into one (files written with their seams split, whose pieces would
/// otherwise read as separate bodies), faces the weld collapses dropped, and the faces turned
/// outward ([`orient_outward`]). The scene kit's bodies need none of it and pass unchanged.
#[derive(Debug, Clone)]
pub struct BodyRepair {
    /// The template's vertex count and faces, as given.
    n_vertices: usize,
    faces: Vec<[u32; 3]>,
    /// Per vertex as given: its vertex after the weld (`None`: no weld).
    weld: Option<Vec<u32>>,
    /// With a weld, per welded vertex: the first vertex as given that it stands for.
    kept: Vec<u32>,
    /// With a weld, per face after the repair: its face as given.
    kept_faces: Vec<u32>,
    /// The faces after the repair.
    repaired: Vec<[u32; 3]>,
    turned_faces: usize,
}

impl BodyRepair {
    /// The repair of `template` (with `weld`, coincident vertices welded), the template body
    /// repaired (`None`: it needed nothing), and the repaired body's topology.
    pub fn of(template: &TriMesh, weld: bool) -> Result<(Self, Option<TriMesh>, Topology), SceneError> {
        let n = template.n_vertices();
        let (weld, kept) = if weld { coincident_vertices(&template.positions) } else { (None, Vec::new()) };
        let Some(map) = &weld else {
            // Nothing welded: the template itself, perhaps with faces turned.
            let topo = Topology::new(template);
            let turn = orient_outward(template, &topo);
            let mut repaired = template.faces.clone();
            turn.apply(&mut repaired);
            let mesh = (turn.flipped > 0).then(|| TriMesh { faces: repaired.clone(), ..template.clone() });
            let kept_faces = Vec::new();
            let turned_faces = turn.flipped;
            let faces = template.faces.clone();
            let repair = Self { n_vertices: n, faces, weld: None, kept, kept_faces, repaired, turned_faces };
            return Ok((repair, mesh, topo));
        };
        let (faces, kept_faces): (Vec<[u32; 3]>, Vec<u32>) = template
            .faces
            .iter()
            .enumerate()
            .map(|(f, t)| (t.map(|v| map[v as usize]), f as u32))
            .filter(|(t, _)| t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
            .unzip();
        let positions: Vec<Vec3> = kept.iter().map(|&v| template.positions[v as usize]).collect();
        let mut mesh = TriMesh { positions, faces, uvs: template.uvs.clone(), uv_faces: Vec::new() };
        if !template.uv_faces.is_empty() {
            mesh.uv_faces = kept_faces.iter().map(|&f| template.uv_faces[f as usize]).collect();
        }
        mesh.validate()?;
        let topo = Topology::new(&mesh);
        let turn = orient_outward(&mesh, &topo);
        turn.apply(&mut mesh.faces);
        let (faces, repaired, turned_faces) = (template.faces.clone(), mesh.faces.clone(), turn.flipped);
        let repair = Self { n_vertices: n, faces, weld, kept, kept_faces, repaired, turned_faces };
        Ok((repair, Some(mesh), topo))
    }

    /// The template's vertex and face counts, as given.
    pub fn n_vertices(&self) -> usize {
        self.n_vertices
    }

    pub fn n_faces(&self) -> usize {
        self.faces.len()
    }

    /// The faces of every repaired body.
    pub fn repaired_faces(&self) -> &[[u32; 3]] {
        &self.repaired
    }

    /// What the repair changes.
    pub fn report(&self) -> BodyRepairReport {
        let welded_vertices = if self.weld.is_some() { self.n_vertices - self.kept.len() } else { 0 };
        BodyRepairReport { welded_vertices, turned_faces: self.turned_faces }
    }

    /// Whether the template needed nothing.
    pub fn is_identity(&self) -> bool {
        self.weld.is_none() && self.repaired == self.faces
    }

    /// `body` repaired: it has the template's vertices and faces as given, or is already
    /// repaired (its faces wound as the repaired template's). `None`: another topology.
    /// Vertices welded on the template must lie within [`WELD_TOLERANCE_M`] of each other here.
    pub fn apply(&self, body: &TriMesh) -> Result<Option<TriMesh>, SceneError> {
        let wound = |faces: &[[u32; 3]]| {
            faces.len() == self.repaired.len() && faces.iter().zip(&self.repaired).all(|(a, b)| same_winding(*a, *b))
        };
        let as_given = body.n_vertices() == self.n_vertices && body.faces == self.faces;
        if !as_given {
            // Already repaired (the same vertex count after the weld, faces wound alike).
            let n = if self.weld.is_some() { self.kept.len() } else { self.n_vertices };
            return Ok((body.n_vertices() == n && wound(&body.faces))
                .then(|| TriMesh { faces: self.repaired.clone(), ..body.clone() }));
        }
        if self.is_identity() {
            return Ok(Some(body.clone()));
        }
        let positions = match &self.weld {
            None => body.positions.clone(),
            Some(map) => {
                for (v, &w) in map.iter().enumerate() {
                    let apart = (body.positions[v] - body.positions[self.kept[w as usize] as usize]).norm();
                    if apart > WELD_TOLERANCE_M {
                        return Err(SceneError::Invalid(format!(
                            "body vertices {v} and {} lie together on the template body and {apart:.2e} m apart on \
                             this one (at most {WELD_TOLERANCE_M} m): a seam that opens",
                            self.kept[w as usize]
                        )));
                    }
                }
                self.kept.iter().map(|&v| body.positions[v as usize]).collect()
            }
        };
        let uv_faces = if body.uv_faces.is_empty() || self.weld.is_none() {
            body.uv_faces.clone()
        } else {
            self.kept_faces.iter().map(|&f| body.uv_faces[f as usize]).collect()
        };
        Ok(Some(TriMesh { positions, faces: self.repaired.clone(), uvs: body.uvs.clone(), uv_faces }))
    }
}

/// Groups of vertices at exactly the same position: per vertex its group, and per group its
/// first vertex; `None` for the map when every vertex stands alone.
fn coincident_vertices(positions: &[Vec3]) -> (Option<Vec<u32>>, Vec<u32>) {
    // −0.0 and 0.0 are the same place.
    let key = |p: &Vec3| p.map(|c| if c == 0.0 { 0.0f64.to_bits() } else { c.to_bits() });
    let mut first: FxHashMap<[u64; 3], u32> = FxHashMap::default();
    first.reserve(positions.len());
    let mut map = Vec::with_capacity(positions.len());
    let mut kept = Vec::with_capacity(positions.len());
    for (v, p) in positions.iter().enumerate() {
        let next = kept.len() as u32;
        let group = *first.entry(key(p).into()).or_insert(next);
        if group == next {
            kept.push(v as u32);
        }
        map.push(group);
    }
    if kept.len() == positions.len() { (None, kept) } else { (Some(map), kept) }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A closed octahedron whose upper and lower halves do not share their equator's vertices
    /// (a seam split in the file): 4 equator vertices twice, 12 vertices in all.
    fn split_octahedron() -> TriMesh {
        let eq =
            [Vec3::new(1.0, 1.0, 0.0), Vec3::new(0.0, 1.0, 1.0), Vec3::new(-1.0, 1.0, 0.0), Vec3::new(0.0, 1.0, -1.0)];
        let mut positions = vec![Vec3::new(0.0, 2.0, 0.0), Vec3::new(0.0, 0.0, 0.0)];
        positions.extend(eq);
        positions.extend(eq);
        let mut faces = Vec::new();
        for k in 0..4u32 {
            let (a, b) = (2 + k, 2 + (k + 1) % 4);
            faces.push([0, b, a]);
            faces.push([1, a + 4, b + 4]);
        }
        TriMesh::new(positions, faces).expect("octahedron")
    }

    #[test]
    fn a_split_seam_is_welded_and_the_target_follows() {
        let template = split_octahedron();
        let (repair, welded, topo) = BodyRepair::of(&template, true).expect("repairs");
        let welded = welded.expect("welded");
        assert!(!repair.is_identity());
        assert_eq!(repair.report(), BodyRepairReport { welded_vertices: 4, turned_faces: 0 });
        assert_eq!((welded.n_vertices(), welded.n_faces()), (6, 8));
        assert_eq!(gensim_mesh::connected_components(6, &topo).1, 1, "one piece after the weld");
        // A target in another place, its seam closed to within rounding.
        let target = template
            .with_positions(template.positions.iter().map(|p| p * 1.1 + Vec3::new(0.3, 0.0, 1e-9)).collect())
            .expect("finite");
        let t = repair.apply(&target).expect("within tolerance").expect("same topology");
        assert_eq!(t.faces, welded.faces);
        assert_eq!(t.positions[2], target.positions[2]);
        // Already repaired, it passes as it is; another topology does not.
        assert_eq!(repair.apply(&t).expect("no weld to check").expect("repaired"), t);
        let mut other = target.clone();
        other.faces.swap(0, 1);
        assert!(repair.apply(&other).expect("no weld checked").is_none());
        // A seam that opens on the target is an error.
        let mut open = target.clone();
        open.positions[6].y += 0.01;
        assert!(repair.apply(&open).is_err());
    }

    #[test]
    fn a_body_without_coincident_vertices_or_inward_faces_passes_unchanged() {
        let mut m = split_octahedron();
        m.positions[6].x += 1e-3;
        m.positions[7].x += 1e-3;
        m.positions[8].x += 1e-3;
        m.positions[9].x += 1e-3;
        let (repair, same, _) = BodyRepair::of(&m, true).expect("repairs");
        assert!(repair.is_identity() && repair.report().is_none());
        assert!(same.is_none(), "nothing to repair");
        assert_eq!(repair.apply(&m).expect("ok").expect("same"), m);
    }
}
