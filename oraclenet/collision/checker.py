"""Validity of configurations and straight motions, against one scene, with FCL geometry built once.

The checker takes its robot as a `RobotModel` (`oraclenet.robots` makes one from a spec) and asks it
for the fastest check it has: one compiled call for a batch of configurations (`valid_many`) or of
motions (`motions_collide`, or an exact sweep), else numpy batches, else FCL one at a time."""

from __future__ import annotations

import time
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from oraclenet.collision.scene import Scene
from oraclenet.geometry.space import ConfigurationSpace

__all__ = ["CollisionChecker", "RobotModel"]

# From how many motions one numpy sweep of all of them beats FCL's one at a time.
SWEEP_BATCH_FROM = 4
REPAIR_BATCH = 1
COARSE_POINTS = 8


class RobotModel(Protocol):
    dof: int
    self_collides_possible: bool  # whether the robot can collide with itself (so even an empty scene can refuse)
    numpy_batches: bool  # whether `collides_many` answers in numpy alone (a small batch costs about one call)
    # From how many configurations (or motions) a batched check beats checking them one at a time:
    # 1 where one compiled loop decides both, so any batch goes to it.
    batch_from: int

    def collides(self, scene: Scene, q: NDArray[np.float64]) -> bool:
        """Whether the robot at `q` touches an obstacle of `scene`."""
        ...

    def sweep_collides(self, scene: Scene, a: NDArray[np.float64], b: NDArray[np.float64]) -> bool | None:
        """Exact check of the straight motion a → b, or None where the model cannot sweep exactly."""
        ...

    def collides_many(self, scene: Scene, qs: NDArray[np.float64]) -> NDArray[np.bool_] | None:
        """`collides` for every row of `qs` at once, or None where the model has no batched check."""
        ...

    def valid_many(
        self, scene: Scene, lo: NDArray[np.float64], hi: NDArray[np.float64], qs: NDArray[np.float64]
    ) -> NDArray[np.bool_] | None:
        """Whether each row of `qs` lies within [lo, hi] and touches nothing, in one compiled call (the
        bounds too: for the few configurations of a planner step, numpy's calls cost more than the
        check); None where the model has none."""
        ...

    def motions_collide(
        self, scene: Scene, space: ConfigurationSpace, resolution: float, a: NDArray[np.float64],
        b: NDArray[np.float64],
    ) -> NDArray[np.bool_] | None:
        """Whether each motion a[i] → b[i] (ends valid) hits something at some configuration of
        `space.interpolate(a[i], b[i], resolution)`, in one compiled call; None where the model has none."""
        ...

    def sweeps_collide_many(
        self, scene: Scene, a: NDArray[np.float64], b: NDArray[np.float64]
    ) -> NDArray[np.bool_] | None:
        """Exact checks of the motions a[i] → b[i] at once, or None where the model cannot sweep them."""
        ...

    def steps_collide(
        self, scene: Scene, space: ConfigurationSpace, resolution: float, a: NDArray[np.float64],
        b: NDArray[np.float64],
    ) -> NDArray[np.bool_] | None:
        """Whether each b[i] lies outside `space`'s bounds or touches something, or the motion to it
        from the valid a[i] does (as `motions_collide` decides it), all in one compiled call (a
        planner's step: its new configuration and the motion there); None where the model has none."""
        ...

    def segments_collide(
        self, scene: Scene, space: ConfigurationSpace, resolution: float, a: NDArray[np.float64],
        b: NDArray[np.float64],
    ) -> NDArray[np.bool_] | None:
        """Whether a[i] or b[i] lies outside `space`'s bounds or touches something, or the motion between
        does (as `motions_collide` decides it), all in one compiled call (a segment neither of whose
        ends is known valid: a shortcut's cut); None where the model has none."""
        ...


