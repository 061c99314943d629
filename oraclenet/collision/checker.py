"""Validity of configurations and straight motions, against one scene, with FCL geometry built once.

The checker takes its robot as a `RobotModel` (`oraclenet.robots` makes one from a spec)."""

from __future__ import annotations

from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from oraclenet.collision.scene import Scene
from oraclenet.geometry.space import ConfigurationSpace

__all__ = ["CollisionChecker", "RobotModel"]

BATCH_FROM = 32
COARSE_POINTS = 8


class RobotModel(Protocol):
    dof: int
    self_collides_possible: bool  # whether the robot can collide with itself (so even an empty scene can refuse)

    def collides(self, scene: Scene, q: NDArray[np.float64]) -> bool:
        """Whether the robot at `q` touches an obstacle of `scene`."""
        ...

    def sweep_collides(self, scene: Scene, a: NDArray[np.float64], b: NDArray[np.float64]) -> bool | None:
        """Exact check of the straight motion a → b, or None where the model cannot sweep exactly."""
        ...

    def collides_many(self, scene: Scene, qs: NDArray[np.float64]) -> NDArray[np.bool_] | None:
        """`collides` for every row of `qs` at once, or None where the model has no batched check."""
        ...


class CollisionChecker:
    """`is_valid`, `are_valid` and `segment_is_free` for one robot in one scene.

    A configuration is valid when it lies within the bounds and the robot touches no obstacle.
    `checks` counts FCL queries, so planners can report how much checking they did.
    """

    def __init__(self, space: ConfigurationSpace, scene: Scene, robot: RobotModel, resolution: float) -> None:
        if robot.dof != space.dof:
            raise ValueError(f"robot has {robot.dof} DOF but the c-space has {space.dof}")
        self.space = space
        self.scene = scene
        self.robot = robot
        self.resolution = resolution
        self.checks = 0
        # Nothing to hit: no obstacle, and a robot that cannot hit itself. Bounds alone decide validity.
        self.nothing_to_hit = scene.is_empty and not robot.self_collides_possible

    def is_valid(self, q: ArrayLike) -> bool:
        q = np.asarray(q, dtype=np.float64)
        # NaN fails both comparisons, and the bounds are finite: this also refuses non-finite values.
        if q.shape != (self.space.dof,) or not ((q >= self.space.lo).all() and (q <= self.space.hi).all()):
            return False
        if self.nothing_to_hit:
            return True
        self.checks += 1
        return not self.robot.collides(self.scene, q)

    def are_valid(self, qs: ArrayLike) -> NDArray[np.bool_]:
        qs = np.asarray(qs, dtype=np.float64).reshape(-1, self.space.dof)
        ok: NDArray[np.bool_] = np.all(np.isfinite(qs), axis=1) & self.space.contains(qs)
        if self.nothing_to_hit:
            return ok
        candidates = np.flatnonzero(ok)
        self.checks += int(candidates.size)
        # A batched check costs a fixed few hundred µs in numpy calls: it pays from a few dozen
        # configurations (a grid, a long motion), not for the handful along one planner step.
        if candidates.size >= BATCH_FROM:
            hits = self.robot.collides_many(self.scene, qs[candidates])
            if hits is not None:
                ok[candidates] = ~hits
                return ok
        for i in candidates:
            ok[i] = not self.robot.collides(self.scene, qs[i])
        return ok

    def segment_is_free(self, a: ArrayLike, b: ArrayLike) -> bool:
        """Whether the straight motion a → b is valid throughout (exactly where the robot can sweep,
        else at every `resolution` step, both ends included)."""
        a = np.asarray(a, dtype=np.float64)
        b = np.asarray(b, dtype=np.float64)
        if not (self.is_valid(a) and self.is_valid(b)):
            return False
        return self.motion_is_free(a, b)

    def motion_is_free(self, a: ArrayLike, b: ArrayLike) -> bool:
        """`segment_is_free` for ends already known valid: the check rewiring a valid path needs."""
        a = np.asarray(a, dtype=np.float64)
        b = np.asarray(b, dtype=np.float64)
        if self.nothing_to_hit:
            return True  # the bounds are convex: both ends inside means the whole segment is
        self.checks += 1
        swept = self.robot.sweep_collides(self.scene, a, b)
        if swept is not None:
            return not swept
        inner = self.space.interpolate(a, b, self.resolution)[1:-1]
        if len(inner) <= COARSE_POINTS:
            return bool(np.all(self.are_valid(inner)))
        # Most long motions a planner tries are blocked (a branch trying to reach the other's head):
        # a few points spread along it, checked one at a time, usually find the obstacle, and only a
        # motion they all pass is checked at every point, in one batch.
        stride = -(-len(inner) // COARSE_POINTS)
        picked = np.zeros(len(inner), dtype=bool)
        picked[stride // 2 :: stride] = True
        for q in inner[picked]:
            if not self.is_valid(q):
                return False
        return bool(np.all(self.are_valid(inner[~picked])))

    def path_is_free(self, path: ArrayLike) -> bool:
        p = np.asarray(path, dtype=np.float64)
        if len(p) == 1:
            return self.is_valid(p[0])
        return all(self.segment_is_free(x, y) for x, y in zip(p[:-1], p[1:]))
