use gensim_mesh::{TriMesh, Vec3};
use gensim_scene::{Affine, SkinWeights};
use nalgebra::UnitQuaternion;

use crate::{ImportError, Phenotype};

/// An Anny body of one phenotype in its rest A-pose, with its rig and skinning; posed by linear
/// blend skinning.
#[derive(Debug, Clone)]
pub struct AnnyBody {
    /// Metres, y up, facing +z, feet on y = 0.
    pub mesh: TriMesh,
    pub bone_names: Vec<String>,
    /// Parent of each bone (parents come first).
    pub parents: Vec<Option<usize>>,
    pub heads: Vec<Vec3>,
    pub tails: Vec<Vec3>,
    /// The four largest weights of each vertex, renormalised.
    pub skin: SkinWeights,
    pub phenotype: Phenotype,
}

impl AnnyBody {
    pub fn n_bones(&self) -> usize {
        self.bone_names.len()
    }

    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.bone_names.iter().position(|b| b == name)
    }

    /// Global rotations from local ones: G_b = G_parent · L_b. Rotations are about the bone head,
    /// in the world-aligned rest frame (rest = identity everywhere).
    pub fn globals_from_locals(&self, locals: &[UnitQuaternion<f64>]) -> Vec<UnitQuaternion<f64>> {
        let mut g = vec![UnitQuaternion::identity(); self.n_bones()];
        for b in 0..self.n_bones() {
            g[b] = match self.parents[b] {
                Some(p) => g[p] * locals[b],
                None => locals[b],
            };
        }
        g
    }

    /// Per-bone maps rest → posed for global rotations `global` (one per bone) and a root
    /// translation: the posed head p'_b = p'_parent + G_parent (h_b − h_parent) (root:
    /// h_root + translation), and x ↦ G_b (x − h_b) + p'_b, which is v' = Σ w · G · R⁻¹ · v with
    /// world-aligned rest frames.
    pub fn bone_transforms(
        &self,
        global: &[UnitQuaternion<f64>],
        root_translation: &Vec3,
    ) -> Result<Vec<Affine>, ImportError> {
        if global.len() != self.n_bones() {
            return Err(ImportError::Invalid(format!("{} rotations for {} bones", global.len(), self.n_bones())));
        }
        if !root_translation.iter().all(|x| x.is_finite())
            || !global.iter().all(|q| q.coords.iter().all(|x| x.is_finite()))
        {
            return Err(ImportError::Invalid("pose has non-finite values".into()));
        }
        let mut posed = vec![Vec3::zeros(); self.n_bones()];
        let mut out = Vec::with_capacity(self.n_bones());
        for b in 0..self.n_bones() {
            posed[b] = match self.parents[b] {
                Some(p) => posed[p] + global[p] * (self.heads[b] - self.heads[p]),
                None => self.heads[b] + root_translation,
            };
            let m = *global[b].to_rotation_matrix().matrix();
            out.push(Affine { m, t: posed[b] - m * self.heads[b] });
        }
        Ok(out)
    }

    /// The body posed by `transforms` (from [`AnnyBody::bone_transforms`]).
    pub fn posed(&self, transforms: &[Affine]) -> Result<TriMesh, ImportError> {
        let p = self.mesh.positions.iter().enumerate().map(|(v, x)| self.skin.blend(v, x, transforms)).collect();
        Ok(self.mesh.with_positions(p)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two bones along +y: a root at the origin and a child at y = 1; vertex 0 on the root,
    /// vertex 1 on the child, vertex 2 half and half.
    fn toy() -> AnnyBody {
        let mesh = TriMesh::new(
            vec![Vec3::new(0.1, 0.5, 0.0), Vec3::new(0.0, 1.5, 0.0), Vec3::new(0.0, 1.0, 0.1)],
            vec![[0, 1, 2]],
        )
        .expect("mesh");
        AnnyBody {
            mesh,
            bone_names: vec!["root".into(), "child".into()],
            parents: vec![None, Some(0)],
            heads: vec![Vec3::zeros(), Vec3::new(0.0, 1.0, 0.0)],
            tails: vec![Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, 2.0, 0.0)],
            skin: SkinWeights::from_dense(&[vec![1.0, 0.0], vec![0.0, 1.0], vec![0.5, 0.5]]),
            phenotype: Phenotype::default(),
        }
    }

    #[test]
    fn identity_pose_is_the_rest_mesh() {
        let b = toy();
        let t = b.bone_transforms(&b.globals_from_locals(&[UnitQuaternion::identity(); 2]), &Vec3::zeros()).expect("t");
        let p = b.posed(&t).expect("posed");
        for (a, r) in p.positions.iter().zip(&b.mesh.positions) {
            assert!((a - r).norm() < 1e-12);
        }
    }

    #[test]
    fn rotating_the_child_by_90_degrees_about_z_by_hand() {
        let b = toy();
        let q = UnitQuaternion::from_axis_angle(&Vec3::z_axis(), std::f64::consts::FRAC_PI_2);
        let t = b.bone_transforms(&b.globals_from_locals(&[UnitQuaternion::identity(), q]), &Vec3::zeros()).expect("t");
        let p = b.posed(&t).expect("posed");
        // Root-only vertex does not move; (0, 1.5) → head (0, 1) + Rz(90°)(0, 0.5) = (−0.5, 1).
        assert!((p.positions[0] - b.mesh.positions[0]).norm() < 1e-12);
        assert!((p.positions[1] - Vec3::new(-0.5, 1.0, 0.0)).norm() < 1e-12);
        // Half-half vertex at the joint: (0, 1, 0.1) maps to itself under both bones... except
        // its offset from the head, (0, 0, 0.1), lies on the rotation axis: unmoved.
        assert!((p.positions[2] - b.mesh.positions[2]).norm() < 1e-12);
    }

    #[test]
    fn a_root_translation_moves_everything() {
        let b = toy();
        let d = Vec3::new(0.0, -0.3, 0.2);
        let t = b.bone_transforms(&[UnitQuaternion::identity(); 2], &d).expect("t");
        let p = b.posed(&t).expect("posed");
        for (a, r) in p.positions.iter().zip(&b.mesh.positions) {
            assert!((a - r - d).norm() < 1e-12);
        }
        assert!(b.bone_transforms(&[UnitQuaternion::identity(); 1], &d).is_err());
        assert!(b.bone_transforms(&[UnitQuaternion::identity(); 2], &Vec3::new(f64::NAN, 0.0, 0.0)).is_err());
    }
}
