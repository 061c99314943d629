"""The paper's figures from a benchmark run: Fig. 3/5 example paths, Fig. 6 time histograms, Fig. 8 time
against dimension, Fig. 9 time against path length."""

from __future__ import annotations

from typing import Any

import matplotlib.pyplot as plt
import numpy as np

from oraclenet.environment import Environment
from oraclenet.planners import PlanResult
from oraclenet.render import draw_environment, draw_path, draw_query, figure_png, spec_png

__all__ = ["figures", "time_vs_dimension", "time_vs_length"]

COLORS = {"oraclenet": "tab:blue", "astar": "tab:orange", "rrtstar": "tab:green"}


def _png(fig: Any) -> bytes:
    try:
        return figure_png(fig)
    finally:
        plt.close(fig)


def time_vs_dimension(rows: list[dict[str, Any]]) -> bytes:
    """The paper's Fig. 8: mean plan time of each planner against the c-space dimension."""
    fig, ax = plt.subplots(figsize=(5, 3.5), dpi=100)
    rows = sorted(rows, key=lambda r: int(r.get("dof", 2)))
    for name, label in (("astar", "A*"), ("rrtstar", "RRT*"), ("oraclenet", "OracleNet")):
        pts = [(int(r.get("dof", 2)), r["time_s"][name]) for r in rows if r["time_s"].get(name)]
        if pts:
            ax.errorbar(
                [d for d, _ in pts], [t["mean"] * 1e3 for _, t in pts], yerr=[t["std"] * 1e3 for _, t in pts],
                marker="o", capsize=3, label=label, color=COLORS[name],
            )
    ax.set_yscale("log")
    ax.set_xlabel("c-space dimension (joints)")
    ax.set_ylabel("mean plan time (ms)")
    ax.set_xticks(sorted({int(r.get("dof", 2)) for r in rows}))
    ax.legend(fontsize=8)
    ax.set_title("plan time against dimension (error bars: std)", fontsize=9)
    return _png(fig)


def time_vs_length(env: Environment, raw: dict[str, Any]) -> bytes:
    """The paper's Fig. 9: plan time of each query against its path length, OracleNet beside A*."""
    fig, ax = plt.subplots(figsize=(5, 3.5), dpi=100)
    for name, label in (("astar", "A*"), ("rrtstar", "RRT*"), ("oraclenet", "OracleNet")):
        pts = [(r.length, r.timings["total_s"] * 1e3) for r in raw["records"][name] if r is not None and r.success]
        if pts:
            ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=5, alpha=0.5, label=label, color=COLORS[name])
    ax.set_yscale("log")
    ax.set_xlabel("path length (c-space units)")
    ax.set_ylabel("plan time (ms)")
    ax.legend(fontsize=8, markerscale=3)
    ax.set_title(f"{env.spec.name}: plan time against path length", fontsize=9)
    return _png(fig)


def figures(env: Environment, raw: dict[str, Any], examples: int = 3) -> dict[str, bytes]:
    """The paper's Fig. 3 (example paths of each planner; for an arm, Fig. 5: its trail along
    OracleNet's path), Fig. 6 (histogram of plan times) and Fig. 9 (time against path length)."""
    out: dict[str, bytes] = {}
    recs = raw["records"]
    if env.spec.robot.kind != "point":
        for k, i in enumerate([i for i, r in enumerate(recs["oraclenet"]) if r is not None and r.success][:examples]):
            r = recs["oraclenet"][i]
            title = f"{env.spec.name}: OracleNet, length {r.length:.2f}, {r.timings['total_s'] * 1e3:.0f} ms"
            scene, space = env.checker.scene, env.checker.space
            out[f"example{k + 1}"] = spec_png(env.spec, scene, space, title, [("oraclenet", r.path)])
        out["times"] = _times_histogram(env, recs)
        out["time-vs-length"] = time_vs_length(env, raw)
        return out
    fig, axes = plt.subplots(1, examples, figsize=(4 * examples, 4), dpi=100)
    shown = [i for i, r in enumerate(recs["rrtstar"]) if r is not None and r.success][:examples]
    for ax, i in zip(np.atleast_1d(axes), shown):
        draw_environment(ax, env.checker.scene, env.checker.space)
        for name in ("astar", "rrtstar", "oraclenet"):
            r = recs[name][i]
            if r is not None and r.success:
                draw_path(ax, r.path, f"{name} ({r.length:.1f})", style=name)
        draw_query(ax, *raw["pairs"][i])
        ax.legend(fontsize=6, loc="upper right")
    fig.suptitle(f"{env.spec.name}: example paths (OracleNet rewired, A* rewired, RRT*)", fontsize=9)
    out["paths"] = _png(fig)
    out["times"] = _times_histogram(env, recs)
    return out


def _times_histogram(env: Environment, recs: dict[str, list[PlanResult | None]]) -> bytes:
    fig, ax = plt.subplots(figsize=(6, 3.5), dpi=100)
    for name in ("oraclenet", "astar", "rrtstar"):
        ts = [r.timings["total_s"] * 1e3 for r in recs[name] if r is not None and r.success]
        if ts:
            ax.hist(ts, bins=list(np.logspace(-1.5, 3.5, 60)), alpha=0.6, label=name)
    ax.set_xscale("log")
    ax.set_xlabel("plan time (ms)")
    ax.set_ylabel("queries")
    ax.legend(fontsize=8)
    ax.set_title(f"{env.spec.name}: plan time distribution", fontsize=9)
    return _png(fig)
