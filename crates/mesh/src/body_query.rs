use std::cell::Cell;
use std::sync::OnceLock;
use std::sync::atomic::AtomicU8;
use std::sync::atomic::Ordering::Relaxed;

use rayon::prelude::*;

use crate::cell_order::cell_order;
use crate::closest_point_on_triangle::{TriangleFeature, closest_point_on_triangle};
use crate::face_bounds::{FaceBounds, LANES, face_data};
use crate::face_bvh::FaceBvh;
use crate::face_geometry::safe_normalize;
use crate::tri_mesh::bounding_box;
use crate::{MeshError, TriMesh, Vec3, WindingTree, face_normals};

/// The closest point of a body surface to a query point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosestPoint {
    /// Closest point on the surface.
    pub point: Vec3,
    /// Face that holds it, and its barycentric weights there.
    pub face: u32,
    pub bary: [f64; 3],
    /// Outward unit pseudo-normal of the feature (face, edge or vertex) the point lies on
    /// (Bærentzen & Aanæs 2005): its sign test is exact on a closed, consistently oriented mesh.
    pub normal: Vec3,
    /// Distance to the surface, negative inside the body.
    pub signed_distance: f64,
}

/// Closest-point, signed-distance and inside queries against one body mesh.
///
/// The fast path is an exact search over a uniform grid of triangle references for points whose
/// grid cell holds faces, and over a bounding-volume hierarchy of the faces for the others
/// (where rings of grid cells would visit many empty ones); both reject faces by an f32 lower
/// bound (plane and disc, four faces at a time: [`FaceBounds`]) before the exact test, and take
/// the sign from angle-weighted pseudo-normals.
/// [`BodyQuery::closest_many_parry`] answers through parry3d's BVH (built lazily), as the
/// reference and the benchmark baseline. [`BodyQuery::near`] builds the structures over only
/// the part of a body near some points, and stays exact (see there).
pub struct BodyQuery {
    positions: Vec<Vec3>,
    faces: Vec<[u32; 3]>,
    face_normal: Vec<Vec3>,
    /// Angle-weighted vertex pseudo-normals.
    vertex_normal: Vec<Vec3>,
    /// The faces around each vertex, in face order (CSR: vertex v's are
    /// `around[around_start[v]..around_start[v + 1]]`), for the edge pseudo-normals, found
    /// only for the answers that lie on an edge (see [`BodyQuery::edge_normal`]).
    around_start: Vec<u32>,
    around: Vec<u32>,
    grid: Grid,
    /// The f32 copies (face bounds, BVH boxes) hold coordinates relative to this point, the
    /// body's box centre, so that they keep f32's precision wherever the body stands.
    origin: Vec3,
    /// Built on the first query far from the surface: the tree and its leaves' rejection data.
    bvh: OnceLock<FarIndex>,
    parry: OnceLock<Option<parry3d::shape::TriMesh>>,
    /// Built on the first winding-number query, over the whole body.
    winding: OnceLock<WindingTree>,
    /// Per whole-body face, whether it is on the outer surface (`OUTER`), buried in another
    /// part (`BURIED`) or not yet tested: [`BodyQuery::outer_faces_near`] tests each face once.
    outer: OnceLock<Vec<AtomicU8>>,
    /// Set when the structures hold only the faces near a box ([`BodyQuery::near`]).
    cull: Option<Cull>,
}

/// States of [`BodyQuery`]'s per-face outer-surface cache.
const UNTESTED: u8 = 0;
const OUTER: u8 = 1;
const BURIED: u8 = 2;

/// A culled query: the faces kept, the box they were kept for, and the whole body for the
/// answers the kept faces cannot vouch for.
struct Cull {
    /// Body face index of each kept face.
    face_ids: Vec<u32>,
    lo: Vec3,
    hi: Vec3,
    body: TriMesh,
    full: OnceLock<Option<Box<BodyQuery>>>,
}

struct Grid {
    origin: Vec3,
    cell: f64,
    dims: [usize; 3],
    /// Each face's corners (one read for an exact test instead of its indices and then three
    /// positions), for the grid and the BVH alike; here because it is built with the grid, on
    /// the second core.
    tris: Vec<[Vec3; 3]>,
    /// CSR over cells (x fastest): cell c holds blocks start[c]..start[c+1] of `bounds`.
    start: Vec<u32>,
    bounds: FaceBounds,
    /// Per cell, a face of the nearest non-empty cell (6-neighbour BFS): a first upper bound.
    hint: Vec<u32>,
    /// Per cell, its BFS step count from the nearest non-empty cell (saturating).
    level: Vec<u8>,
}

/// Points whose home cell is more than this many BFS steps from a non-empty cell (or outside
/// the grid by more than this many cells) are searched through the BVH. 0 (every point whose
/// cell is empty) measured faster than 1 for points up to 5 cm off a body (`gensim bench
/// query`: band 10.0–12.0 ms against 13.0–13.4 ms, interleaved runs, 2026-12-15).
const GRID_LEVELS: u8 = 0;

/// A search bounded to this many grid cells runs on the grid even from an empty cell.
const BOUNDED_GRID_CELLS: f64 = 2.0;

impl BodyQuery {
    /// Precomputes normals and the grid. The body is validated; it should be closed and
    /// consistently oriented for signs to be meaningful (see [`crate::manifold_report`]).
    pub fn new(body: &TriMesh) -> Result<Self, MeshError> {
        if body.positions.is_empty() || body.faces.is_empty() {
            return Err(MeshError::EmptyBody);
        }
        body.validate()?;
        let face_normal = face_normals(body);
        let (lo, hi) = bounding_box(&body.positions);
        let origin = (lo + hi) * 0.5;
        // The vertex pseudo-normals on one core, the grid on the other (its parallel parts take
        // both once the normals are done).
        let ((vertex_normal, (around_start, around)), grid) =
            rayon::join(|| pseudo_normals(body, &face_normal), || Grid::new(body, &face_normal, &origin));
        Ok(Self {
            positions: body.positions.clone(),
            faces: body.faces.clone(),
            face_normal,
            vertex_normal,
            around_start,
            around,
            grid,
            origin,
            bvh: OnceLock::new(),
            parry: OnceLock::new(),
            winding: OnceLock::new(),
            outer: OnceLock::new(),
            cull: None,
        })
    }

    /// A query over only the faces of `body` that come within `margin` of the bounding box of
    /// `points` (the garment, say): cheaper to build when the rest of the body is far away.
    /// Answers are those of [`BodyQuery::new`] on the whole body, face indices included: an
    /// answer at distance d from a query point p is exact when the ball of radius d around p
    /// lies inside the box grown by `margin` (every face that could be closer is kept);
    /// otherwise that query is answered again by the whole body (built on first need).
    pub fn near(body: &TriMesh, points: &[Vec3], margin: f64) -> Result<Self, MeshError> {
        body.validate()?;
        check_queries(points)?;
        if points.is_empty() || !margin.is_finite() {
            return Self::new(body);
        }
        let (lo, hi) = bounding_box(points);
        let m = Vec3::repeat(margin.max(0.0));
        let (lo, hi) = (lo - m, hi + m);
        let face_ids: Vec<u32> = (0..body.n_faces() as u32)
            .filter(|&f| {
                let (a, b) = bounding_box(&body.triangle(f as usize));
                (0..3).all(|k| a[k] <= hi[k] && b[k] >= lo[k])
            })
            .collect();
        if face_ids.is_empty() || face_ids.len() * 10 > body.n_faces() * 9 {
            return Self::new(body);
        }
        let mut index = vec![u32::MAX; body.n_vertices()];
        let mut positions = Vec::new();
        let faces: Vec<[u32; 3]> = face_ids
            .iter()
            .map(|&f| {
                body.faces[f as usize].map(|v| {
                    if index[v as usize] == u32::MAX {
                        index[v as usize] = positions.len() as u32;
                        positions.push(body.positions[v as usize]);
                    }
                    index[v as usize]
                })
            })
            .collect();
        let mut q = Self::new(&TriMesh::new(positions, faces)?)?;
        q.cull = Some(Cull { face_ids, lo, hi, body: body.clone(), full: OnceLock::new() });
        Ok(q)
    }

