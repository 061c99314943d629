"""Occupancy maps as environments: how long an import takes, and how a map trained through the same
pipeline plans its MovingAI scenarios.

    python -m benchmarks.maps              # both parts (the second trains for --minutes)
    python -m benchmarks.maps --import-only

1. Import: a 512 × 512 MovingAI map of random rooms and pillars, read, covered with rectangles and
   checked as a spec, 5 times (median and max). Target: ≤ 2 s.
2. Scenarios: a 64 × 64 map of rooms and doors made here (`benchmarks/maps/rooms.map`), 200 scenarios
   between random free cells with their octile optimum (`rooms.scen`, as MovingAI writes them). The
   commands below import it, make its dataset, train it and run `oraclenet benchmark-scen` with
   OracleNet and with A*. Targets: success 100%, mean length ≤ 1.00 × the published optimum.

Writes benchmarks/maps.{json,md}.
"""

from __future__ import annotations

import argparse
import json
import shlex
import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from oraclenet.evaluation import machine
from oraclenet.occupancy import read_movingai, spec_from_map
from oraclenet.occupancy.scenarios import octile_distances
from oraclenet.spec import parse_spec

OUT = Path(__file__).resolve().parent
ROOT = OUT.parent
FOLDER = Path("benchmarks") / "maps"  # relative to ROOT, where the commands run


def map_text(occupied: np.ndarray) -> str:
    rows, cols = occupied.shape
    body = "\n".join("".join("@" if v else "." for v in row) for row in occupied)
    return f"type octile\nheight {rows}\nwidth {cols}\nmap\n{body}\n"


def random_rooms(size: int, seed: int) -> np.ndarray:
    """Walls on a grid of rooms, each wall with a door, and scattered pillars."""
    rng = np.random.default_rng(seed)
    occupied = np.zeros((size, size), dtype=bool)
    room = max(8, size // 8)
    for k in range(room, size - 1, room):
        occupied[k, :] = True
        occupied[:, k] = True
    for k in range(room, size - 1, room):
        for start in range(0, size, room):
            for wall in ("row", "col"):
                door = start + int(rng.integers(1, room - 3))
                if wall == "row":
                    occupied[k, door : door + 3] = False
                else:
                    occupied[door : door + 3, k] = False
    for _ in range(size * size // 400):
        r, c = rng.integers(0, size - 2, 2)
        occupied[r : r + 2, c : c + 2] = True
    return occupied


def time_import(size: int = 512, repeats: int = 5) -> dict[str, Any]:
    text = map_text(random_rooms(size, 0))
    times, boxes = [], 0
    for _ in range(repeats):
        began = time.perf_counter()
        spec = parse_spec(spec_from_map(read_movingai(text), "big"))
        times.append(time.perf_counter() - began)
        boxes = len(spec.obstacles)
    return {"size": size, "boxes": boxes, "median_s": float(np.median(times)), "max_s": float(max(times))}


def write_scenarios(occupied: np.ndarray, count: int, seed: int) -> str:
    rng = np.random.default_rng(seed)
    free = np.argwhere(~occupied)
    rows, cols = occupied.shape
    lines = ["version 1"]
    while len(lines) <= count:
        (sy, sx), (gy, gx) = free[rng.integers(0, len(free), 2)]
        optimum = octile_distances(occupied, (int(sx), int(sy)))[gy, gx]
        if np.isfinite(optimum) and optimum > 0:
            lines.append(f"{int(optimum // 4)}\trooms.map\t{cols}\t{rows}\t{sx}\t{sy}\t{gx}\t{gy}\t{optimum:.8f}")
    return "\n".join(lines) + "\n"


def run(command: list[str]) -> str:
    print("$", shlex.join(command), flush=True)
    return subprocess.run(command, check=True, capture_output=True, text=True, cwd=ROOT).stdout


def scenarios(minutes: float, paths: int) -> dict[str, Any]:
    (ROOT / FOLDER).mkdir(exist_ok=True)
    occupied = random_rooms(64, 1)
    (ROOT / FOLDER / "rooms.map").write_text(map_text(occupied))
    (ROOT / FOLDER / "rooms.scen").write_text(write_scenarios(occupied, 200, 2))
    exe = shutil.which("oraclenet", path=str(Path(sys.executable).parent)) or "oraclenet"
    models, data = str(FOLDER / "models"), str(FOLDER / "data")
    spec = str(FOLDER / "rooms.yaml")
    commands = [
        [exe, "import-map", str(FOLDER / "rooms.map"), "--name", "rooms", "--output", spec],
        [exe, "--data-dir", data, "dataset", spec, "--paths", str(paths)],
        [exe, "--data-dir", data, "--models-dir", models, "train", spec, "--threads", "1", "--max-minutes",
         str(minutes)],
    ]
    for command in commands:
        run(command)
    out: dict[str, Any] = {"commands": [shlex.join(["oraclenet", *c[1:]]) for c in commands]}
    for planner in ("oraclenet", "astar"):
        command = [exe, "--models-dir", models, "benchmark-scen", str(FOLDER / "rooms.map"),
                   str(FOLDER / "rooms.scen"), "--spec", spec, "--planner", planner, "--json"]
        out[planner] = json.loads(run(command))
        out["commands"].append(shlex.join(["oraclenet", *command[1:]]))
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--import-only", action="store_true")
    parser.add_argument("--minutes", type=float, default=4.0, help="training budget for the rooms map")
    parser.add_argument("--paths", type=int, default=5000)
    args = parser.parse_args()
    result: dict[str, Any] = {"machine": machine(), "import": time_import()}
    if not args.import_only:
        result["scenarios"] = scenarios(args.minutes, args.paths)
    (OUT / "maps.json").write_text(json.dumps(result, indent=2) + "\n")
    imp = result["import"]
    md = [
        "# Occupancy maps as environments\n",
        f"`python -m benchmarks.maps{' --import-only' if args.import_only else ''}` on {result['machine']}.\n",
        f"- Import of a {imp['size']} × {imp['size']} MovingAI map (rooms, doors, pillars) into a checked spec of "
        f"{imp['boxes']} boxes: median {imp['median_s']:.2f} s, max {imp['max_s']:.2f} s over 5 "
        f"(target ≤ 2 s: {'met' if imp['max_s'] <= 2 else 'missed'}).",
    ]
    if "scenarios" in result:
        sc = result["scenarios"]
        md += ["", "The 64 × 64 rooms map, 200 scenarios with their octile optimum (the published optimum's "
               "rules: no corner cutting; a path through the plane may be shorter):", "",
               "| planner | success | direct | neural (non-direct) | median / p99 (ms) "
               "| length / optimum: mean / max |",
               "|---|---|---|---|---|---|"]
        for planner in ("oraclenet", "astar"):
            s = sc[planner]
            md.append(f"| {planner} | {s['success_rate']:.1%} | {s['direct_rate']:.1%} | "
                      f"{s['neural_success_rate_nontrivial']:.1%} | {s['time_s']['median'] * 1e3:.1f} / "
                      f"{s['time_s']['p99'] * 1e3:.1f} | {s['length_ratio']['mean']:.3f} / "
                      f"{s['length_ratio']['max']:.3f} |")
        md += ["", "Targets: success 100%, mean length ≤ 1.00 × optimum. Commands:", "", "```",
               *sc["commands"], "```"]
    (OUT / "maps.md").write_text("\n".join(md) + "\n")
    print("\n".join(md))
    return 0


if __name__ == "__main__":
    sys.exit(main())
