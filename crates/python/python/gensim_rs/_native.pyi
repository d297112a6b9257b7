"""Type stubs of gensim_rs._native (the Rust extension)."""

from os import PathLike
from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

Vertices = npt.NDArray[np.float64]
"""Vertex positions, shape (N, 3), metres, Y up."""
Faces = npt.NDArray[np.int64]
"""Triangles as vertex indices, shape (F, 3)."""
Mesh = Tuple[npt.ArrayLike, npt.ArrayLike]
"""A (vertices, faces) pair: float64 or float32 (N, 3) and any integer (F, 3)."""
Path = Union[str, PathLike[str]]

class GensimError(Exception):
    """Bad input, or a drape that could not finish (the CLI's message)."""

def drape(
    garment: Mesh,
    body_template: Mesh,
    body_target: Mesh,
    *,
    fabric: str = "cotton",
    garment_type: str = "skirt-long",
    pins: Optional[Sequence[int]] = None,
    stages: str = "arap+refine",
    refine_iters: int = 100,
) -> Tuple[Vertices, dict[str, Any]]:
    """Drapes ``garment`` (resting on ``body_template``) onto ``body_target`` (the template's
    vertices in another pose or shape, same faces). ``pins`` are garment vertex indices
    (found from ``garment_type`` when None). Returns the draped vertices (the garment's faces
    are unchanged) and the report (as ``gensim drape --json``). Releases the GIL."""

def drape_scene(
    path: Path, *, stages: str = "arap+refine", refine_iters: int = 100
) -> Tuple[Vertices, Faces, dict[str, Any]]:
    """Drapes a scene folder (as ``gensim drape --scene``): vertices, faces and report."""

def make_scene(
    garment: str = "skirt-long",
    *,
    vertices: int = 3000,
    pose: str = "walk",
    shape: str = "default",
    fabric: str = "cotton",
    seed: int = 0,
    out: Optional[Path] = None,
) -> dict[str, Any]:
    """A scene-kit scene on the mannequin (as ``gensim scene``): ``garment``,
    ``body_template`` and ``body_target`` as (vertices, faces) pairs, ``pins``,
    ``garment_type`` and ``fabric``; also written as a scene folder to ``out``."""

def read_obj(path: Path) -> Tuple[Vertices, Faces]:
    """Reads an OBJ file (polygons fanned, vertex order kept)."""

def write_obj(path: Path, vertices: npt.ArrayLike, faces: npt.ArrayLike) -> None:
    """Writes a mesh as an OBJ file."""

def fabrics() -> list[str]:
    """The fabrics of the embedded library (configs/fabrics.toml)."""

def garment_types() -> list[str]:
    """The garment types of the scene kit."""