    /// Whether an answer (`found`: distance of the best kept face, `None` if none within
    /// `max_dist`) for `p` is the whole body's answer.
    fn vouched(&self, p: &Vec3, found: Option<f64>, max_dist: f64) -> bool {
        let Some(c) = &self.cull else { return true };
        // Distance from p to the outside of the box (negative when p is outside it).
        let inner = (0..3).map(|k| (p[k] - c.lo[k]).min(c.hi[k] - p[k])).fold(f64::INFINITY, f64::min);
        found.unwrap_or(max_dist) <= inner
    }

    /// The query over the whole body (itself when not culled).
    fn full(&self) -> Result<&BodyQuery, MeshError> {
        let Some(c) = &self.cull else { return Ok(self) };
        match c.full.get_or_init(|| Self::new(&c.body).ok().map(Box::new)) {
            Some(q) => Ok(q),
            // The body was validated when the culled query was built; report what failed.
            None => Err(Self::new(&c.body).err().unwrap_or(MeshError::EmptyBody)),
        }
    }

    pub fn n_faces(&self) -> usize {
        self.faces.len()
    }

    /// Closest point to `p` (which must be finite).
    pub fn closest(&self, p: &Vec3) -> ClosestPoint {
        let c = self.closest_one(p);
        if self.vouched(p, Some(c.signed_distance.abs()), f64::INFINITY) {
            return c;
        }
        match self.full() {
            Ok(full) => full.closest(p),
            Err(_) => c,
        }
    }

    /// Closest points for many points, in parallel. Errors on a non-finite point.
    pub fn closest_many(&self, points: &[Vec3]) -> Result<Vec<ClosestPoint>, MeshError> {
        self.closest_many_from(points, None)
    }

    /// [`BodyQuery::closest_many`] with a face per point that is probably near its answer (the
    /// answer of a nearby earlier query, say: where the point was before it moved). The hint
    /// only gives the search a first upper bound, so the answers are those of `closest_many`
    /// (measured gain: about 5 % on points moved by up to 1 mm, `gensim bench query`; the
    /// rejection bounds, not the first bound, decide most of the work). A hint out of range (or
    /// any hint on a culled query, whose face numbering is the whole body's) is ignored.
    pub fn closest_many_hinted(&self, points: &[Vec3], hints: &[u32]) -> Result<Vec<ClosestPoint>, MeshError> {
        if hints.len() != points.len() {
            return Err(MeshError::HintCount { points: points.len(), hints: hints.len() });
        }
        self.closest_many_from(points, self.cull.is_none().then_some(hints))
    }

    /// The unbounded searches' answers (which always find a face: the mesh is not empty), those
    /// a culled query cannot vouch for answered again by the whole body.
    fn closest_many_from(&self, points: &[Vec3], hints: Option<&[u32]>) -> Result<Vec<ClosestPoint>, MeshError> {
        let mut out = self.answers(points, f64::INFINITY, hints, |p, hit| match hit {
            Some(h) => self.answer(p, h),
            None => self.on_face(p, 0),
        })?;
        let redo = self.unvouched(points, f64::INFINITY, |i| Some(out[i].signed_distance.abs()));
        if !redo.is_empty() {
            let again = self.full()?.closest_many(&redo.iter().map(|&i| points[i]).collect::<Vec<_>>())?;
            for (i, a) in redo.into_iter().zip(again) {
                out[i] = a;
            }
        }
        Ok(out)
    }

    /// Parallel grid searches in grid-cell order, each rayon job under its thread's stamps; then
    /// `make(point, hit)` in the caller's order makes each point's answer (in parallel), so the
    /// answers are built once, where they are returned.
    fn answers<T: Send>(
        &self,
        points: &[Vec3],
        max_dist: f64,
        hints: Option<&[u32]>,
        make: impl Fn(&Vec3, &Option<Hit>) -> T + Sync,
    ) -> Result<Vec<T>, MeshError> {
        check_queries(points)?;
        // Visit the points in grid-cell order (z-slabs, then rows): neighbouring queries touch the
        // same cells and faces, so the cell lists stay in cache whatever order the caller uses.
        let g = &self.grid;
        let cells: Vec<u32> = points.par_iter().with_min_len(1024).map(|p| g.index(g.cell_of(p)) as u32).collect();
        let order = cell_order(&cells, g.dims.iter().product());
        // Each rayon job of points runs under its thread's stamps (see `Stamps`).
        let hits: Vec<Option<Hit>> = order
            .par_iter()
            .with_min_len(STAMP_CHUNK)
            .map_init(
                || (StampGuard::take(), u32::MAX, usize::MAX),
                |(s, last_cell, last_face), &(cell, i)| {
                    let tick = s.0.next(self.faces.len());
                    let p = &points[i as usize];
                    let hint = hints.map(|h| h[i as usize] as usize).filter(|&f| f < self.faces.len());
                    // The previous point's answer when it was in the same cell: nearby, so
                    // probably near this point's answer too.
                    let previous = (cell == *last_cell && *last_face != usize::MAX).then_some(*last_face);
                    let hit = self.grid_search(p, &mut s.0.stamp, tick, max_dist, hint, previous);
                    (*last_cell, *last_face) = (cell, hit.map_or(usize::MAX, |h| h.face));
                    hit
                },
            )
            .collect();
        // Back to the caller's order: each point's position in the visit order, then a gather.
        let mut at = vec![0u32; points.len()];
        for (k, &(_, i)) in order.iter().enumerate() {
            at[i as usize] = k as u32;
        }
        Ok(at.par_iter().zip(points).with_min_len(1024).map(|(&k, p)| make(p, &hits[k as usize])).collect())
    }

    /// The points whose answers (`found(i)`: point i's distance, `None` when nothing was found
    /// within `max_dist`) a culled query cannot vouch for; none when not culled.
    fn unvouched(&self, points: &[Vec3], max_dist: f64, found: impl Fn(usize) -> Option<f64>) -> Vec<usize> {
        if self.cull.is_none() {
            return Vec::new();
        }
        (0..points.len()).filter(|&i| !self.vouched(&points[i], found(i), max_dist)).collect()
    }

    /// Closest points for the points within `max_dist` of the surface (exact), `None` for the
    /// others. Much cheaper than [`BodyQuery::closest_many`] for points far from the body.
    pub fn closest_many_within(&self, points: &[Vec3], max_dist: f64) -> Result<Vec<Option<ClosestPoint>>, MeshError> {
        let max_dist = if max_dist.is_nan() { 0.0 } else { max_dist.max(0.0) };
        let mut out = self.answers(points, max_dist, None, |p, hit| hit.as_ref().map(|h| self.answer(p, h)))?;
        let redo = self.unvouched(points, max_dist, |i| out[i].map(|c| c.signed_distance.abs()));
        if !redo.is_empty() {
            let again =
                self.full()?.closest_many_within(&redo.iter().map(|&i| points[i]).collect::<Vec<_>>(), max_dist)?;
            for (i, a) in redo.into_iter().zip(again) {
                out[i] = a;
            }
        }
        Ok(out)
    }

