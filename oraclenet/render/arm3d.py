"""A 3D drawing of a URDF arm's environment and a path through it (matplotlib Agg, no display needed).

A joint-space path means little to look at; what shows it is the arm itself at a few poses along it and
the track its tool point draws in space. Each call builds its own Figure and canvas, so no pyplot state
is shared between threads or requests.
"""

from __future__ import annotations

import io

import numpy as np
import trimesh
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from mpl_toolkits.mplot3d.art3d import Poly3DCollection
from numpy.typing import NDArray

from oraclenet.collision.scene import Scene
from oraclenet.geometry.space import ConfigurationSpace
from oraclenet.robots.serial_arm import SerialArmModel
from oraclenet.spec import EnvironmentSpec, SerialArmRobot

# The tool point's trace is drawn through configurations at most this far apart (radians, metres).
_TRACE_STEP = 0.02
# A fixed viewpoint: from the front left, a little above, so a shelf in front of the arm shows its inside.
_ELEVATION, _AZIMUTH = 22.0, -125.0
_OBSTACLE = to_rgba("0.55", 0.18)
_ARM = np.array(to_rgba("tab:blue"))
_MARGIN = 0.1  # metres of room around the arm's reach in the view


def _clip(mesh: trimesh.Trimesh, lo: NDArray[np.float64], hi: NDArray[np.float64]) -> trimesh.Trimesh | None:
    """`mesh` cut to the box [lo, hi], so a large table does not shrink the arm to a speck."""
    bounds = np.asarray(mesh.bounds)
    if np.all(bounds[0] >= lo) and np.all(bounds[1] <= hi):
        return mesh
    if np.any(bounds[1] < lo) or np.any(bounds[0] > hi):
        return None
    cut = mesh
    try:
        for axis in range(3):
            normal = np.eye(3)[axis]
            if cut.bounds[0][axis] < lo[axis]:
                cut = cut.slice_plane(lo * normal, normal, cap=True)
            if cut.bounds[1][axis] > hi[axis]:
                cut = cut.slice_plane(hi * normal, -normal, cap=True)
    except (ValueError, IndexError):  # a mesh that is not closed cannot be capped: draw it whole
        return mesh
    return cut if len(cut.faces) else None


def _triangles(meshes: list[trimesh.Trimesh]) -> NDArray[np.float64]:
    if not meshes:
        return np.zeros((0, 3, 3))
    return np.concatenate([np.asarray(m.vertices)[np.asarray(m.faces)] for m in meshes])


def _dense(space: ConfigurationSpace, path: NDArray[np.float64]) -> NDArray[np.float64]:
    """The path through configurations at most `_TRACE_STEP` apart, waypoints included."""
    if len(path) == 1:
        return path
    pieces = [space.interpolate(a, b, _TRACE_STEP)[:-1] for a, b in zip(path[:-1], path[1:])]
    return np.concatenate([*pieces, path[-1:]])


def png_serial_arm(
    spec: EnvironmentSpec,
    path: NDArray[np.float64] | None,
    poses: int = 4,
    size: tuple[int, int] = (800, 600),
    title: str | None = None,
    scene: Scene | None = None,
) -> bytes:
    """PNG of `spec`'s obstacles, the arm at `poses` configurations spread evenly along `path` (start and
    end included; more opaque further along), and the tool point's trace. No path: the arm at rest
    (every joint at 0, or at the bound nearest 0)."""
    if not isinstance(spec.robot, SerialArmRobot):
        raise ValueError(f"png_serial_arm draws URDF arms, not a {spec.robot.kind!r} robot")
    model = SerialArmModel(spec.robot)
    space = ConfigurationSpace(spec.bounds, spec.continuous)
    if path is None:
        waypoints = np.clip(np.zeros(space.dof), space.lo, space.hi)[None]
    else:
        waypoints = np.asarray(path, dtype=np.float64).reshape(-1, space.dof)
        if len(waypoints) == 0:
            raise ValueError("path: needs at least one configuration")
    dense = _dense(space, waypoints)
    # Poses evenly spaced by joint-space distance, so a path with one long segment still shows its middle.
    steps = np.r_[0.0, np.cumsum(space.distance(dense[:-1], dense[1:]))] if len(dense) > 1 else np.zeros(1)
    marks = np.linspace(0.0, steps[-1], max(1, poses)) if len(dense) > 1 else np.zeros(1)
    chosen = sorted({int(i) for i in np.searchsorted(steps, marks).clip(0, len(dense) - 1)})
    trace = model.end_effector(dense)

    arm_meshes = [model.meshes_at(dense[i]) for i in chosen]
    arm_points = np.concatenate([np.asarray(m.vertices) for ms in arm_meshes for m in ms] + [trace])
    # The view: what the arm can reach, with a margin; obstacles are cut to it.
    reach = float(np.max(np.linalg.norm(arm_points - model.base[:3, 3], axis=1)))
    reach = max(reach, sum(float(np.linalg.norm(j.origin[:3, 3])) for j in model.chain.joints))
    lo = model.base[:3, 3] - reach - _MARGIN
    hi = model.base[:3, 3] + reach + _MARGIN
    lo = np.minimum(lo, arm_points.min(axis=0) - _MARGIN)
    hi = np.maximum(hi, arm_points.max(axis=0) + _MARGIN)
    obstacles = [c for o in (scene or Scene(spec)).obstacles if (c := _clip(o.mesh, lo, hi)) is not None]
    drawn = np.concatenate([arm_points, *[np.asarray(m.vertices) for m in obstacles]])
    lo, hi = np.maximum(lo, drawn.min(axis=0)), np.minimum(hi, drawn.max(axis=0))

    width, height = size
    fig = Figure(figsize=(width / 100, height / 100), dpi=100)
    FigureCanvasAgg(fig)
    # Drawn in call order, not by depth: the trace stays visible in front of the arm it belongs to.
    ax = fig.add_subplot(projection="3d", computed_zorder=False)
    fig.subplots_adjust(left=0.0, right=1.0, bottom=0.02, top=0.95)
    ax.view_init(elev=_ELEVATION, azim=_AZIMUTH)
    if obstacles:
        ax.add_collection3d(
            Poly3DCollection(_triangles(obstacles), facecolors=_OBSTACLE, edgecolors=(0.3, 0.3, 0.3, 0.08),
                             linewidths=0.3)
        )
    for k, meshes in enumerate(arm_meshes):
        alpha = 0.2 + 0.7 * (k + 1) / len(arm_meshes)
        ax.add_collection3d(
            Poly3DCollection(_triangles(meshes), facecolors=(*_ARM[:3], alpha), linewidths=0.0, shade=True)
        )
    ax.plot(trace[:, 0], trace[:, 1], trace[:, 2], color="tab:orange", lw=1.8, label="tool path")
    ax.scatter(*trace[0], color="tab:green", s=30, depthshade=False, label="start")
    ax.scatter(*trace[-1], color="tab:red", marker="*", s=80, depthshade=False, label="goal")
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(tuple((hi - lo).tolist()), zoom=1.15)  # metres the same along every axis
    ax.set_xlabel("x", fontsize=7)
    ax.set_ylabel("y", fontsize=7)
    ax.set_zlabel("z", fontsize=7)
    ax.tick_params(labelsize=6)
    ax.set_title(title or spec.name, fontsize=9)
    if path is not None:
        ax.legend(fontsize=7, loc="upper right")
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return buf.getvalue()
