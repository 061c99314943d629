"""The planar n-link arm: forward kinematics, link collision, and planning in its (wrapping) joint space."""

from __future__ import annotations

import copy
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from oraclenet.builtins import builtin_names, builtin_spec
from oraclenet.collision.scene import Scene
from oraclenet.environment import Environment
from oraclenet.errors import SpecError
from oraclenet.learning import checkpoint
from oraclenet.learning.store import ModelStore
from oraclenet.planners import PlanOptions
from oraclenet.robots import PlanarArmModel, PointRobotModel, collision_checker, robot_model
from oraclenet.spec import EnvironmentSpec, PlanarArmRobot, load_spec, parse_spec
from tests.support import random_free_points, tiny_raw

TWO_PI = 2 * math.pi
# The paper's 3-link arm; a built-in environment once it ships with a trained model (the arms issue).
ARM3 = Path(__file__).parent / "data" / "arm3.yaml"


def arm_raw(**overrides: Any) -> dict[str, Any]:
    raw: dict[str, Any] = yaml.safe_load(ARM3.read_text())
    raw.update(copy.deepcopy(overrides))
    return raw


def one_box_arm(shape: str = "box") -> EnvironmentSpec:
    """The arm3 links with a single box obstacle on the x axis at x in [1.6, 1.8]."""
    return parse_spec(arm_raw(
        robot={**arm_raw()["robot"], "link_shape": shape},
        obstacles=[{"type": "box", "size": [0.2, 0.2, 2], "pose": {"xyz": [1.7, 0.0, 0.0]}}],
    ))


def test_arm3_is_a_three_link_arm_with_a_continuous_base() -> None:
    spec = load_spec(ARM3)
    assert isinstance(spec.robot, PlanarArmRobot) and spec.dof == 3
    assert [link.length for link in spec.robot.links] == [1.0, 0.8, 0.6]
    assert spec.continuous == [True, False, False]
    assert spec.bounds[0] == pytest.approx((0.0, TWO_PI))
    assert spec.bounds[1] == spec.bounds[2] == pytest.approx((-math.pi, math.pi))
    assert spec.collision.resolution == 0.05 and spec.oracle.nodes_per_axis == 50
    assert isinstance(robot_model(spec), PlanarArmModel)


@pytest.mark.parametrize(
    ("q", "end"),
    [
        ((0.0, 0.0, 0.0), (2.4, 0.0)),
        ((math.pi / 2, 0.0, 0.0), (0.0, 2.4)),
        ((0.0, math.pi / 2, 0.0), (1.0, 1.4)),
        ((0.0, math.pi / 2, -math.pi / 2), (1.6, 0.8)),
        ((math.pi, math.pi, 0.0), (-1.0 + 1.4, 0.0)),
    ],
)
def test_forward_kinematics_matches_hand_computed_poses(q: tuple[float, ...], end: tuple[float, float]) -> None:
    model = PlanarArmModel(load_spec(ARM3).robot)  # type: ignore[arg-type]
    assert model.end_effector([q])[0] == pytest.approx(end, abs=1e-12)


def test_joint_positions_and_link_frames_are_batched_and_consistent() -> None:
    raw = arm_raw(robot={**arm_raw()["robot"], "base": [0.5, -0.25]})
    model = PlanarArmModel(parse_spec(raw).robot)  # type: ignore[arg-type]
    qs = np.array([[0.0, math.pi / 2, 0.0], [math.pi / 2, 0.0, 0.0]])
    joints = model.joint_positions(qs)
    assert joints.shape == (2, 4, 2)
    assert joints[0] == pytest.approx(np.array([[0.5, -0.25], [1.5, -0.25], [1.5, 0.55], [1.5, 1.15]]))
    frames = model.link_frames(qs)
    assert frames.shape == (2, 3, 3)
    assert frames[0] == pytest.approx(np.array([[1.0, -0.25, 0.0], [1.5, 0.15, math.pi / 2], [1.5, 0.85, math.pi / 2]]))
    assert frames[1, :, 2] == pytest.approx([math.pi / 2] * 3)
    assert np.allclose(frames[..., :2], (joints[:, :-1] + joints[:, 1:]) / 2)
    # The link lengths are the distances between consecutive joints, whatever the angles.
    rng = np.random.default_rng(0)
    many = model.joint_positions(rng.uniform(-4, 4, size=(50, 3)))
    assert np.allclose(np.linalg.norm(np.diff(many, axis=1), axis=-1), [1.0, 0.8, 0.6])
    assert model.end_effector(qs) == pytest.approx(joints[:, -1])


