"""The `oraclenet` command line: dataset, train, plan, benchmark, envs (and the service's up/worker)."""

from __future__ import annotations

import argparse
import json
import os
import shlex
import sys
import time
from pathlib import Path
from typing import Any

from oraclenet.errors import OracleNetError
from oraclenet.threads import limit_blas_threads

DEFAULT_DATA = os.environ.get("ORACLENET_DATA_DIR", "data")
DEFAULT_MODELS = os.environ.get("ORACLENET_MODELS_DIR", "models")


class ProgressBar:
    """One self-rewriting line on stderr: bar, percentage, epoch, loss, ETA."""

    def __init__(self, stream: Any = sys.stderr, width: int = 28) -> None:
        self.stream, self.width = stream, width
        self.tty = hasattr(stream, "isatty") and stream.isatty()
        self._last = 0.0

    def __call__(self, p: Any) -> None:
        now = time.monotonic()
        final = p.val_loss is not None or p.fraction >= 1.0
        if not final and now - self._last < 0.5:
            return
        self._last = now
        filled = int(round(self.width * min(1.0, p.fraction)))
        bar = "#" * filled + "." * (self.width - filled)
        parts = [f"{p.stage:8s} [{bar}] {p.fraction:6.1%}"]
        if p.epoch is not None:
            parts.append(f"epoch {p.epoch}/{p.epochs}")
        if p.loss is not None:
            parts.append(f"loss {p.loss:.5f}")
        if p.val_loss is not None:
            parts.append(f"val {p.val_loss:.5f}")
        if p.eta_s is not None:
            parts.append(f"ETA {int(p.eta_s) // 60}m{int(p.eta_s) % 60:02d}s")
        if p.message and p.epoch is None:
            parts.append(p.message)
        line = "  ".join(parts)
        if self.tty:
            self.stream.write("\r" + line.ljust(110) + ("\n" if p.val_loss is not None else ""))
        elif final:
            self.stream.write(line + "\n")
        self.stream.flush()


def _point(text: str) -> list[float]:
    try:
        return [float(v) for v in text.split(",")]
    except ValueError as e:
        raise argparse.ArgumentTypeError(f"{text!r} is not a comma-separated list of numbers") from e


def cmd_envs(args: argparse.Namespace) -> int:
    from oraclenet.builtins import builtin_names, builtin_spec
    from oraclenet.learning.store import ModelStore

    store = ModelStore(args.models_dir)
    for name in builtin_names():
        spec = builtin_spec(name)
        trained = "trained" if store.active_version(name) else "untrained"
        print(f"{name:12s} {spec.robot.kind:6s} dof={spec.dof}  {trained:9s}  {spec.description}")
    return 0


def cmd_dataset(args: argparse.Namespace) -> int:
    from oraclenet.builtins import resolve_spec
    from oraclenet.oracle.dataset import dataset_path, generate_dataset, save_dataset
    from oraclenet.oracle.grid import cached_grid, grid_path

    spec = resolve_spec(args.env)
    bar = ProgressBar()
    graph, grid_s = None, 0.0
    if spec.oracle.kind == "grid":  # kept on disk: the benchmark's A* and the service reuse it
        t0 = time.perf_counter()
        graph = cached_grid(spec, grid_path(args.data_dir, spec.name), progress=bar)
        grid_s = time.perf_counter() - t0
    dataset = generate_dataset(spec, progress=bar, paths=args.paths, graph=graph)
    dataset.meta["timings"] = {"grid_s": grid_s, **dataset.meta["timings"]}
    path = dataset_path(args.data_dir, spec.name)
    save_dataset(dataset, path)
    t = dataset.meta["timings"]
    print(
        f"{spec.name}: {dataset.meta['paths']} oracle paths -> {path}  "
        f"(grid {t['grid_s']:.1f} s, oracle {t['oracle_s']:.1f} s, shorten+resample {t['postprocess_s']:.1f} s)"
    )
    return 0


def _code_version() -> str:
    """The git commit the command ran from (`-dirty` with uncommitted changes), when there is one."""
    import subprocess

    try:
        head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, timeout=5)
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], capture_output=True,
                               text=True, timeout=5)
    except (OSError, subprocess.TimeoutExpired):
        return "unknown"
    return "unknown" if head.returncode != 0 else head.stdout.strip() + ("-dirty" if dirty.stdout.strip() else "")


