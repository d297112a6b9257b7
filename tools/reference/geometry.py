"""Closest points, winding numbers and face frames on triangle meshes (warp kernels, CPU)."""

from __future__ import annotations

import numpy as np
import warp as wp


@wp.kernel
def _closest(mesh: wp.uint64, pts: wp.array(dtype=wp.vec3), face: wp.array(dtype=int), uv: wp.array(dtype=wp.vec2)):
    i = wp.tid()
    q = wp.mesh_query_point_no_sign(mesh, pts[i], 1.0e6)
    if q.result:
        face[i] = q.face
        uv[i] = wp.vec2(q.u, q.v)
    else:
        face[i] = -1


@wp.kernel
def _winding(mesh: wp.uint64, pts: wp.array(dtype=wp.vec3), sign: wp.array(dtype=float)):
    i = wp.tid()
    q = wp.mesh_query_point_sign_winding_number(mesh, pts[i], 1.0e6, 2.0, 0.5)
    sign[i] = 0.0
    if q.result:
        sign[i] = q.sign


class MeshQuery:
    """A static triangle mesh for closest-point and inside/outside queries."""

    def __init__(self, verts: np.ndarray, faces: np.ndarray):
        self.verts, self.faces = verts, faces
        self.mesh = wp.Mesh(
            points=wp.array(verts, dtype=wp.vec3, device="cpu"),
            indices=wp.array(faces.reshape(-1).astype(np.int32), dtype=int, device="cpu"),
            support_winding_number=True,
        )

    def closest(self, pts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per point: face index, barycentric weights (F×3, of the face's three corners), closest point."""
        n = len(pts)
        face = wp.zeros(n, dtype=int, device="cpu")
        uv = wp.zeros(n, dtype=wp.vec2, device="cpu")
        wp.launch(_closest, dim=n, inputs=[self.mesh.id, wp.array(pts, dtype=wp.vec3, device="cpu"), face, uv], device="cpu")
        f, uv = face.numpy(), uv.numpy().astype(np.float64)
        bary = np.stack([uv[:, 0], uv[:, 1], 1.0 - uv[:, 0] - uv[:, 1]], axis=1)
        tri = self.verts[self.faces[f]]
        return f, bary, np.einsum("nk,nkd->nd", bary, tri)

    def inside(self, pts: np.ndarray) -> np.ndarray:
        """True where a point is inside the mesh by its generalised winding number."""
        n = len(pts)
        sign = wp.zeros(n, dtype=float, device="cpu")
        wp.launch(_winding, dim=n, inputs=[self.mesh.id, wp.array(pts, dtype=wp.vec3, device="cpu"), sign], device="cpu")
        return sign.numpy() < 0.0


def mesh_edges(faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The unique edges (E×2, sorted pairs) of triangles F×3 and how many faces hold each."""
    e = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1)
    return np.unique(e, axis=0, return_counts=True)


def self_crossed_faces(x: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """The faces (ascending) that an edge of the same mesh, sharing none of their vertices, passes
    through: where cloth crosses itself (gensim's `self_crossed_pct` counts the same)."""
    from scipy.spatial import cKDTree

    e, _ = mesh_edges(faces)
    tri = x[faces]
    c = tri.mean(1)
    rad = np.linalg.norm(tri - c[:, None], axis=2).max(1)
    mid = x[e].mean(1)
    half = np.linalg.norm(x[e[:, 0]] - x[e[:, 1]], axis=1) / 2
    cand = cKDTree(c).query_ball_point(mid, rad.max() + half.max())
    ei = np.repeat(np.arange(len(e)), [len(k) for k in cand])
    fi = np.concatenate([np.asarray(k, dtype=np.int64) for k in cand]) if len(cand) else np.zeros(0, np.int64)
    keep = ~(faces[fi][:, :, None] == e[ei][:, None, :]).any(axis=(1, 2))
    ei, fi = ei[keep], fi[keep]
    p0, p1 = x[e[ei, 0]], x[e[ei, 1]]
    a, b, cc = x[faces[fi, 0]], x[faces[fi, 1]], x[faces[fi, 2]]
    n = np.cross(b - a, cc - a)
    d0, d1 = ((p0 - a) * n).sum(1), ((p1 - a) * n).sum(1)
    ok = d0 * d1 < 0
    q = p0 + (p1 - p0) * (d0 / np.where(ok, d0 - d1, 1.0))[:, None]

    def left(u, v):
        return (np.cross(v - u, q - u) * n).sum(1) > 0

    hit = ok & left(a, b) & left(b, cc) & left(cc, a)
    return np.unique(fi[hit])


def face_frames(tri: np.ndarray) -> np.ndarray:
    """Orthonormal frames (F×3×3, columns: first edge, in-plane normal, face normal) of triangles F×3×3."""
    e1 = tri[:, 1] - tri[:, 0]
    e1 /= np.maximum(np.linalg.norm(e1, axis=1, keepdims=True), 1e-15)
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-30)
    e2 = np.cross(n, e1)
    return np.stack([e1, e2, n], axis=2)


class Binding:
    """Points tied to body triangles (closest point plus an offset in the face frame), so they
    follow any body with the same topology."""

    def __init__(self, body: MeshQuery, pts: np.ndarray):
        self.faces = body.faces
        self.face, self.bary, anchor = body.closest(pts)
        frames = face_frames(body.verts[body.faces[self.face]])
        self.local = np.einsum("nji,nj->ni", frames, pts - anchor)

    def place(self, body_verts: np.ndarray) -> np.ndarray:
        tri = body_verts[self.faces[self.face]]
        anchor = np.einsum("nk,nkd->nd", self.bary, tri)
        return anchor + np.einsum("nij,nj->ni", face_frames(tri), self.local)


def flat_triangles(verts: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Each triangle laid flat in its own plane (3F×2, counter-clockwise): its rest shape as a panel."""
    tri = verts[faces]
    frames = face_frames(tri)
    rel = tri - tri[:, :1]
    local = np.einsum("fji,fkj->fki", frames, rel)
    return local[:, :, :2].reshape(-1, 2)
