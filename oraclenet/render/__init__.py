"""Drawings as PNG bytes: a 2D map with paths (the paper's Fig. 3), a planar arm's trail in its workspace
(Fig. 5), and a URDF arm in a fixed 3D view. `spec_png` picks the one that suits a spec's robot."""

from oraclenet.render.arm3d import png_serial_arm
from oraclenet.render.figures import (
    draw_environment,
    draw_path,
    draw_query,
    environment_png,
    figure_png,
    planar_arm_png,
    spec_png,
)

__all__ = [
    "draw_environment",
    "draw_path",
    "draw_query",
    "environment_png",
    "figure_png",
    "planar_arm_png",
    "png_serial_arm",
    "spec_png",
]