def _with_overrides(spec: Any, args: argparse.Namespace) -> Any:
    """The spec with the network and training settings given on the command line."""
    network = {k: v for k, v in (("kind", args.network), ("layers", args.layers), ("units", args.units)) if v}
    training = {k: v for k, v in (("epochs", args.epochs), ("max_minutes", args.max_minutes)) if v}
    raw = spec.model_dump(mode="json")
    raw["network"].update(network)
    raw["training"].update(training)
    from oraclenet.spec import parse_spec

    return parse_spec(raw)


def cmd_train(args: argparse.Namespace) -> int:
    import torch

    from oraclenet.builtins import resolve_spec
    from oraclenet.learning import checkpoint
    from oraclenet.learning.store import ModelStore
    from oraclenet.learning.training import train
    from oraclenet.oracle.dataset import dataset_path, generate_dataset, load_dataset, save_dataset

    spec = _with_overrides(resolve_spec(args.env), args)
    if args.threads:
        torch.set_num_threads(args.threads)
    path = dataset_path(args.data_dir, spec.name)
    if path.exists():
        dataset = load_dataset(path, spec)
    else:
        print(f"no dataset at {path}: generating it first", file=sys.stderr)
        dataset = generate_dataset(spec, progress=ProgressBar())
        save_dataset(dataset, path)
    # the code as it starts: a long run's checkout may move on before it ends
    command, code = "oraclenet " + " ".join(shlex.quote(a) for a in args.argv), _code_version()
    outcome = train(spec, dataset, progress=ProgressBar())
    info = {"command": command, "code": code, "dataset": dataset.meta}
    data = checkpoint.to_dict(spec, outcome, info)
    version = ModelStore(args.models_dir).save(spec.name, data, info)
    m = outcome.metrics
    print(
        f"{spec.name}: model {version} (best val loss {m['best_val_loss']:.5f} at epoch {m['best_epoch']}, "
        f"{m['epochs_run']} epochs, {m['train_time_s']:.0f} s, stopped by {m['stopped']})"
    )
    return 0


def cmd_aggregate(args: argparse.Namespace) -> int:
    import torch

    from oraclenet.builtins import resolve_spec
    from oraclenet.imitation import aggregate
    from oraclenet.learning import ModelStore, checkpoint
    from oraclenet.oracle import cached_grid, dataset_path, grid_path, keep_labels, load_dataset, stored_labels
    from oraclenet.spec import parse_spec

    base = resolve_spec(args.env)
    raw = base.model_dump(mode="json")
    given = {"rounds": args.rounds, "finetune_minutes": args.minutes, "queries": args.queries,
             "max_states": args.max_states, "learning_rate": args.learning_rate, "eval_queries": args.eval_queries,
             "neural_success_floor": args.neural_success_floor, "distil_base": args.distil_base}
    raw["aggregation"].update({k: v for k, v in given.items() if v is not None})
    spec = parse_spec(raw)
    if args.threads:
        torch.set_num_threads(args.threads)
    store = ModelStore(args.models_dir)
    model = checkpoint.load(store.active_path(spec.name), base)
    dataset = load_dataset(dataset_path(args.data_dir, spec.name), spec)
    graph = cached_grid(spec, grid_path(args.data_dir, spec.name)) if spec.oracle.kind == "grid" else None
    # Each model's record holds the rounds of its own lineage, as the pipeline's fine-tune jobs write it:
    # a round that was not kept is in its own model's record, not in those made after it.
    lineage = list(model.meta.get("aggregation") or [])
    command, version = "oraclenet " + " ".join(shlex.quote(a) for a in args.argv), store.active_version(spec.name)
    code = _code_version()  # as the rounds start, as `train`'s
    first = max((int(r["round"]) for r in lineage), default=0) + 1
    earlier = stored_labels(args.data_dir, spec, range(1, first))  # DAgger aggregates every round's labels
    if earlier:
        print(f"{spec.name}: aggregating {sum(len(d.paths) for d in earlier)} labelled paths of earlier rounds")
    for outcome, record in aggregate(spec, model, dataset, graph=graph, first_round=first, earlier=earlier,
                                     collected=lambda part: keep_labels(args.data_dir, part), progress=ProgressBar()):
        history = [*lineage, {**record, "from_version": version}]
        info = {"command": command, "code": code, "dataset": dataset.meta, "aggregation": history}
        made = store.save(spec.name, checkpoint.to_dict(spec, outcome, info), info, activate=record["kept"])
        b, a = record["before"], record["after"]
        print(
            f"{spec.name} round {record['round']}: +{record['labelled_paths_this_round']} labelled paths; "
            f"no-repair success {b['no_repair_success_rate']:.1%} -> {a['no_repair_success_rate']:.1%}, repaired "
            f"share {b['repaired_step_share']:.1%} -> {a['repaired_step_share']:.1%}; model {made} "
            + ("(active)" if record["kept"] else f"(not made active, {version} stays: {record['kept_why']})")
        )
        if record["kept"]:
            version, lineage = made, history
    return 0