    /// Whether each point is inside the body by its generalised winding number ([`WindingTree`]),
    /// which, unlike the closest feature's sign, holds where the body passes through itself.
    pub fn inside_many(&self, points: &[Vec3]) -> Result<Vec<bool>, MeshError> {
        check_queries(points)?;
        let tree = self.winding_tree();
        Ok(tree.winding_numbers(points).into_iter().map(|w| w > 0.5).collect())
    }

    /// The whole body's positions and faces (those of the body a culled query was cut from).
    fn whole(&self) -> (&[Vec3], &[[u32; 3]]) {
        match &self.cull {
            Some(c) => (&c.body.positions, &c.body.faces),
            None => (&self.positions, &self.faces),
        }
    }

    fn winding_tree(&self) -> &WindingTree {
        self.winding.get_or_init(|| {
            let (positions, faces) = self.whole();
            WindingTree::new(positions, faces)
        })
    }

    /// Builds the winding-number tree now (it is otherwise built on the first inside query).
    pub fn prepare_inside_queries(&self) {
        self.winding_tree();
    }

    /// The faces of the outer surface of the body near `points` (whole-body face indices): those
    /// that come within `radius` of one of them (by bounding box) and are not buried in another
    /// part of the body (just in front of the face's centroid is outside by winding number).
    pub fn outer_faces_near(&self, points: &[Vec3], radius: f64) -> Result<Vec<u32>, MeshError> {
        check_queries(points)?;
        if points.is_empty() || radius.is_nan() || radius <= 0.0 {
            return Ok(Vec::new());
        }
        let (positions, faces) = self.whole();
        let key = |p: &Vec3| p.map(|c| (c / radius).floor() as i64);
        let mut cells: rustc_hash::FxHashMap<[i64; 3], Vec<Vec3>> = rustc_hash::FxHashMap::default();
        for p in points {
            cells.entry(key(p).into()).or_default().push(*p);
        }
        // The points' own box: a face's box apart from it needs no cell lookups (a few inside
        // vertices are usually in one place).
        let (all_lo, all_hi) = bounding_box(points);
        let near: Vec<u32> = (0..faces.len() as u32)
            .into_par_iter()
            .filter(|&f| {
                let (lo, hi) = bounding_box(&faces[f as usize].map(|v| positions[v as usize]));
                let (lo, hi) = (lo - Vec3::repeat(radius), hi + Vec3::repeat(radius));
                if (0..3).any(|a| hi[a] < all_lo[a] || lo[a] > all_hi[a]) {
                    return false;
                }
                let within = |p: &Vec3| (0..3).all(|a| p[a] >= lo[a] && p[a] <= hi[a]);
                let (a, b) = (key(&lo), key(&hi));
                (a.x..=b.x).any(|i| {
                    (a.y..=b.y)
                        .any(|j| (a.z..=b.z).any(|k| cells.get(&[i, j, k]).is_some_and(|c| c.iter().any(within))))
                })
            })
            .collect();
        let known = self.outer.get_or_init(|| (0..faces.len()).map(|_| AtomicU8::new(UNTESTED)).collect());
        let untested: Vec<u32> =
            near.iter().copied().filter(|&f| known[f as usize].load(Relaxed) == UNTESTED).collect();
        // Just in front of a face: a tenth of a millimetre along its normal.
        let probes: Vec<Vec3> = untested
            .iter()
            .map(|&f| {
                let [a, b, c] = faces[f as usize].map(|v| positions[v as usize]);
                (a + b + c) / 3.0 + safe_normalize((b - a).cross(&(c - a))) * 1e-4
            })
            .collect();
        for (f, w) in untested.into_iter().zip(self.winding_tree().winding_numbers(&probes)) {
            known[f as usize].store(if w <= 0.5 { OUTER } else { BURIED }, Relaxed);
        }
        Ok(near.into_iter().filter(|&f| known[f as usize].load(Relaxed) == OUTER).collect())
    }

    /// A query over some of the whole body's faces (`face_ids`); its answers' `face` is the
    /// index into `face_ids`. `None` when `face_ids` is empty.
    pub fn part(&self, face_ids: &[u32]) -> Result<Option<BodyQuery>, MeshError> {
        let (positions, faces) = self.whole();
        let mut index = rustc_hash::FxHashMap::default();
        let mut kept_positions = Vec::new();
        let mut kept = Vec::with_capacity(face_ids.len());
        for &f in face_ids {
            let face = faces.get(f as usize).ok_or(MeshError::NoSuchFace { face: f as usize, n_faces: faces.len() })?;
            kept.push(face.map(|v| {
                *index.entry(v).or_insert_with(|| {
                    kept_positions.push(positions[v as usize]);
                    (kept_positions.len() - 1) as u32
                })
            }));
        }
        if kept.is_empty() {
            return Ok(None);
        }
        Ok(Some(Self::new(&TriMesh::new(kept_positions, kept)?)?))
    }

    /// The same answers through parry3d's BVH alone (reference path, and benchmark baseline).
    /// Signs come from parry's pseudo-normal inside test; parry works in f32.
    pub fn closest_many_parry(&self, points: &[Vec3]) -> Result<Vec<ClosestPoint>, MeshError> {
        check_queries(points)?;
        if self.cull.is_some() {
            return self.full()?.closest_many_parry(points);
        }
        Ok(points.par_iter().with_min_len(256).map(|p| self.closest_parry(p)).collect())
    }

    fn parry_mesh(&self) -> Option<&parry3d::shape::TriMesh> {
        self.parry
            .get_or_init(|| {
                let v = self
                    .positions
                    .iter()
                    .map(|p| parry3d::math::Vector::new(p.x as f32, p.y as f32, p.z as f32))
                    .collect();
                // ORIENTED gives pseudo-normals; it fails on non-manifold bodies, then parry is unused.
                parry3d::shape::TriMesh::with_flags(v, self.faces.clone(), parry3d::shape::TriMeshFlags::ORIENTED).ok()
            })
            .as_ref()
    }

    fn closest_parry(&self, p: &Vec3) -> ClosestPoint {
        use parry3d::query::PointQueryWithLocation;
        let Some(mesh) = self.parry_mesh() else {
            return self.closest_one(p);
        };
        let q = parry3d::math::Vector::new(p.x as f32, p.y as f32, p.z as f32);
        let (proj, (face, _)) = mesh.project_local_point_and_get_location(q, false);
        let face = face.min(self.faces.len() as u32 - 1);
        // Exact f64 answer on the face parry found; parry's own inside flag gives the sign.
        let mut cp = self.on_face(p, face as usize);
        cp.signed_distance = if proj.is_inside { -cp.signed_distance.abs() } else { cp.signed_distance.abs() };
        cp
    }

    /// The grid search's answer for one point, under this thread's stamps.
    fn closest_one(&self, p: &Vec3) -> ClosestPoint {
        with_stamps(|s| {
            let tick = s.next(self.faces.len());
            // Unbounded search always finds a face (the mesh is not empty).
            match self.grid_search(p, &mut s.stamp, tick, f64::INFINITY, None, None) {
                Some(hit) => self.answer(p, &hit),
                None => self.on_face(p, 0),
            }
        })
    }

