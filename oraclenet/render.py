"""Drawings of 2D environments and paths (matplotlib, no display needed)."""

from __future__ import annotations

import io
from collections.abc import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.patches import Polygon as PolygonPatch
from numpy.typing import ArrayLike

from oraclenet.scene import Scene
from oraclenet.space import ConfigurationSpace

STYLES = {
    "oraclenet": {"color": "tab:blue", "lw": 2.0},
    "astar": {"color": "tab:orange", "lw": 1.5, "ls": "--"},
    "rrtstar": {"color": "tab:green", "lw": 1.2, "ls": ":"},
    "rrtconnect": {"color": "tab:purple", "lw": 1.2, "ls": "-."},
    "raw": {"color": "tab:gray", "lw": 0.8, "alpha": 0.8},
}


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
    fig, ax = plt.subplots(figsize=(size, size), dpi=100)
    try:
        draw_environment(ax, scene, space)
        for label, path in paths:
            draw_path(ax, path, label)
        if query is not None:
            draw_query(ax, *query)
        if paths or query is not None:
            ax.legend(fontsize=7, loc="upper right")
        ax.set_title(title, fontsize=9)
        buf = io.BytesIO()
        fig.savefig(buf, format="png", bbox_inches="tight")
        return buf.getvalue()
    finally:
        plt.close(fig)
