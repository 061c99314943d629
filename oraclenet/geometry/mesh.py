"""Triangle meshes from a spec: the one loader for obstacle meshes and URDF link meshes, with one face cap,
and their FCL geometry.

FCL checks a BVH mesh by its triangles only, so a robot wholly inside a non-convex mesh would not collide:
a convex mesh becomes an `fcl.Convex` (a solid), any other mesh a surface-only BVH.
"""

from __future__ import annotations

import base64
import binascii
import io

import fcl
import numpy as np
import trimesh
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "MAX_MESH_FACES", "MESH_FILE_TYPES", "MeshError", "convex", "fcl_geometry", "mesh_from_arrays", "mesh_from_base64",
]

MAX_MESH_FACES = 20_000
# The suffixes trimesh reads from bytes alone (no textures or side files needed).
MESH_FILE_TYPES = ("stl", "obj", "ply", "off", "glb")


MAX_COORDINATE = 1e6  # as the spec's own coordinates (oraclenet.spec.base.MAX_COORDINATE)


class MeshError(ValueError):
    """A mesh that cannot be used: unreadable, empty, or over the face cap. The message says which."""


def _capped(mesh: trimesh.Trimesh, what: str) -> trimesh.Trimesh:
    if len(mesh.faces) == 0:
        raise MeshError(f"{what} holds no triangles")
    if len(mesh.faces) > MAX_MESH_FACES:
        raise MeshError(f"{what} has {len(mesh.faces)} faces, at most {MAX_MESH_FACES}")
    vertices = np.asarray(mesh.vertices, dtype=np.float64)
    if not np.isfinite(vertices).all() or np.abs(vertices).max() > MAX_COORDINATE:
        raise MeshError(f"{what} has a vertex that is not finite or beyond ±{MAX_COORDINATE:g}")
    flat = int(np.count_nonzero(np.asarray(mesh.area_faces) <= 1e-12 * max(1.0, float(np.ptp(vertices))) ** 2))
    if flat:
        raise MeshError(f"{what} has {flat} face(s) of zero area (degenerate triangles)")
    return mesh


def mesh_from_arrays(vertices: ArrayLike, faces: ArrayLike, what: str = "the mesh") -> trimesh.Trimesh:
    faces_array = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    if len(faces_array) > MAX_MESH_FACES:  # before trimesh processes them
        raise MeshError(f"{what} has {len(faces_array)} faces, at most {MAX_MESH_FACES}")
    mesh = trimesh.Trimesh(np.asarray(vertices, dtype=np.float64), faces_array, process=True)
    return _capped(mesh, what)


def mesh_from_base64(data: str, file_type: str, what: str = "the mesh") -> trimesh.Trimesh:
    """A mesh from a file's bytes in base64, read as `file_type` (e.g. 'stl')."""
    try:
        blob = base64.b64decode(data, validate=True)
    except (binascii.Error, ValueError) as e:
        raise MeshError(f"{what} is not valid base64") from e
    try:
        loaded = trimesh.load(io.BytesIO(blob), file_type=file_type, force="mesh")
    except Exception as e:  # trimesh raises many kinds for unreadable files
        raise MeshError(f"{what} could not be read as {file_type}: {e}") from e
    if not isinstance(loaded, trimesh.Trimesh):
        raise MeshError(f"{what} holds no triangles")
    return _capped(loaded, what)


def convex(vertices: NDArray[np.float64], faces: NDArray[np.int64]) -> fcl.Convex:
    flat = np.hstack([np.full((len(faces), 1), 3), faces]).ravel()
    return fcl.Convex(np.ascontiguousarray(vertices, dtype=np.float64), len(faces), flat.astype(np.int64))


def fcl_geometry(mesh: trimesh.Trimesh) -> fcl.CollisionGeometry:
    """A solid `fcl.Convex` for a convex mesh, else its surface as a BVH (see the module docstring)."""
    if mesh.is_convex:
        return convex(np.asarray(mesh.vertices, dtype=np.float64), np.asarray(mesh.faces, dtype=np.int64))
    bvh = fcl.BVHModel()
    bvh.beginModel(len(mesh.vertices), len(mesh.faces))
    bvh.addSubModel(np.asarray(mesh.vertices, float), np.asarray(mesh.faces, int))
    bvh.endModel()
    return bvh
