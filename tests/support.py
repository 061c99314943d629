"""Shared test data and helpers: the tiny environment every core test plans in."""

from __future__ import annotations

import copy
from typing import Any

import numpy as np

from oraclenet.collision.checker import CollisionChecker
from oraclenet.planners import RepairDraws, repair_steps

# A wall x in [9, 11], y in [0, 14] (touching the lower bound, so left and right only meet above it),
# a disc, and a non-convex L-shaped polygon.
TINY_RAW: dict[str, Any] = {
    "name": "tiny",
    "description": "a tiny test environment",
    "bounds": [[0, 20], [0, 20]],
    "obstacles": [
        {"type": "box", "size": [2, 14, 2], "pose": {"xyz": [10, 7, 0]}},
        {"type": "cylinder", "radius": 2, "pose": {"xyz": [4, 15, 0]}},
        {"type": "polygon", "vertices": [[13, 13], [18, 13], [18, 18], [16, 18], [16, 15], [13, 15]]},
    ],
    "oracle": {"nodes_per_axis": 20, "paths": 300, "resample_step": 1.0},
    "network": {"layers": 1, "units": 16},
    "training": {"epochs": 3, "batch_size": 32, "threads": 1, "learning_rate": 0.01},
    "planner": {"max_steps": 60, "fallback_time_s": 0.5, "rrtstar_time_s": 0.2},
}

# A query whose straight line crosses the wall: the path must climb above y = 14.
HARD_START = np.array([8.0, 2.0])
HARD_GOAL = np.array([12.0, 2.0])
# The exact optimum: up to the wall's top-left corner, across its top, down to the goal.
HARD_OPTIMUM = 2 * float(np.hypot(1.0, 12.0)) + 2.0


def tiny_raw(**overrides: Any) -> dict[str, Any]:
    """A deep copy of TINY_RAW with top-level keys replaced."""
    raw = copy.deepcopy(TINY_RAW)
    raw.update(copy.deepcopy(overrides))
    return raw


def random_free_points(checker: CollisionChecker, n: int, rng: np.random.Generator) -> np.ndarray:
    out: list[np.ndarray] = []
    while len(out) < n:
        q = checker.space.sample(rng)
        if checker.is_valid(q):
            out.append(q)
    return np.array(out)


def repair(
    checker: CollisionChecker, last: np.ndarray, epsilon: float, tries: int, rng: np.random.Generator
) -> np.ndarray | None:
    """`repair_steps` of one configuration over one checker's step check and wrap."""
    out, found = repair_steps(
        last[None, :], RepairDraws([rng], checker.space.dof, epsilon), [0],
        steps_free=checker.steps_are_free, wrap=checker.space.wrap, tries=tries, batch=checker.repair_batch,
    )
    return out[0] if found[0] else None


def assert_motions_match_fcl(checker: CollisionChecker, seed: int, wrap: bool = False) -> float:
    """Random motions between valid ends, short and long (with `wrap`, across a continuous joint's seam
    too), checked by the checker at once and one at a time: each answer must be FCL's on every
    configuration the c-space interpolates along it. Returns the share of free motions."""
    collides_fcl = getattr(checker.robot, "collides_fcl")  # noqa: B009 - only some robot models have it
    rng = np.random.default_rng(seed)
    valid = checker.space.sample(rng, 1200)
    valid = valid[checker.are_valid(valid)]
    half = len(valid) // 2
    a = valid[:half]
    step = checker.space.difference(a, valid[half : 2 * half]) if wrap else valid[half : 2 * half] - a
    b = a + step * rng.choice([0.05, 0.3, 1.0], size=(half, 1))
    b = checker.space.wrap(b) if wrap else b
    keep = checker.are_valid(b)  # motions between valid ends, as planners check them
    a, b = a[keep], b[keep]
    reference = np.array([
        not any(collides_fcl(checker.scene, q) for q in checker.space.interpolate(x, y, checker.resolution))
        for x, y in zip(a, b)
    ])
    np.testing.assert_array_equal(checker.motions_are_free(a, b), reference)
    np.testing.assert_array_equal([checker.motion_is_free(x, y) for x, y in zip(a, b)], reference)
    return float(reference.mean())


def blas_threads() -> set[int]:
    """The thread counts of the BLAS pools loaded in this process (numpy's OpenBLAS)."""
    from threadpoolctl import threadpool_info

    return {int(pool["num_threads"]) for pool in threadpool_info() if pool["user_api"] == "blas"}
