"""The batched planar collision check agrees with FCL, and says when it cannot be exact."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from oraclenet.builtins import builtin_spec
from oraclenet.collision import CollisionChecker
from oraclenet.robots import PlanarArmModel, PointRobotModel, collision_checker
from oraclenet.spec import EnvironmentSpec, parse_spec
from tests.support import assert_motions_match_fcl


def _variant(spec: EnvironmentSpec, shape: str) -> EnvironmentSpec:
    raw = spec.model_dump(mode="json")
    raw["robot"]["link_shape"] = shape
    # A non-convex polygon obstacle (split into convex pieces), and for capsules a sphere centred on
    # the plane (exact for them; a slab's cross-section of a sphere shrinks off the plane).
    raw["obstacles"] += [
        {"type": "polygon", "vertices": [[-0.4, 1.4], [0.4, 1.4], [0.4, 1.9], [0.1, 1.9], [0.1, 1.6], [-0.4, 1.6]]},
    ]
    if shape == "capsule":
        raw["obstacles"].append({"type": "sphere", "radius": 0.2, "pose": {"xyz": [1.0, -1.0, 0.0]}})
    return parse_spec(raw)


def _arm_args(checker: CollisionChecker) -> tuple[Any, ...]:
    """A planar arm's compiled-check arguments, as its kernels take them: the footprint's arrays, the
    base, the links and their shape."""
    from oraclenet.planners.compiled import robot_kernel_args

    args = robot_kernel_args(checker)
    assert args is not None
    return (*args[:6], *args[7:12])


@pytest.mark.parametrize("name", ["arm3", "arm4", "arm6"])
@pytest.mark.parametrize("shape", ["box", "capsule"])
def test_batched_check_equals_fcl_one_by_one(name: str, shape: str) -> None:
    checker = collision_checker(_variant(builtin_spec(name), shape))
    robot = checker.robot
    assert isinstance(robot, PlanarArmModel)
    qs = checker.space.sample(np.random.default_rng(1), 1500)
    batched = robot.collides_many(checker.scene, qs)
    assert batched is not None
    one_by_one = np.array([robot.collides_fcl(checker.scene, q) for q in qs])
    assert 0.05 < one_by_one.mean() < 0.95  # both answers occur
    assert np.array_equal(batched, one_by_one)
    # One configuration at a time, the box links' plain-float check answers as FCL does too.
    assert np.array_equal([robot.collides(checker.scene, q) for q in qs], one_by_one)


def test_obstacles_not_uniform_across_the_arm_fall_back_to_fcl() -> None:
    raw = builtin_spec("arm3").model_dump(mode="json")
    # A box that ends inside the arm's slab, and one tilted out of the plane: no exact cross-section.
    for extra in (
        {"type": "box", "size": [0.3, 0.3, 0.004], "pose": {"xyz": [1.0, 0.0, 0.0]}},
        {"type": "box", "size": [0.3, 0.3, 2.0], "pose": {"xyz": [1.0, 0.0, 0.0], "rpy": [0.3, 0.0, 0.0]}},
    ):
        spec = parse_spec({**raw, "obstacles": raw["obstacles"] + [extra]})
        checker = collision_checker(spec)
        qs = checker.space.sample(np.random.default_rng(2), 300)
        assert checker.robot.collides_many(checker.scene, qs) is None
        # are_valid still answers, one by one through FCL.
        expected = np.array([not checker.robot.collides(checker.scene, q) for q in qs])
        assert np.array_equal(checker.are_valid(qs), expected)


MAPS = ["simple1", "simple2", "simple3", "simple4", "difficult1", "difficult2", "difficult3", "difficult4"]


def _disc_variant(name: str, radius: float) -> EnvironmentSpec:
    raw = builtin_spec(name).model_dump(mode="json")
    raw["robot"]["radius"] = radius
    raw["obstacles"] += [  # a non-convex polygon and a sphere on the plane, beside the map's own pieces
        {"type": "polygon", "vertices": [[2, 2], [4, 2], [4, 4], [3, 4], [3, 3], [2, 3]]},
        {"type": "sphere", "radius": 0.7, "pose": {"xyz": [-5.0, 5.0, 0.0]}},
    ]
    return parse_spec(raw)


def _point_robot(checker: CollisionChecker) -> PointRobotModel:
    assert isinstance(checker.robot, PointRobotModel)
    return checker.robot


@pytest.mark.parametrize("name", MAPS)
def test_point_robot_checks_agree_with_fcl(name: str) -> None:
    """Configurations and swept motions, checked at once or one at a time by the compiled capsule
    test: the answers FCL gives one by one."""
    checker = collision_checker(builtin_spec(name))
    robot = _point_robot(checker)
    rng = np.random.default_rng(3)
    qs = checker.space.sample(rng, 3000)
    batched = robot.collides_many(checker.scene, qs)
    assert batched is not None
    fcl_hits = np.array([robot.collides_fcl(checker.scene, q) for q in qs])
    assert 0.05 < fcl_hits.mean() < 0.95
    assert np.array_equal(batched, fcl_hits)
    assert np.array_equal([robot.collides(checker.scene, q) for q in qs], fcl_hits)
    # Motions of all lengths, from short (grazing an obstacle's edge) to across the map.
    a = qs[:1500]
    b = np.clip(a + rng.normal(size=a.shape) * rng.choice([0.1, 1.0, 5.0], size=(len(a), 1)),
                checker.space.lo, checker.space.hi)
    swept = robot.sweeps_collide_many(checker.scene, a, b)
    fcl_swept = np.array([robot.sweep_collides_fcl(checker.scene, x, y) for x, y in zip(a, b)])
    assert 0.05 < fcl_swept.mean() < 0.95
    assert swept is not None and np.array_equal(swept, fcl_swept)
    assert np.array_equal([bool(robot.sweep_collides(checker.scene, x, y)) for x, y in zip(a, b)], fcl_swept)


@pytest.mark.parametrize("radius", [0.0, 0.05, 0.3])
def test_point_robot_discs_are_checked_exactly_and_never_called_free_when_fcl_collides(radius: float) -> None:
    # A disc of some size near a polygon's corner: the capsule test rounds the corner as FCL does.
    # Its padding of a hair may refuse a touch FCL allows, never the other way round.
    checker = collision_checker(_disc_variant("difficult3", radius))
    robot = _point_robot(checker)
    rng = np.random.default_rng(4)
    qs = checker.space.sample(rng, 4000)
    batched = robot.collides_many(checker.scene, qs)
    assert batched is not None
    fcl_hits = np.array([robot.collides_fcl(checker.scene, q) for q in qs])
    assert not np.any(fcl_hits & ~batched)
    assert np.mean(batched != fcl_hits) < 1e-3
    a, b = qs[:2000], qs[2000:]
    b = a + (b - a) * rng.uniform(0, 0.3, size=(len(a), 1))
    swept = robot.sweeps_collide_many(checker.scene, a, b)
    fcl_swept = np.array([robot.sweep_collides_fcl(checker.scene, x, y) for x, y in zip(a, b)])
    assert swept is not None and not np.any(fcl_swept & ~swept)
    assert np.mean(swept != fcl_swept) < 1e-3


@pytest.mark.parametrize("name", ["difficult3", "arm4", "panda_shelf"])
def test_motions_checked_at_once_answer_as_one_at_a_time(name: str) -> None:
    checker = collision_checker(builtin_spec(name))
    rng = np.random.default_rng(5)
    qs = checker.space.sample(rng, 400)
    valid = qs[checker.are_valid(qs)]
    a, b = valid[: len(valid) // 2], valid[len(valid) // 2 : 2 * (len(valid) // 2)]
    b = checker.space.wrap(a + checker.space.difference(a, b) * rng.uniform(0.2, 1.0, size=(len(a), 1)))
    b_ok = checker.are_valid(b)
    a, b = a[b_ok], b[b_ok]
    at_once = checker.motions_are_free(a, b)
    one_by_one = np.array([checker.motion_is_free(x, y) for x, y in zip(a, b)])
    assert 0.02 < one_by_one.mean() < 0.98
    assert np.array_equal(at_once, one_by_one)


@pytest.mark.parametrize("name", ["arm3", "arm4", "arm6"])
@pytest.mark.parametrize("shape", ["box", "capsule"])
def test_compiled_arm_motions_answer_as_their_configurations_checked_one_by_one(name: str, shape: str) -> None:
    """A planar arm's motion is checked in one compiled loop; the reference is every configuration the
    c-space interpolates along it at the resolution, checked by FCL."""
    checker = collision_checker(_variant(builtin_spec(name), shape))
    assert isinstance(checker.robot, PlanarArmModel) and checker.compiled_motions
    assert 0.1 < assert_motions_match_fcl(checker, seed=6, wrap=True) < 0.9


@pytest.mark.parametrize("name", ["arm3", "arm6"])
@pytest.mark.parametrize("shape", ["box", "capsule"])
def test_an_arm_motion_is_blocked_from_the_first_stretch_that_reaches_an_obstacle(name: str, shape: str) -> None:
    # A free configuration's clearance lets the motion check pass over the configurations after it:
    # motions cut ever longer towards an obstacle must turn blocked exactly where one of their
    # configurations first touches it, as FCL finds it checking each of them.
    checker = collision_checker(_variant(builtin_spec(name), shape))
    collides_fcl = checker.robot.collides_fcl  # type: ignore[attr-defined]
    rng = np.random.default_rng(12)
    valid = checker.space.sample(rng, 400)
    valid = valid[checker.are_valid(valid)]
    turned = 0
    for a, b in zip(valid[:20], valid[20:40]):
        step = checker.space.difference(a, b)
        ends = np.array([checker.space.wrap(a + s * step) for s in np.linspace(0.05, 1.0, 40)])
        ends_ok = checker.are_valid(ends)
        starts = np.repeat(a[None], int(ends_ok.sum()), axis=0)
        reference = np.array([
            not any(collides_fcl(checker.scene, q) for q in checker.space.interpolate(a, e, checker.resolution))
            for e in ends[ends_ok]
        ])
        np.testing.assert_array_equal(checker.motions_are_free(starts, ends[ends_ok]), reference)
        turned += int(reference.any() and not reference.all())
    assert turned >= 5  # many of these motions run free, then reach an obstacle


@pytest.mark.parametrize("name", ["difficult3", "arm4"])
def test_compiled_validity_checks_bounds_and_collisions_as_fcl(name: str) -> None:
    # One compiled call decides a whole batch's validity, bounds included: NaN, infinities and
    # configurations outside the bounds are invalid, the rest are what FCL says.
    checker = collision_checker(builtin_spec(name))
    assert checker.compiled_validity
    robot = checker.robot
    rng = np.random.default_rng(9)
    span = checker.space.hi - checker.space.lo
    qs = rng.uniform(checker.space.lo - 0.1 * span, checker.space.hi + 0.1 * span, size=(2000, checker.space.dof))
    qs[:20, 0] = np.nan
    qs[20:40, -1] = np.inf
    inside = np.all((qs >= checker.space.lo) & (qs <= checker.space.hi), axis=1)
    expected = inside.copy()
    expected[inside] = [not robot.collides_fcl(checker.scene, q) for q in qs[inside]]  # type: ignore[attr-defined]
    assert 0.2 < expected.mean() < 0.9
    np.testing.assert_array_equal(checker.are_valid(qs), expected)
    np.testing.assert_array_equal([checker.is_valid(q) for q in qs], expected)


def test_a_motion_tests_each_of_its_points_once_the_middle_first() -> None:
    # The order a motion's points are tested in decides only how soon a blocked one is found: every
    # point must come exactly once (or a collision there would go unseen), the middle first.
    from oraclenet.geometry.chains import MIDDLE_FIRST

    for count in range(1, MIDDLE_FIRST.shape[0]):
        order = MIDDLE_FIRST[count, :count]
        assert sorted(order.tolist()) == list(range(count)) and (MIDDLE_FIRST[count, count:] == -1).all()
        assert order[0] == (count - 1) // 2


@pytest.mark.parametrize("name", ["arm4", "arm6"])
def test_a_hint_changes_which_point_blocks_a_motion_first_never_whether_it_is_blocked(name: str) -> None:
    # Rewiring and the rollout's joins test a motion first where the last one was blocked: whatever the
    # hint, the motion must be blocked exactly when the checker says so, at a point that really is in
    # collision (or out of bounds).
    from oraclenet.geometry.chains import chain_motion_hit_at

    checker = collision_checker(builtin_spec(name))
    arm = _arm_args(checker)
    vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y, lengths, half_widths, capsule = arm
    space = checker.space
    rng = np.random.default_rng(4)
    valid = space.sample(rng, 600)
    valid = valid[checker.are_valid(valid)]
    a, b = valid[:150], valid[150:300]
    free = checker.motions_are_free(a, b)
    delta, q = np.empty(space.dof), np.empty(space.dof)
    continuous = np.asarray(space.continuous)
    hinted = 0
    for x, y, expected in zip(a, b, free):
        for hint in (-1.0, 0.05, 0.5, 0.93, float(rng.uniform())):
            at = chain_motion_hit_at(vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y, lengths,
                                     half_widths, capsule, x, y, checker.resolution, space.lo, space.hi, continuous,
                                     delta, q, hint)
            assert (at < 0.0) == expected
            if at >= 0.0:
                assert not checker.is_valid(space.wrap(x + at * space.difference(x, y)))
                hinted += hint > 0
    assert hinted > 100 and 0.2 < free.mean() < 0.9


@pytest.mark.parametrize("name", ["arm4", "arm6"])
@pytest.mark.parametrize("shape", ["box", "capsule"])
def test_a_free_arms_clearance_certifies_only_free_configurations(name: str, shape: str) -> None:
    # A long motion's check passes over the configurations a free one's clearance certifies, either
    # way along the motion: every one of them must be free, and the test that bounds the clearance
    # must call touching exactly what the arm's own check does.
    from oraclenet.geometry.certificates import chain_clearance, link_speeds

    checker = collision_checker(_variant(builtin_spec(name), shape))
    arm = _arm_args(checker)
    vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y, lengths, half_widths, capsule = arm
    space = checker.space
    rng = np.random.default_rng(8)
    qs = space.sample(rng, 1500)
    valid = checker.are_valid(qs)
    assert 0.5 < valid.mean() < 0.99
    certified = []
    for q, ok in zip(qs, valid):
        delta = rng.normal(size=space.dof)
        delta *= rng.uniform(0.3, 3.0) / np.linalg.norm(delta)
        n = int(np.ceil(np.linalg.norm(delta) / checker.resolution))
        steps = chain_clearance(vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y, lengths,
                                half_widths, capsule, q, link_speeds(lengths, half_widths, delta, n), n)
        assert (steps >= 0) == ok
        if steps > 0:
            near = space.wrap(q + np.arange(-steps, steps + 1)[:, None] * delta / n)
            inside = space.contains(near)
            assert checker.are_valid(near[inside]).all()
            certified.append(steps)
    assert np.mean(certified) > 2  # the bound is not vacuous: most free configurations certify a stretch


def test_a_long_motion_tests_each_of_its_configurations_once_the_middle_first() -> None:
    # Long motions (a planar arm's, the 7-DOF arm's) are tested in bisection order: every configuration
    # between the ends exactly once (or a collision there would go unseen), the middle first, then the
    # middles of the halves.
    from oraclenet.geometry.chains import bisection_order

    for n in (2, 3, 17, 20, 64, 101, 1000):
        order = bisection_order(n).tolist()
        assert sorted(order) == list(range(1, n))
        if n >= 17:
            assert abs(order[0] - n / 2) <= 0.5
            assert sorted(order[1:3]) == [round(n / 4), round(3 * n / 4)]
