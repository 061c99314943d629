"""The command line of occupancy maps: `oraclenet import-map` and `oraclenet benchmark-scen`."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

__all__ = ["add_parsers"]


def add_parsers(sub: Any) -> None:
    """Register the two commands on the `oraclenet` parser's subparsers."""
    p = sub.add_parser("import-map", help="write an environment spec from a ROS or MovingAI occupancy map")
    p.add_argument("file", help="a MovingAI .map, a ROS map YAML, or a ROS map image (then --yaml)")
    p.add_argument("--yaml", help="the ROS map's YAML, when FILE is its image")
    p.add_argument("--name", required=True, help="the environment's name")
    p.add_argument("--output", help="the spec file to write (default: NAME.yaml)")
    p.set_defaults(func=cmd_import_map)

    p = sub.add_parser("benchmark-scen", help="plan every scenario of a MovingAI .scen file on its map")
    p.add_argument("map", help="the MovingAI .map")
    p.add_argument("scen", help="its .scen file")
    p.add_argument("--spec", help="the environment's spec (default: the map imported, named after the file)")
    p.add_argument("--planner", choices=["oraclenet", "astar", "rrtconnect"], default="oraclenet")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_benchmark_scen)


def cmd_import_map(args: argparse.Namespace) -> int:
    from oraclenet.occupancy.cover import import_map

    out, spec = import_map(args.file, args.yaml, args.name, args.output)
    print(f"{out}: {len(spec.obstacles)} boxes in {spec.bounds}")
    return 0


def cmd_benchmark_scen(args: argparse.Namespace) -> int:
    from oraclenet.builtins import resolve_spec
    from oraclenet.environment import Environment
    from oraclenet.learning import checkpoint
    from oraclenet.learning.store import ModelStore
    from oraclenet.occupancy.cover import spec_from_map
    from oraclenet.occupancy.formats import load_map
    from oraclenet.occupancy.scenarios import read_scen, run_scenarios
    from oraclenet.spec import parse_spec

    grid = load_map(args.map)
    # Without --spec, the map as `import-map` would write it, named after the file.
    spec = resolve_spec(args.spec) if args.spec else parse_spec(spec_from_map(grid, Path(args.map).stem.lower()))
    store = ModelStore(args.models_dir)
    model = None
    if args.planner == "oraclenet" or store.active_version(spec.name):
        model = checkpoint.load(store.active_path(spec.name), spec)
    scenarios = read_scen(Path(args.scen).read_text(), grid)
    summary = {"map": args.map, "scen": args.scen, "planner": args.planner,
               **run_scenarios(Environment(spec, model).planner(args.planner), scenarios)}
    if args.json:
        print(json.dumps(summary))
    else:
        t, r = summary["time_s"], summary["length_ratio"]
        print(f"{summary['scenarios']} scenarios, {args.planner}: success {summary['success_rate']:.1%} "
              f"(direct {summary['direct_rate']:.1%}), time median {t['median'] * 1e3:.1f} ms, "
              f"p99 {t['p99'] * 1e3:.1f} ms; length / published optimum: mean {r['mean']:.3f}, max {r['max']:.3f}")
    return 0
