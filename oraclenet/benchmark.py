"""The paper's Tables I and II for one environment: plan time, success and path-length ratios of
OracleNet against A* (rewired) and RRT*, over random continuous queries, all in one run on one machine;
and its figures (Fig. 3/5 example paths, Fig. 6 time histograms, Fig. 8 time against dimension, Fig. 9
time against path length)."""

from __future__ import annotations

import os
import platform
import time
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from oraclenet.environment import Environment
from oraclenet.planning import PlanOptions, PlanResult

Array = NDArray[np.float64]

# The paper's Table I: mean (std) seconds and ratios, per environment.
PAPER_TABLE1: dict[str, dict[str, str]] = {
    "simple1": {"astar": "0.08 (0.06)", "rrtstar": "1.98 (3.68)", "oraclenet": "0.13 (0.18)", "r_astar": "0.97 (0.08)", "r_rrtstar": "0.84 (0.16)"},
    "simple2": {"astar": "0.09 (0.07)", "rrtstar": "1.23 (1.76)", "oraclenet": "0.24 (0.18)", "r_astar": "0.96 (0.03)", "r_rrtstar": "0.86 (0.11)"},
    "simple3": {"astar": "0.07 (0.06)", "rrtstar": "0.93 (2.9)", "oraclenet": "0.16 (0.19)", "r_astar": "0.96 (0.04)", "r_rrtstar": "0.86 (0.10)"},
    "simple4": {"astar": "0.08 (0.05)", "rrtstar": "1.53 (2.43)", "oraclenet": "0.18 (0.20)", "r_astar": "0.98 (0.05)", "r_rrtstar": "0.87 (0.12)"},
    "difficult1": {"astar": "0.07 (0.05)", "rrtstar": "2.69 (3.54)", "oraclenet": "0.18 (0.10)", "r_astar": "0.97 (0.07)", "r_rrtstar": "0.87 (0.10)"},
    "difficult2": {"astar": "0.07 (0.05)", "rrtstar": "3.67 (6.31)", "oraclenet": "0.18 (0.12)", "r_astar": "0.99 (0.05)", "r_rrtstar": "0.88 (0.12)"},
    "difficult3": {"astar": "0.09 (0.06)", "rrtstar": "5.17 (11.57)", "oraclenet": "0.17 (0.12)", "r_astar": "0.96 (0.22)", "r_rrtstar": "0.87 (0.12)"},
    "difficult4": {"astar": "0.05 (0.04)", "rrtstar": "8.79 (12.81)", "oraclenet": "0.18 (0.09)", "r_astar": "0.96 (0.17)", "r_rrtstar": "0.89 (0.11)"},
}


# The paper's Table II (planar arms) and the 7-DOF Baxter figure of its text.
PAPER_TABLE2: dict[str, dict[str, str]] = {
    "arm3": {"astar": "2.707 (4.28)", "rrtstar": "3.83 (6.68)", "oraclenet": "0.22 (0.21)", "r_astar": "1.02 (0.12)", "r_rrtstar": "0.75 (0.20)"},
    "arm4": {"astar": "61.87 (95.07)", "rrtstar": "18.21 (14.76)", "oraclenet": "1.18 (0.87)", "r_astar": "0.99 (0.14)", "r_rrtstar": "0.86 (0.11)"},
    "arm6": {"astar": "727.56 (105.11)", "rrtstar": "29.32 (6.25)", "oraclenet": "1.24 (0.72)", "r_astar": "0.95 (0.15)", "r_rrtstar": "0.85 (0.17)"},
    "panda_shelf": {"astar": "", "rrtstar": "", "oraclenet": "0.56 (0.39)", "r_astar": "", "r_rrtstar": ""},
}
PAPER = {**PAPER_TABLE1, **PAPER_TABLE2}


