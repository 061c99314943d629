"""Capacity and data by measurement: which network, how big, and how many oracle paths, at equal CPU
budget. Each run trains one network from scratch for the same CPU minutes on one core, keeps what training
would have returned after every epoch, and afterwards measures each of those snapshots on the same
held-apart queries that no straight motion solves (fallback off): no-repair success and the repaired
share of branch steps, against training minutes and against the paths the network was trained on.

    # the datasets, as shards made by 2 processes at once (the queue's 2 workers), then merged
    python benchmarks/capacity.py data difficult3 --paths 20000 --shards 2
    python benchmarks/capacity.py data difficult3 --paths 100000 --shards 4
    # one run per compared network (each writes benchmarks/capacity/<env>-<label>.{json,pt})
    python benchmarks/capacity.py train difficult3 mlp3x256-20k --kind mlp --layers 3 --units 256 \
        --paths 20000 --minutes 8
    python benchmarks/capacity.py report           # benchmarks/capacity.md (+ figures) from every run

The commands that made the committed runs are in each run's JSON. Datasets go to `data/capacity/`.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import sys
import time
from pathlib import Path
from typing import Any

import torch

from oraclenet import atomic
from oraclenet.builtins import builtin_spec
from oraclenet.evaluation import machine
from oraclenet.imitation import evaluate
from oraclenet.learning import checkpoint, train
from oraclenet.learning.network import NumpyPolicy
from oraclenet.oracle import Dataset, cached_grid, generate_shard, grid_path, load_dataset, merge_shards, save_dataset
from oraclenet.robots import collision_checker
from oraclenet.spec import EnvironmentSpec, parse_spec

OUT = Path(__file__).resolve().parent / "capacity"
DATA = Path("data")


def _spec(env: str, paths: int, shards: int, eval_queries: int, network: dict[str, Any] | None = None,
          minutes: float | None = None, clearance: float | None = None, floor: float | None = None) -> EnvironmentSpec:
    raw = builtin_spec(env).model_dump(mode="json")
    raw["oracle"].update({"paths": paths, "shards": shards})
    # a grid oracle keeps its c-space distance (`oracle.clearance`), an OMPL one its covering spheres'
    # distance in metres (`oracle.sphere_clearance`)
    raw["oracle"]["clearance" if raw["oracle"]["kind"] == "grid" else "sphere_clearance"] = clearance
    if floor is not None:  # halving down to it where a query's ends are not that clear
        raw["oracle"]["sphere_clearance_floor"] = floor
    raw["aggregation"]["eval_queries"] = eval_queries
    if network is not None:
        raw["network"].update(network)
    if minutes is not None:
        raw["training"].update({"max_minutes": minutes, "epochs": 10_000, "patience": 10_000, "threads": 1})
    return parse_spec(raw)


def _dataset_file(env: str, paths: int, clearance: float | None = None, floor: float | None = None) -> Path:
    name = f"{env}-{paths}" + ("" if clearance is None else f"-clear{clearance:g}") + ("" if floor is None else
                                                                                     f"-floor{floor:g}")
    return DATA / "capacity" / f"{name}.npz"


def _shard(job: tuple[str, int, int, int, float | None, float | None]) -> Dataset:
    env, paths, shards, shard, clearance, floor = job
    torch.set_num_threads(1)
    spec = _spec(env, paths, shards, 10, clearance=clearance, floor=floor)
    checker = collision_checker(spec)
    graph = cached_grid(spec, grid_path(DATA, env), checker) if spec.oracle.kind == "grid" else None
    return generate_shard(spec, shard, checker, graph)


def make_data(env: str, paths: int, shards: int, workers: int, clearance: float | None = None,
              floor: float | None = None) -> dict[str, Any]:
    spec = _spec(env, paths, shards, 10, clearance=clearance, floor=floor)
    if spec.oracle.kind == "grid":  # built once, before the shards read it
        cached_grid(spec, grid_path(DATA, env), collision_checker(spec))
    started = time.perf_counter()
    with multiprocessing.get_context("spawn").Pool(workers) as pool:
        parts = pool.map(_shard, [(env, paths, shards, i, clearance, floor) for i in range(shards)])
    wall = time.perf_counter() - started
    merged = merge_shards(spec, parts)
    merged.meta["wall_s"] = wall
    save_dataset(merged, _dataset_file(env, paths, clearance, floor))
    print(f"{env}: {paths} paths in {shards} shards on {workers} processes, {wall:.0f} s wall", flush=True)
    return merged.meta


def run(args: argparse.Namespace) -> dict[str, Any]:
    torch.set_num_threads(1)
    network = {"kind": args.kind, "layers": args.layers, "units": args.units}
    data = load_dataset(_dataset_file(args.env, args.paths, args.clearance, args.floor))
    spec = _spec(args.env, args.paths, int(data.meta.get("shards", 1)), args.eval_queries, network, args.minutes,
                 args.clearance, args.floor)
    snapshots: list[tuple[float, int, dict[str, torch.Tensor]]] = []
    marks = iter(sorted(args.marks))
    next_mark = [next(marks, None)]

    def keep(train_s: float, epoch: int, weights: dict[str, torch.Tensor]) -> None:
        # the first epoch, then the first epoch past each mark (minutes): the curve's points
        mark = next_mark[0]
        if not snapshots or (mark is not None and train_s >= mark * 60):
            snapshots.append((train_s, epoch, weights))
            while next_mark[0] is not None and train_s >= next_mark[0] * 60:
                next_mark[0] = next(marks, None)

    # CPU time: the budget each network gets does not depend on what else shares the machine
    outcome = train(spec, data, snapshot=keep, clock=time.process_time)
    if snapshots[-1][1] != outcome.metrics["epochs_run"]:
        snapshots.append((outcome.metrics["train_time_s"], outcome.metrics["epochs_run"], outcome.weights))
    checker = collision_checker(spec)
    curve = []
    for train_s, epoch, weights in snapshots:
        figures = evaluate(NumpyPolicy(outcome.network, outcome.norm, weights), checker, spec)
        curve.append({
            "train_minutes": train_s / 60, "epoch": epoch,
            "no_repair_success_rate": figures["no_repair_success_rate"],
            "repaired_step_share": figures["repaired_step_share"],
            "neural_success_rate": figures["neural_success_rate"],
            "median_ms": figures["time_s"]["median"] * 1e3, "p99_ms": figures["time_s"]["p99"] * 1e3,
        })
        print(f"{args.env} {args.label}: {curve[-1]}", flush=True)
    metrics = {k: v for k, v in outcome.metrics.items() if k != "history"}
    result = {
        "environment": args.env, "label": args.label, "network": network, "paths": args.paths,
        "clearance": args.clearance, "clearance_floor": args.floor,
        "budget_minutes": args.minutes, "eval_queries": args.eval_queries, "metrics": metrics,
        "curve": curve, "machine": machine(), "date": time.strftime("%Y-%m-%d"),
        "command": "python benchmarks/capacity.py " + " ".join(sys.argv[1:]),
    }
    OUT.mkdir(parents=True, exist_ok=True)
    checkpoint.save(checkpoint.to_dict(spec, outcome, {"capacity_benchmark": result}),
                    OUT / f"{args.env}-{args.label}.pt")
    atomic.write_text(OUT / f"{args.env}-{args.label}.json", json.dumps(result, indent=2) + "\n")
    return result


def shipped(env: str, eval_queries: int) -> dict[str, Any]:
    """The shipped model (its first training, then its data-aggregation rounds) on the same queries: the
    "with aggregation" point. Its minutes are those its own record holds (wall time, when it was made)."""
    from oraclenet.learning import ModelStore

    torch.set_num_threads(1)
    spec = _spec(env, builtin_spec(env).oracle.paths, builtin_spec(env).oracle.shards, eval_queries)
    store = ModelStore("models")
    model = checkpoint.load(store.active_path(env), builtin_spec(env))
    rounds = model.meta.get("aggregation") or []
    finetune_s = sum(float(r["finetune"]["train_time_s"]) for r in rounds)
    # The first training: the version the first round started from, as its record holds it.
    start = rounds[0]["from_version"] if rounds else store.active_version(env)
    base_s = next((float(v["metrics"]["train_time_s"]) for v in store.versions(env) if v.get("version") == start),
                  float(model.metrics.get("train_time_s", 0.0)))
    figures = evaluate(model.policy(), collision_checker(spec), spec)
    point = {
        "train_minutes": (max(base_s, 0.0) + finetune_s) / 60, "epoch": int(model.metrics.get("epochs_run", 0)),
        "no_repair_success_rate": figures["no_repair_success_rate"],
        "repaired_step_share": figures["repaired_step_share"],
        "neural_success_rate": figures["neural_success_rate"],
        "median_ms": figures["time_s"]["median"] * 1e3, "p99_ms": figures["time_s"]["p99"] * 1e3,
    }
    network = {k: model.network.model_dump()[k] for k in ("kind", "layers", "units")}
    oracle = model.spec.get("oracle", {})  # the paths it learned from, as its own spec has them
    result = {
        "environment": env, "label": f"shipped (+{len(rounds)} aggregation rounds)", "network": network,
        "paths": builtin_spec(env).oracle.paths, "clearance": oracle.get("clearance") or oracle.get("sphere_clearance"),
        "clearance_floor": oracle.get("sphere_clearance_floor"),
        "budget_minutes": point["train_minutes"],
        "eval_queries": eval_queries, "metrics": {"parameters": model.metrics.get("parameters"),
                                                  "epochs_run": point["epoch"]},
        "curve": [point], "machine": machine(), "date": time.strftime("%Y-%m-%d"),
        "labelled_paths": rounds[-1]["labelled_paths_total"] if rounds else 0,
        "command": "python benchmarks/capacity.py " + " ".join(sys.argv[1:]),
    }
    OUT.mkdir(parents=True, exist_ok=True)
    atomic.write_text(OUT / f"{env}-shipped.json", json.dumps(result, indent=2) + "\n")
    return result


def planned_lengths(
    planners: dict[str, Any], pairs: list[tuple[Any, Any]], reference: list[float]
) -> dict[str, dict[str, Any]]:
    """Each planner's paths on `pairs` (fallback off; seeded per query), the planners taking turns query by
    query so that a change in the machine's load falls on all alike, against `reference` lengths: the mean
    and worst ratio over the solved queries, no-repair success, and the plan time (median, p99, in ms)."""
    import time

    import numpy as np

    from oraclenet.planners import PlanOptions

    results: dict[str, list[Any]] = {label: [] for label in planners}
    spent: dict[str, list[float]] = {label: [] for label in planners}
    for i, (s, g) in enumerate(pairs):
        for label, planner in planners.items():
            began = time.perf_counter()
            results[label].append(planner.plan(s, g, PlanOptions(seed=i, fallback=False, other_routes=False)))
            spent[label].append((time.perf_counter() - began) * 1e3)
    out = {}
    for label, done in results.items():
        ratios = np.array([r.length / ref for r, ref in zip(done, reference) if r.success and ref > 0])
        out[label] = {"queries": len(pairs), "solved": len(ratios), "mean": float(ratios.mean()),
                      "max": float(ratios.max()),
                      "no_repair": float(np.mean([r.success and r.stats.repairs == 0 for r in done])),
                      "time_ms": {"median": float(np.median(spent[label])),
                                  "p99": float(np.percentile(spent[label], 99))}}
    return out


def lengths(env: str, labels: list[str], queries: int) -> None:
    """The path length each run's final checkpoint gives, against A* (rewired and shortcut alike), on the
    same non-trivial queries, fallback off: a run that repairs less may still take longer ways round.
    Written into each run's JSON as `length_vs_astar`."""
    import numpy as np

    from oraclenet.cli import load_environment
    from oraclenet.imitation import nontrivial_queries
    from oraclenet.planners import OracleNetPlanner, PlanOptions

    torch.set_num_threads(1)
    environment = load_environment(env, "models")
    checker = environment.checker
    pairs = nontrivial_queries(checker, queries, np.random.default_rng(11))
    astar = environment.planner("astar")
    reference = [astar.plan(s, g, PlanOptions(seed=i)).length for i, (s, g) in enumerate(pairs)]
    planners = {label: OracleNetPlanner(checkpoint.load(OUT / f"{env}-{label}.pt").policy(), checker,
                                        builtin_spec(env).planner) for label in labels}
    for label, measured in planned_lengths(planners, pairs, reference).items():
        figures = {**measured, "command": "python benchmarks/capacity.py " + " ".join(sys.argv[1:])}
        path = OUT / f"{env}-{label}.json"
        result = json.loads(path.read_text())
        result["length_vs_astar"] = figures
        atomic.write_text(path, json.dumps(result, indent=2) + "\n")
        print(f"{env} {label}: length vs A* mean {figures['mean']:.4f}, max {figures['max']:.3f}", flush=True)


