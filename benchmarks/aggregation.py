"""Does oracle-labelled data aggregation beat the same minutes of plain training? From one shipped model,
R rounds of each, side by side, evaluated after every round on the same held-apart queries that no
straight motion solves (fallback off):

- `dagger`: each round collects the model's mistakes on fresh queries, the oracle labels them, and the
  model is fine-tuned on the dataset plus every labelled path so far;
- `control`: each round fine-tunes for the same minutes on the original dataset only.

    python benchmarks/aggregation.py difficult1 dagger --rounds 3 --minutes 5 --queries 1500 --max-states 6000
    python benchmarks/aggregation.py difficult1 control --rounds 3 --minutes 5
    python benchmarks/aggregation.py --report          # benchmarks/aggregation.md from every run's JSON
    python benchmarks/aggregation.py --rounds-of benchmarks/aggregation/2026-12-21   # its README's table

Each run writes `benchmarks/aggregation/<env>-<variant>.json` and its final checkpoint beside it. The
dataset must exist (`oraclenet dataset ENV`); the grid is read from, or saved to, the data folder.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

import torch

from oraclenet import atomic
from oraclenet.builtins import builtin_spec
from oraclenet.evaluation import machine
from oraclenet.imitation import collect_shard, evaluate, finetune
from oraclenet.learning import Checkpoint, ModelStore, checkpoint
from oraclenet.oracle import Dataset, cached_grid, dataset_path, grid_path, load_dataset
from oraclenet.robots import collision_checker
from oraclenet.spec import EnvironmentSpec, parse_spec

OUT = Path(__file__).resolve().parent / "aggregation"


def _spec(env: str, args: argparse.Namespace) -> EnvironmentSpec:
    raw = builtin_spec(env).model_dump(mode="json")
    raw["aggregation"].update(
        {"rounds": args.rounds, "finetune_minutes": args.minutes, "queries": args.queries,
         "max_states": args.max_states, "eval_queries": args.eval_queries}
    )
    return parse_spec(raw)


def run(env: str, variant: str, args: argparse.Namespace) -> dict[str, Any]:
    torch.set_num_threads(1)
    spec = _spec(env, args)
    checker = collision_checker(spec)
    store = ModelStore(args.models_dir)
    model = checkpoint.load(store.active_path(env), builtin_spec(env))
    base = load_dataset(dataset_path(args.data_dir, env), spec)
    graph = cached_grid(spec, grid_path(args.data_dir, env), checker) if spec.oracle.kind == "grid" else None
    first = evaluate(model.policy(), checker, spec)
    curve: list[dict[str, Any]] = [{"round": 0, "train_minutes": 0.0, "labelled_paths": 0, **_point(first)}]
    labelled: list[Dataset] = []
    current = model
    minutes = 0.0
    for round_ in range(1, args.rounds + 1):
        started = time.perf_counter()
        if variant == "dagger":
            labelled.append(collect_shard(spec, current, round_, 0, checker=checker, graph=graph))
        outcome, record = finetune(spec, current, base, labelled, round_, checker=checker)
        minutes += outcome.metrics["train_time_s"] / 60
        curve.append({
            "round": round_, "train_minutes": minutes, "labelled_paths": record["labelled_paths_total"],
            "round_s": time.perf_counter() - started, **_point(record["after"]),
            "collection": record["collection"],
        })
        current = Checkpoint(outcome.network, outcome.dof, outcome.norm, outcome.weights, current.spec_hash,
                             current.spec, outcome.metrics, current.meta)
        print(f"{env} {variant} round {round_}: {curve[-1]}", flush=True)
        last_outcome = outcome
    result = {
        "environment": env, "variant": variant, "rounds": args.rounds, "minutes_per_round": args.minutes,
        "queries_per_round": args.queries, "max_states": args.max_states, "eval_queries": args.eval_queries,
        "base_paths": len(base.paths), "network": spec.network.model_dump(mode="json"),
        "from_model": store.active_version(env), "curve": curve, "machine": machine(),
        "date": time.strftime("%Y-%m-%d"), "command": "python benchmarks/aggregation.py " + " ".join(sys.argv[1:]),
    }
    OUT.mkdir(parents=True, exist_ok=True)
    info = {"command": result["command"], "aggregation_benchmark": curve}
    checkpoint.save(checkpoint.to_dict(spec, last_outcome, info), OUT / f"{env}-{variant}.pt")
    atomic.write_text(OUT / f"{env}-{variant}.json", json.dumps(result, indent=2) + "\n")
    return result


def _point(figures: dict[str, Any]) -> dict[str, Any]:
    keys = ("no_repair_success_rate", "repaired_step_share", "neural_success_rate")
    return {**{k: figures[k] for k in keys}, "p99_ms": figures["time_s"]["p99"] * 1e3}


def report() -> str:
    runs = [json.loads(p.read_text()) for p in sorted(OUT.glob("*.json"))]
    lines = [
        "# Data aggregation against the same minutes of plain training",
        "",
        "Made by `benchmarks/aggregation.py` (the commands are in each row's JSON, `benchmarks/aggregation/`,",
        "beside the final checkpoints). Every point is measured on the same held-apart queries that no straight",
        "motion solves, with the fallback off; round 0 is the shipped model.",
        "",
        "| environment | variant | round | training minutes | labelled paths | no-repair success | repaired share "
        "| neural success | p99 (ms) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in runs:
        for p in r["curve"]:
            cells = [
                r["environment"], r["variant"], p["round"], f"{p['train_minutes']:.1f}", p["labelled_paths"],
                f"{p['no_repair_success_rate']:.1%}", f"{p['repaired_step_share']:.1%}",
                f"{p['neural_success_rate']:.1%}", f"{p['p99_ms']:.1f}",
            ]
            lines.append("| " + " | ".join(str(c) for c in cells) + " |")
    machines = sorted({r["machine"] for r in runs})
    lines += ["", f"Machine: {'; '.join(machines)}. Other jobs shared the 2 cores during these runs."]
    return "\n".join(lines) + "\n"


def shipped_report(models_dir: str) -> str:
    """The aggregation rounds in the records of the shipped (active) models, as the pipeline wrote them."""
    from oraclenet.builtins import builtin_names

    lines = [
        "# Data aggregation rounds of the shipped models",
        "",
        "From each active model's own record (`meta.aggregation`), as `oraclenet aggregate ENV` wrote it: every",
        "round's figures before and after its fine-tune, on the same held-apart queries that no straight",
        "motion solves, fallback off. Made by `python benchmarks/aggregation.py --shipped`.",
        "",
        "| environment | round | labelled paths (round / total) | no-repair success | repaired share | neural success "
        "| fine-tune (min) |",
        "|---|---|---|---|---|---|---|",
    ]
    store = ModelStore(models_dir)
    for env in builtin_names():
        model = checkpoint.load(store.active_path(env), builtin_spec(env))
        for r in model.meta.get("aggregation") or []:
            b, a = r["before"], r["after"]
            cells = [
                env, r["round"], f"{r['labelled_paths_this_round']} / {r['labelled_paths_total']}",
                f"{b['no_repair_success_rate']:.1%} → {a['no_repair_success_rate']:.1%}",
                f"{b['repaired_step_share']:.1%} → {a['repaired_step_share']:.1%}",
                f"{b['neural_success_rate']:.1%} → {a['neural_success_rate']:.1%}",
                f"{r['finetune']['train_time_s'] / 60:.1f}",
            ]
            lines.append("| " + " | ".join(str(c) for c in cells) + " |")
    return "\n".join(lines) + "\n"


def rounds_table(folder: Path) -> str:
    """One row per model record (`<version>.json`, as the model store writes them) in `folder`: the
    round that made it, how it was fine-tuned, and its figures before and after."""
    lines = [
        "| environment | version | round | labelled paths (round / aggregated) | learning rate | epoch chosen "
        "| held-apart queries | no-repair success | repaired share | neural success | made active |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for path in sorted(folder.glob("*.json")):
        record = json.loads(path.read_text())
        r = record["aggregation"][-1]
        b, a, tuned = r["before"], r["after"], r["finetune"]
        chosen = tuned.get("chosen_epoch")
        cells = [
            record["dataset"]["environment"], record["version"], r["round"],
            f"{r['labelled_paths_this_round']} / {r['labelled_paths_total']}",
            f"{tuned.get('learning_rate', 1e-3):g}",
            "lowest validation loss" if chosen is None else f"{chosen} of {len(tuned['epochs']) - 1}",
            b["queries"],
            f"{b['no_repair_success_rate']:.1%} → {a['no_repair_success_rate']:.1%}",
            f"{b['repaired_step_share']:.1%} → {a['repaired_step_share']:.1%}",
            f"{b['neural_success_rate']:.1%} → {a['neural_success_rate']:.1%}",
            "yes" if r["kept"] else "no",
        ]
        lines.append("| " + " | ".join(str(c) for c in cells) + " |")
    return "\n".join(lines) + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("env", nargs="?")
    parser.add_argument("variant", nargs="?", choices=["dagger", "control"])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--minutes", type=float, default=5.0)
    parser.add_argument("--queries", type=int, default=1500)
    parser.add_argument("--max-states", type=int, default=6000)
    parser.add_argument("--eval-queries", type=int, default=100)
    parser.add_argument("--models-dir", default="models")
    parser.add_argument("--data-dir", default="data")
    parser.add_argument("--report", action="store_true")
    parser.add_argument("--shipped", action="store_true", help="the rounds in the shipped models' records")
    parser.add_argument("--rounds-of", type=Path, help="print the table of the model records in this folder")
    args = parser.parse_args()
    if args.rounds_of:
        print(rounds_table(args.rounds_of), end="")
        return 0
    if args.shipped:
        atomic.write_text(OUT.parent / "aggregation_shipped.md", shipped_report(args.models_dir))
        return 0
    if args.report:
        atomic.write_text(OUT.parent / "aggregation.md", report())
        return 0
    if args.env is None or args.variant is None:
        parser.error("give ENV and VARIANT, or --report")
    run(args.env, args.variant, args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
