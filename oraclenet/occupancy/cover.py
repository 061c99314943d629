"""An occupancy map as an environment: its occupied cells merged into few axis-aligned rectangles
(boxes), and the bounds from the map."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from oraclenet.errors import SpecError
from oraclenet.occupancy.formats import OccupancyMap

if TYPE_CHECKING:
    from oraclenet.spec import EnvironmentSpec

__all__ = ["MAX_NODES_PER_AXIS", "MAX_RECTANGLES", "import_map", "rectangles", "spec_from_map"]

MAX_RECTANGLES = 2000  # what a spec holds (EnvironmentSpec.obstacles)
MAX_NODES_PER_AXIS = 256  # the oracle grid of an imported map: two nodes a cell, up to this a side


def rectangles(occupied: NDArray[np.bool_]) -> list[tuple[int, int, int, int]]:
    """Cover the occupied cells exactly with disjoint rectangles `(row0, col0, row1, col1)` (ends
    exclusive): each row's runs of occupied cells, and a run carried down while the rows below repeat
    it exactly. Rows of a wall or a block merge into one rectangle; the cover is exact, not minimal."""
    rows, cols = occupied.shape
    out: list[tuple[int, int, int, int]] = []
    open_runs: dict[tuple[int, int], int] = {}  # (col0, col1) -> the row it started in
    padded = np.zeros(cols + 2, dtype=np.int8)
    for r in range(rows + 1):
        runs: set[tuple[int, int]] = set()
        if r < rows:
            padded[1:-1] = occupied[r]
            edges = np.flatnonzero(np.diff(padded))
            runs = {(int(a), int(b)) for a, b in zip(edges[::2], edges[1::2])}
        for run in [run for run in open_runs if run not in runs]:
            out.append((open_runs.pop(run), run[0], r, run[1]))
        for run in runs:
            open_runs.setdefault(run, r)
    return out


def spec_from_map(
    grid: OccupancyMap, name: str, description: str = "", robot_radius: float = 0.0, paths: int = 20_000,
    nodes_per_axis: int | None = None,
) -> dict[str, Any]:
    """An environment spec (as a dict, for `parse_spec`) of a point robot in the map. The oracle grid
    puts two nodes a cell along each axis (so that it threads one-cell corridors), up to
    `MAX_NODES_PER_AXIS` a side."""
    boxes = rectangles(grid.occupied)
    if len(boxes) > MAX_RECTANGLES:
        raise SpecError(f"the map's obstacles make {len(boxes)} rectangles; a spec holds at most {MAX_RECTANGLES} "
                        "(downsample the map first)")
    if not (~grid.occupied).any():
        raise SpecError("every cell of the map is occupied: there is nowhere to plan")
    rows, cols = grid.shape
    res = grid.resolution
    obstacles = []
    for r0, c0, r1, c1 in boxes:
        cx, cy = grid.world((c0 + c1) / 2, (r0 + r1) / 2)
        obstacles.append({"type": "box", "size": [(c1 - c0) * res, (r1 - r0) * res, 2.0],
                          "pose": {"xyz": [cx, cy, 0.0]}})
    nodes = nodes_per_axis or min(2 * max(rows, cols), MAX_NODES_PER_AXIS)
    return {
        "name": name,
        "description": description or f"imported occupancy map, {cols} × {rows} cells of {res:g}",
        "robot": {"kind": "point", "radius": robot_radius},
        "bounds": [list(b) for b in grid.bounds],
        "obstacles": obstacles,
        "oracle": {"nodes_per_axis": nodes, "paths": paths},
    }


def import_map(file: str, meta: str | None, name: str, output: str | None = None) -> tuple[Path, EnvironmentSpec]:
    """`oraclenet import-map`: read the map, check its spec as the API would, and write it (atomically)
    to `output`, by default `<name>.yaml`. Returns the path and the spec."""
    import yaml

    from oraclenet import atomic
    from oraclenet.occupancy.formats import load_map
    from oraclenet.spec import parse_spec

    data = spec_from_map(load_map(file, meta), name)
    spec = parse_spec(data)
    out = Path(output or f"{name}.yaml")
    atomic.write_text(out, yaml.safe_dump(data, sort_keys=False, allow_unicode=True, default_flow_style=None))
    return out, spec
