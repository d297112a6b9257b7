use std::sync::OnceLock;

use gensim_mesh::{Topology, TriMesh, Vec3, rotation_between};
use nalgebra::{Matrix3, UnitQuaternion};

use crate::body_field::{BodyField, girth_factors};
use crate::marching_tetrahedra::marching_tetrahedra;
use crate::surface_relax::relax;
use crate::{Affine, BodyShape, Joint, N_JOINTS, Pose, SceneError, Skeleton, SkinWeights};

/// The procedural, posable mannequin: one canonical rest mesh (A-pose, default shape) with
/// skinning weights. Every shape and pose is a deformation of that mesh, so all bodies share
/// its topology vertex for vertex.
#[derive(Debug, Clone)]
pub struct Mannequin {
    /// The shape the canonical mesh was built for (`BodyShape::default()`).
    pub shape: BodyShape,
    pub skeleton: Skeleton,
    /// Canonical rest mesh: closed, manifold, genus 0.
    pub mesh: TriMesh,
    pub weights: SkinWeights,
    /// The implicit body the mesh was extracted from.
    pub field: BodyField,
}

/// Grid spacing of the canonical mesh: gives about 11k vertices.
const CANONICAL_SPACING_M: f64 = 0.025;

/// Half-width of the weight blend around each joint, metres at 1.75 m (index = joint).
fn blend_length(j: Joint) -> f64 {
    use Joint::*;
    match j {
        Pelvis => 0.0,
        Spine | Chest => 0.09,
        Neck => 0.04,
        Head => 0.04,
        LShoulder | RShoulder => 0.06,
        LElbow | RElbow => 0.045,
        LWrist | RWrist => 0.03,
        LHip | RHip => 0.08,
        LKnee | RKnee => 0.055,
        LAnkle | RAnkle => 0.04,
    }
}

static STANDARD: OnceLock<Result<Mannequin, String>> = OnceLock::new();

impl Mannequin {
    /// The standard mannequin, built once per process (about 11k vertices).
    pub fn standard() -> Result<&'static Mannequin, SceneError> {
        STANDARD
            .get_or_init(|| Mannequin::build(CANONICAL_SPACING_M).map_err(|e| e.to_string()))
            .as_ref()
            .map_err(|e| SceneError::Extraction(e.clone()))
    }

    /// Builds the canonical mesh by marching tetrahedra on the implicit body with grid spacing
    /// `spacing_m`, relaxes it, and computes skinning weights.
    pub fn build(spacing_m: f64) -> Result<Self, SceneError> {
        if !(spacing_m.is_finite() && (0.004..=0.05).contains(&spacing_m)) {
            return Err(SceneError::Invalid(format!("mannequin grid spacing {spacing_m} m is outside [0.004, 0.05]")));
        }
        let shape = BodyShape::default();
        let skeleton = Skeleton::rest(&shape);
        let field = BodyField::new(&shape);
        let (lo, hi) = field.bounds(2.0 * spacing_m);
        let f = |p: &Vec3| field.eval(p);
        let mut raw = marching_tetrahedra(lo, hi, spacing_m, &f).cleaned(true);
        relax(&mut raw, &f, None, 8, 1e-4);
        let mesh = TriMesh::new(raw.positions, raw.faces)?;
        let weights = skin_weights(&mesh, &field, &skeleton);
        Ok(Self { shape, skeleton, mesh, weights, field })
    }

    /// Per-joint affine maps from the canonical rest body to the body of `shape` in `pose`.
    pub fn bone_transforms(&self, shape: &BodyShape, pose: &Pose) -> Result<[Affine; N_JOINTS], SceneError> {
        shape.validate()?;
        let rot = pose.rotations()?;
        if !pose.root_translation_m.iter().all(|x| x.is_finite()) {
            return Err(SceneError::Invalid("root translation is not finite".into()));
        }
        let target = Skeleton::rest(shape);
        let g0 = girth_factors(&self.shape);
        let g1 = girth_factors(shape);
        let (global_rot, global_pos) = forward_kinematics(&target, &rot, &Vec3::from(pose.root_translation_m));
        Ok(std::array::from_fn(|i| {
            let j = Joint::ALL[i];
            // Shape: map the canonical bone onto the target bone (length along it, girth across).
            let (a0, b0) = (self.skeleton.joints[i], self.skeleton.tips[i]);
            let (a1, b1) = (target.joints[i], target.tips[i]);
            let (d0, d1) = ((b0 - a0).normalize(), (b1 - a1).normalize());
            let lambda = (b1 - a1).norm() / (b0 - a0).norm();
            let k = girth_index(j);
            let rho = g1[k] / g0[k];
            let along = d0 * d0.transpose();
            let scale = along * lambda + (Matrix3::identity() - along) * rho;
            let align = rotation_between(&d0, &d1);
            let m_shape = align.matrix() * scale;
            // Pose: rotate about the target joint and move it where kinematics puts it.
            let q = global_rot[i].to_rotation_matrix();
            let m = q.matrix() * m_shape;
            Affine { m, t: global_pos[i] - m * a0 }
        }))
    }

    /// Joint positions of `shape` in `pose`.
    pub fn posed_joints(&self, shape: &BodyShape, pose: &Pose) -> Result<[Vec3; N_JOINTS], SceneError> {
        shape.validate()?;
        let rot = pose.rotations()?;
        Ok(forward_kinematics(&Skeleton::rest(shape), &rot, &Vec3::from(pose.root_translation_m)).1)
    }

    /// The body mesh of `shape` in `pose` (same topology as [`Mannequin::mesh`]).
    pub fn body(&self, shape: &BodyShape, pose: &Pose) -> Result<TriMesh, SceneError> {
        let t = self.bone_transforms(shape, pose)?;
        let positions = self.mesh.positions.iter().enumerate().map(|(v, x)| self.weights.blend(v, x, &t)).collect();
        Ok(self.mesh.with_positions(positions)?)
    }
}

