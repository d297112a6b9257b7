use faer::Mat;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::Llt;
use gensim_mesh::Vec3;
use nalgebra::{Matrix3, UnitQuaternion};
use rayon::prelude::*;

use crate::arap_precompute::{ArapData, Role};
use crate::{ArapError, closest_rotation};

/// Rotations kept between solves (warm start of the local step).
#[derive(Debug, Clone)]
pub struct ArapState {
    pub rotations: Vec<UnitQuaternion<f64>>,
    /// Targets of the body-follow term, one per `data.follow` entry (set by the caller before
    /// a solve; they start at the rest positions).
    pub follow_targets: Vec<Vec3>,
    /// Soft contact pulls of the current step: (free index, weight, target), and the factor of
    /// the system with their weights on its diagonal (`None`: no contacts, `data.llt` is used).
    pub contacts: Vec<(u32, f64, Vec3)>,
    pub contact_llt: Option<Llt<usize, f64>>,
}

impl ArapState {
    pub fn new(data: &ArapData) -> Self {
        Self {
            rotations: vec![UnitQuaternion::identity(); data.n_vertices],
            follow_targets: data.follow.iter().map(|&(i, _)| data.rest[data.free[i as usize] as usize]).collect(),
            contacts: Vec::new(),
            contact_llt: None,
        }
    }

    /// Sets the contact pulls and factors the system for them (an empty list goes back to
    /// `data.llt`). When the pulled vertices and weights are those already set, only the
    /// targets change and nothing is refactored.
    pub fn set_contacts(&mut self, data: &ArapData, contacts: Vec<(u32, f64, Vec3)>) -> Result<(), ArapError> {
        let same = self.contacts.len() == contacts.len()
            && self.contacts.iter().zip(&contacts).all(|(a, b)| a.0 == b.0 && a.1 == b.1);
        if !same {
            let weights: Vec<(u32, f64)> = contacts.iter().map(|&(i, w, _)| (i, w)).collect();
            self.contact_llt = if contacts.is_empty() { None } else { data.factor_with_diagonal(&weights)? };
        }
        self.contacts = contacts;
        Ok(())
    }
}

/// Iterations of the polar-rotation refinement per local step (warm-started, so few are needed;
/// each one raises tr(Rᵀ A), so the energy still never increases).
const ROTATION_ITERATIONS: usize = 3;

/// Which energies [`arap_solve`] evaluates (each evaluation costs about a local step).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EnergyReport {
    None,
    /// After the last iteration only.
    Last,
    /// After every iteration.
    EveryIteration,
}

/// Runs `iterations` alternations of the local step (best rotation per vertex) and the global
/// step (one solve with the prefactored system) with the handles at `handle_positions`
/// (libigl's `arap_solve`). `x` holds the warm start on entry and the result on exit.
/// Returns the energy after the global steps `report` asks for; it never increases.
///
/// # Parameters
/// - `handle_positions`: in, one position per handle, in `data.handles` order.
/// - `x`: in/out, #V garment positions.
pub fn arap_solve(
    data: &ArapData,
    handle_positions: &[Vec3],
    x: &mut [Vec3],
    state: &mut ArapState,
    iterations: usize,
    report: EnergyReport,
) -> Result<Vec<f64>, ArapError> {
    if handle_positions.len() != data.handles.len() || x.len() != data.n_vertices {
        return Err(ArapError::Config(format!(
            "{} handle positions for {} handles, {} positions for {} vertices",
            handle_positions.len(),
            data.handles.len(),
            x.len(),
            data.n_vertices
        )));
    }
    for (&h, p) in data.handles.iter().zip(handle_positions) {
        x[h as usize] = *p;
    }
    let mut energies = Vec::with_capacity(iterations);
    for it in 0..iterations {
        local_step(data, x, state);
        global_step(data, x, state)?;
        carry_rigid_groups(data, x);
        if report == EnergyReport::EveryIteration || (report == EnergyReport::Last && it + 1 == iterations) {
            energies.push(arap_energy(data, x, &state.rotations));
        }
    }
    Ok(energies)
}

/// Per-face deformed-by-rest covariance `C_f = Σ_k w_k e_k ê_kᵀ`.
fn face_covariances(data: &ArapData, x: &[Vec3]) -> Vec<Matrix3<f64>> {
    data.faces
        .par_iter()
        .zip(&data.face_weights)
        .zip(&data.face_rest_edges)
        .map(|((t, w), rest)| {
            let mut c = Matrix3::zeros();
            for k in 0..3 {
                let e = x[t[(k + 1) % 3] as usize] - x[t[(k + 2) % 3] as usize];
                c += e * rest[k].transpose() * w[k];
            }
            c
        })
        .collect()
}

/// Spokes and rims: vertex v's rotation fits every edge of every face around v.
fn local_step(data: &ArapData, x: &[Vec3], state: &mut ArapState) {
    let cov = face_covariances(data, x);
    state.rotations.par_iter_mut().enumerate().for_each(|(v, q)| {
        let mut a = Matrix3::zeros();
        for &f in data.faces_of(v) {
            a += cov[f as usize];
        }
        closest_rotation(&a, q, ROTATION_ITERATIONS);
    });
}

