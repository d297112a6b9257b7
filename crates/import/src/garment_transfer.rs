use gensim_mesh::{BodyQuery, Topology, TriMesh, Vec3, rotation_between};
use gensim_scene::{Affine, GarmentTemplate, Joint, MIN_CLEARANCE_M, Mannequin, find_pins, push_outside_of};
use nalgebra::Matrix3;

use crate::{AnnyBody, ImportError, anny_bone_of};

/// Smallest and largest accepted girth ratio between the bodies, per bone.
const GIRTH_RATIO: (f64, f64) = (0.6, 1.8);

fn distance_to_segment(p: &Vec3, a: &Vec3, b: &Vec3) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(&ab) / ab.norm_squared().max(1e-18)).clamp(0.0, 1.0);
    (p - (a + ab * t)).norm()
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    Some(v[v.len() / 2])
}

/// The mannequin joint that owns each Anny bone: its own when it is mapped, else its nearest
/// mapped ancestor (clavicles belong to the chest, fingers to the wrist, toes to the ankle).
fn owners(body: &AnnyBody) -> Vec<Option<Joint>> {
    let mut own = vec![None; body.n_bones()];
    for b in 0..body.n_bones() {
        own[b] = Joint::ALL
            .iter()
            .copied()
            .find(|j| anny_bone_of(*j) == body.bone_names[b])
            .or_else(|| body.parents[b].and_then(|p| own[p]));
    }
    own
}

/// Pushes vertices that are inside or too close to the body out along the normal by what they
/// lack, and relaxes the pushed region (uniform Laplacian, half steps) so that vertices that met
/// at one body point spread again; repeated a few times. Snapping straight to the closest point
/// collapses triangles where the garment passes through concave body regions.
fn push_out_and_relax(mesh: &mut TriMesh, q: &BodyQuery) -> Result<(), ImportError> {
    let topo = Topology::new(mesh);
    let n = mesh.n_vertices();
    let mut touched = vec![false; n];
    let want = 1.5 * MIN_CLEARANCE_M;
    for _ in 0..8 {
        let cps = q.closest_many(&mesh.positions)?;
        let mut any = false;
        for (v, c) in cps.iter().enumerate() {
            if c.signed_distance < want {
                mesh.positions[v] += c.normal * (want - c.signed_distance);
                touched[v] = true;
                any = true;
            }
        }
        if !any {
            break;
        }
        let mut region = touched.clone();
        for (v, _) in touched.iter().enumerate().filter(|(_, t)| **t) {
            for &w in topo.neighbours_of(v) {
                region[w as usize] = true;
            }
        }
        for _ in 0..2 {
            let old = mesh.positions.clone();
            for v in (0..n).filter(|&v| region[v]) {
                let nb = topo.neighbours_of(v);
                if nb.is_empty() {
                    continue;
                }
                let mean = nb.iter().map(|&w| old[w as usize]).sum::<Vec3>() / nb.len() as f64;
                mesh.positions[v] = old[v] * 0.5 + mean * 0.5;
            }
        }
    }
    Ok(())
}

/// Carries a garment fitted on the rest mannequin onto the rest pose of an Anny body (any rigged
/// body the joint map covers): each mannequin bone gets the map that aligns it with its Anny bone,
/// scales it by the ratio of bone lengths along the bone and by the ratio of median body radii
/// across it; garment vertices blend these maps with the skinning weights at their closest
/// mannequin point (as the LBS baseline does), then any vertex inside or closer than the minimum
/// clearance to the Anny body is pushed out along its normal. Pins are found again from the type.
pub fn transfer_garment(garment: &GarmentTemplate, body: &AnnyBody) -> Result<GarmentTemplate, ImportError> {
    let m = Mannequin::standard()?;
    let sk = &m.skeleton;
    let own = owners(body);
    let dominant = |w: &[f64; 4], j: &[u8; 4]| j[(0..4).max_by(|&a, &b| w[a].total_cmp(&w[b])).unwrap_or(0)] as usize;
    let maps: Vec<Affine> = Joint::ALL
        .iter()
        .map(|&j| {
            let b = body
                .index_of(anny_bone_of(j))
                .ok_or_else(|| ImportError::Invalid(format!("the body has no bone {}", anny_bone_of(j))))?;
            let (a0, b0) = (sk.joint(j), sk.tip(j));
            let (a1, b1) = (body.heads[b], body.tails[b]);
            let r0 = median(
                (0..m.mesh.n_vertices())
                    .filter(|&v| dominant(&m.weights.weights[v], &m.weights.joints[v]) == j.index())
                    .map(|v| distance_to_segment(&m.mesh.positions[v], &a0, &b0))
                    .collect(),
            );
            let r1 = median(
                (0..body.mesh.n_vertices())
                    .filter(|&v| own[dominant(&body.skin.weights[v], &body.skin.joints[v])] == Some(j))
                    .map(|v| distance_to_segment(&body.mesh.positions[v], &a1, &b1))
                    .collect(),
            );
            let rho = match (r0, r1) {
                (Some(r0), Some(r1)) if r0 > 1e-6 => (r1 / r0).clamp(GIRTH_RATIO.0, GIRTH_RATIO.1),
                _ => 1.0,
            };
            let (d0, d1) = ((b0 - a0).try_normalize(1e-9), (b1 - a1).try_normalize(1e-9));
            let (Some(d0), Some(d1)) = (d0, d1) else {
                return Ok(Affine { m: Matrix3::identity(), t: a1 - a0 });
            };
            let lambda = ((b1 - a1).norm() / (b0 - a0).norm()).clamp(0.3, 3.0);
            let along = d0 * d0.transpose();
            let scale = along * lambda + (Matrix3::identity() - along) * rho;
            let mm = rotation_between(&d0, &d1).matrix() * scale;
            Ok(Affine { m: mm, t: a1 - mm * a0 })
        })
        .collect::<Result<_, ImportError>>()?;
    let q = BodyQuery::new(&m.mesh)?;
    let closest = q.closest_many(&garment.mesh.positions)?;
    let positions: Vec<Vec3> = garment
        .mesh
        .positions
        .iter()
        .zip(&closest)
        .map(|(x, c)| {
            let t = m.mesh.faces[c.face as usize];
            (0..3).map(|k| m.weights.blended_map(t[k] as usize, &maps).apply(x) * c.bary[k]).sum()
        })
        .collect();
    let mut mesh: TriMesh = garment.mesh.with_positions(positions)?;
    let body_query = BodyQuery::new(&body.mesh)?;
    push_out_and_relax(&mut mesh, &body_query)?;
    push_outside_of(&mut mesh, &body_query)?;
    let pins = find_pins(garment.kind, &mesh);
    Ok(GarmentTemplate { kind: garment.kind, mesh, pins })
}
