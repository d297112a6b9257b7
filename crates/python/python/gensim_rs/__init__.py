"""Drape any 3D garment on any 3D human body in any pose: gensim-rs from Python.

Meshes are ``(vertices, faces)`` pairs of NumPy arrays: vertices float64 of shape (N, 3) in
metres with Y up, faces integer of shape (F, 3). Every function releases the GIL while it
works, so threads drape in parallel.
"""

from ._native import (
    GensimError,
    drape,
    drape_scene,
    fabrics,
    garment_types,
    make_scene,
    read_obj,
    write_obj,
)

__all__ = [
    "GensimError",
    "drape",
    "drape_scene",
    "fabrics",
    "garment_types",
    "make_scene",
    "read_obj",
    "write_obj",
]