def targets_missed(r: dict[str, Any]) -> list[str]:
    """The issues' targets this row misses. Point robots (Table I): neural success ≥ 97%, median ≤ 20 ms.
    Arms (Table II): neural ≥ 95%, median ≤ 50 ms (6-link) or ≤ 100 ms (7-DOF), ≥ 20 × faster than A*
    (4-link). Both: success 100%, /A* ≤ 1.00, /RRT* ≤ 0.90, p99 ≤ 3 × median."""
    t, lr = r["time_s"], r["length_ratio"]
    on = t["oraclenet"] or {}
    arm = r.get("robot", "point") != "point"
    misses = []
    if r["success_rate"] < 1.0:
        misses.append("success < 100%")
    neural = 0.95 if arm else 0.97
    if r["neural_success_rate"] < neural:
        misses.append(f"neural < {neural:.0%}")
    if lr["astar"] and lr["astar"]["mean"] > 1.0:
        misses.append("/A* > 1.00")
    if lr["rrtstar"] and lr["rrtstar"]["mean"] > 0.90:
        misses.append("/RRT* > 0.90")
    limit = {"point": 0.020, "urdf": 0.100}.get(r.get("robot", "point"), 0.050 if r.get("dof") == 6 else None)
    if on and limit is not None and on["median"] > limit:
        misses.append(f"median > {limit * 1e3:.0f} ms")
    if on and on["p99"] > 3 * on["median"]:
        misses.append(f"p99 = {on['p99'] / on['median']:.1f} × median")
    speedup = r.get("astar_speedup")
    if r.get("dof") == 4 and arm and speedup is not None and speedup.get("of_means", 0.0) < 20:
        misses.append(f"only {speedup.get('of_means', 0.0):.1f} × faster than A* (mean times)")
    return misses


def machine() -> str:
    cpu = platform.processor() or "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return f"{cpu}, {cores} cores, Python {platform.python_version()}"


def random_queries(env: Environment, n: int, rng: np.random.Generator) -> list[tuple[Array, Array]]:
    """`n` pairs of valid continuous configurations, each pair distinct."""
    out: list[tuple[Array, Array]] = []
    space, checker = env.checker.space, env.checker
    while len(out) < n:
        s, g = space.sample(rng), space.sample(rng)
        if checker.is_valid(s) and checker.is_valid(g) and space.distance(s, g) > 1e-6:
            out.append((s, g))
    return out


def _summary(values: list[float]) -> dict[str, float] | None:
    if not values:
        return None
    v = np.asarray(values)
    return {
        "mean": float(v.mean()),
        "std": float(v.std()),
        "median": float(np.median(v)),
        "p99": float(np.percentile(v, 99)),
        "min": float(v.min()),
        "max": float(v.max()),
    }