fn girth_index(j: Joint) -> usize {
    use Joint::*;
    match j {
        Chest => 0,
        Spine => 1,
        Pelvis => 2,
        LShoulder | LElbow | LWrist | RShoulder | RElbow | RWrist => 3,
        LHip | LKnee | LAnkle | RHip | RKnee | RAnkle => 4,
        Neck | Head => 5,
    }
}

/// Global rotations and positions of the joints: `Q_j = Q_parent · R_j`,
/// `P_j = P_parent + Q_parent (J_j − J_parent)`, root at `J_0 + translation`.
fn forward_kinematics(
    rest: &Skeleton,
    local: &[UnitQuaternion<f64>; N_JOINTS],
    translation: &Vec3,
) -> ([UnitQuaternion<f64>; N_JOINTS], [Vec3; N_JOINTS]) {
    let mut q = [UnitQuaternion::identity(); N_JOINTS];
    let mut p = [Vec3::zeros(); N_JOINTS];
    for j in Joint::ALL {
        let i = j.index();
        match j.parent() {
            None => {
                q[i] = local[i];
                p[i] = rest.joints[i] + translation;
            }
            Some(par) => {
                let pi = par.index();
                q[i] = q[pi] * local[i];
                p[i] = p[pi] + q[pi] * (rest.joints[i] - rest.joints[pi]);
            }
        }
    }
    (q, p)
}

/// Skinning weights: each vertex belongs to the bone of its nearest body part; around each
/// joint the weight passes linearly from parent to child over ±`blend_length` along the child
/// bone; then four rounds of neighbour averaging smooth the seams.
fn skin_weights(mesh: &TriMesh, field: &BodyField, sk: &Skeleton) -> SkinWeights {
    let n = mesh.n_vertices();
    let s = field.scale;
    let children = |b: Joint| Joint::ALL.iter().copied().filter(move |c| c.parent() == Some(b));
    let mut rows: Vec<Vec<f64>> = vec![vec![0.0; N_JOINTS]; n];
    for (v, x) in mesh.positions.iter().enumerate() {
        let bone = field.parts[field.nearest_part(x)].bone;
        let mut own = 1.0;
        // Towards the parent at this bone's own joint.
        if let Some(par) = bone.parent() {
            let bl = blend_length(bone) * s;
            let d = (sk.tip(bone) - sk.joint(bone)).normalize();
            let t = (x - sk.joint(bone)).dot(&d);
            let w_own = (0.5 + 0.5 * t / bl).clamp(0.0, 1.0);
            rows[v][par.index()] += own * (1.0 - w_own);
            own *= w_own;
        }
        // Towards the nearest child at the far end of this bone.
        if let Some(child) =
            children(bone).min_by(|a, b| (x - sk.joint(*a)).norm().total_cmp(&(x - sk.joint(*b)).norm()))
        {
            let bl = blend_length(child) * s;
            let d = (sk.tip(child) - sk.joint(child)).normalize();
            let t = (x - sk.joint(child)).dot(&d);
            let w_child = (0.5 + 0.5 * t / bl).clamp(0.0, 1.0);
            rows[v][child.index()] += own * w_child;
            own *= 1.0 - w_child;
        }
        rows[v][bone.index()] += own;
    }
    let topo = Topology::new(mesh);
    for _ in 0..4 {
        let old = rows.clone();
        for (v, row) in rows.iter_mut().enumerate() {
            let nb = topo.neighbours_of(v);
            for (j, r) in row.iter_mut().enumerate() {
                let mean = nb.iter().map(|&w| old[w as usize][j]).sum::<f64>() / nb.len().max(1) as f64;
                *r = 0.5 * old[v][j] + 0.5 * mean;
            }
        }
    }
    SkinWeights::from_dense(&rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rest_pose_of_the_canonical_shape_is_the_identity() {
        let m = Mannequin::standard().expect("mannequin builds");
        let body = m.body(&BodyShape::default(), &Pose::rest()).expect("pose");
        for (a, b) in body.positions.iter().zip(&m.mesh.positions) {
            assert!((a - b).norm() < 1e-9);
        }
        assert!((7_000..=15_000).contains(&m.mesh.n_vertices()), "{} vertices", m.mesh.n_vertices());
    }

    #[test]
    fn one_rotated_knee_moves_only_the_leg_below_it() {
        let m = Mannequin::standard().expect("mannequin builds");
        let mut pose = Pose::rest();
        pose.rotations_deg.insert("l_knee".into(), [60.0, 0.0, 0.0]);
        let body = m.body(&BodyShape::default(), &pose).expect("pose");
        let knee = m.skeleton.joint(Joint::LKnee);
        for (a, b) in body.positions.iter().zip(&m.mesh.positions) {
            let moved = (a - b).norm() > 1e-9;
            if moved {
                assert!(b.x > 0.0 && b.y < knee.y + 0.15, "vertex at {b:?} moved");
            }
        }
    }
}

#[cfg(test)]
mod topology_tests {
    use super::*;
    use gensim_mesh::manifold_report;

    #[test]
    fn canonical_mesh_is_a_closed_sphere() {
        let m = Mannequin::standard().expect("mannequin builds");
        let r = manifold_report(&m.mesh, &Topology::new(&m.mesh));
        eprintln!("{} vertices, {r:?}", m.mesh.n_vertices());
        assert!(r.is_watertight(), "{r:?}");
        assert_eq!(r.euler_characteristic, 2);
    }
}