    /// Exact closest point on face f with the feature's pseudo-normal sign.
    fn on_face(&self, p: &Vec3, f: usize) -> ClosestPoint {
        self.answer(p, &self.hit(p, f).1)
    }

    /// The answer for `p` from its closest point on a face (as a search found it: the weights
    /// and the feature are not computed again), with the feature's pseudo-normal sign.
    fn answer(&self, p: &Vec3, hit: &Hit) -> ClosestPoint {
        let Hit { face: f, bary, feature } = *hit;
        let [a, b, c] = self.grid.tris[f];
        let point = a * bary[0] + b * bary[1] + c * bary[2];
        let normal = match feature {
            TriangleFeature::Face => self.face_normal[f],
            TriangleFeature::Edge(k) => self.edge_normal(f, k as usize),
            TriangleFeature::Vertex(k) => self.vertex_normal[self.faces[f][k as usize] as usize],
        };
        let d = p - point;
        let dist = d.norm();
        let signed_distance = if d.dot(&normal) < 0.0 { -dist } else { dist };
        let face = self.cull.as_ref().map_or(f as u32, |c| c.face_ids[f]);
        ClosestPoint { point, face, bary, normal, signed_distance }
    }

    /// Pseudo-normal of face f's edge k (opposite corner k): the normalised sum of the normals
    /// of the faces that hold the edge (those around one end that hold the other: a validated
    /// face repeats no vertex, so it holds the edge once). Found when an answer needs it: the
    /// edge normals of every face cost a build more than the answers that lie on edges do
    /// (about 4 ms a build for 30k faces, 2026-12-15).
    fn edge_normal(&self, f: usize, k: usize) -> Vec3 {
        let t = self.faces[f];
        let (a, b) = (t[(k + 1) % 3], t[(k + 2) % 3]);
        let around = &self.around[self.around_start[a as usize] as usize..self.around_start[a as usize + 1] as usize];
        let sum = around
            .iter()
            .filter(|&&g| self.faces[g as usize].contains(&b))
            .fold(Vec3::zeros(), |sum, &g| sum + self.face_normal[g as usize]);
        safe_normalize(sum)
    }

    /// Exact closest face within `max_dist` (unbounded when infinite), with the closest point
    /// there; `None` if there is none.
    /// `hint`: a face that gives a first upper bound (see [`BodyQuery::closest_many_hinted`]);
    /// `previous`: another (the answer of a point nearby), for the BVH's search.
    fn grid_search(
        &self,
        p: &Vec3,
        stamp: &mut [u32],
        tick: u32,
        max_dist: f64,
        hint: Option<usize>,
        previous: Option<usize>,
    ) -> Option<Hit> {
        let g = &self.grid;
        let home = g.cell_of(p);
        let home_index = g.index(home);
        // Off the surface, rings of cells would visit many empty ones; the BVH does not. A search
        // bounded to a couple of cells stays on the grid (and leaves the BVH unbuilt).
        let far = GRID_LEVELS as f64 * g.cell;
        if (g.level[home_index] > GRID_LEVELS || g.outside_distance2(p) > far * far)
            && max_dist > far.max(BOUNDED_GRID_CELLS * g.cell)
        {
            let (mut d2, mut start) = self.hit(p, g.hint[home_index] as usize);
            for h in [hint, previous].into_iter().flatten() {
                let (hd2, hit) = self.hit(p, h);
                if closer(hd2, h, d2, start.face) {
                    (d2, start) = (hd2, hit);
                }
            }
            return self.bvh_search(p, max_dist, start, d2);
        }
        let mut best_d2 = max_dist * max_dist;
        let mut best = Hit::NONE;
        // Exact test of one face (deduplicated across cells by `stamp`).
        let mut exact = |f: usize, best_d2: &mut f64, best: &mut Hit| {
            if stamp[f] == tick {
                return;
            }
            stamp[f] = tick;
            let (d2, hit) = self.hit(p, f);
            if closer(d2, f, *best_d2, best.face) || (best.face == usize::MAX && !best_d2.is_finite()) {
                *best_d2 = best_d2.min(d2);
                *best = hit;
            }
        };
        // A first bound from the caller's hint, then the home cell (or the cell's hint: a face of
        // the nearest non-empty cell).
        if let Some(h) = hint {
            exact(h, &mut best_d2, &mut best);
        }
        let home_empty = g.start[home_index] == g.start[home_index + 1];
        if home_empty && !best_d2.is_finite() {
            exact(g.hint[home_index] as usize, &mut best_d2, &mut best);
        }
        let q = self.relative(p);
        // A cell's faces are tested exactly unless their f32 lower bound rules them out; the home
        // cell's face of lowest bound first: usually the answer or close to it, so that the
        // bounds rule out most of the others.
        let mut scan = |cell: usize, lowest_first: bool, best_d2: &mut f64, best: &mut Hit| {
            let blocks = g.start[cell] as usize..g.start[cell + 1] as usize;
            g.bounds.scan(q, blocks, rejection_limit(*best_d2), lowest_first, |f| {
                exact(f, best_d2, best);
                rejection_limit(*best_d2)
            });
        };
        if !home_empty {
            scan(home_index, true, &mut best_d2, &mut best);
        }
        if !best_d2.is_finite() {
            return None;
        }
        // Then rings of cells around the home cell, nearest first. Every cell of ring k is at
        // least (k − 1) cells away, so the search stops once that exceeds the best distance.
        // (For a point outside the grid the bound holds for its projection onto the grid box,
        // which is never farther from a cell than the point itself.)
        // (Truncation + 2 ≥ ceiling + 1, and cheaper: the ring loop's own test ends it.)
        let max_ring = ((best_d2.sqrt() / g.cell) as usize + 2).min(g.dims.iter().copied().max().unwrap_or(1));
        for ring in 1..=max_ring {
            let lb = (ring - 1) as f64 * g.cell;
            if lb * lb > best_d2 * (1.0 + TIE) {
                break;
            }
            g.for_ring_within(p, home, ring, best_d2 * (1.0 + TIE), |cell| {
                scan(g.index(cell), false, &mut best_d2, &mut best);
                best_d2 * (1.0 + TIE)
            });
        }
        (best.face != usize::MAX).then_some(best)
    }

    /// The BVH of far queries, built on first need (about 5 ms for 30k faces), with its leaves'
    /// rejection data.
    fn far_index(&self) -> &FarIndex {
        self.bvh.get_or_init(|| FarIndex::new(&self.grid.tris, &self.face_normal, &self.origin))
    }

    /// Builds now what the first query far from the surface would build (the BVH), so a caller
    /// with a spare core can take that cost off a later critical path.
    pub fn prepare_far_queries(&self) {
        self.far_index();
    }

    /// `p` relative to the origin of the f32 copies, in f32.
    fn relative(&self, p: &Vec3) -> [f32; 3] {
        let q = p - self.origin;
        [q.x as f32, q.y as f32, q.z as f32]
    }

    /// Squared distance from p to face f, and p's closest point there.
    fn hit(&self, p: &Vec3, f: usize) -> (f64, Hit) {
        // The corners from the per-face copy (the same values as through `faces` and
        // `positions`, one cache line instead of four).
        let (d2, bary, feature) = triangle_closest(p, &self.grid.tris[f]);
        (d2, Hit { face: f, bary, feature })
    }

