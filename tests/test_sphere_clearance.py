"""The URDF arm's oracle with a clearance (`oracle.sphere_clearance`): its paths keep their distance from
the shelf where there is room, and the check that says so never calls a grazing configuration clear."""

from __future__ import annotations

import fcl
import numpy as np
import pytest

from oraclenet.builtins import builtin_spec
from oraclenet.collision import CollisionChecker
from oraclenet.oracle.sphere_clearance import SphereClearance, oracle_path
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


def test_the_oracle_keeps_its_distance_where_both_ends_allow(shelf: Shelf) -> None:
    checker, keep = shelf
    spec = builtin_spec("panda_shelf")
    rng = np.random.default_rng(8)
    kept = plain = 0
    for _ in range(12):
        qs = checker.space.sample(rng, 200)
        start, goal = [q for q in qs if keep.valid(q)][:2]
        clear_path = oracle_path(spec, checker, keep, np.random.default_rng(1), start, goal).path
        grazing = oracle_path(spec, checker, None, np.random.default_rng(1), start, goal).path
        assert clear_path is not None and grazing is not None
        assert checker.path_is_free(clear_path)
        kept += all(keep.motion_is_clear(a, b) for a, b in zip(clear_path[:-1], clear_path[1:]))
        plain += all(keep.motion_is_clear(a, b) for a, b in zip(grazing[:-1], grazing[1:]))
    assert kept == 12 and plain < 12


def test_sphere_clearance_needs_the_ompl_oracle_and_a_urdf_arm() -> None:
    raw = builtin_spec("arm3").model_dump(mode="json")
    raw["oracle"]["sphere_clearance"] = 0.05
    with pytest.raises(ValueError, match="sphere_clearance needs the OMPL oracle"):
        parse_spec(raw)
    raw["oracle"].update(kind="ompl", paths=100, clearance=None)
    with pytest.raises(ValueError, match="sphere_clearance needs a URDF arm"):
        parse_spec(raw)
