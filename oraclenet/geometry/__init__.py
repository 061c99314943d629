"""Pure geometry, with no spec and no state: the configuration space, poses, meshes, the planar
footprint and its compiled capsule and arm tests, and the post-processing of paths (rewire, resample)."""

from oraclenet.geometry.mesh import MAX_MESH_FACES, MeshError, fcl_geometry, mesh_from_arrays, mesh_from_base64
from oraclenet.geometry.paths import resample, rewire
from oraclenet.geometry.planar import Footprint, assemble_footprint
from oraclenet.geometry.space import ConfigurationSpace, wrap_angle
from oraclenet.geometry.transforms import fcl_transform, pose_matrix

__all__ = [
    "MAX_MESH_FACES",
    "ConfigurationSpace",
    "Footprint",
    "MeshError",
    "assemble_footprint",
    "fcl_geometry",
    "fcl_transform",
    "mesh_from_arrays",
    "mesh_from_base64",
    "pose_matrix",
    "resample",
    "rewire",
    "wrap_angle",
]