    /// Exact closest point within `max_dist` through the BVH, starting from `start` (at squared
    /// distance `start_d2`) when that is within `max_dist`.
    fn bvh_search(&self, p: &Vec3, max_dist: f64, start: Hit, start_d2: f64) -> Option<Hit> {
        let max_d2 = max_dist * max_dist;
        let (mut best_d2, mut best) = if start_d2 <= max_d2 { (start_d2, start) } else { (max_d2, Hit::NONE) };
        let far = self.far_index();
        let q = self.relative(p);
        far.bvh.nearest(&(p - self.origin), best_d2, |slots| {
            let first = far.leaf_block[slots.start] as usize;
            let blocks = first..first + slots.len().div_ceil(LANES);
            far.bounds.scan(q, blocks, rejection_limit(best_d2), false, |f| {
                let (d2, hit) = self.hit(p, f);
                if closer(d2, f, best_d2, best.face) {
                    best_d2 = best_d2.min(d2);
                    best = hit;
                }
                rejection_limit(best_d2)
            });
            best_d2
        });
        (best.face != usize::MAX).then_some(best)
    }
}

/// A face a search found and the closest point there (its barycentric weights and feature).
#[derive(Clone, Copy)]
struct Hit {
    face: usize,
    bary: [f64; 3],
    feature: TriangleFeature,
}

impl Hit {
    /// Nothing found yet.
    const NONE: Hit = Hit { face: usize::MAX, bary: [0.0; 3], feature: TriangleFeature::Face };
}

/// Points searched at least per rayon job (under one take of a thread's stamps).
const STAMP_CHUNK: usize = 256;

/// A thread's deduplication stamps: `stamp[f] == tick` when the current search has tested face
/// f. Kept per thread across calls and bodies (a fresh buffer per rayon job zeroed 120 KB each
/// time: about 130 instructions per point for 10k points). Ticks only grow, so a stale stamp
/// (another search's, another body's) never equals the current tick; at the wrap to 0 every
/// stamp is cleared.
#[derive(Default)]
struct Stamps {
    stamp: Vec<u32>,
    tick: u32,
}

impl Stamps {
    /// The tick of a new search over `n_faces` faces.
    fn next(&mut self, n_faces: usize) -> u32 {
        if self.stamp.len() < n_faces {
            self.stamp.resize(n_faces, 0);
        }
        self.tick = self.tick.wrapping_add(1);
        if self.tick == 0 {
            self.stamp.iter_mut().for_each(|s| *s = 0);
            self.tick = 1;
        }
        self.tick
    }
}

thread_local! {
    static STAMPS: Cell<Stamps> = Cell::new(Stamps::default());
}

/// This thread's stamps, taken out of their slot while a job uses them and put back when it is
/// done. A job that starts on the same thread meanwhile (a search that waits on rayon, building
/// the BVH say, may run another) finds the slot empty and grows fresh ones; each buffer keeps
/// its own tick, so either may go back.
struct StampGuard(Stamps);

impl StampGuard {
    fn take() -> Self {
        Self(STAMPS.try_with(Cell::take).unwrap_or_default())
    }
}

impl Drop for StampGuard {
    fn drop(&mut self) {
        let s = std::mem::take(&mut self.0);
        // At thread exit the slot may be gone already; the buffer is then dropped.
        let _ = STAMPS.try_with(|slot| slot.set(s));
    }
}

/// Runs `f` with this thread's stamps (see [`StampGuard`]).
fn with_stamps<R>(f: impl FnOnce(&mut Stamps) -> R) -> R {
    f(&mut StampGuard::take().0)
}

/// The f32 limit above which a face's lower bound rules it out against the best squared
/// distance so far (padded by 1e-5 against rounding; none while nothing is found).
fn rejection_limit(best_d2: f64) -> f32 {
    if best_d2.is_finite() { best_d2 as f32 * (1.0 + 1e-5) } else { f32::INFINITY }
}

/// Angle-weighted vertex pseudo-normals, and the faces around each vertex (CSR: start, faces).
fn pseudo_normals(body: &TriMesh, face_normal: &[Vec3]) -> (Vec<Vec3>, (Vec<u32>, Vec<u32>)) {
    let n = body.n_vertices();
    let mut vertex_normal = vec![Vec3::zeros(); n];
    // Faces around each vertex, in face order (CSR by counting): an edge's faces are the faces
    // around one of its ends that also hold the other (cheaper than hashing every edge).
    let mut start = vec![0u32; n + 1];
    for t in &body.faces {
        for &v in t {
            start[v as usize + 1] += 1;
        }
    }
    for v in 0..n {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut around = vec![0u32; body.n_faces() * 3];
    for (f, t) in body.faces.iter().enumerate() {
        for &v in t {
            around[fill[v as usize] as usize] = f as u32;
            fill[v as usize] += 1;
        }
        let p = body.triangle(f);
        for k in 0..3 {
            let u = safe_normalize(p[(k + 1) % 3] - p[k]);
            let v = safe_normalize(p[(k + 2) % 3] - p[k]);
            let angle = u.dot(&v).clamp(-1.0, 1.0).acos();
            vertex_normal[t[k] as usize] += face_normal[f] * angle;
        }
    }
    let vertex_normal: Vec<Vec3> = vertex_normal.into_iter().map(safe_normalize).collect();
    (vertex_normal, (start, around))
}

/// The far-query BVH over a body's faces, its leaves' rejection data (each leaf a group of
/// blocks), and each leaf's first block by its first slot.
struct FarIndex {
    bvh: FaceBvh,
    bounds: FaceBounds,
    leaf_block: Vec<u32>,
}

impl FarIndex {
    /// The index over the faces `tris` (corners), its boxes and bounds relative to `origin`.
    fn new(tris: &[[Vec3; 3]], face_normal: &[Vec3], origin: &Vec3) -> Self {
        let relative = |f: u32| tris[f as usize].map(|c| c - origin);
        let boxes: Vec<(Vec3, Vec3)> = (0..tris.len() as u32).map(|f| bounding_box(&relative(f))).collect();
        let bvh = FaceBvh::new(&boxes);
        let leaves = bvh.leaves();
        let order = bvh.order();
        let sizes: Vec<usize> = leaves.iter().map(|&(_, count)| count).collect();
        let (bounds, first) = FaceBounds::new(&sizes, |leaf| {
            let (start, count) = leaves[leaf];
            order[start..start + count].iter().map(|&f| (f, face_data(&relative(f), &face_normal[f as usize])))
        });
        let mut leaf_block = vec![0u32; order.len()];
        for (&(start, _), &b) in leaves.iter().zip(&first) {
            leaf_block[start] = b;
        }
        Self { bvh, bounds, leaf_block }
    }
}

/// Squared distance from p to the triangle with corners `t` (for the tests' brute force).
#[cfg(test)]
pub(crate) fn triangle_distance2(p: &Vec3, t: &[Vec3; 3]) -> f64 {
    triangle_closest(p, t).0
}

/// Squared distance from p to the triangle with corners `t`, and the barycentric weights and
/// feature of p's closest point there.
fn triangle_closest(p: &Vec3, t: &[Vec3; 3]) -> (f64, [f64; 3], TriangleFeature) {
    let (w, feature) = closest_point_on_triangle(p, &t[0], &t[1], &t[2]);
    ((t[0] * w[0] + t[1] * w[1] + t[2] * w[2] - p).norm_squared(), w, feature)
}

/// Relative tolerance on squared distances under which two faces are equally close.
pub(crate) const TIE: f64 = 1e-9;

/// Whether face `f` at squared distance `d2` beats the best so far: nearer beyond the
/// tolerance, or as near and with a lower index. The tie rule makes the answer independent of
/// the order in which faces are visited (grid, BVH, a culled query): a point on an edge or a
/// vertex always gets the same face, so bindings built on it are reproducible.
pub(crate) fn closer(d2: f64, f: usize, best_d2: f64, best_face: usize) -> bool {
    d2 < best_d2 * (1.0 - TIE) || (d2 <= best_d2 * (1.0 + TIE) && f < best_face)
}

fn check_queries(points: &[Vec3]) -> Result<(), MeshError> {
    match points.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        Some(index) => Err(MeshError::NonFiniteQuery { index }),
        None => Ok(()),
    }
}

