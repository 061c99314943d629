"""Drawings of environments and paths (matplotlib, no display needed): the plane of a point robot,
the workspace of a planar arm."""

from __future__ import annotations

import io
from collections.abc import Callable, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Circle
from matplotlib.patches import Polygon as PolygonPatch
from numpy.typing import ArrayLike

from oraclenet.collision.scene import Scene
from oraclenet.geometry.space import ConfigurationSpace
from oraclenet.render.arm3d import png_serial_arm
from oraclenet.robots.planar_arm import PlanarArmModel
from oraclenet.spec import EnvironmentSpec, PlanarArmRobot, PointRobot

STYLES = {
    "oraclenet": {"color": "tab:blue", "lw": 2.0},
    "astar": {"color": "tab:orange", "lw": 1.5, "ls": "--"},
    "rrtstar": {"color": "tab:green", "lw": 1.2, "ls": ":"},
    "rrtconnect": {"color": "tab:purple", "lw": 1.2, "ls": "-."},
    "raw": {"color": "tab:gray", "lw": 0.8, "alpha": 0.8},
}


def figure_png(fig: Figure) -> bytes:
    """The figure as PNG bytes, cropped to what is drawn (the caller closes it)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", bbox_inches="tight")
    return buf.getvalue()


def draw_environment(ax: Axes, scene: Scene, space: ConfigurationSpace) -> None:
    for obstacle in scene.obstacles:
        shape = obstacle.footprint
        if shape is None:
            continue
        for poly in getattr(shape, "geoms", [shape]):
            ax.add_patch(PolygonPatch(np.asarray(poly.exterior.coords), closed=True, color="0.25"))
    ax.set_xlim(space.lo[0], space.hi[0])
    ax.set_ylim(space.lo[1], space.hi[1])
    ax.set_aspect("equal")
    ax.tick_params(labelsize=7)


def draw_path(ax: Axes, path: ArrayLike, label: str, style: str | None = None) -> None:
    p = np.asarray(path, dtype=float)
    if p.size == 0:
        return
    ax.plot(p[:, 0], p[:, 1], marker=".", ms=3, label=label, **STYLES.get(style or label, {}))  # type: ignore[arg-type]


def _square_png(size: float, title: str, draw: Callable[[Axes], None]) -> bytes:
    """A square figure `size` inches wide, drawn by `draw`, titled, as PNG bytes."""
    fig, ax = plt.subplots(figsize=(size, size), dpi=100)
    try:
        draw(ax)
        ax.set_title(title, fontsize=9)
        return figure_png(fig)
    finally:
        plt.close(fig)


def draw_query(ax: Axes, start: ArrayLike, goal: ArrayLike) -> None:
    s, g = np.asarray(start, float), np.asarray(goal, float)
    ax.plot(*s, "o", color="tab:red", ms=7, label="start")
    ax.plot(*g, "*", color="tab:green", ms=11, label="goal")


def environment_png(
    scene: Scene,
    space: ConfigurationSpace,
    title: str,
    paths: Sequence[tuple[str, ArrayLike]] = (),
    query: tuple[ArrayLike, ArrayLike] | None = None,
    size: float = 5.0,
) -> bytes:
    def draw(ax: Axes) -> None:
        draw_environment(ax, scene, space)
        for label, path in paths:
            draw_path(ax, path, label)
        if query is not None:
            draw_query(ax, *query)
        if paths or query is not None:
            ax.legend(fontsize=7, loc="upper right")

    return _square_png(size, title, draw)


def planar_arm_png(
    scene: Scene,
    arm: PlanarArmModel,
    space: ConfigurationSpace,
    title: str,
    path: ArrayLike | None = None,
    trail: int = 12,
    size: float = 5.0,
) -> bytes:
    """The arm's workspace (the paper's Fig. 5): obstacles, the arm at `trail` poses along the path
    (fading in from start to goal; start red, goal green) and the trace of its end effector."""
    def draw(ax: Axes) -> None:
        reach = float(arm.lengths.sum()) * 1.08
        bx, by = arm.base
        draw_environment(ax, scene, ConfigurationSpace([[bx - reach, bx + reach], [by - reach, by + reach]]))
        ax.add_patch(Circle((bx, by), reach / 1.08, fill=False, ls=":", color="0.6", lw=0.8))
        if path is not None and len(np.asarray(path)) > 0:
            p = np.asarray(path, dtype=np.float64).reshape(-1, arm.dof)
            dense = np.concatenate(
                [space.interpolate(a, b, 0.02)[:-1] for a, b in zip(p[:-1], p[1:])] + [p[-1:]]
            ) if len(p) > 1 else p
            ee = arm.end_effector(dense)
            ax.plot(ee[:, 0], ee[:, 1], color="tab:blue", lw=1.5, label="end effector")
            picks = np.unique(np.linspace(0, len(dense) - 1, max(2, trail)).round().astype(int))
            joints = arm.joint_positions(dense[picks])
            width = max(1.0, float(arm.widths.mean()) * 72 * size / (2 * reach) * 0.6)
            for i, pose in enumerate(joints):
                if i == 0:
                    color, alpha, lw, label = "tab:red", 1.0, width, "start"
                elif i == len(joints) - 1:
                    color, alpha, lw, label = "tab:green", 1.0, width, "goal"
                else:
                    color, alpha, lw, label = "tab:blue", 0.15 + 0.5 * i / len(joints), width * 0.6, None
                ax.plot(pose[:, 0], pose[:, 1], "-o", color=color, alpha=alpha, lw=lw, ms=2.5, label=label,
                        solid_capstyle="round")
            ax.legend(fontsize=7, loc="upper right")
        ax.plot(bx, by, "ks", ms=5)

    return _square_png(size, title, draw)


def spec_png(
    spec: EnvironmentSpec,
    scene: Scene,
    space: ConfigurationSpace,
    title: str,
    paths: Sequence[tuple[str, ArrayLike]] = (),
    query: tuple[ArrayLike, ArrayLike] | None = None,
) -> bytes:
    """The drawing that suits the robot: the plane for a point robot (paths and query), the workspace
    trail for a planar arm, and a fixed 3D view with the end-effector trace for a URDF arm (the first
    path, or the query's start when there is none)."""
    if isinstance(spec.robot, PointRobot):
        return environment_png(scene, space, title, paths, query)
    path = np.asarray(paths[0][1]) if paths else (np.asarray([query[0]], dtype=np.float64) if query else None)
    if isinstance(spec.robot, PlanarArmRobot):
        return planar_arm_png(scene, PlanarArmModel(spec.robot), space, title, path)
    return png_serial_arm(spec, path, title=title, scene=scene)