def load_environment(env_arg: str, models_dir: str, need_model: bool = True) -> Any:
    from oraclenet.builtins import resolve_spec
    from oraclenet.environment import Environment
    from oraclenet.learning import checkpoint
    from oraclenet.learning.store import ModelStore

    spec = resolve_spec(env_arg)
    model = None
    store = ModelStore(models_dir)
    if need_model or store.active_version(spec.name):
        model = checkpoint.load(store.active_path(spec.name), spec)
    return Environment(spec, model)


def cmd_plan(args: argparse.Namespace) -> int:
    from oraclenet.planners import PlanOptions
    from oraclenet.render.figures import spec_png

    env = load_environment(args.env, args.models_dir, need_model=args.planner == "oraclenet")
    options = PlanOptions(
        bidirectional=not args.unidirectional, repair=not args.no_repair, rewire=not args.no_rewire,
        fallback=not args.no_fallback, max_steps=args.max_steps, seed=args.seed,
    )
    result = env.planner(args.planner).plan(args.start, args.goal, options)
    if args.png:
        png = spec_png(
            env.spec, env.checker.scene, env.checker.space,
            f"{env.spec.name}: {result.planner}, length {result.length:.2f}",
            [(result.planner, result.path)], (args.start, args.goal),
        )
        Path(args.png).write_bytes(png)
    if args.json:
        print(json.dumps(result.to_dict()))
    else:
        status = "success" if result.success else "FAILED"
        print(
            f"{status}: {result.planner}, {len(result.path)} waypoints, length {result.length:.3f}, "
            f"{result.timings['total_s'] * 1e3:.2f} ms, {result.stats.steps} steps, {result.stats.repairs} repairs"
            + (f" ({result.message})" if result.message else "")
        )
        for p in result.path:
            print("  " + ", ".join(f"{v:.4f}" for v in p))
    return 0 if result.success else 1


def _bench_bar(name: str) -> Any:
    from oraclenet.progress import Progress

    bar = ProgressBar()
    return lambda i, n: bar(Progress("bench", i / n, f"{name} {i}/{n}"))


def cmd_benchmark(args: argparse.Namespace) -> int:
    from oraclenet import atomic
    from oraclenet.evaluation import figures, markdown_table, nontrivial_table, run_benchmark, write_table

    out = Path(args.out)
    rows = []
    for env_arg in args.env:
        env = load_environment(env_arg, args.models_dir)
        if env.spec.oracle.kind == "grid" and args.astar_queries != 0:  # the grid the dataset used, from disk
            from oraclenet.oracle.grid import cached_grid, grid_path

            env.use_grid(cached_grid(env.spec, grid_path(args.data_dir, env.spec.name), env.checker))
        row, raw = run_benchmark(
            env, args.queries, args.rrtstar_queries, args.seed, progress=_bench_bar(env.spec.name),
            astar_queries=args.astar_queries,
        )
        rows.append(row)
        name = env.spec.name
        atomic.write_text(out / "runs" / f"{name}.json", json.dumps(row, indent=2) + "\n")
        atomic.write_text(out / "runs" / f"{name}.md", markdown_table([row]) + "\n" + nontrivial_table([row]))
        for kind, png in figures(env, raw).items():
            atomic.write_bytes(out / "figures" / f"{name}-{kind}.png", png)
        print(markdown_table([row]))
    write_table(out, args.table, rows)
    return 0


def cmd_up(args: argparse.Namespace) -> int:
    from runtime.adoption import LauncherRunning
    from runtime.launcher import up
    from runtime.settings import Settings

    try:
        return up(args.host, args.port, args.workers, Settings(data_dir=args.data_dir, models_dir=args.models_dir))
    except LauncherRunning as e:
        print(f"error: {e}", file=sys.stderr)
        return 1


