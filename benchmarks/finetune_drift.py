"""Why aggregation rounds on the shipped arm models stopped being kept: how a fine-tune's epochs plan,
from the shipped model, at several learning rates. Each run fine-tunes the active model as a round does
(`oraclenet.imitation.rounds.finetune`: the base dataset plus labelled paths, from the model's own
weights and normalisation) and after every epoch plans the round's selection queries (`select`, fallback
off). Epoch 0 is the shipped model. If even a tiny learning rate makes the first epoch plan worse, the
step size is not what undoes it: the next-waypoint loss the fine-tune lowers is not what the rollouts need.

    oraclenet --data-dir DATA dataset arm6     # the base dataset, and aggregation labels in DATA
    python -m benchmarks.finetune_drift arm6 --data-dir DATA --rounds 11 --learning-rates 2e-5 1e-4 --minutes 2

The labelled paths are the stored rounds `--rounds` of `DATA` (`oraclenet aggregate` keeps them there).
Writes benchmarks/finetune_drift.{md,json}.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
import torch

from oraclenet.builtins import builtin_spec
from oraclenet.evaluation import machine, write_records
from oraclenet.imitation.rounds import aggregated, select, selection_queries
from oraclenet.learning import ModelStore, checkpoint
from oraclenet.learning.network import NumpyPolicy
from oraclenet.learning.training import train
from oraclenet.oracle.dataset import load_dataset, stored_labels
from oraclenet.robots import collision_checker
from oraclenet.threads import limit_blas_threads

OUT = Path(__file__).resolve().parent
ORACLE = "the oracle's"


def measure(env: str, data_dir: str, rounds: list[int], learning_rate: float, minutes: float,
            eval_queries: int, distil: bool = False) -> dict[str, Any]:
    spec = builtin_spec(env)
    spec = spec.model_copy(update={"aggregation": spec.aggregation.model_copy(update={"eval_queries": eval_queries})})
    checker = collision_checker(spec)
    model = checkpoint.load(ModelStore("models").active_path(env), spec)
    base = load_dataset(Path(data_dir) / "datasets" / env / "dataset.npz", spec)
    labelled = stored_labels(data_dir, spec, range(min(rounds), max(rounds) + 1))
    data = aggregated(base, labelled)
    queries = selection_queries(checker, spec)
    ok, repaired = select(model.policy(), checker, spec, queries)
    epochs = [{"epoch": 0, "train_s": 0.0, "neural_success_rate": ok, "repaired_step_share": repaired}]

    def judged(train_s: float, epoch: int, weights: dict[str, torch.Tensor]) -> None:
        ok, repaired = select(NumpyPolicy(model.network, model.norm, weights), checker, spec, queries)
        epochs.append({"epoch": epoch, "train_s": train_s, "neural_success_rate": ok, "repaired_step_share": repaired})
        print(json.dumps({"learning_rate": learning_rate, **epochs[-1]}), flush=True)

    # --distil: the base paths taught as the shipped model steps along them, the labels as the oracle
    flags = np.arange(len(data.paths)) < len(base.paths) if distil else None
    outcome = train(spec, data, start_from=(model.weights, model.norm), max_minutes=minutes,
                    learning_rate=learning_rate, snapshot=judged, snapshot_weights="last", distil=flags)
    history = outcome.metrics["history"]
    return {"environment": env, "model": ModelStore("models").active_version(env), "learning_rate": learning_rate,
            "base_targets": "the shipped model's own steps" if distil else ORACLE,
            "base_paths": len(base.paths), "labelled_paths": len(data.paths) - len(base.paths),
            "selection_queries": len(queries), "epochs": epochs,
            "val_loss": [h["val_loss"] for h in history]}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("env")
    parser.add_argument("--data-dir", required=True)
    parser.add_argument("--rounds", type=int, nargs="+", required=True, help="the stored rounds whose labels to add")
    parser.add_argument("--learning-rates", type=float, nargs="+", default=[2e-5, 1e-4])
    parser.add_argument("--minutes", type=float, default=2.0)
    parser.add_argument("--eval-queries", type=int, default=300)
    parser.add_argument("--distil", action="store_true",
                        help="also each learning rate with the base paths taught as the shipped model steps")
    args = parser.parse_args()
    limit_blas_threads()
    torch.set_num_threads(1)
    rows = [measure(args.env, args.data_dir, args.rounds, lr, args.minutes, args.eval_queries, distil)
            for lr in args.learning_rates for distil in ([False, True] if args.distil else [False])]
    command = (f"python -m benchmarks.finetune_drift {args.env} --data-dir DATA --rounds "
               + " ".join(map(str, args.rounds)) + " --learning-rates " + " ".join(map(str, args.learning_rates))
               + f" --minutes {args.minutes} --eval-queries {args.eval_queries}" + (" --distil" if args.distil else ""))
    lines = [
        "# A fine-tune's epochs from a shipped model, by how they plan", "",
        f"`{command}` on {machine()}. Each row fine-tunes the active model (as an aggregation round does: "
        "base dataset plus the stored rounds' labelled paths, from its own weights) and plans the round's "
        "selection queries after every epoch, fallback off; epoch 0 is the shipped model. Cells: repaired "
        "share of branch steps, then neural success.", "",
        "| env | learning rate | base paths' targets | base + labelled paths | " + " | ".join(
            f"epoch {k}" for k in range(max(len(r["epochs"]) for r in rows))) + " |",
        "|---|---|---|---|" + "---|" * max(len(r["epochs"]) for r in rows),
    ]
    for r in rows:
        cells = [f"{e['repaired_step_share']:.1%}, {e['neural_success_rate']:.1%}" for e in r["epochs"]]
        lines.append(f"| {r['environment']} | {r['learning_rate']:g} | {r.get('base_targets', ORACLE)} "
                     f"| {r['base_paths']} + {r['labelled_paths']} | "
                     + " | ".join(cells) + " |")
    write_records(OUT / "finetune_drift", command, {"rows": rows}, "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