def load_runs() -> list[dict[str, Any]]:
    return [json.loads(p.read_text()) for p in sorted(OUT.glob("*.json"))]


def report(runs: list[dict[str, Any]]) -> str:
    lines = [
        "# Capacity and data at equal CPU budget",
        "",
        "Made by `benchmarks/capacity.py` (each run's command is in its JSON in `benchmarks/capacity/`, beside",
        "its final checkpoint). Every run trains from scratch on one core for the same budget; each point is",
        "what training would have returned at that minute (its best validation epoch so far: where points repeat,",
        "the validation loss had stopped falling), measured on the same held-apart queries that no straight",
        "motion solves, fallback off. The figures are `capacity-<env>.png`.",
        "",
    ]
    for env in sorted({r["environment"] for r in runs}):
        mine = [r for r in runs if r["environment"] == env]
        lines += [
            f"## {env}",
            "",
            "| run | network | parameters | oracle | paths | budget (min) | epochs | no-repair success "
            "| repaired share | neural success | median / p99 (ms) | length vs A* (mean / max) | machine |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
        ]
        for r in mine:
            n, last = r["network"], r["curve"][-1]
            oracle = _oracle_label(env, r.get("clearance"), r.get("clearance_floor"))
            length = r.get("length_vs_astar")
            lengths_cell = f"{length['mean']:.3f} / {length['max']:.3f}" if length else "–"
            lines.append(
                f"| {r['label']} | {n['kind']} {n['layers']}×{n['units']} | {r['metrics']['parameters']:,} "
                f"| {oracle} | {r['paths']:,} | {r['budget_minutes']:g} | {r['metrics']['epochs_run']} "
                f"| {last['no_repair_success_rate']:.1%} | {last['repaired_step_share']:.1%} "
                f"| {last['neural_success_rate']:.1%} | {last['median_ms']:.1f} / {last['p99_ms']:.1f} "
                f"| {lengths_cell} "
                f"| {r['machine'].split(',')[0]} |"
            )
        lines += _clearance_lines(mine)
        lines += ["", "The curves (no-repair success / repaired share at each snapshot):", ""]
        for r in mine:
            points = ", ".join(
                f"{p['train_minutes']:.1f} min: {p['no_repair_success_rate']:.0%} / {p['repaired_step_share']:.1%}"
                for p in r["curve"]
            )
            lines.append(f"- {r['label']}: {points}")
        lines.append("")
    machines = sorted({r["machine"] for r in runs})
    lines += [f"Machines: {'; '.join(machines)}. Two runs shared the 2 cores at a time, one core each. Budgets are"
              " CPU minutes, so a slower machine does less in the same budget: compare rows of one machine.", ""]
    return "\n".join(lines)