def run_benchmark(
    env: Environment,
    queries: int,
    rrtstar_queries: int | None = None,
    seed: int = 0,
    progress: Callable[[int, int], None] | None = None,
    astar_queries: int | None = None,
) -> tuple[dict[str, Any], dict[str, Any]]:
    """Returns the table row and the raw per-query records (for figures). RRT* and A* run on the first
    `rrtstar_queries` and `astar_queries` queries (None: all); an environment whose oracle is not a
    grid has no A*."""
    rng = np.random.default_rng(seed)
    pairs = random_queries(env, queries, rng)
    n_rrt = queries if rrtstar_queries is None else min(queries, rrtstar_queries)
    n_astar = queries if astar_queries is None else min(queries, astar_queries)
    if env.spec.oracle.kind != "grid":
        n_astar = 0
    if n_astar:
        _ = env.grid  # built before timing: the grid is the A* planner's precomputed map, as in the paper
    oraclenet, rrtstar = env.planner("oraclenet"), env.planner("rrtstar")
    astar = env.planner("astar") if n_astar else None
    records: dict[str, list[PlanResult | None]] = {"oraclenet": [], "norepair": [], "astar": [], "rrtstar": []}
    for i, (s, g) in enumerate(pairs):
        records["oraclenet"].append(oraclenet.plan(s, g, PlanOptions(seed=i)))
        records["norepair"].append(oraclenet.plan(s, g, PlanOptions(seed=i, repair=False, fallback=False)))
        records["astar"].append(astar.plan(s, g) if astar is not None and i < n_astar else None)
        records["rrtstar"].append(rrtstar.plan(s, g, PlanOptions(seed=i + 1)) if i < n_rrt else None)
        if progress is not None:
            progress(i + 1, queries)

    on = records["oraclenet"]
    ok = [r for r in on if r is not None and r.success]

    def times(name: str) -> dict[str, float] | None:
        return _summary([r.timings["total_s"] for r in records[name] if r is not None and r.success])

    def ratio(name: str) -> dict[str, float] | None:
        rs = [
            a.length / b.length
            for a, b in zip(on, records[name])
            if a is not None and b is not None and a.success and b.success and b.length > 0
        ]
        if not rs:
            return None
        return {"mean": float(np.mean(rs)), "std": float(np.std(rs)), "n": len(rs)}

    def speedup() -> dict[str, float] | None:
        """How much faster OracleNet is than A* on the same queries (both successful): the ratio of their
        mean times (the paper's comparison), and the median of per-query ratios (near 1 where both
        find the straight line at once)."""
        both = [
            (a.timings["total_s"], b.timings["total_s"])
            for a, b in zip(on, records["astar"])
            if a is not None and b is not None and a.success and b.success and a.timings["total_s"] > 0
        ]
        if not both:
            return None
        t_on, t_astar = np.array(both).T
        return {
            "of_means": float(t_astar.mean() / t_on.mean()),
            "median": float(np.median(t_astar / t_on)),
            "n": len(both),
        }

    row: dict[str, Any] = {
        "environment": env.spec.name,
        "robot": env.spec.robot.kind,
        "dof": env.spec.dof,
        "spec_hash": env.spec.spec_hash(),
        "queries": queries,
        "rrtstar_queries": n_rrt,
        "astar_queries": n_astar,
        "success_rate": len(ok) / queries,
        "neural_success_rate": sum(1 for r in on if r is not None and r.stats.neural_success) / queries,
        "no_repair_success_rate": sum(1 for r in records["norepair"] if r is not None and r.success) / queries,
        "fallback_rate": sum(1 for r in on if r is not None and r.stats.fallback) / queries,
        "astar_success_rate": sum(1 for r in records["astar"] if r is not None and r.success) / n_astar
        if n_astar
        else None,
        "rrtstar_success_rate": sum(1 for r in records["rrtstar"] if r is not None and r.success) / max(1, n_rrt),
        "time_s": {"oraclenet": times("oraclenet"), "astar": times("astar"), "rrtstar": times("rrtstar")},
        "length_ratio": {"astar": ratio("astar"), "rrtstar": ratio("rrtstar")},
        "astar_speedup": speedup(),
        "repairs_mean": float(np.mean([r.stats.repairs for r in ok])) if ok else None,
        "steps_mean": float(np.mean([r.stats.steps for r in ok])) if ok else None,
        "collision_checks_mean": float(np.mean([r.stats.collision_checks for r in ok])) if ok else None,
        "network": env.model.config.to_dict() if env.model else None,
        "offline": _offline(env),
        "rrtstar_budget_s": env.spec.planner.rrtstar_time_s,
        "machine": machine(),
        "date": time.strftime("%Y-%m-%d"),
    }
    return row, {"pairs": pairs, "records": records}


def _offline(env: Environment) -> dict[str, Any] | None:
    """What the model cost to make: dataset stages and training, as its checkpoint recorded them."""
    if env.model is None:
        return None
    dataset = env.model.meta.get("dataset") or {}
    m = env.model.metrics
    return {
        "dataset_paths": dataset.get("paths"),
        "dataset_timings_s": dataset.get("timings"),
        "train_time_s": m.get("train_time_s"),
        "epochs_run": m.get("epochs_run"),
        "best_val_loss": m.get("best_val_loss"),
        "stopped": m.get("stopped"),
        "threads": m.get("threads"),
        "command": env.model.meta.get("command"),
        "code": env.model.meta.get("code"),
    }


