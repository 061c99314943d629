"""The benchmark tables as Markdown, this project's figures beside the paper's."""

from __future__ import annotations

import fcntl
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from oraclenet import atomic
from oraclenet.evaluation.metrics import nontrivial_targets_missed, targets_missed
from oraclenet.evaluation.plots import time_vs_dimension
from oraclenet.evaluation.runner import machine

__all__ = ["PAPER", "markdown_table", "nontrivial_table", "offline_table", "write_table"]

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


def _markdown(columns: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    """A Markdown table: a header, its rule, one line per row."""
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(str(cell) for cell in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def offline_table(rows: list[dict[str, Any]]) -> str:
    body = []
    for r in rows:
        o = r.get("offline") or {}
        t = o.get("dataset_timings_s") or {}
        oracle = (t.get("grid_s") or 0) + (t.get("oracle_s") or 0)
        body.append([
            r["environment"], o.get("dataset_paths"), f"{oracle:.1f}", f"{t.get('postprocess_s', 0):.1f}",
            f"{(o.get('train_time_s') or 0) / 60:.1f}", o.get("epochs_run"), o.get("stopped"), o.get("threads"),
            f"`{o.get('command')}`",
        ])
    columns = [
        "Environment", "oracle paths", "grid + oracle (s)", "shorten + resample (s)", "training (min)", "epochs",
        "stopped by", "threads", "command",
    ]
    return _markdown(columns, body)


def _fmt(summary: dict[str, float] | None, key: str = "mean", digits: int = 3) -> str:
    if not summary:
        return "–"
    return f"{summary[key]:.{digits}f} ({summary['std']:.{digits}f})"


def markdown_table(rows: list[dict[str, Any]]) -> str:
    """This project's figures beside the paper's, row by row, with each target checked."""
    body: list[list[object]] = []
    for r in rows:
        t, lr = r["time_s"], r["length_ratio"]
        on = t["oraclenet"] or {}
        speed = r.get("astar_speedup") or {}
        faster = f"{speed['of_means']:.1f} × ({speed['median']:.1f} ×)" if "of_means" in speed else "–"
        body.append([
            r["environment"], _fmt(t["astar"]), _fmt(t["rrtstar"]), _fmt(t["oraclenet"], digits=4),
            f"{on.get('median', 0):.4f} / {on.get('p99', 0):.4f}", _fmt(lr["astar"]), _fmt(lr["rrtstar"]), faster,
            f"{r['success_rate']:.1%}", f"{r['neural_success_rate']:.1%}", f"{r['no_repair_success_rate']:.1%}",
            f"{r['fallback_rate']:.1%}", ", ".join(targets_missed(r)) or "none",
        ])
        paper = PAPER.get(r["environment"])
        if paper:
            cells = [f"*{paper[k]}*" if paper[k] else "–" for k in ("astar", "rrtstar", "oraclenet", "r_astar", "r_rrtstar")]
            body.append(["*paper*", *cells[:3], "", *cells[3:], "", "", "", "", "", ""])
    columns = [
        "Environment", "A* (s)", "RRT* (s)", "OracleNet (s)", "OracleNet median / p99 (s)", "OracleNet / A*",
        "OracleNet / RRT*", "A* ÷ OracleNet time: of means (median per query)", "success", "neural (no fallback)",
        "no repair", "fallback", "targets missed",
    ]
    return _markdown(columns, body)


def nontrivial_table(rows: list[dict[str, Any]]) -> str:
    """The figures over the queries that need the network (no single straight motion joins start and
    goal), with the imitation and fixed-time issues' targets checked."""
    body = []
    for r in rows:
        nt = r.get("nontrivial") or {}
        if not nt.get("queries"):
            continue
        t, fastest, first = nt["time_s"], nt.get("time_s_fastest"), nt.get("time_s_interleaved")
        body.append([
            r["environment"], f"{r['direct_rate']:.1%}", nt["queries"], f"{nt['success_rate']:.1%}",
            f"{nt['neural_success_rate']:.1%}", f"{nt['no_repair_success_rate']:.1%}", f"{nt['fallback_rate']:.1%}",
            f"{nt['repaired_step_share']:.1%}", _tail_ms(t), _tail_ms(first) if first else "–",
            _tail_ms(fastest) if fastest else "–",
            ", ".join(nontrivial_targets_missed(r)) or "none",
        ])
    columns = [
        "Environment", "direct (all queries)", "non-trivial queries", "success", "neural (no fallback)", "no repair",
        "fallback", "repaired share of branch steps", "median / p99 / max (ms)",
        "first pass, after each previous query's A* and RRT* plans: median / p99 / max (ms)", "each query's fastest of its tries: median / p99 / max (ms)", "targets missed",
    ]
    return _markdown(columns, body)


def _tail_ms(t: dict[str, float]) -> str:
    return f"{t['median'] * 1e3:.1f} / {t['p99'] * 1e3:.1f} / {t['max'] * 1e3:.1f}"


def _machines(rows: list[dict[str, Any]]) -> str:
    """Where the rows were measured: rows are merged in from runs on other days, maybe other machines."""
    def of(row: dict[str, Any]) -> str:
        return str(row.get("machine", "an unrecorded machine"))

    names = sorted({of(r) for r in rows})
    if len(names) <= 1:
        return names[0] if names else machine()
    each = "; ".join(f"{m} ({', '.join(r['environment'] for r in rows if of(r) == m)})" for m in names)
    return each + ", so times compare within a row, and across rows only of one machine"


def _header(table_name: str, rows: list[dict[str, Any]]) -> str:
    return (
        f"# {table_name}: OracleNet against A* and RRT*\n\n"
        f"Measured with `oraclenet benchmark` on {_machines(rows)}. Times are mean (std) seconds per plan; "
        "ratios are mean (std) of per-query path-length ratios (below 1: OracleNet is shorter). *paper* rows are "
        "the paper's figures (a Titan Xp GPU machine, Keras). RRT* and A* ran on the first `rrtstar_queries` and "
        "`astar_queries` queries of each row, RRT* with the budget `rrtstar_budget_s` (see the JSON).\n\n"
        "The first table is over **all** queries, the direct ones included (one free straight motion joins "
        "start and goal: no network step runs). The second counts only what needs the network.\n\n"
    )


def write_table(out: Path, table_name: str, rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Merge `rows` into `out/<table_name>.json` (a row per environment, the newest kept) and write its
    Markdown beside it; returns the merged rows. Benchmarks of several environments may run at once: a
    lock file serialises the merges."""
    table = out / f"{table_name}.json"
    out.mkdir(parents=True, exist_ok=True)
    with open(out / f".{table_name}.lock", "w") as lock:  # benchmarks of several environments may run at once
        fcntl.flock(lock, fcntl.LOCK_EX)
        merged = _upsert_rows(table, rows)
        atomic.write_text(table, json.dumps(merged, indent=2) + "\n")
        offline = (
            "\n## Offline cost per environment\n\n"
            "Targets: 20,000 oracle paths in under 30 s; training in at most 20 minutes on 2 cores.\n\n"
        )
        nontrivial = (
            "\n## Queries that need the network\n\n"
            "Over the queries no single straight motion solves; `repaired share` is repairs over all branch "
            "proposals; times are the product's plans (repair and fallback on), failures included. Plans are "
            "seeded, so each pass over these queries plans as the first did (`tries` in the JSON). The first pass "
            "interleaves the baselines: each OracleNet plan there follows the previous query's A* plan and RRT*'s "
            "(a second's search on the first `rrtstar_queries`), which leave the caches cold for it. The table's "
            "times are the next pass, OracleNet's own over the same queries, one plan after another as a "
            "planning service runs them; each query's fastest over all passes shows what of the tail was this "
            "shared host's load, not the planner. The targets are checked on OracleNet's own pass.\n\n"
        )
        atomic.write_text(
            out / f"{table_name}.md",
            _header(table_name, merged) + markdown_table(merged) + nontrivial + nontrivial_table(merged) + offline
            + offline_table(merged),
        )
        if len(merged) > 1 and any(r.get("robot", "point") != "point" for r in merged):
            atomic.write_bytes(out / "figures" / f"{table_name}-time-vs-dimension.png", time_vs_dimension(merged))
    return merged


def _upsert_rows(path: Path, rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    existing: list[dict[str, Any]] = json.loads(path.read_text()) if path.exists() else []
    by_name = {r["environment"]: r for r in existing}
    for r in rows:
        by_name[r["environment"]] = r
    order = [r["environment"] for r in existing] + [r["environment"] for r in rows]
    seen: list[str] = []
    for n in order:
        if n not in seen:
            seen.append(n)
    return [by_name[n] for n in seen]
