use faer::Side;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMat, Triplet};
use gensim_mesh::{Topology, TriMesh, Vec3, connected_components, cotan_weights};

use crate::ArapError;

/// Smallest cotangent used as an ARAP weight. Obtuse corners have negative cotangents, which
/// would make the energy indefinite (no monotone descent, possibly no Cholesky); they are
/// raised to this, so every edge weight is positive and the system is positive definite.
pub const ARAP_MIN_COT: f64 = 1e-3;

/// What a garment vertex is to the solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Unknown of the linear system (index into the free list).
    Free(u32),
    /// Prescribed position (index into the handle list).
    Handle(u32),
    /// In a component without handles: carried rigidly by group `g`.
    Rigid(u32),
}

/// A component without handles and the handle-bearing component that carries it rigidly.
#[derive(Debug, Clone)]
pub struct RigidGroup {
    pub vertices: Vec<u32>,
    /// Vertices of the nearest component that has handles.
    pub anchor: Vec<u32>,
}

/// Everything ARAP needs that does not change while the garment moves: rest geometry, weights,
/// the factored system (libigl's `arap_precompute`).
#[derive(Clone)]
pub struct ArapData {
    pub n_vertices: usize,
    pub roles: Vec<Role>,
    pub handles: Vec<u32>,
    pub free: Vec<u32>,
    pub rest: Vec<Vec3>,
    pub faces: Vec<[u32; 3]>,
    /// Weight of each face's edge opposite corner k: max(cot, ARAP_MIN_COT)/2.
    pub face_weights: Vec<[f64; 3]>,
    /// Rest edge vectors: edge k of face t goes from t[k+2] to t[k+1] (x̂[t[k+1]] − x̂[t[k+2]]).
    pub face_rest_edges: Vec<[Vec3; 3]>,
    pub vertex_face_offsets: Vec<u32>,
    pub vertex_faces: Vec<u32>,
    /// Per free vertex, its couplings to handles: (handle index, summed weight), CSR.
    pub free_handle_offsets: Vec<u32>,
    pub free_handle: Vec<(u32, f64)>,
    pub rigid_groups: Vec<RigidGroup>,
    /// Free vertices softly pulled toward a target (the body-follow term): (free index,
    /// weight), in the order of [`crate::ArapState::follow_targets`].
    pub follow: Vec<(u32, f64)>,
    /// Cholesky factor of L_FF + diag(follow weights) (absent when nothing is free).
    pub llt: Option<Llt<usize, f64>>,
    /// L_FF + diag(follow weights), its symbolic factorisation and the position of each
    /// diagonal entry in its values: what [`ArapData::factor_with_diagonal`] refactors.
    system: Option<System>,
}

/// The assembled system, its symbolic factorisation and the value slot of each diagonal entry.
type System = (SparseColMat<usize, f64>, SymbolicLlt<usize>, Vec<usize>);

/// Precomputes ARAP for a garment at rest with the given handle vertices (spokes-and-rims
/// energy, cotangent weights). Components of the garment that contain no handle are carried
/// rigidly by the nearest component that does.
///
/// # Parameters
/// - `rest`: in, the garment template (#V positions, #F faces).
/// - `handles`: in, garment vertices whose positions will be prescribed (deduplicated here).
pub fn arap_precompute(rest: &TriMesh, handles: &[u32]) -> Result<ArapData, ArapError> {
    arap_precompute_with(rest, handles, &[])
}