/// Grid cell size in mean body edge lengths.
const CELL_EDGES: f64 = 2.0;

impl Grid {
    /// The grid over `body`, with the faces' rejection data (`face_normal`: their unit normals)
    /// relative to `origin`.
    fn new(body: &TriMesh, face_normal: &[Vec3], origin: &Vec3) -> Self {
        let (lo, hi) = bounding_box(&body.positions);
        // Each face's corners, gathered once (the cell lists, the bounds and the exact tests read
        // these).
        let tris: Vec<[Vec3; 3]> =
            (0..body.n_faces()).into_par_iter().with_min_len(4096).map(|f| body.triangle(f)).collect();
        let edge_sum: f64 =
            tris.iter().map(|p| (p[1] - p[0]).norm() + (p[2] - p[1]).norm() + (p[0] - p[2]).norm()).sum();
        let mean_edge = edge_sum / (3.0 * body.n_faces() as f64);
        let extent = hi - lo;
        // About one mean edge per cell, but never more than ~2M cells.
        let min_cell = (extent.x * extent.y * extent.z / 2.0e6).cbrt();
        let cell = (CELL_EDGES * mean_edge).max(min_cell).max(extent.max() / 512.0).max(1e-9);
        let dims = std::array::from_fn(|k| ((extent[k] / cell).floor() as usize + 1).max(1));
        let n_cells = dims[0] * dims[1] * dims[2];
        let mut grid = Self {
            origin: lo,
            cell,
            dims,
            start: vec![0; n_cells + 1],
            bounds: FaceBounds::new(&[], |_| std::iter::empty()).0,
            tris,
            hint: Vec::new(),
            level: Vec::new(),
        };
        // (cell, face) for each cell that a face's box overlaps, in face order: plain loops over
        // chunks of faces, then the chunks joined (nested iterator adaptors cost about 160
        // instructions a pair, a fifth of a build).
        let g = &grid;
        const FACES_PER_JOB: usize = 4096;
        let parts: Vec<Vec<(u32, u32)>> = g
            .tris
            .par_chunks(FACES_PER_JOB)
            .enumerate()
            .map(|(job, tris)| {
                let mut out = Vec::with_capacity(tris.len() * 4);
                for (i, tri) in tris.iter().enumerate() {
                    let f = (job * FACES_PER_JOB + i) as u32;
                    let (a, b) = bounding_box(tri);
                    let (ca, cb) = (g.cell_of(&a), g.cell_of(&b));
                    for z in ca[2]..=cb[2] {
                        for y in ca[1]..=cb[1] {
                            let row = g.index([0, y, z]);
                            out.extend((ca[0]..=cb[0]).map(|x| ((row + x) as u32, f)));
                        }
                    }
                }
                out
            })
            .collect();
        let pairs = parts.concat();
        for &(c, _) in &pairs {
            grid.start[c as usize + 1] += 1;
        }
        for c in 0..n_cells {
            grid.start[c + 1] += grid.start[c];
        }
        // Each cell's faces in index order (a counting sort), then as a group of blocks.
        let mut fill = grid.start.clone();
        let mut order = vec![0u32; pairs.len()];
        for &(c, f) in &pairs {
            order[fill[c as usize] as usize] = f;
            fill[c as usize] += 1;
        }
        // Each face's bounding data once (a face lies in about two cells).
        // In parallel: rayon gives the other core a share when the pseudo-normals are done.
        let data: Vec<_> = grid
            .tris
            .par_iter()
            .zip(face_normal)
            .with_min_len(1024)
            .map(|(t, n)| face_data(&t.map(|c| c - origin), n))
            .collect();
        let entry_start = &grid.start;
        let sizes: Vec<usize> = entry_start.windows(2).map(|w| (w[1] - w[0]) as usize).collect();
        let (bounds, block_start) = FaceBounds::new(&sizes, |c| {
            order[entry_start[c] as usize..entry_start[c + 1] as usize].iter().map(|&f| (f, data[f as usize]))
        });
        (grid.bounds, grid.start) = (bounds, block_start);
        (grid.hint, grid.level) = grid.nearest_face_hints();
        grid
    }

    /// Multi-source breadth-first search over the 6-neighbourhood from the non-empty cells.
    fn nearest_face_hints(&self) -> (Vec<u32>, Vec<u8>) {
        let n = self.dims[0] * self.dims[1] * self.dims[2];
        let mut hint = vec![u32::MAX; n];
        let mut level = vec![u8::MAX; n];
        let mut queue = std::collections::VecDeque::new();
        for c in 0..n {
            if self.start[c + 1] > self.start[c] {
                hint[c] = self.bounds.face(self.start[c] as usize * LANES).unwrap_or(0) as u32;
                level[c] = 0;
                queue.push_back(c);
            }
        }
        let (dx, dy) = (self.dims[0], self.dims[1]);
        while let Some(c) = queue.pop_front() {
            let (x, y, z) = (c % dx, (c / dx) % dy, c / (dx * dy));
            let next_level = level[c].saturating_add(1);
            let mut visit = |nc: usize| {
                if hint[nc] == u32::MAX {
                    hint[nc] = hint[c];
                    level[nc] = next_level;
                    queue.push_back(nc);
                }
            };
            if x > 0 {
                visit(c - 1);
            }
            if x + 1 < dx {
                visit(c + 1);
            }
            if y > 0 {
                visit(c - dx);
            }
            if y + 1 < dy {
                visit(c + dx);
            }
            if z > 0 {
                visit(c - dx * dy);
            }
            if z + 1 < self.dims[2] {
                visit(c + dx * dy);
            }
        }
        (hint, level)
    }