class CollisionChecker:
    """`is_valid`, `are_valid` and `segment_is_free` for one robot in one scene.

    A configuration is valid when it lies within the bounds and the robot touches no obstacle.
    `checks` counts configurations and motions checked, so planners can report how much checking they did.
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
        # Whether the robot checks batches of configurations at once in this scene (else one by one).
        self.batched = robot.collides_many(scene, space.lo[None, :].copy()) is not None
        # Whether a batch costs about one numpy call (then checks are worth gathering into batches).
        self.cheap_batches = self.batched and robot.numpy_batches
        # Repair candidates drawn per failed branch and checked together: one, as the first free one ends
        # the search, and several cost several checks on every robot here (measured: 8 at a time made
        # the planar arms' plans 5x slower). A batch of plans still checks all its branches' candidates
        # in one batch (`rollout_many`).
        self.repair_batch = REPAIR_BATCH
        # Whether it sweeps a motion exactly (else motions are checked at the resolution).
        self.sweeps = robot.sweep_collides(scene, space.lo.copy(), space.lo.copy()) is not None
        # Where a motion's check looks, for a shortcut's pieces (`oraclenet.geometry.cuts`): 0.0 for an
        # exact sweep, else the resolution (a motion of length L at ceil(L / resolution) even steps).
        self.motion_grid = 0.0 if self.sweeps else resolution
        # Whether it checks configurations, bounds included, in one compiled call.
        self.compiled_validity = robot.valid_many(scene, space.lo, space.hi, space.lo[None, :].copy()) is not None
        # Whether it checks motions at the resolution in one compiled call (else point by point here).
        self.compiled_motions = not self.sweeps and robot.motions_collide(
            scene, space, resolution, space.lo[None, :].copy(), space.lo[None, :].copy()
        ) is not None
        # Whether a step (its new configuration, bounds included, and the motion there) is one compiled call.
        self.compiled_steps = robot.steps_collide(
            scene, space, resolution, space.lo[None, :].copy(), space.lo[None, :].copy()
        ) is not None
        # Whether a segment (both ends, bounds included, and the motion between) is one compiled call.
        self.compiled_segments = robot.segments_collide(
            scene, space, resolution, space.lo[None, :].copy(), space.lo[None, :].copy()
        ) is not None
        # Seconds one configuration's check costs, a running average over batches (`motion_cost_s`).
        self.config_cost_s = 0.0
        # What other modules build once over this checker, by name (`oraclenet.planners.compiled`'s
        # loops: building one costs a few µs, a plan on a 2D map some 400).
        self.memo: dict[str, Any] = {}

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
        if self.compiled_validity and not self.nothing_to_hit:
            valid = self.robot.valid_many(self.scene, self.space.lo, self.space.hi, qs)
            if valid is not None:
                self.checks += len(qs)
                return valid
        ok: NDArray[np.bool_] = np.all(np.isfinite(qs), axis=1) & self.space.contains(qs)
        if self.nothing_to_hit:
            return ok
        candidates = np.flatnonzero(ok)
        self.checks += int(candidates.size)
        # A batched numpy check costs a fixed few hundred µs in numpy calls: it pays from a few dozen
        # configurations (a grid, a long motion), not for the handful along one planner step.
        if candidates.size >= self.robot.batch_from:
            began = time.perf_counter()
            hits = self.robot.collides_many(self.scene, qs[candidates])
            if hits is not None:
                ok[candidates] = ~hits
                cost = (time.perf_counter() - began) / candidates.size
                self.config_cost_s = cost if not self.config_cost_s else 0.9 * self.config_cost_s + 0.1 * cost
                return ok
        for i in candidates:
            ok[i] = not self.robot.collides(self.scene, qs[i])
        return ok

    def motion_cost_s(self, a: ArrayLike, b: ArrayLike) -> float:
        """About what checking the free motion a → b costs, from the running cost of a configuration
        (0 until a batch has been timed, and for robots that sweep exactly): what a deadline needs to
        know before it starts a long check it cannot interrupt."""
        if self.sweeps or self.nothing_to_hit or not self.config_cost_s:
            return 0.0
        steps = float(np.linalg.norm(self.space.difference(np.asarray(a, dtype=np.float64), b))) / self.resolution
        return steps * self.config_cost_s

    def segment_is_free(self, a: ArrayLike, b: ArrayLike) -> bool:
        """Whether the straight motion a → b is valid throughout (exactly where the robot can sweep,
        else at every `resolution` step, both ends included)."""
        a = np.asarray(a, dtype=np.float64)
        b = np.asarray(b, dtype=np.float64)
        if self.compiled_segments and a.shape == b.shape == (self.space.dof,) and not self.nothing_to_hit:
            return bool(self.segments_are_free(a, b)[0])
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
        if self.compiled_motions:
            hits = self.robot.motions_collide(self.scene, self.space, self.resolution, a[None, :], b[None, :])
            if hits is not None:
                return not bool(hits[0])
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

    def motions_are_free(self, a: ArrayLike, b: ArrayLike) -> NDArray[np.bool_]:
        """`motion_is_free` of every pair of rows a[i] → b[i] (ends already known valid), at once: exactly
        where the robot sweeps batches, else all interpolated configurations of all motions in one
        validity batch."""
        a = np.asarray(a, dtype=np.float64).reshape(-1, self.space.dof)
        b = np.asarray(b, dtype=np.float64).reshape(-1, self.space.dof)
        n = len(a)
        if self.nothing_to_hit or n == 0:
            return np.ones(n, dtype=bool)
        if self.compiled_motions:
            hits = self.robot.motions_collide(self.scene, self.space, self.resolution, a, b)
            if hits is not None:
                self.checks += n
                compiled: NDArray[np.bool_] = ~hits
                return compiled
        if n >= min(SWEEP_BATCH_FROM, self.robot.batch_from):
            swept = self.robot.sweeps_collide_many(self.scene, a, b)
            if swept is not None:
                self.checks += n
                free: NDArray[np.bool_] = ~swept
                return free
        if n > 1 and self.batched and self.robot.numpy_batches and not self.sweeps:
            # No exact sweep, but cheap batches: a motion is its configurations at the resolution, and
            # all of them, of every motion, go through one numpy check. (One motion, or FCL checks,
            # do better one motion at a time: a few spread points usually find a blocked motion's
            # obstacle first.)
            inner = [self.space.interpolate(x, y, self.resolution)[1:-1] for x, y in zip(a, b)]
            sizes = [len(p) for p in inner]
            if sum(sizes) >= self.robot.batch_from:
                self.checks += n
                owner = np.repeat(np.arange(n), sizes)
                ok = self.are_valid(np.concatenate(inner))
                blocked = np.zeros(n, dtype=bool)
                blocked[owner[~ok]] = True
                result: NDArray[np.bool_] = ~blocked
                return result
        return np.array([self.motion_is_free(x, y) for x, y in zip(a, b)], dtype=bool)

    def steps_are_free(self, a: ArrayLike, b: ArrayLike) -> NDArray[np.bool_]:
        """Whether each b[i] is valid and the motion to it from a[i] (already known valid) free: a
        planner's steps, in one compiled call where the robot has one, else `are_valid` of the b[i]
        and `motions_are_free` of the motions to the valid ones."""
        a = np.asarray(a, dtype=np.float64).reshape(-1, self.space.dof)
        b = np.asarray(b, dtype=np.float64).reshape(-1, self.space.dof)
        if self.compiled_steps and not self.nothing_to_hit:
            blocked = self.robot.steps_collide(self.scene, self.space, self.resolution, a, b)
            if blocked is not None:
                self.checks += 2 * len(a)
                free: NDArray[np.bool_] = ~blocked
                return free
        ok = self.are_valid(b)
        if ok.any():
            ok[ok] = self.motions_are_free(a[ok], b[ok])
        return ok

    def segments_are_free(self, a: ArrayLike, b: ArrayLike) -> NDArray[np.bool_]:
        """`segment_is_free` of every pair of rows a[i] → b[i], ends included, at once."""
        a = np.asarray(a, dtype=np.float64).reshape(-1, self.space.dof)
        b = np.asarray(b, dtype=np.float64).reshape(-1, self.space.dof)
        if self.compiled_steps and self.sweeps and not self.nothing_to_hit:
            # An exact sweep touches whatever either end touches: a step check decides all but a's
            # bounds (NaN fails them too).
            blocked = self.robot.steps_collide(self.scene, self.space, self.resolution, a, b)
            if blocked is not None:
                self.checks += 3 * len(a)
                swept: NDArray[np.bool_] = self.space.contains(a) & ~blocked
                return swept
        if self.compiled_segments and not self.nothing_to_hit:
            blocked = self.robot.segments_collide(self.scene, self.space, self.resolution, a, b)
            if blocked is not None:
                self.checks += 3 * len(a)
                segments: NDArray[np.bool_] = ~blocked
                return segments
        ok = self.are_valid(np.concatenate([a, b]))
        free = ok[: len(a)] & ok[len(a) :]
        if free.any():
            free[free] = self.motions_are_free(a[free], b[free])
        return free

    def path_is_free(self, path: ArrayLike) -> bool:
        p = np.asarray(path, dtype=np.float64)
        if len(p) == 1:
            return self.is_valid(p[0])
        return all(self.segment_is_free(x, y) for x, y in zip(p[:-1], p[1:]))