/// [`arap_precompute`] with a soft pull of some vertices toward targets given at solve time:
/// `follow` holds (vertex, weight ≥ 0) and adds Σ weight·|x_v − target_v|² to the energy
/// (weights in the units of the cotangent weights; handles and rigidly carried vertices are
/// skipped).
pub fn arap_precompute_with(rest: &TriMesh, handles: &[u32], follow: &[(u32, f64)]) -> Result<ArapData, ArapError> {
    rest.validate()?;
    let n = rest.n_vertices();
    let mut handle_list: Vec<u32> = handles.to_vec();
    handle_list.sort_unstable();
    handle_list.dedup();
    if let Some(&bad) = handle_list.iter().find(|&&h| h as usize >= n) {
        return Err(ArapError::BadHandle { index: bad, n_vertices: n });
    }
    if handle_list.is_empty() {
        return Err(ArapError::NoHandles { threshold_m: 0.0 });
    }
    let topo = Topology::new(rest);
    let (label, n_comp) = connected_components(n, &topo);
    let mut comp_has_handle = vec![false; n_comp];
    for &h in &handle_list {
        comp_has_handle[label[h as usize] as usize] = true;
    }
    let mut roles = vec![Role::Free(0); n];
    for (k, &h) in handle_list.iter().enumerate() {
        roles[h as usize] = Role::Handle(k as u32);
    }
    // Rigid groups: components without a handle, anchored to the component of the nearest handle.
    let mut rigid_groups = Vec::new();
    for (c, _) in comp_has_handle.iter().enumerate().filter(|(_, has)| !**has) {
        let vertices: Vec<u32> = (0..n as u32).filter(|&v| label[v as usize] as usize == c).collect();
        let centre = vertices.iter().map(|&v| rest.positions[v as usize]).sum::<Vec3>() / vertices.len() as f64;
        let nearest = handle_list
            .iter()
            .min_by(|&&a, &&b| {
                (rest.positions[a as usize] - centre).norm().total_cmp(&(rest.positions[b as usize] - centre).norm())
            })
            .copied()
            .unwrap_or(handle_list[0]);
        let anchor_comp = label[nearest as usize];
        let anchor = (0..n as u32).filter(|&v| label[v as usize] == anchor_comp).collect();
        for &v in &vertices {
            roles[v as usize] = Role::Rigid(rigid_groups.len() as u32);
        }
        rigid_groups.push(RigidGroup { vertices, anchor });
    }
    let mut free = Vec::new();
    for (v, role) in roles.iter_mut().enumerate() {
        if let Role::Free(_) = role {
            *role = Role::Free(free.len() as u32);
            free.push(v as u32);
        }
    }
    let cot = cotan_weights(rest);
    let face_weights: Vec<[f64; 3]> = cot.cot.iter().map(|c| c.map(|x| 0.5 * x.max(ARAP_MIN_COT))).collect();
    let face_rest_edges = rest_edges(&rest.positions, &rest.faces);
    // L_FF and the free–handle couplings.
    let mut triplets = Vec::new();
    let mut couplings: Vec<Vec<(u32, f64)>> = vec![Vec::new(); free.len()];
    for (t, w) in rest.faces.iter().zip(&face_weights) {
        for k in 0..3 {
            let (a, b) = (t[(k + 1) % 3] as usize, t[(k + 2) % 3] as usize);
            for (p, q) in [(a, b), (b, a)] {
                if let Role::Free(i) = roles[p] {
                    triplets.push(Triplet::new(i as usize, i as usize, w[k]));
                    match roles[q] {
                        Role::Free(j) => triplets.push(Triplet::new(i as usize, j as usize, -w[k])),
                        Role::Handle(h) => couplings[i as usize].push((h, w[k])),
                        Role::Rigid(_) => {}
                    }
                }
            }
        }
    }
    let mut follow_list = Vec::new();
    for &(v, w) in follow {
        if v as usize >= n || !(w.is_finite() && w >= 0.0) {
            return Err(ArapError::Config(format!("follow weight {w} of vertex {v} is not usable")));
        }
        if let Role::Free(i) = roles[v as usize]
            && w > 0.0
        {
            triplets.push(Triplet::new(i as usize, i as usize, w));
            follow_list.push((i, w));
        }
    }
    let mut free_handle_offsets = vec![0u32];
    let mut free_handle = Vec::new();
    for mut c in couplings {
        c.sort_by_key(|x| x.0);
        let mut merged: Vec<(u32, f64)> = Vec::with_capacity(c.len());
        for (h, w) in c {
            match merged.last_mut() {
                Some(last) if last.0 == h => last.1 += w,
                _ => merged.push((h, w)),
            }
        }
        free_handle.extend(merged);
        free_handle_offsets.push(free_handle.len() as u32);
    }
    let (llt, system) = if free.is_empty() {
        (None, None)
    } else {
        let nf = free.len();
        let a = SparseColMat::<usize, f64>::try_new_from_triplets(nf, nf, &triplets)
            .map_err(|e| ArapError::Factorisation(format!("{e:?}")))?;
        let sym =
            SymbolicLlt::try_new(a.symbolic(), Side::Lower).map_err(|e| ArapError::Factorisation(format!("{e:?}")))?;
        let llt = Llt::try_new_with_symbolic(sym.clone(), a.as_ref(), Side::Lower)
            .map_err(|e| ArapError::Factorisation(format!("{e:?}")))?;
        let diagonal = diagonal_slots(&a);
        (Some(llt), Some((a, sym, diagonal)))
    };
    Ok(ArapData {
        n_vertices: n,
        roles,
        handles: handle_list,
        free,
        rest: rest.positions.clone(),
        faces: rest.faces.clone(),
        face_weights,
        face_rest_edges,
        vertex_face_offsets: topo.face_offsets.clone(),
        vertex_faces: topo.incident_faces.clone(),
        free_handle_offsets,
        free_handle,
        rigid_groups,
        follow: follow_list,
        llt,
        system,
    })
}