@pytest.mark.parametrize("shape", ["box", "capsule"])
def test_a_link_on_an_obstacle_collides_and_the_arm_folded_away_is_free(shape: str) -> None:
    spec = one_box_arm(shape)
    checker = collision_checker(spec)
    assert not checker.is_valid([0.0, 0.0, 0.0])  # outstretched: the second and third links cross the box
    assert not checker.is_valid([0.0, 0.0, math.pi / 2])  # the second link alone ends inside it
    assert checker.is_valid([math.pi / 2, 0.0, 0.0])  # pointing up: far from it
    assert checker.is_valid([0.0, math.pi / 2, 0.0])  # the elbow folded up: nothing beyond x = 1.05
    assert checker.is_valid([0.0, math.pi, 0.0])  # the elbow folded back over the first link
    # The links have width: the arm along the x axis (top edge y = 0.05) clears a box whose lower edge
    # is at y = 0.11, and touches it once turned up by 0.2 rad.
    near = parse_spec(arm_raw(obstacles=[{"type": "box", "size": [0.2, 0.2, 2], "pose": {"xyz": [0.5, 0.21, 0]}}]))
    near_checker = collision_checker(near)
    assert near_checker.is_valid([0.0, 0.0, 0.0])
    assert not near_checker.is_valid([0.2, 0.0, 0.0])


def test_arm_collisions_agree_with_the_geometry_of_its_links() -> None:
    """Against a disc: a box link collides exactly when the disc's centre is within its rectangle grown
    by the radius (rounded corners), checked on many random configurations."""
    radius, centre = 0.3, np.array([1.2, 0.9])
    raw = arm_raw(obstacles=[{"type": "sphere", "radius": radius, "pose": {"xyz": [*centre, 0.0]}}])
    spec = parse_spec(raw)
    checker = collision_checker(spec)
    model = checker.robot
    assert isinstance(model, PlanarArmModel)
    rng = np.random.default_rng(3)
    qs = checker.space.sample(rng, 400)
    frames = model.link_frames(qs)
    checked = 0
    for q, frame in zip(qs, frames):
        distances = []
        for (x, y, theta), length, width in zip(frame, model.lengths, model.widths):
            d = np.array([math.cos(theta), math.sin(theta)])
            rel = centre - (x, y)
            along, across = abs(rel @ d), abs(rel @ np.array([-d[1], d[0]]))
            gap = np.hypot(max(along - length / 2, 0.0), max(across - width / 2, 0.0))
            distances.append(gap)
        gap = min(distances)
        if abs(gap - radius) < 1e-3:
            continue  # too close to call
        checked += 1
        assert model.collides(checker.scene, q) == (gap < radius)
    assert checked > 350


def test_sweep_is_not_exact_for_the_arm_so_segments_are_sampled() -> None:
    spec = one_box_arm()
    checker = collision_checker(spec)
    assert checker.robot.sweep_collides(checker.scene, np.zeros(3), np.ones(3)) is None
    # Both ends free, but the straight joint motion swings the arm through the box.
    a, b = np.array([-0.5 + TWO_PI, 0.0, 0.0]), np.array([0.5, 0.0, 0.0])
    assert checker.is_valid(a) and checker.is_valid(b)
    assert not checker.segment_is_free(a, b)
    # The same ends, the other way round the base joint: still through the box (the short way is taken).
    assert not checker.segment_is_free(b, a)
    # Folding the elbow up first keeps clear.
    up = np.array([0.5, math.pi / 2, 0.0])
    assert checker.segment_is_free(b, up)


def test_point_robot_model_is_unchanged() -> None:
    spec = parse_spec(tiny_raw())
    model = robot_model(spec)
    assert isinstance(model, PointRobotModel)
    assert model.sweep_collides(Scene(spec), np.array([8.0, 2.0]), np.array([12.0, 2.0])) is True


def test_bounds_must_match_the_links() -> None:
    with pytest.raises(SpecError, match="3 links"):
        parse_spec(arm_raw(bounds=[[0, TWO_PI], [-math.pi, math.pi]], continuous=None))
    with pytest.raises(SpecError, match="links"):
        parse_spec(arm_raw(robot={"kind": "planar_arm", "links": []}, bounds=[], continuous=None))
    with pytest.raises(SpecError, match="length"):
        parse_spec(arm_raw(robot={"kind": "planar_arm", "links": [{"length": 0, "width": 0.1}] * 3}))
    with pytest.raises(SpecError, match="width"):
        parse_spec(arm_raw(robot={"kind": "planar_arm", "links": [{"length": 1, "width": -1}] * 3}))
    with pytest.raises(SpecError, match="link_shape"):
        parse_spec(arm_raw(robot={**arm_raw()["robot"], "link_shape": "sphere"}))