def _oracle_label(env: str, clearance: float | None, floor: float | None = None) -> str:
    """A grid oracle's paths are optimal, or keep `clearance` in c-space units; an OMPL oracle's are one
    simplified RRT-Connect run, or keep their covering spheres `clearance` metres from the scene (down to
    `floor` where a query's ends are not that clear)."""
    if builtin_spec(env).oracle.kind == "grid":
        return f"clearance {clearance:g}" if clearance else "optimal"
    if not clearance:
        return "RRT-Connect, simplified"
    return f"spheres {clearance * 100:g} cm clear" + (f", down to {floor * 100:g} cm" if floor else "")


def _clearance_lines(runs: list[dict[str, Any]]) -> list[str]:
    """Each run on oracle paths with a clearance against its twin on optimal paths (same network, paths,
    budget and machine): what keeping the distance buys, and what it costs in length."""
    out = []
    for r in runs:
        if not r.get("clearance"):
            continue
        twin = next((o for o in runs if not o.get("clearance") and o["network"] == r["network"]
                     and o["paths"] == r["paths"] and o["budget_minutes"] == r["budget_minutes"]
                     and o["machine"] == r["machine"]), None)
        if twin is None:
            continue
        a, b = twin["curve"][-1], r["curve"][-1]
        la, lb = twin.get("length_vs_astar"), r.get("length_vs_astar")
        length = f"; length vs A* {la['mean']:.3f} → {lb['mean']:.3f} (worst {la['max']:.3f} → {lb['max']:.3f})" \
            if la and lb else ""
        mine = _oracle_label(r["environment"], r["clearance"], r.get("clearance_floor"))
        out.append(f"- {mine} ({r['label']}) against"
                   f" {_oracle_label(r['environment'], None)} ({twin['label']}), same"
                   f" budget: no-repair success {a['no_repair_success_rate']:.1%} → {b['no_repair_success_rate']:.1%},"
                   f" repaired share {a['repaired_step_share']:.1%} → {b['repaired_step_share']:.1%}{length}")
    return [""] + out if out else []