/// Edge k of each face, from corner k+2 to corner k+1, at `positions`.
fn rest_edges(positions: &[Vec3], faces: &[[u32; 3]]) -> Vec<[Vec3; 3]> {
    faces
        .iter()
        .map(|t| std::array::from_fn(|k| positions[t[(k + 1) % 3] as usize] - positions[t[(k + 2) % 3] as usize]))
        .collect()
}

/// Index in `a`'s values of each diagonal entry (every free vertex has one: its edge weights
/// are positive).
fn diagonal_slots(a: &SparseColMat<usize, f64>) -> Vec<usize> {
    let (col_ptr, rows) = (a.symbolic().col_ptr(), a.symbolic().row_idx());
    (0..a.ncols()).map(|j| (col_ptr[j]..col_ptr[j + 1]).find(|&k| rows[k] == j).unwrap_or(col_ptr[j])).collect()
}

impl ArapData {
    /// The same weights, handles, factored system and rest edges (the template's), starting from
    /// `positions` (rigid groups are carried from there): a garment carried on from an earlier
    /// drape of it. The rest edges stay the template's so that stretch a drape holds is not
    /// taken as rest and handed on, growing from frame to frame.
    pub fn starting_at(&self, positions: &[Vec3]) -> Result<ArapData, ArapError> {
        if positions.len() != self.n_vertices {
            return Err(ArapError::Config(format!(
                "a rest shape of {} vertices for a garment of {}",
                positions.len(),
                self.n_vertices
            )));
        }
        if let Some(i) = positions.iter().position(|p| !p.iter().all(|v| v.is_finite())) {
            return Err(ArapError::Config(format!("rest position of vertex {i} is not finite")));
        }
        Ok(ArapData { rest: positions.to_vec(), ..self.clone() })
    }

    /// Factors the system with `extra` added to its diagonal: (free index, weight ≥ 0) pairs,
    /// the soft contact pulls of one step. Reuses the symbolic factorisation (the pattern does
    /// not change). `None` when nothing is free.
    pub fn factor_with_diagonal(&self, extra: &[(u32, f64)]) -> Result<Option<Llt<usize, f64>>, ArapError> {
        let Some((a, sym, diagonal)) = &self.system else { return Ok(None) };
        let mut a = a.clone();
        let values = a.val_mut();
        for &(i, w) in extra {
            let slot = diagonal.get(i as usize).ok_or_else(|| {
                ArapError::Config(format!("free index {i} out of range ({} free vertices)", self.free.len()))
            })?;
            values[*slot] += w;
        }
        Llt::try_new_with_symbolic(sym.clone(), a.as_ref(), Side::Lower)
            .map(Some)
            .map_err(|e| ArapError::Factorisation(format!("{e:?}")))
    }

