"""Scores a drape against the simulator's rest state of the same scene.

    python tools/reference/score.py SCENE_DIR DRAPED.obj [REFERENCE.obj]

Prints JSON: mean vertex error and symmetric chamfer distance (vertex to surface, both ways) in
mm, the share of vertices inside the target body (winding number), the mean strain of the free
edges (boundary edges with no pinned end), the share of garment faces the garment crosses itself
through (in the drape and in the reference), and the mean height of the free boundary (the hem)
with its difference from the reference's.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from sceneio import read_obj, read_scene  # noqa: E402


def score(scene_dir: Path, draped: np.ndarray, reference: np.ndarray, scene=None, body_query=None) -> dict:
    """Scores `draped` against `reference`; `scene` (`read_scene(scene_dir)`) and `body_query`
    (a `MeshQuery` of its target body) are read or built here unless given, for a caller that
    scores several drapes of one scene."""
    import warp as wp

    wp.config.quiet = True
    from geometry import MeshQuery, mesh_edges, self_crossed_faces

    sc = scene or read_scene(scene_dir)
    f = sc.garment_faces
    if draped.shape != reference.shape or draped.shape != sc.garment.shape:
        raise SystemExit(f"{scene_dir}: the drape, the reference and the garment differ in vertex count")
    finite = bool(np.isfinite(draped).all())
    d = np.where(np.isfinite(draped), draped, 0.0)
    vertex_err = np.linalg.norm(d - reference, axis=1)
    ref_q, drape_q = MeshQuery(reference, f), MeshQuery(d, f)
    to_ref = np.linalg.norm(d - ref_q.closest(d)[2], axis=1)
    to_drape = np.linalg.norm(reference - drape_q.closest(reference)[2], axis=1)
    body = body_query or MeshQuery(sc.body_target, sc.body_faces)
    inside = body.inside(d)
    pinned = np.zeros(len(d), dtype=bool)
    pinned[sc.pins] = True
    edges, faces_per_edge = mesh_edges(f)
    be = edges[faces_per_edge == 1]
    free_e = be[~(pinned[be[:, 0]] | pinned[be[:, 1]])]
    l0 = np.linalg.norm(sc.garment[free_e[:, 0]] - sc.garment[free_e[:, 1]], axis=1)

    def strain(x):
        return float(np.abs(np.linalg.norm(x[free_e[:, 0]] - x[free_e[:, 1]], axis=1) / np.maximum(l0, 1e-12) - 1).mean())

    hem = np.unique(free_e)
    return {
        "finite": finite,
        "vertex_error_mm": 1e3 * float(vertex_err.mean()),
        "chamfer_mm": 1e3 * 0.5 * float(to_ref.mean() + to_drape.mean()),
        "inside_pct": 100.0 * float(inside.mean()),
        "free_edge_strain": strain(d) if len(free_e) else 0.0,
        "reference_free_edge_strain": strain(reference) if len(free_e) else 0.0,
        "self_crossed_pct": 100.0 * len(self_crossed_faces(d, f)) / max(len(f), 1),
        "reference_self_crossed_pct": 100.0 * len(self_crossed_faces(reference, f)) / max(len(f), 1),
        "hem_height_m": float(d[hem, 1].mean()) if len(hem) else float("nan"),
        "hem_height_diff_mm": 1e3 * float(d[hem, 1].mean() - reference[hem, 1].mean()) if len(hem) else float("nan"),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene", type=Path)
    ap.add_argument("draped", type=Path)
    ap.add_argument("reference", type=Path, nargs="?")
    a = ap.parse_args()
    draped, _ = read_obj(a.draped)
    reference, _ = read_obj(a.reference or a.scene / "reference.obj")
    print(json.dumps(score(a.scene, draped, reference)))


if __name__ == "__main__":
    main()
