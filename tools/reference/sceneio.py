"""Reading and writing the files of a gensim scene folder (OBJ, scene.toml, fabrics.toml)."""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]


def read_obj(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (N×3 float64) and triangles (F×3 int64) of an OBJ; polygons are fanned."""
    verts, faces = [], []
    for line in Path(path).read_text().splitlines():
        parts = line.split()
        if not parts:
            continue
        if parts[0] == "v":
            verts.append([float(c) for c in parts[1:4]])
        elif parts[0] == "f":
            idx = [int(p.split("/")[0]) for p in parts[1:]]
            idx = [i - 1 if i > 0 else len(verts) + i for i in idx]
            faces.extend([idx[0], idx[k], idx[k + 1]] for k in range(1, len(idx) - 1))
    return np.asarray(verts, dtype=np.float64), np.asarray(faces, dtype=np.int64).reshape(-1, 3)


def write_obj(path: Path, verts: np.ndarray, faces: np.ndarray) -> None:
    lines = [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in verts]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in faces]
    tmp = Path(str(path) + ".tmp")
    tmp.write_text("\n".join(lines) + "\n")
    tmp.replace(path)


@dataclass
class Fabric:
    name: str
    density_kg_m2: float
    stretch_stiffness_n_m: float
    bending_stiffness_nm: float


def read_fabric(name: str, fabrics_toml: Path | None = None) -> Fabric:
    table = tomllib.loads(Path(fabrics_toml or REPO / "configs" / "fabrics.toml").read_text())
    if name not in table:
        raise SystemExit(f"unknown fabric {name!r}: {', '.join(sorted(table))}")
    f = table[name]
    return Fabric(name, f["density_kg_m2"], f["stretch_stiffness_n_m"], f["bending_stiffness_nm"])


@dataclass
class Scene:
    dir: Path
    garment: np.ndarray
    garment_faces: np.ndarray
    body_template: np.ndarray
    body_target: np.ndarray
    body_faces: np.ndarray
    pins: np.ndarray
    fabric: Fabric
    garment_type: str


def read_scene(path: Path, fabrics_toml: Path | None = None) -> Scene:
    path = Path(path)
    meta = tomllib.loads((path / "scene.toml").read_text())
    g, gf = read_obj(path / "garment_template.obj")
    bt, bf = read_obj(path / "body_template.obj")
    bp, bf2 = read_obj(path / "body_target.obj")
    if bt.shape != bp.shape or not np.array_equal(bf, bf2):
        raise SystemExit(f"{path}: the two bodies do not correspond")
    pins = np.asarray(meta.get("pins", []), dtype=np.int64)
    return Scene(path, g, gf, bt, bp, bf, pins, read_fabric(meta["fabric"], fabrics_toml), meta["garment_type"])