    pub fn faces_of(&self, v: usize) -> &[u32] {
        &self.vertex_faces[self.vertex_face_offsets[v] as usize..self.vertex_face_offsets[v + 1] as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;
    use faer::linalg::solvers::Solve;

    /// A 4 × 4 grid of vertices in the XZ plane, two triangles per square.
    fn patch() -> TriMesh {
        let positions = (0..16).map(|i| Vec3::new((i % 4) as f64 * 0.1, 0.0, (i / 4) as f64 * 0.1)).collect();
        let mut faces = Vec::new();
        for r in 0..3u32 {
            for c in 0..3u32 {
                let v = r * 4 + c;
                faces.push([v, v + 4, v + 1]);
                faces.push([v + 1, v + 4, v + 5]);
            }
        }
        TriMesh::new(positions, faces).expect("valid")
    }

    #[test]
    fn refactoring_with_a_diagonal_matches_a_system_built_with_it() {
        let g = patch();
        let handles = [0, 1, 2, 3];
        let extra = [(9u32, 0.7), (14, 2.5)];
        let built = arap_precompute_with(&g, &handles, &extra).expect("precomputes");
        let plain = arap_precompute(&g, &handles).expect("precomputes");
        let to_free = |v: u32| match plain.roles[v as usize] {
            Role::Free(i) => (i, 0.0),
            _ => unreachable!("vertex {v} is free"),
        };
        let diag: Vec<(u32, f64)> = extra.iter().map(|&(v, w)| (to_free(v).0, w)).collect();
        let refactored = plain.factor_with_diagonal(&diag).expect("factors").expect("free vertices");
        let nf = plain.free.len();
        let rhs = Mat::<f64>::from_fn(nf, 3, |i, k| (i as f64 * 0.37 + k as f64).sin());
        let (mut a, mut b) = (rhs.clone(), rhs.clone());
        built.llt.as_ref().expect("factored").solve_in_place(a.as_mut());
        refactored.solve_in_place(b.as_mut());
        let unchanged = {
            let mut c = rhs.clone();
            plain.llt.as_ref().expect("factored").solve_in_place(c.as_mut());
            c
        };
        let diff = (0..nf).flat_map(|i| (0..3).map(move |k| (i, k))).map(|(i, k)| (a[(i, k)] - b[(i, k)]).abs());
        assert!(diff.fold(0.0, f64::max) < 1e-12);
        // The extra weights did change the system.
        assert!((0..nf).any(|i| (unchanged[(i, 0)] - b[(i, 0)]).abs() > 1e-6));
        assert!(matches!(plain.factor_with_diagonal(&[(nf as u32, 1.0)]), Err(ArapError::Config(_))));
    }

    #[test]
    fn a_new_start_keeps_the_system_and_the_rest_edges() {
        let g = patch();
        let data = arap_precompute(&g, &[0, 1, 2, 3]).expect("precomputes");
        // The patch bent up along x, as a drape of it might be.
        let bent: Vec<Vec3> = g.positions.iter().map(|p| Vec3::new(p.x, (p.x * 7.0).sin() * 0.05, p.z)).collect();
        let carried = data.starting_at(&bent).expect("carries");
        assert_eq!((carried.handles.clone(), carried.free.clone()), (data.handles.clone(), data.free.clone()));
        assert_eq!(carried.face_weights, data.face_weights);
        assert_eq!(carried.rest, bent);
        assert_eq!(carried.face_rest_edges, data.face_rest_edges);
        assert!(matches!(data.starting_at(&bent[1..]), Err(ArapError::Config(_))));
        let mut broken = bent.clone();
        broken[5].y = f64::NAN;
        assert!(matches!(data.starting_at(&broken), Err(ArapError::Config(_))));
    }
}