def figures(runs: list[dict[str, Any]]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    for env in sorted({r["environment"] for r in runs}):
        fig, axes = plt.subplots(1, 3, figsize=(14, 4))
        for r in (r for r in runs if r["environment"] == env):
            minutes = [p["train_minutes"] for p in r["curve"]]
            axes[0].plot(minutes, [p["no_repair_success_rate"] for p in r["curve"]], marker="o", label=r["label"])
            axes[1].plot(minutes, [p["repaired_step_share"] for p in r["curve"]], marker="o", label=r["label"])
            axes[2].scatter([r["paths"]], [r["curve"][-1]["no_repair_success_rate"]], label=r["label"])
        axes[0].set(xlabel="training minutes (1 core)", ylabel="no-repair success", title=env)
        axes[1].set(xlabel="training minutes (1 core)", ylabel="repaired share of branch steps")
        axes[2].set(xlabel="oracle paths", ylabel="no-repair success at the budget", xscale="log")
        axes[0].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(OUT.parent / "figures" / f"capacity-{env}.png", dpi=90)
        plt.close(fig)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    d = sub.add_parser("data")
    d.add_argument("env")
    d.add_argument("--paths", type=int, required=True)
    d.add_argument("--shards", type=int, default=2)
    d.add_argument("--workers", type=int, default=2)
    d.add_argument("--clearance", type=float, default=None,
                   help="oracle paths that keep this distance (grid: c-space units; URDF arm: its spheres, metres)")
    d.add_argument("--floor", type=float, default=None, help="URDF arm: halve the clearance down to this")
    t = sub.add_parser("train")
    t.add_argument("env")
    t.add_argument("label")
    t.add_argument("--kind", choices=["mlp", "lstm"], default="mlp")
    t.add_argument("--layers", type=int, default=3)
    t.add_argument("--units", type=int, default=256)
    t.add_argument("--paths", type=int, default=20000)
    t.add_argument("--minutes", type=float, default=8.0)
    t.add_argument("--marks", type=float, nargs="+", default=[1, 2, 4, 6])
    t.add_argument("--eval-queries", type=int, default=200)
    t.add_argument("--clearance", type=float, default=None, help="train on the dataset made with this clearance")
    t.add_argument("--floor", type=float, default=None, help="... and this floor")
    sh = sub.add_parser("shipped")
    sh.add_argument("env")
    sh.add_argument("--eval-queries", type=int, default=200)
    ln = sub.add_parser("lengths")
    ln.add_argument("env")
    ln.add_argument("labels", nargs="+")
    ln.add_argument("--queries", type=int, default=300)
    sub.add_parser("report")
    args = parser.parse_args()
    if args.command == "data":
        make_data(args.env, args.paths, args.shards, args.workers, args.clearance, args.floor)
    elif args.command == "train":
        run(args)
    elif args.command == "shipped":
        shipped(args.env, args.eval_queries)
    elif args.command == "lengths":
        lengths(args.env, args.labels, args.queries)
    else:
        runs = load_runs()
        figures(runs)
        atomic.write_text(OUT.parent / "capacity.md", report(runs))
    return 0


if __name__ == "__main__":
    sys.exit(main())
