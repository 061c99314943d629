"""The URDF arm's oracle with a clearance (`oracle.sphere_clearance`): its paths keep their distance from
the shelf where there is room, and the check that says so never calls a grazing configuration clear."""

from __future__ import annotations

import fcl
import numpy as np
import pytest

from oraclenet.builtins import builtin_spec
from oraclenet.collision import CollisionChecker
from oraclenet.oracle.sphere_clearance import ClearanceLevels, SphereClearance, oracle_path, sphere_clearance
from oraclenet.robots import SerialArmModel, collision_checker
from oraclenet.spec import parse_spec

DISTANCE = 0.04


def _shelf_distance(robot: SerialArmModel, pieces: list[fcl.CollisionObject], q: np.ndarray) -> float:
    """FCL's distance from the arm's moving links at `q` to the given scene pieces."""
    placed = robot.shape_transforms(q)[0]
    nearest = np.inf
    for k, shape in enumerate(robot._shapes):
        if robot._shape_body[k] == 0:
            continue
        link = fcl.CollisionObject(shape.geometry, fcl.Transform(placed[k, :3, :3], placed[k, :3, 3]))
        for piece in pieces:
            nearest = min(nearest, fcl.distance(link, piece, fcl.DistanceRequest(), fcl.DistanceResult()))
    return float(nearest)


Shelf = tuple[CollisionChecker, SphereClearance]


@pytest.fixture(scope="module")
def shelf() -> Shelf:
    checker = collision_checker(builtin_spec("panda_shelf"))
    return checker, SphereClearance(checker, DISTANCE)


def test_a_clear_configuration_keeps_the_distance_from_the_shelf_by_fcl(shelf: Shelf) -> None:
    checker, keep = shelf
    robot = checker.robot
    assert isinstance(robot, SerialArmModel)
    # the table the arm stands on is not held off (its first link is always within a few cm of it)
    table = int(np.argmin(checker.scene.box_hi[:, 2]))
    shelf_pieces = [p for j, p in enumerate(checker.scene.pieces) if j != table]
    rng = np.random.default_rng(4)
    qs = checker.space.sample(rng, 400)
    valid = qs[checker.are_valid(qs)]
    clear = [q for q in valid if keep.clear(q)]
    near = [q for q in valid if not keep.clear(q)]
    assert len(clear) > 50 and len(near) > 5  # the check does refuse valid configurations near the shelf
    for q in clear:
        assert _shelf_distance(robot, shelf_pieces, q) >= DISTANCE - 1e-6
    assert min(_shelf_distance(robot, shelf_pieces, q) for q in near) < DISTANCE


def _clear_paths(
    checker: CollisionChecker, queries: list[tuple[np.ndarray, np.ndarray]], keep: ClearanceLevels | SphereClearance,
    other: SphereClearance | None, judge: SphereClearance,
) -> tuple[int, int]:
    """How many of the oracle's paths with `keep`, and with `other`, stay `judge`-clear all along."""
    spec = builtin_spec("panda_shelf")
    kept = plain = 0
    for start, goal in queries:
        clear_path = oracle_path(spec, checker, keep, np.random.default_rng(1), start, goal).path
        grazing = oracle_path(spec, checker, other, np.random.default_rng(1), start, goal).path
        assert clear_path is not None and grazing is not None
        assert checker.path_is_free(clear_path)
        kept += all(judge.motion_is_clear(a, b) for a, b in zip(clear_path[:-1], clear_path[1:]))
        plain += all(judge.motion_is_clear(a, b) for a, b in zip(grazing[:-1], grazing[1:]))
    return kept, plain


def test_the_oracle_keeps_its_distance_where_both_ends_allow(shelf: Shelf) -> None:
    checker, keep = shelf
    rng = np.random.default_rng(8)
    queries = []
    for _ in range(12):
        start, goal = [q for q in checker.space.sample(rng, 200) if keep.valid(q)][:2]
        queries.append((start, goal))
    kept, plain = _clear_paths(checker, queries, keep, None, keep)
    assert kept == 12 and plain < 12


def test_sphere_clearance_needs_the_ompl_oracle_and_a_urdf_arm() -> None:
    raw = builtin_spec("arm3").model_dump(mode="json")
    raw["oracle"]["sphere_clearance"] = 0.05
    with pytest.raises(ValueError, match="sphere_clearance needs the OMPL oracle"):
        parse_spec(raw)
    raw["oracle"].update(kind="ompl", paths=100, clearance=None)
    with pytest.raises(ValueError, match="sphere_clearance needs a URDF arm"):
        parse_spec(raw)


def test_a_floor_halves_the_distance_down_to_it() -> None:
    spec = builtin_spec("panda_shelf")
    checker = collision_checker(spec)
    floored = spec.oracle.model_copy(update={"sphere_clearance": 0.08, "sphere_clearance_floor": 0.01})
    levels = sphere_clearance(checker, floored)
    assert levels is not None and [k.distance for k in levels.levels] == pytest.approx([0.08, 0.04, 0.02, 0.01])
    one = sphere_clearance(checker, floored.model_copy(update={"sphere_clearance_floor": None}))
    assert one is not None and [k.distance for k in one.levels] == [0.08]
    assert sphere_clearance(checker, spec.oracle.model_copy(update={"sphere_clearance": None})) is None


def test_with_a_floor_the_oracle_keeps_what_distance_tight_ends_allow(shelf: Shelf) -> None:
    # Ends 2 cm clear but not 4: without a floor such a query is planned with the plain checks, and its
    # path grazes the shelf; with one it keeps 2 cm wherever it goes.
    checker, four = shelf
    levels = ClearanceLevels(checker, DISTANCE, DISTANCE / 2)
    two = levels.levels[1]
    rng = np.random.default_rng(3)
    tight: list[np.ndarray] = []
    while len(tight) < 16:
        tight += [q for q in checker.space.sample(rng, 400) if two.valid(q) and not four.clear(q)]
    queries = list(zip(tight[:8], tight[8:16]))
    assert all(levels.widest_clearing(start, goal) is two for start, goal in queries)
    kept, plain = _clear_paths(checker, queries, levels, four, two)
    assert kept == 8 and plain < 8


def test_a_floor_needs_a_sphere_clearance_at_least_as_large() -> None:
    raw = builtin_spec("panda_shelf").model_dump(mode="json")
    raw["oracle"].update(sphere_clearance=None, sphere_clearance_floor=0.01)
    with pytest.raises(ValueError, match="sphere_clearance_floor needs a sphere_clearance"):
        parse_spec(raw)
    raw["oracle"].update(sphere_clearance=0.01, sphere_clearance_floor=0.02)
    with pytest.raises(ValueError, match="sphere_clearance_floor needs a sphere_clearance"):
        parse_spec(raw)
    raw["oracle"].update(sphere_clearance=0.08, sphere_clearance_floor=0.01)
    assert parse_spec(raw).spec_hash() != builtin_spec("panda_shelf").spec_hash()
