"""Occupancy maps as environments: what a 2D user with a ROS or MovingAI map gets. The boxes cover
exactly the occupied cells, the world frame is the map's (origin, resolution, rows from the top), and
a bad file is refused with a message, not a crash."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from oraclenet.errors import SpecError
from oraclenet.occupancy import import_map, load_map, read_movingai, read_ros, rectangles, spec_from_map
from oraclenet.robots import collision_checker
from oraclenet.spec import load_spec, parse_spec

MOVINGAI = "type octile\nheight 4\nwidth 6\nmap\n......\n.@@@..\n.@@@.T\nW...O.\n"


def _covered(boxes: list[tuple[int, int, int, int]], shape: tuple[int, int]) -> np.ndarray:
    cover = np.zeros(shape, dtype=int)
    for r0, c0, r1, c1 in boxes:
        cover[r0:r1, c0:c1] += 1
    return cover


@pytest.mark.parametrize("density", [0.0, 0.05, 0.4, 0.9, 1.0])
def test_rectangles_cover_the_occupied_cells_exactly_and_once(density: float) -> None:
    occupied = np.random.default_rng(int(density * 100)).random((37, 53)) < density
    cover = _covered(rectangles(occupied), occupied.shape)
    assert (cover == occupied).all()  # every occupied cell once, no free cell


def test_a_solid_block_and_a_wall_are_one_rectangle_each() -> None:
    occupied = np.zeros((50, 60), dtype=bool)
    occupied[10:30, 5:25] = True
    occupied[0:50, 40] = True
    assert sorted(rectangles(occupied)) == [(0, 40, 50, 41), (10, 5, 30, 25)]


def test_movingai_blocked_characters_and_world_frame() -> None:
    grid = read_movingai(MOVINGAI)
    assert grid.occupied.sum() == 3 * 2 + 1 + 2  # the block, the tree, the water and the out-of-bounds
    spec = parse_spec(spec_from_map(grid, "tiny"))
    assert spec.bounds == [(0.0, 6.0), (0.0, 4.0)]
    checker = collision_checker(spec)
    rows, cols = grid.shape
    centres = np.array([[c + 0.5, rows - r - 0.5] for r in range(rows) for c in range(cols)])
    # Each cell's centre is free exactly where the map says the cell is passable (row 0 is the top).
    assert (checker.are_valid(centres) == ~grid.occupied.reshape(-1)).all()


def _pgm(values: np.ndarray) -> bytes:
    out = io.BytesIO()
    Image.fromarray(values.astype(np.uint8), mode="L").save(out, format="PPM")
    return out.getvalue()


def test_ros_thresholds_negate_unknown_origin_and_resolution() -> None:
    values = np.full((4, 5), 254, dtype=np.uint8)  # free (white)
    values[0, 0] = 0  # occupied (black)
    values[1, 1] = 205  # unknown grey: p = 0.196.. between the thresholds
    meta = {"resolution": 0.5, "origin": [-1.0, 2.0, 0.0], "occupied_thresh": 0.65, "free_thresh": 0.196}
    grid = read_ros(_pgm(values), meta)
    assert grid.occupied.sum() == 2 and grid.occupied[0, 0] and grid.occupied[1, 1]
    assert grid.bounds == [(-1.0, 1.5), (2.0, 4.0)]
    negated = read_ros(_pgm(values), {**meta, "negate": 1})
    assert negated.occupied[0, 2] and not negated.occupied[0, 0]  # white is occupied now
    spec = parse_spec(spec_from_map(grid, "ros"))
    checker = collision_checker(spec)
    assert not checker.is_valid([-0.75, 3.75])  # the top-left cell, black
    assert checker.is_valid([0.25, 3.25])


@pytest.mark.parametrize(
    ("text", "says"),
    [
        ("type octile\nheight x\nwidth 3\nmap\n...\n", "integer"),
        ("type octile\nheight 3\nwidth 3\n", "no `map` line"),
        ("type octile\nheight 3\nwidth 3\nmap\n...\n..\n", "fewer than 3 rows"),
        ("type octile\nheight 100000\nwidth 100000\nmap\n", "at most"),
        ("type octile\nheight 1\nwidth 2\nmap\n@@\n", "every cell"),
    ],
)
def test_bad_maps_are_refused_with_the_reason(text: str, says: str) -> None:
    with pytest.raises(SpecError, match=says):
        spec_from_map(read_movingai(text), "bad")


def test_a_ros_image_that_is_not_one_and_a_rotated_origin_are_refused() -> None:
    with pytest.raises(SpecError, match="cannot be read"):
        read_ros(b"not an image", {"resolution": 1})
    with pytest.raises(SpecError, match="yaw"):
        read_ros(_pgm(np.full((2, 2), 254)), {"resolution": 1, "origin": [0, 0, 0.5]})


def test_import_map_writes_a_spec_file_that_loads_and_plans(tmp_path: Path) -> None:
    (tmp_path / "room.pgm").write_bytes(_pgm(np.pad(np.full((8, 8), 254), 1)))  # a free room, walled
    (tmp_path / "room.yaml").write_text("image: room.pgm\nresolution: 0.25\norigin: [0, 0, 0]\n"
                                        "occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n")
    out, spec = import_map(str(tmp_path / "room.yaml"), None, "room", str(tmp_path / "room-spec.yaml"))
    assert load_spec(out) == spec and len(spec.obstacles) == 4  # the four walls
    assert load_map(str(tmp_path / "room.pgm"), str(tmp_path / "room.yaml")).shape == (10, 10)
    checker = collision_checker(spec)
    assert checker.segment_is_free([0.4, 0.4], [2.1, 2.1]) and not checker.is_valid([0.1, 1.0])


def test_benchmark_scen_plans_every_scenario_and_compares_with_the_octile_optimum(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import json

    from oraclenet.cli import main
    from oraclenet.occupancy.scenarios import octile_distances

    rows = ["." * 12] * 2 + ["....@@@@...."] * 4 + ["." * 12] * 2
    (tmp_path / "w.map").write_text("type octile\nheight 8\nwidth 12\nmap\n" + "\n".join(rows) + "\n")
    occupied = read_movingai((tmp_path / "w.map").read_text()).occupied
    pairs = [((1, 4), (10, 4)), ((0, 0), (11, 7)), ((2, 6), (9, 1))]
    lines = ["version 1"] + [
        f"0\tw.map\t12\t8\t{s[0]}\t{s[1]}\t{g[0]}\t{g[1]}\t{octile_distances(occupied, s)[g[1], g[0]]:.8f}"
        for s, g in pairs
    ]
    (tmp_path / "w.scen").write_text("\n".join(lines) + "\n")
    assert main(["--models-dir", str(tmp_path / "models"), "benchmark-scen", str(tmp_path / "w.map"),
                 str(tmp_path / "w.scen"), "--planner", "astar", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["scenarios"] == 3 and summary["success_rate"] == 1.0
    # Any-angle paths through the plane are no longer than octile paths between the same cell centres.
    assert summary["length_ratio"]["max"] <= 1.0 + 1e-6
    assert octile_distances(occupied, (1, 4))[4, 10] > 9  # the wall is in the way: more than the 9 straight cells