def cmd_worker(args: argparse.Namespace) -> int:
    from runtime.worker import main as worker_main

    argv = (["--url", args.url] if args.url else []) + (["--queue", args.queue] if args.queue else [])
    return worker_main(argv + (["--burst"] if args.burst else []))


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="oraclenet", description=__doc__)
    parser.add_argument("--data-dir", default=DEFAULT_DATA, help="where datasets are kept (default: %(default)s)")
    parser.add_argument("--models-dir", default=DEFAULT_MODELS, help="the model store (default: %(default)s)")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("envs", help="list the built-in environments")
    p.set_defaults(func=cmd_envs)

    p = sub.add_parser("dataset", help="generate the oracle dataset of an environment")
    p.add_argument("env", help="a built-in name or a spec file")
    p.add_argument("--paths", type=int, default=None, help="number of paths (default: the spec's)")
    p.set_defaults(func=cmd_dataset)

    p = sub.add_parser("train", help="train the environment's model (generates the dataset if missing)")
    p.add_argument("env")
    p.add_argument("--threads", type=int, default=0, help="torch threads (default: torch's choice)")
    p.add_argument("--network", choices=["lstm", "mlp"], help="override the spec's network kind")
    p.add_argument("--layers", type=int, help="override the spec's number of layers")
    p.add_argument("--units", type=int, help="override the spec's units per layer")
    p.add_argument("--epochs", type=int, help="override the spec's maximum epochs")
    p.add_argument("--max-minutes", type=float, help="override the spec's training time budget")
    p.set_defaults(func=cmd_train)

    p = sub.add_parser("aggregate", help="oracle-labelled data aggregation rounds on the active model (DAgger)")
    p.add_argument("env", help="a built-in name or a spec file (its dataset must exist)")
    p.add_argument("--rounds", type=int, help="rounds (default: the spec's aggregation.rounds)")
    p.add_argument("--minutes", type=float, help="fine-tuning minutes per round")
    p.add_argument("--queries", type=int, help="fresh queries per round")
    p.add_argument("--max-states", type=int, help="states labelled per round, at most")
    p.add_argument("--learning-rate", type=float, help="the fine-tuning's learning rate")
    p.add_argument("--eval-queries", type=int, help="held-apart queries that decide whether a round is kept")
    p.add_argument("--distil-base", action="store_true", default=None, help="teach the base paths as the model steps")
    p.add_argument("--neural-success-floor", type=float, help="keep a round that repairs less down to this success")
    p.add_argument("--threads", type=int, default=0, help="torch threads (0: torch's default)")
    p.set_defaults(func=cmd_aggregate)

    from oraclenet.occupancy.command import add_parsers

    add_parsers(sub)  # import-map, benchmark-scen

    p = sub.add_parser("plan", help="plan one path")
    p.add_argument("env")
    p.add_argument("--start", type=_point, required=True, help="comma-separated configuration")
    p.add_argument("--goal", type=_point, required=True)
    p.add_argument("--planner", choices=["oraclenet", "astar", "rrtstar", "rrtconnect"], default="oraclenet")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--png", help="draw the environment and the path to this file")
    p.add_argument("--seed", type=int, default=None)
    p.add_argument("--max-steps", type=int, default=None)
    p.add_argument("--unidirectional", action="store_true")
    p.add_argument("--no-repair", action="store_true")
    p.add_argument("--no-rewire", action="store_true")
    p.add_argument("--no-fallback", action="store_true")
    p.set_defaults(func=cmd_plan)

    p = sub.add_parser("benchmark", help="the paper's Table I / II columns over random queries")
    p.add_argument("env", nargs="+")
    p.add_argument("--queries", type=int, default=1000)
    p.add_argument("--rrtstar-queries", type=int, default=100, help="run RRT* on the first N queries")
    p.add_argument("--astar-queries", type=int, default=None, help="run A* on the first N queries (default: all)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default="benchmarks")
    p.add_argument("--table", default="table1", help="name of the merged table under --out")
    p.set_defaults(func=cmd_benchmark)

    # The service reads its configuration (data and models folders included) from ORACLENET_* / .env.
    p = sub.add_parser("up", help="run the service: Redis (embedded unless REDIS_URL is set), workers, API")
    p.add_argument("--host", default="127.0.0.1")
    p.add_argument("--port", type=int, default=8000)
    p.add_argument("--workers", type=int, default=1, help="rq worker processes (default: %(default)s)")
    p.set_defaults(func=cmd_up)

    p = sub.add_parser("worker", help="run one job worker (same as `python -m workers`)")
    p.add_argument("--url", help="Redis URL (default: REDIS_URL)")
    p.add_argument("--queue", help="queue name (default: the settings' queue_name)")
    p.add_argument("--burst", action="store_true", help="quit when the queue is empty")
    p.set_defaults(func=cmd_worker)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    args = build_parser().parse_args(argv)
    args.argv = argv  # recorded with what it makes (e.g. the training command in a checkpoint)
    if args.func not in (cmd_up, cmd_worker):  # those processes set their own, from the runtime's settings
        limit_blas_threads()  # it plans as the service's processes do (`plan`, `benchmark`, aggregation)
    try:
        return int(args.func(args))
    except OracleNetError as e:
        print(f"error [{e.code}]: {e.message}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())

