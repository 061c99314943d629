"""The batched planar collision check agrees with FCL, and says when it cannot be exact."""

from __future__ import annotations

import numpy as np
import pytest

from oraclenet.builtins import builtin_spec
from oraclenet.robots import collision_checker
from oraclenet.spec import EnvironmentSpec, parse_spec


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


@pytest.mark.parametrize("name", ["arm3", "arm4", "arm6"])
@pytest.mark.parametrize("shape", ["box", "capsule"])
def test_batched_check_equals_fcl_one_by_one(name: str, shape: str) -> None:
    checker = collision_checker(_variant(builtin_spec(name), shape))
    qs = checker.space.sample(np.random.default_rng(1), 1500)
    batched = checker.robot.collides_many(checker.scene, qs)
    assert batched is not None
    one_by_one = np.array([checker.robot.collides(checker.scene, q) for q in qs])
    assert 0.05 < one_by_one.mean() < 0.95  # both answers occur
    assert np.array_equal(batched, one_by_one)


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