fn global_step(data: &ArapData, x: &mut [Vec3], state: &ArapState) -> Result<(), ArapError> {
    let Some(llt) = state.contact_llt.as_ref().or(data.llt.as_ref()) else { return Ok(()) };
    let rot: Vec<Matrix3<f64>> = state.rotations.par_iter().map(|q| q.to_rotation_matrix().into_inner()).collect();
    // Face-averaged rotations: each face edge is fitted by the rotations of its three corners.
    let face_rot: Vec<Matrix3<f64>> =
        data.faces.par_iter().map(|t| (rot[t[0] as usize] + rot[t[1] as usize] + rot[t[2] as usize]) / 3.0).collect();
    let nf = data.free.len();
    let rows: Vec<Vec3> = data
        .free
        .par_iter()
        .enumerate()
        .map(|(i, &v)| {
            let mut b = Vec3::zeros();
            for &f in data.faces_of(v as usize) {
                let f = f as usize;
                let t = data.faces[f];
                let c = (0..3).find(|&k| t[k] == v).unwrap_or(0);
                let (k_plus, k_minus) = ((c + 2) % 3, (c + 1) % 3);
                b += face_rot[f] * data.face_rest_edges[f][k_plus] * data.face_weights[f][k_plus];
                b -= face_rot[f] * data.face_rest_edges[f][k_minus] * data.face_weights[f][k_minus];
            }
            let (s, e) = (data.free_handle_offsets[i] as usize, data.free_handle_offsets[i + 1] as usize);
            for &(h, w) in &data.free_handle[s..e] {
                b += x[data.handles[h as usize] as usize] * w;
            }
            b
        })
        .collect();
    let mut rhs = Mat::<f64>::zeros(nf, 3);
    for (i, b) in rows.iter().enumerate() {
        for k in 0..3 {
            rhs[(i, k)] = b[k];
        }
    }
    for (&(i, w), t) in data.follow.iter().zip(&state.follow_targets) {
        for k in 0..3 {
            rhs[(i as usize, k)] += w * t[k];
        }
    }
    if state.contact_llt.is_some() {
        for &(i, w, t) in &state.contacts {
            for k in 0..3 {
                rhs[(i as usize, k)] += w * t[k];
            }
        }
    }
    llt.solve_in_place(rhs.as_mut());
    for (i, &v) in data.free.iter().enumerate() {
        let p = Vec3::new(rhs[(i, 0)], rhs[(i, 1)], rhs[(i, 2)]);
        if !p.iter().all(|c| c.is_finite()) {
            return Err(ArapError::NonFinite { step: 0 });
        }
        x[v as usize] = p;
    }
    Ok(())
}

/// Components without handles follow the best rigid motion (Kabsch) of their anchor component.
fn carry_rigid_groups(data: &ArapData, x: &mut [Vec3]) {
    for g in &data.rigid_groups {
        let (rot, t) = kabsch(&g.anchor.iter().map(|&v| (data.rest[v as usize], x[v as usize])).collect::<Vec<_>>());
        for &v in &g.vertices {
            x[v as usize] = rot * data.rest[v as usize] + t;
        }
    }
}

/// Best rigid motion (R, t) taking the first points of `pairs` to the second (least squares).
pub fn kabsch(pairs: &[(Vec3, Vec3)]) -> (Matrix3<f64>, Vec3) {
    if pairs.is_empty() {
        return (Matrix3::identity(), Vec3::zeros());
    }
    let n = pairs.len() as f64;
    let ca = pairs.iter().map(|p| p.0).sum::<Vec3>() / n;
    let cb = pairs.iter().map(|p| p.1).sum::<Vec3>() / n;
    let mut a = Matrix3::zeros();
    for (p, q) in pairs {
        a += (q - cb) * (p - ca).transpose();
    }
    let r = crate::closest_rotation_svd(&a);
    (r, cb - r * ca)
}

/// Spokes-and-rims ARAP energy `Σ_f Σ_{v∈f} Σ_k w_k |e_k − R_v ê_k|²` (J·m⁻² in weight units).
pub fn arap_energy(data: &ArapData, x: &[Vec3], rotations: &[UnitQuaternion<f64>]) -> f64 {
    // Fixed chunks summed in order: the same value on every run, whatever the threads did.
    const CHUNK: usize = 1024;
    let partial: Vec<f64> = data
        .faces
        .par_chunks(CHUNK)
        .enumerate()
        .map(|(c, faces)| {
            let mut e = 0.0;
            for (i, t) in faces.iter().enumerate() {
                let f = c * CHUNK + i;
                for &v in t {
                    let r = rotations[v as usize];
                    for k in 0..3 {
                        let d = x[t[(k + 1) % 3] as usize] - x[t[(k + 2) % 3] as usize];
                        e += data.face_weights[f][k] * (d - r * data.face_rest_edges[f][k]).norm_squared();
                    }
                }
            }
            e
        })
        .collect();
    partial.iter().sum()
}

impl ArapData {
    /// Whether vertex `v` is prescribed (a handle).
    pub fn is_handle(&self, v: usize) -> bool {
        matches!(self.roles[v], Role::Handle(_))
    }
}