    /// Calls `visit` on each in-grid cell at Chebyshev distance exactly `ring` (≥ 1) from `home`
    /// whose box is within √`bound2` of p; `visit` returns the bound as it then is. Per axis the
    /// distance from p to each slab of cells is found once, and a row of cells is skipped as soon
    /// as the slabs chosen so far are too far: a point near the surface visits a few of ring 1's
    /// 26 cells, and computes no box distance for the others.
    fn for_ring_within(
        &self,
        p: &Vec3,
        home: [usize; 3],
        ring: usize,
        mut bound2: f64,
        mut visit: impl FnMut([usize; 3]) -> f64,
    ) {
        let r = ring as i64;
        // Squared distance from p to the slab of cells at offset o from home along axis k (the
        // distance of p to the cell box along k), or None when the slab is outside the grid.
        let slab = |k: usize, o: i64| -> Option<f64> {
            let c = home[k] as i64 + o;
            if c < 0 || c >= self.dims[k] as i64 {
                return None;
            }
            let lo = self.origin[k] + c as f64 * self.cell;
            let e = (lo - p[k]).max(p[k] - lo - self.cell).max(0.0);
            Some(e * e)
        };
        let cell = |ox: i64, oy: i64, oz: i64| {
            [(home[0] as i64 + ox) as usize, (home[1] as i64 + oy) as usize, (home[2] as i64 + oz) as usize]
        };
        for ox in -r..=r {
            let Some(ex) = slab(0, ox) else { continue };
            if ex > bound2 {
                continue;
            }
            for oy in -r..=r {
                let Some(ey) = slab(1, oy) else { continue };
                let exy = ex + ey;
                if exy > bound2 {
                    continue;
                }
                // On the shell: any z if x or y is at the ring, else only the two z ends.
                let rim = ox.abs() == r || oy.abs() == r;
                let mut oz = -r;
                while oz <= r {
                    if let Some(ez) = slab(2, oz)
                        && exy + ez <= bound2
                    {
                        bound2 = visit(cell(ox, oy, oz));
                    }
                    oz += if rim { 1 } else { 2 * r };
                }
            }
        }
    }

    /// Squared distance from p to the grid's box (0 inside).
    fn outside_distance2(&self, p: &Vec3) -> f64 {
        let mut d2 = 0.0;
        for k in 0..3 {
            let hi = self.origin[k] + self.dims[k] as f64 * self.cell;
            let e = (self.origin[k] - p[k]).max(p[k] - hi).max(0.0);
            d2 += e * e;
        }
        d2
    }

    fn cell_of(&self, p: &Vec3) -> [usize; 3] {
        std::array::from_fn(|k| {
            // The saturating cast is floor and clamp at once: it truncates (floor for x ≥ 0) and
            // maps negative values and NaN to 0 (and is cheaper than `floor`, a library call
            // on the x86-64 baseline).
            let x = (p[k] - self.origin[k]) / self.cell;
            (x as usize).min(self.dims[k] - 1)
        })
    }