def test_continuous_axes_must_span_two_pi_and_match_the_dof() -> None:
    with pytest.raises(SpecError, match=r"continuous.*axis 1.*2π"):
        parse_spec(arm_raw(continuous=[True, True, False], bounds=[[0, TWO_PI], [-3, 3], [-math.pi, math.pi]]))
    with pytest.raises(SpecError, match=r"continuous.*axis 0.*2π"):
        parse_spec(arm_raw(bounds=[[0, 6.0], [-math.pi, math.pi], [-math.pi, math.pi]]))
    with pytest.raises(SpecError, match=r"continuous.*one flag per c-space axis"):
        parse_spec(arm_raw(continuous=[True, False]))
    # A point robot may wrap too (a torus), when its axes span 2π; not by default.
    assert parse_spec(tiny_raw()).continuous is None
    with pytest.raises(SpecError, match="continuous"):
        parse_spec(tiny_raw(continuous=[True, False]))


def test_specs_without_continuous_hash_as_before() -> None:
    # Fields added since the point models shipped (`continuous`, the oracle's shards, targets per
    # source, edge resolution, OMPL settings) leave those specs' hashes as they were: the models
    # shipped in models/ still match their environments.
    store = ModelStore(Path(__file__).parents[1] / "models")
    for name in [n for n in builtin_names() if builtin_spec(n).robot.kind == "point"]:
        checkpoint.load(store.active_path(name), builtin_spec(name))  # refuses a model of another world
    arm = load_spec(ARM3)
    flat = parse_spec(arm_raw(continuous=None, bounds=[[0, 6.0], [-3, 3], [-3, 3]]))
    assert arm.world_hash() != flat.world_hash()


@pytest.fixture(scope="module")
def small_arm() -> Environment:
    """arm3 on a coarse grid (12 nodes an axis) and a coarser resolution, to keep the test quick."""
    oracle = {**arm_raw()["oracle"], "nodes_per_axis": 12}
    return Environment(parse_spec(arm_raw(oracle=oracle, collision={"resolution": 0.1})))


def test_astar_plans_valid_arm_paths(small_arm: Environment) -> None:
    checker = small_arm.checker
    planner = small_arm.planner("astar")
    rng = np.random.default_rng(7)
    solved = 0
    for _ in range(10):
        start, goal = random_free_points(checker, 2, rng)
        result = planner.plan(start, goal)
        if not result.success:
            continue
        solved += 1
        path = result.path
        assert path[0] == pytest.approx(start) and path[-1] == pytest.approx(goal)
        assert checker.space.contains(path).all()
        assert all(checker.segment_is_free(a, b) for a, b in zip(path[:-1], path[1:]))
        assert result.length == pytest.approx(checker.space.path_length(path))
        assert result.length >= float(checker.space.distance(start, goal)) - 1e-9
    assert solved >= 8


def test_astar_on_a_grid_checked_coarsely_returns_no_path_through_an_obstacle() -> None:
    # A grid whose edges were checked at 0.3 rad, planned at the checker's 0.05: the shortcuts cut at
    # points of the path's segments they take as checked, so an edge that clipped an obstacle gave a
    # "successful" path with a waypoint in it (3 of these 60 queries did). Its path is checked again
    # before they cut.
    oracle = {**arm_raw()["oracle"], "nodes_per_axis": 20, "edge_resolution": 0.3}
    env = Environment(parse_spec(arm_raw(oracle=oracle, collision={"resolution": 0.05})))
    checker, planner = env.checker, env.planner("astar")
    rng = np.random.default_rng(7)
    solved = 0
    for i in range(60):
        start, goal = random_free_points(checker, 2, rng)
        result = planner.plan(start, goal, PlanOptions(seed=i))
        if result.success:
            solved += 1
            assert all(checker.is_valid(q) for q in result.path)
            assert all(checker.segment_is_free(a, b) for a, b in zip(result.path[:-1], result.path[1:]))
    assert solved >= 50


def test_astar_takes_the_short_way_across_the_seam(small_arm: Environment) -> None:
    checker = small_arm.checker
    start = np.array([0.15, math.pi / 2, 0.0])  # pointing up-ish, elbow folded: clear of the obstacles
    goal = np.array([TWO_PI - 0.15, math.pi / 2, 0.0])
    assert checker.is_valid(start) and checker.is_valid(goal)
    result = small_arm.planner("astar").plan(start, goal)
    assert result.success
    assert result.length == pytest.approx(0.3, abs=1e-9)  # straight across the seam, not 2π − 0.3