def offline_table(rows: list[dict[str, Any]]) -> str:
    lines = [
        "| Environment | oracle paths | grid + oracle (s) | shorten + resample (s) | training (min) | epochs | "
        "stopped by | threads | command |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        o = r.get("offline") or {}
        t = o.get("dataset_timings_s") or {}
        oracle = (t.get("grid_s") or 0) + (t.get("oracle_s") or 0)
        lines.append(
            f"| {r['environment']} | {o.get('dataset_paths')} | {oracle:.1f} | {t.get('postprocess_s', 0):.1f} "
            f"| {(o.get('train_time_s') or 0) / 60:.1f} | {o.get('epochs_run')} | {o.get('stopped')} "
            f"| {o.get('threads')} | `{o.get('command')}` |"
        )
    return "\n".join(lines) + "\n"


def _fmt(summary: dict[str, float] | None, key: str = "mean", digits: int = 3) -> str:
    if not summary:
        return "–"
    return f"{summary[key]:.{digits}f} ({summary['std']:.{digits}f})"


def markdown_table(rows: list[dict[str, Any]]) -> str:
    """This project's figures beside the paper's, row by row, with each target checked."""
    lines = [
        "| Environment | A* (s) | RRT* (s) | OracleNet (s) | OracleNet median / p99 (s) | OracleNet / A* | OracleNet / RRT* "
        "| A* ÷ OracleNet time: of means (median per query) | success | neural (no fallback) | no repair | fallback "
        "| targets missed |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        t, lr = r["time_s"], r["length_ratio"]
        on = t["oraclenet"] or {}
        misses = targets_missed(r)
        speed = r.get("astar_speedup") or {}
        faster = f"{speed['of_means']:.1f} × ({speed['median']:.1f} ×)" if "of_means" in speed else "–"
        lines.append(
            f"| {r['environment']} | {_fmt(t['astar'])} | {_fmt(t['rrtstar'])} | {_fmt(t['oraclenet'], digits=4)} "
            f"| {on.get('median', 0):.4f} / {on.get('p99', 0):.4f} | {_fmt(lr['astar'])} | {_fmt(lr['rrtstar'])} "
            f"| {faster} | {r['success_rate']:.1%} | {r['neural_success_rate']:.1%} | {r['no_repair_success_rate']:.1%} "
            f"| {r['fallback_rate']:.1%} | {', '.join(misses) or 'none'} |"
        )
        paper = PAPER.get(r["environment"])
        if paper:
            cells = [f"*{paper[k]}*" if paper[k] else "–" for k in ("astar", "rrtstar", "oraclenet", "r_astar", "r_rrtstar")]
            lines.append(f"| *paper* | {cells[0]} | {cells[1]} | {cells[2]} | | {cells[3]} | {cells[4]} | | | | | | |")
    return "\n".join(lines) + "\n"


def _png(fig: Any) -> bytes:
    import matplotlib.pyplot as plt

    from oraclenet.render import figure_png

    try:
        return figure_png(fig)
    finally:
        plt.close(fig)


def time_vs_dimension(rows: list[dict[str, Any]]) -> bytes:
    """The paper's Fig. 8: mean plan time of each planner against the c-space dimension."""
    import matplotlib.pyplot as plt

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


COLORS = {"oraclenet": "tab:blue", "astar": "tab:orange", "rrtstar": "tab:green"}


def time_vs_length(env: Environment, raw: dict[str, Any]) -> bytes:
    """The paper's Fig. 9: plan time of each query against its path length, OracleNet beside A*."""
    import matplotlib.pyplot as plt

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
    import matplotlib.pyplot as plt

    from oraclenet.render import draw_environment, draw_path, draw_query, spec_png

    out: dict[str, bytes] = {}
    recs = raw["records"]
    if env.spec.robot.kind != "point":
        for k, i in enumerate([i for i, r in enumerate(recs["oraclenet"]) if r is not None and r.success][:examples]):
            r = recs["oraclenet"][i]
            title = f"{env.spec.name}: OracleNet, length {r.length:.2f}, {r.timings['total_s'] * 1e3:.0f} ms"
            out[f"example{k + 1}"] = spec_png(env.spec, env.checker.scene, env.checker.space, title, [("oraclenet", r.path)])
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
    import matplotlib.pyplot as plt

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