    fn index(&self, c: [usize; 3]) -> usize {
        c[0] + self.dims[0] * (c[1] + self.dims[1] * c[2])
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// An octahedron-refined sphere of radius r (closed, outward).
    pub(crate) fn sphere(r: f64, subdivisions: usize) -> TriMesh {
        let mut pos = vec![Vec3::x(), -Vec3::x(), Vec3::y(), -Vec3::y(), Vec3::z(), -Vec3::z()];
        let mut faces: Vec<[u32; 3]> =
            vec![[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
        for _ in 0..subdivisions {
            let mut mid = std::collections::HashMap::new();
            let mut next = Vec::new();
            for t in &faces {
                let m: [u32; 3] = std::array::from_fn(|k| {
                    let (a, b) = (t[k], t[(k + 1) % 3]);
                    *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                        pos.push((pos[a as usize] + pos[b as usize]).normalize());
                        (pos.len() - 1) as u32
                    })
                });
                next.extend([[t[0], m[0], m[2]], [m[0], t[1], m[1]], [m[2], m[1], t[2]], [m[0], m[1], m[2]]]);
            }
            faces = next;
        }
        TriMesh::new(pos.into_iter().map(|p| p * r).collect(), faces).expect("valid sphere")
    }

    #[test]
    fn sphere_distances_and_signs() {
        let s = sphere(0.5, 4);
        let q = BodyQuery::new(&s).expect("body");
        let pts: Vec<Vec3> = (0..400)
            .map(|i| {
                let t = i as f64 * 0.61;
                let dir = Vec3::new(t.cos() * (t * 0.3).sin(), (t * 0.3).cos(), t.sin() * (t * 0.3).sin()).normalize();
                dir * (0.05 + 1.5 * (i as f64 / 400.0))
            })
            .collect();
        let fast = q.closest_many(&pts).expect("finite");
        let reference = q.closest_many_parry(&pts).expect("finite");
        for ((p, a), b) in pts.iter().zip(&fast).zip(&reference) {
            // Inscribed polyhedron: distance within the chord sagitta of the true sphere's.
            assert!((a.signed_distance - (p.norm() - 0.5)).abs() < 0.01);
            assert!(
                (a.signed_distance - b.signed_distance).abs() < 1e-5,
                "grid {} parry {}",
                a.signed_distance,
                b.signed_distance
            );
            if p.norm() < 0.49 || p.norm() > 0.5 {
                assert_eq!(a.signed_distance < 0.0, p.norm() < 0.49);
            }
            assert_eq!(a.signed_distance < 0.0, crate::winding_number(&s, p) > 0.5);
        }
    }

    #[test]
    fn hinted_search_agrees_with_unhinted() {
        let q = BodyQuery::new(&sphere(0.5, 3)).expect("body");
        let n = q.n_faces() as u32;
        // Near and far points, inside and out; hints good (the point's own answer before a
        // move), arbitrary, and out of range.
        let pts: Vec<Vec3> = (0..300)
            .map(|i| {
                let t = i as f64 * 0.618;
                Vec3::new(t.sin(), (1.7 * t).cos(), (2.3 * t).sin()).normalize() * (0.2 + 0.004 * i as f64)
            })
            .collect();
        let plain = q.closest_many(&pts).expect("finite");
        let moved: Vec<Vec3> = pts.iter().map(|p| p * 1.02 + Vec3::new(0.003, -0.002, 0.001)).collect();
        let moved_plain = q.closest_many(&moved).expect("finite");
        for hints in [
            plain.iter().map(|c| c.face).collect::<Vec<_>>(),
            (0..300).map(|i| (i * 7919) % n).collect(),
            vec![u32::MAX; 300],
        ] {
            let hinted = q.closest_many_hinted(&moved, &hints).expect("finite");
            for (a, b) in hinted.iter().zip(&moved_plain) {
                assert_eq!(a.face, b.face);
                assert_eq!(a.signed_distance, b.signed_distance);
            }
        }
        assert!(matches!(q.closest_many_hinted(&moved, &[0]), Err(MeshError::HintCount { points: 300, hints: 1 })));
    }

    #[test]
    fn bounded_search_agrees_with_unbounded() {
        let q = BodyQuery::new(&sphere(0.5, 3)).expect("body");
        // Along a ray from inside the sphere to well outside it: neighbours share cells, some
        // within the bound and some not, on the grid (5 cm) and through the BVH (60 cm, about
        // three cells).
        let pts: Vec<Vec3> =
            (0..300).map(|i| Vec3::new(0.0, 0.1, 1.0).normalize() * (0.3 + 0.003 * i as f64)).collect();
        let all = q.closest_many(&pts).expect("finite");
        for bound in [0.05, 0.6] {
            let near = q.closest_many_within(&pts, bound).expect("finite");
            for (a, b) in all.iter().zip(&near) {
                match b {
                    Some(b) => assert!((a.signed_distance - b.signed_distance).abs() < 1e-12 && a.face == b.face),
                    None => assert!(a.signed_distance.abs() > bound - 1e-12),
                }
            }
            assert!(near.iter().any(|b| b.is_none()) && near.iter().any(|b| b.is_some()));
        }
    }

    #[test]
    fn culled_query_gives_the_whole_bodys_answers() {
        let s = sphere(0.5, 4);
        let full = BodyQuery::new(&s).expect("body");
        // A patch of points near the +x pole: the culled query keeps a fraction of the faces.
        let patch: Vec<Vec3> = (0..50).map(|i| Vec3::new(0.52, 0.002 * i as f64 - 0.05, 0.03)).collect();
        let near = BodyQuery::near(&s, &patch, 0.05).expect("body");
        assert!(near.n_faces() * 4 < full.n_faces(), "{} of {}", near.n_faces(), full.n_faces());
        // Queries near the patch, inside the body, and far away (answered by the whole body).
        let mut queries = patch.clone();
        queries.extend((0..60).map(|i| Vec3::new(0.3 + 0.01 * i as f64, 0.01, -0.02)));
        queries.extend([Vec3::new(-0.6, 0.0, 0.0), Vec3::zeros(), Vec3::new(3.0, 2.0, 1.0)]);
        let a = full.closest_many(&queries).expect("finite");
        let b = near.closest_many(&queries).expect("finite");
        for ((q, x), y) in queries.iter().zip(&a).zip(&b) {
            assert!((x.signed_distance - y.signed_distance).abs() < 1e-12, "{q:?}: {x:?} vs {y:?}");
            assert_eq!(x.face, y.face, "{q:?}");
            assert_eq!(near.closest(q).face, x.face);
        }
        for r in [0.01, 0.2] {
            let a = full.closest_many_within(&queries, r).expect("finite");
            let b = near.closest_many_within(&queries, r).expect("finite");
            assert_eq!(
                a.iter().map(|c| c.map(|c| c.face)).collect::<Vec<_>>(),
                b.iter().map(|c| c.map(|c| c.face)).collect::<Vec<_>>()
            );
        }
    }

    #[test]
    fn points_over_an_edge_get_the_lower_face_on_every_path() {
        let s = sphere(0.5, 3);
        let q = BodyQuery::new(&s).expect("body");
        let mut checked = 0;
        for f in (0..s.n_faces()).step_by(7) {
            let [a, b, _] = s.faces[f];
            let Some(g) = (0..s.n_faces()).find(|&g| g != f && s.faces[g].contains(&a) && s.faces[g].contains(&b))
            else {
                continue;
            };
            let mid = (s.positions[a as usize] + s.positions[b as usize]) * 0.5;
            // Near the surface (grid) and far from it (BVH), straight out from the edge.
            for scale in [1.01, 4.0] {
                let c = q.closest(&(mid * scale));
                assert_eq!(c.face as usize, f.min(g), "faces {f} and {g}, scale {scale}");
                checked += 1;
            }
        }
        assert!(checked > 40);
    }

    #[test]
    fn stamps_are_cleared_when_the_tick_wraps() {
        let mut s = Stamps { stamp: vec![u32::MAX, 5, 0], tick: u32::MAX - 1 };
        assert_eq!(s.next(3), u32::MAX);
        s.stamp[1] = u32::MAX;
        // The wrap: tick 0 is skipped and every old stamp (u32::MAX included) is cleared, so
        // none can equal a later tick.
        assert_eq!(s.next(4), 1);
        assert_eq!(s.stamp, [0, 0, 0, 0]);
        // A body with more faces grows the buffer with cleared stamps.
        assert_eq!(s.next(6), 2);
        assert_eq!(s.stamp.len(), 6);
        assert!(s.stamp.iter().all(|&t| t == 0));
    }

    #[test]
    fn searches_on_one_thread_across_bodies_agree_with_fresh_ones() {
        // The thread's stamps carry over from one body's searches to another's.
        let (a, b) = (sphere(1.0, 3), sphere(0.5, 5));
        let (qa, qb) = (BodyQuery::new(&a).expect("sphere"), BodyQuery::new(&b).expect("sphere"));
        let pts: Vec<Vec3> = (0..200)
            .map(|i| Vec3::new((i as f64 * 0.7).sin(), (i as f64 * 1.3).cos(), (i as f64 * 0.3).sin()))
            .collect();
        let first: Vec<u32> = pts.iter().map(|p| qa.closest(p).face).collect();
        for p in &pts {
            qb.closest(p);
        }
        let again: Vec<u32> = pts.iter().map(|p| qa.closest(p).face).collect();
        assert_eq!(first, again);
        let brute: Vec<u32> = pts
            .iter()
            .map(|p| {
                (0..a.n_faces()).fold(0, |best, f| {
                    let d = triangle_distance2(p, &a.triangle(f));
                    if closer(d, f, triangle_distance2(p, &a.triangle(best)), best) { f } else { best }
                }) as u32
            })
            .collect();
        assert_eq!(first, brute);
    }

    #[test]
    fn far_points_and_nan() {
        let q = BodyQuery::new(&sphere(0.5, 2)).expect("body");
        let c = q.closest(&Vec3::new(100.0, 0.0, 0.0));
        assert!((c.signed_distance - 99.5).abs() < 1e-6);
        assert!(matches!(
            q.closest_many(&[Vec3::new(f64::NAN, 0.0, 0.0)]),
            Err(MeshError::NonFiniteQuery { index: 0 })
        ));
    }

    #[test]
    fn outer_faces_leave_out_what_is_buried_and_each_face_is_tested_once() {
        // Two spheres through each other as one mesh: the big one's faces inside the small one
        // (and the small one's inside the big one) are not on the outer surface.
        let (a, b) = (sphere(0.3, 4), sphere(0.2, 4));
        let shift = Vec3::new(0.35, 0.0, 0.0);
        let k = a.n_vertices() as u32;
        let mut positions = a.positions.clone();
        positions.extend(b.positions.iter().map(|p| p + shift));
        let mut faces = a.faces.clone();
        faces.extend(b.faces.iter().map(|f| f.map(|v| v + k)));
        let body = TriMesh::new(positions, faces).expect("test data");
        let centroid = |f: u32| body.faces[f as usize].iter().map(|&v| body.positions[v as usize]).sum::<Vec3>() / 3.0;
        let buried = |f: u32| {
            let c = centroid(f);
            if (f as usize) < a.faces.len() { (c - shift).norm() < 0.199 } else { c.norm() < 0.299 }
        };
        let near_crease = [Vec3::new(0.25, 0.1, 0.0), Vec3::new(0.3, -0.1, 0.05)];
        let everywhere = [Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.35, 0.0, 0.0)];
        let q = BodyQuery::new(&body).expect("body");
        let first = q.outer_faces_near(&near_crease, 0.1).expect("faces");
        let all = q.outer_faces_near(&everywhere, 1.0).expect("faces");
        let fresh = BodyQuery::new(&body).expect("body").outer_faces_near(&everywhere, 1.0).expect("faces");
        assert_eq!(all, fresh, "answers after a first call are those of a fresh query");
        assert!(!first.is_empty() && first.iter().all(|f| all.contains(f)));
        let n_buried = (0..body.n_faces() as u32).filter(|&f| buried(f)).count();
        assert!(n_buried > 20, "the spheres overlap: {n_buried} buried faces");
        assert_eq!(all.len(), body.n_faces() - n_buried);
        assert!(all.iter().all(|&f| !buried(f)));
        // Only faces within the radius of a point (by box): the far side of the big sphere is out.
        assert!(
            first
                .iter()
                .all(|&f| (centroid(f) - near_crease[0]).norm() < 0.25 || (centroid(f) - near_crease[1]).norm() < 0.25)
        );
    }
}
