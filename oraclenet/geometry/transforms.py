"""Rigid poses as homogeneous matrices, and as FCL transforms."""

from __future__ import annotations

from collections.abc import Sequence

import fcl
import numpy as np
import trimesh
from numpy.typing import NDArray

__all__ = ["fcl_transform", "pose_matrix"]


def pose_matrix(xyz: Sequence[float], rpy: Sequence[float]) -> NDArray[np.float64]:
    """Homogeneous 4 × 4 matrix of a translation and roll-pitch-yaw (radians, about fixed x, y, z as in URDF)."""
    roll, pitch, yaw = rpy
    matrix = trimesh.transformations.euler_matrix(roll, pitch, yaw, axes="sxyz")  # type: ignore[no-untyped-call]
    matrix[:3, 3] = xyz
    return np.asarray(matrix, dtype=np.float64)


def fcl_transform(matrix: NDArray[np.float64]) -> fcl.Transform:
    return fcl.Transform(np.ascontiguousarray(matrix[:3, :3]), np.ascontiguousarray(matrix[:3, 3]))
