"""MovingAI scenario files (`.scen`): start and goal cells with the published optimal length, as a
benchmark of a planner on an imported map.

The published optimum is octile distance with no corner cutting, between cell centres; a continuous
path may be shorter than it, so the ratio of a plan's length to it is reported as it is."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from oraclenet.errors import SpecError
from oraclenet.occupancy.formats import OccupancyMap

if TYPE_CHECKING:
    from oraclenet.planners import Planner

__all__ = ["Scenario", "octile_distances", "read_scen", "run_scenarios"]


@dataclass(frozen=True)
class Scenario:
    bucket: int
    start: tuple[float, float]  # world coordinates of the cell's centre
    goal: tuple[float, float]
    optimal: float  # the published optimal length, in world units


def read_scen(text: str, grid: OccupancyMap) -> list[Scenario]:
    """The scenarios of a `.scen` file (`version 1`, then bucket, map, width, height, start x, start y,
    goal x, goal y, optimal length per line; x is the column, y the row from the top) on `grid`."""
    rows, cols = grid.shape
    out = []
    for number, line in enumerate(text.splitlines(), start=1):
        parts = line.split()
        if not parts or parts[0].lower() == "version":
            continue
        try:
            bucket, width, height = int(parts[0]), int(parts[2]), int(parts[3])
            sx, sy, gx, gy = (int(v) for v in parts[4:8])
            optimal = float(parts[8])
        except (IndexError, ValueError):
            raise SpecError(f"line {number} of the scenarios is not a MovingAI scenario") from None
        if (width, height) != (cols, rows):
            raise SpecError(f"line {number} is for a {width} × {height} map; this map is {cols} × {rows}")
        if not all(0 <= x < cols for x in (sx, gx)) or not all(0 <= y < rows for y in (sy, gy)):
            raise SpecError(f"line {number} has a cell outside the map")
        start, goal = grid.world(sx + 0.5, sy + 0.5), grid.world(gx + 0.5, gy + 0.5)
        out.append(Scenario(bucket, start, goal, optimal * grid.resolution))
    return out


def run_scenarios(planner: Planner, scenarios: list[Scenario], seed: int = 0) -> dict[str, Any]:
    """Plan every scenario with `planner`, one at a time. Returns success (and, apart, the scenarios one
    straight motion solves), the times and the ratio of each found path's length to the published
    optimum (where that is > 0)."""
    from oraclenet.planners import PlanOptions

    times, ratios, failed, neural, direct = [], [], [], 0, 0
    for i, scenario in enumerate(scenarios):
        began = time.perf_counter()
        result = planner.plan(np.array(scenario.start), np.array(scenario.goal), PlanOptions(seed=seed + i))
        times.append(time.perf_counter() - began)
        if not result.success:
            failed.append(i)
            continue
        direct += result.stats.direct
        neural += result.stats.neural_success and not result.stats.direct
        if scenario.optimal > 0:
            ratios.append(result.length / scenario.optimal)
    t = np.array(times) if times else np.zeros(1)
    r = np.array(ratios) if ratios else np.full(1, np.nan)
    return {
        "scenarios": len(scenarios), "success_rate": 1 - len(failed) / max(len(scenarios), 1),
        "direct_rate": direct / max(len(scenarios), 1),
        "neural_success_rate_nontrivial": neural / max(len(scenarios) - direct, 1), "failed": failed,
        "time_s": {"median": float(np.median(t)), "p99": float(np.percentile(t, 99)), "max": float(t.max())},
        "length_ratio": {"mean": float(np.nanmean(r)), "max": float(np.nanmax(r)), "min": float(np.nanmin(r))},
    }


def octile_distances(occupied: np.ndarray, source: tuple[int, int]) -> np.ndarray:
    """MovingAI's optimal lengths from the cell `source` (column, row) to every cell: 8-connected moves
    of 1 and √2 between passable cells, a diagonal only where both cells beside it are passable (no
    corner cutting). Unreachable cells are inf. For writing `.scen` files of one's own maps."""
    import heapq
    import math

    rows, cols = occupied.shape
    dist = np.full((rows, cols), np.inf)
    x, y = source
    dist[y, x] = 0.0
    heap = [(0.0, y, x)]
    steps = [(dy, dx, math.hypot(dy, dx)) for dy in (-1, 0, 1) for dx in (-1, 0, 1) if dy or dx]
    while heap:
        d, r, c = heapq.heappop(heap)
        if d > dist[r, c]:
            continue
        for dy, dx, cost in steps:
            nr, nc = r + dy, c + dx
            if not (0 <= nr < rows and 0 <= nc < cols) or occupied[nr, nc]:
                continue
            if dy and dx and (occupied[r + dy, c] or occupied[r, c + dx]):
                continue
            if d + cost < dist[nr, nc]:
                dist[nr, nc] = d + cost
                heapq.heappush(heap, (d + cost, nr, nc))
    return dist
