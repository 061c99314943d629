"""Validity of configurations and straight motions against every primitive, for points and discs."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from oraclenet.collision.checker import CollisionChecker
from oraclenet.collision.scene import Scene
from oraclenet.robots import collision_checker
from oraclenet.spec import parse_spec
from tests.support import random_free_points, tiny_raw


def checker_for(*obstacles: dict[str, Any], radius: float = 0.0, **overrides: Any) -> CollisionChecker:
    raw = tiny_raw(obstacles=list(obstacles), robot={"kind": "point", "radius": radius}, **overrides)
    return collision_checker(parse_spec(raw))


U_SHAPE = [[2, 2], [8, 2], [8, 8], [6, 8], [6, 4], [4, 4], [4, 8], [2, 8]]  # a U open at the top


@pytest.mark.parametrize(
    ("obstacle", "inside", "outside"),
    [
        pytest.param(
            {"type": "box", "size": [4, 2, 2], "pose": {"xyz": [10, 10, 0]}},
            [[10, 10], [11.9, 10.9], [8.1, 9.1]],
            [[12.1, 10], [10, 11.1], [5, 5]],
            id="box",
        ),
        pytest.param(
            # 8 x 2 box turned 45 degrees: along the diagonal it reaches (12.8, 12.8); (13.5, 10) is
            # inside the unrotated box but outside the rotated one.
            {"type": "box", "size": [8, 2, 2], "pose": {"xyz": [10, 10, 0], "rpy": [0, 0, math.pi / 4]}},
            [[12, 12], [8, 8], [12.5, 12.5]],
            [[13.5, 10], [10, 13.5], [12, 8], [6, 10]],
            id="box-yaw",
        ),
        pytest.param(
            {"type": "cylinder", "radius": 3, "pose": {"xyz": [10, 10, 0]}},
            [[10, 10], [12.8, 10], [10 + 2.1, 10 + 2.1]],
            [[13.2, 10], [10 + 2.2, 10 + 2.2], [2, 2]],
            id="cylinder",
        ),
        pytest.param(
            {"type": "sphere", "radius": 2.5, "pose": {"xyz": [5, 15, 0]}},
            [[5, 15], [7.4, 15], [5, 12.6]],
            [[7.6, 15], [5, 12.4], [15, 5]],
            id="sphere",
        ),
        pytest.param(
            {"type": "polygon", "vertices": [[2, 2], [8, 2], [5, 8]]},
            [[5, 3], [5, 7.5], [2.5, 2.2]],
            [[2.5, 7], [7.5, 7], [5, 1.5]],
            id="triangle",
        ),
        pytest.param(
            {"type": "polygon", "vertices": U_SHAPE},
            [[3, 6], [7, 6], [5, 3], [2.1, 7.9], [7.9, 2.1]],
            [[5, 6], [5, 7.9], [5, 4.1], [1.9, 5], [9, 9]],
            id="non-convex-polygon",
        ),
        pytest.param(
            {"type": "polygon", "vertices": U_SHAPE, "pose": {"xyz": [10, 10, 0]}},
            [[13, 16], [17, 16], [15, 13]],
            [[15, 16], [3, 6], [5, 3]],
            id="polygon-with-pose",
        ),
    ],
)
def test_points_inside_and_outside_each_primitive(
    obstacle: dict[str, Any], inside: list[list[float]], outside: list[list[float]]
) -> None:
    checker = checker_for(obstacle)
    for q in inside:
        assert not checker.is_valid(q), f"{q} should be in collision"
    for q in outside:
        assert checker.is_valid(q), f"{q} should be free"
    assert not checker.are_valid(inside).any()
    assert checker.are_valid(outside).all()


def test_non_convex_notch_is_reachable_but_arms_block() -> None:
    checker = checker_for({"type": "polygon", "vertices": U_SHAPE})
    assert checker.segment_is_free([5, 10], [5, 4.5])  # straight down into the notch
    assert not checker.segment_is_free([1, 6], [5, 6])  # through the left arm
    assert not checker.segment_is_free([5, 6], [9, 6])  # through the right arm
    assert not checker.segment_is_free([5, 6], [5, 1])  # through the base


@pytest.mark.parametrize(
    "q",
    [[-0.1, 5], [5, 20.1], [25, 25], [float("nan"), 5], [5, float("inf")], [5], [5, 5, 5], [[5, 5]]],
    ids=["x-low", "y-high", "far", "nan", "inf", "1-d", "3-d", "nested"],
)
def test_out_of_bounds_non_finite_and_misshapen_are_invalid(q: list[Any]) -> None:
    checker = checker_for()
    assert not checker.is_valid(q)


def test_bounds_edges_are_valid_and_invalid_rows_in_a_batch() -> None:
    checker = checker_for()
    assert checker.is_valid([0, 0]) and checker.is_valid([20, 20])
    rows: list[list[float]] = [[1, 1], [-1, 1], [float("nan"), 1], [19, 19], [1, 21]]
    ok = checker.are_valid(rows)
    assert ok.tolist() == [True, False, False, True, False]


def test_segment_through_a_wall_thinner_than_the_resolution_is_not_free() -> None:
    wall = {"type": "box", "size": [0.1, 10, 2], "pose": {"xyz": [10, 10, 0]}}  # x in [9.95, 10.05]
    checker = checker_for(wall, collision={"resolution": 0.5})
    a, b = np.array([9.0, 10.0]), np.array([10.8, 10.0])
    # Checking only every `resolution` along the motion would miss the wall entirely:
    samples = checker.space.interpolate(a, b, checker.resolution)
    assert checker.are_valid(samples).all()
    assert checker.is_valid(a) and checker.is_valid(b)
    assert not checker.segment_is_free(a, b)
    assert not checker.segment_is_free(b, a)
    assert not checker.segment_is_free([9.0, 8.0], [11.0, 12.3])  # diagonally through it
    assert checker.segment_is_free([9.0, 15.5], [11.0, 15.5])  # above its end (y = 15)
    assert not checker.path_is_free([[9.0, 15.5], [11.0, 15.5], [9.0, 10.0]])
    assert checker.path_is_free([[9.0, 15.5], [11.0, 15.5], [11.0, 10.0]])


def test_segment_with_an_invalid_end_is_not_free() -> None:
    checker = checker_for({"type": "box", "size": [2, 2, 2], "pose": {"xyz": [10, 10, 0]}})
    assert not checker.segment_is_free([10, 10], [15, 15])
    assert not checker.segment_is_free([5, 5], [25, 5])
    assert not checker.segment_is_free([5, 5], [float("nan"), 5])
    assert checker.segment_is_free([5, 5], [5, 5])
    assert not checker.segment_is_free([10, 10], [10, 10])


def test_are_valid_agrees_with_is_valid_on_random_points(tiny_checker: CollisionChecker) -> None:
    rng = np.random.default_rng(1)
    pts = rng.uniform(-1.0, 21.0, size=(400, 2))  # some outside the bounds
    batch = tiny_checker.are_valid(pts)
    single = np.array([tiny_checker.is_valid(q) for q in pts])
    assert np.array_equal(batch, single)
    assert 0 < batch.sum() < len(pts)


def test_batched_motions_agree_with_segment_is_free(tiny_checker: CollisionChecker) -> None:
    from oraclenet.oracle.grid import motions_are_free

    rng = np.random.default_rng(2)
    a, b = random_free_points(tiny_checker, 60, rng), random_free_points(tiny_checker, 60, rng)
    batch = motions_are_free(tiny_checker, a, b)  # the point robot sweeps each motion exactly
    assert batch.tolist() == [tiny_checker.segment_is_free(x, y) for x, y in zip(a, b)]
    assert 0 < batch.sum() < len(a)


@pytest.mark.parametrize("radius", [0.0, 0.3])
def test_a_step_check_is_its_end_s_validity_and_the_motion_there(radius: float) -> None:
    # A rollout checks its proposals in one compiled call where the robot has one (the point robot's
    # capsule holds both end discs): it must decide every step as validity then motion would, bounds
    # and non-finite ends included.
    checker = collision_checker(parse_spec(tiny_raw(robot={"kind": "point", "radius": radius})))
    assert checker.compiled_steps
    rng = np.random.default_rng(7)
    a = random_free_points(checker, 500, rng)
    b = a + rng.normal(scale=3.0, size=a.shape)  # some into the wall, some out of the bounds
    b[:5] = [np.nan, 3.0]
    got = checker.steps_are_free(a, b)
    expected = checker.are_valid(b)
    expected[expected] = [checker.segment_is_free(x, y) for x, y in zip(a[expected], b[expected])]
    assert np.array_equal(got, expected)
    assert 0.2 < got.mean() < 0.95 and not got[:5].any()
    # A segment's check is a step's where its start is valid, and refuses the others (NaN included).
    a[5:15] = [[np.nan, 3.0]] * 5 + [[-1.0, 3.0]] * 5
    segments = checker.segments_are_free(a, b)
    assert segments.tolist() == [checker.segment_is_free(x, y) for x, y in zip(a, b)]
    assert np.array_equal(segments[15:], got[15:]) and not segments[:15].any()


def test_a_disc_robot_collides_before_a_point() -> None:
    box = {"type": "box", "size": [4, 4, 2], "pose": {"xyz": [10, 10, 0]}}  # [8, 12]^2
    point, disc = checker_for(box), checker_for(box, radius=1.0)
    near = [12.5, 10.0]  # 0.5 from the right face
    assert point.is_valid(near) and not disc.is_valid(near)
    assert point.is_valid([13.5, 10]) and disc.is_valid([13.5, 10])
    # A motion passing 0.5 above the top face.
    assert point.segment_is_free([5, 12.5], [15, 12.5])
    assert not disc.segment_is_free([5, 12.5], [15, 12.5])
    assert disc.segment_is_free([5, 13.5], [15, 13.5])


def test_empty_scene_is_free_everywhere_inside_the_bounds() -> None:
    checker = checker_for()
    assert checker.scene.is_empty
    pts = checker.space.sample(np.random.default_rng(0), 50)
    assert checker.are_valid(pts).all()
    assert checker.segment_is_free([0, 0], [20, 20])
    assert not checker.segment_is_free([0, 0], [21, 20])


def test_checks_are_counted(tiny_checker: CollisionChecker) -> None:
    before = tiny_checker.checks
    tiny_checker.is_valid([1, 1])
    tiny_checker.segment_is_free([1, 1], [2, 2])
    assert tiny_checker.checks > before


def test_scene_meshes_cover_every_obstacle(tiny_checker: CollisionChecker) -> None:
    scene = tiny_checker.scene
    assert isinstance(scene, Scene)
    assert len(scene.obstacles) == 3
    assert len(scene.to_trimesh().geometry) == 3
    wall = scene.obstacles[0]
    assert np.allclose(wall.mesh.bounds[:, :2], [[9, 0], [11, 14]])
    assert wall.footprint is not None and wall.footprint.area == pytest.approx(28.0, rel=1e-6)


@pytest.mark.parametrize("name", ["arm3", "arm6"])
def test_a_planar_arm_s_step_check_is_its_end_s_validity_and_the_motion_there(name: str) -> None:
    # The arms' step check is one compiled loop too: the new configuration (bounds and links), then
    # the motion at the resolution, as the two separate checks decide them.
    from oraclenet.builtins import builtin_spec

    checker = collision_checker(builtin_spec(name))
    assert checker.compiled_steps
    rng = np.random.default_rng(8)
    a = random_free_points(checker, 300, rng)
    b = checker.space.wrap(a + rng.normal(scale=0.6, size=a.shape))
    b[:3, 0] = [np.nan, checker.space.hi[0] + 0.1, checker.space.lo[0] - 0.1]
    got = checker.steps_are_free(a, b)
    expected = checker.are_valid(b)
    expected[expected] = [checker.motion_is_free(x, y) for x, y in zip(a[expected], b[expected])]
    assert np.array_equal(got, expected)
    assert 0.1 < got.mean() < 0.95 and not got[:3].any()
