"""Oracle paths of a URDF arm that keep their distance from the scene (`OracleSettings.sphere_clearance`:
the OMPL oracle's counterpart of the grid's `clearance`, `oraclenet.oracle.clearance`).

Simplified RRT-Connect paths graze the shelf's boards, and a network that imitates them lands a small
error inside a board as often as not. Here the arm's covering spheres (`oraclenet.robots.spheres`),
each grown by the distance, must touch no scene box: a configuration they clear keeps at least that
far from the scene, but for what the arm stands on (the boxes within that distance of its base body,
which no configuration moves) and for the arm itself (the exact check still refuses every contact of
either). The oracle plans a query with these checks where both its ends are that clear, and with the
plain checks elsewhere or where those find nothing; shortening keeps a shortcut between two clear
points only where the motion stays clear. So paths keep their distance where there is room, and the
planners keep the true checks: only the oracle's choice among paths changes.

With a floor (`OracleSettings.sphere_clearance_floor`), the distance halves down to it where a query's
ends are not that clear (`ClearanceLevels`): on the shelf 43% of queries have an end within 8 cm of it,
and 12.5% one within 1 cm (`benchmarks/repair_sites.md` finds 90% of the shipped network's repairs at
heads under 2 cm clear). Without one, all of those are planned with the plain checks and graze.

From scratch at the spec's training, on the shelf, a clearance of 4 cm took no-repair success on the
held-apart queries from 15.0% to 26.0% and the repaired share from 52.7% to 44.5%
(`benchmarks/aggregation/2026-12-24/README.md`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from oraclenet.collision.checker import CollisionChecker
from oraclenet.oracle.ompl import OmplResult, best_ompl_plan
from oraclenet.robots.serial_arm import SerialArmModel
from oraclenet.robots.sphere_motion import motion_stage
from oraclenet.robots.sphere_stage import ARM_FIELDS, CLEAR, sphere_stage
from oraclenet.spec import EnvironmentSpec, OracleSettings

__all__ = ["ClearanceLevels", "SphereClearance", "oracle_path", "sphere_clearance"]

Array = NDArray[np.float64]
_FIELD = {name: i for i, name in enumerate(ARM_FIELDS)}


class SphereClearance:
    """The checks that keep a URDF arm's covering spheres `distance` metres from the scene."""

    def __init__(self, checker: CollisionChecker, distance: float) -> None:
        robot = checker.robot
        if not isinstance(robot, SerialArmModel):
            raise ValueError("sphere_clearance needs a URDF arm")
        self.checker, self.distance = checker, distance
        arm = list(robot.stage_arrays(checker.scene))
        # the base body's spheres, placed once: the boxes they come within `distance` of are what it stands on
        shape = arm[_FIELD["sphere_shape"]]
        fixed = arm[_FIELD["shape_body"]][shape] == 0
        centres = (arm[_FIELD["sphere_local"]][fixed] @ arm[_FIELD["base"]].T)[:, :3]
        reach = arm[_FIELD["sphere_radius"]][fixed] + distance
        lo, hi = arm[_FIELD["box_lo"]], arm[_FIELD["box_hi"]]
        gap = np.maximum(0.0, np.maximum(lo[None] - centres[:, None], centres[:, None] - hi[None]))
        keep = ~((gap**2).sum(axis=2) <= reach[:, None] ** 2).any(axis=0)
        for name in ("box_lo", "box_hi", "solid"):
            arm[_FIELD[name]] = np.ascontiguousarray(arm[_FIELD[name]][keep])
        for name in ("sphere_radius", "bound_radius"):
            arm[_FIELD[name]] = arm[_FIELD[name]] + distance
        for name in ("pair_sa", "pair_sb"):  # the arm against itself: the exact check's alone
            arm[_FIELD[name]] = arm[_FIELD[name]][:0].copy()
        self._arm = tuple(arm)

    def clear(self, q: Array) -> bool:
        """Whether the grown spheres at `q` touch nothing they are held from (not whether `q` is valid)."""
        q = np.ascontiguousarray(q, dtype=np.float64).reshape(1, -1)
        return bool(sphere_stage(q, self._arm)[0] == CLEAR)

    def valid(self, q: Array) -> bool:
        return self.checker.is_valid(q) and self.clear(q)

    def motion_is_clear(self, a: Array, b: Array) -> bool:
        """Whether the grown spheres clear every configuration of a -> b at the resolution, ends included."""
        space = self.checker.space
        starts = np.ascontiguousarray(a, dtype=np.float64).reshape(1, -1)
        ends = np.ascontiguousarray(b, dtype=np.float64).reshape(1, -1)
        verdict, *_ = motion_stage(starts, ends, self.checker.resolution, space.lo, space.hi, space.continuous,
                                     self._arm, 2)
        return bool(verdict[0] == CLEAR)

    def segment_is_free(self, a: Array, b: Array) -> bool:
        return self.motion_is_clear(a, b) and self.checker.segment_is_free(a, b)

    def shortcut_keeps(self, a: Array, b: Array) -> bool:
        """A shortcut between two clear points must stay clear; any other may graze (the plain check)."""
        return not (self.clear(a) and self.clear(b)) or self.motion_is_clear(a, b)


class ClearanceLevels:
    """Sphere clearances from `widest` down to `floor`, halving (only `widest` without a floor)."""

    def __init__(self, checker: CollisionChecker, widest: float, floor: float | None = None) -> None:
        distances = [widest]
        while floor is not None and distances[-1] / 2 >= floor * (1 - 1e-9):
            distances.append(distances[-1] / 2)
        self.levels = [SphereClearance(checker, d) for d in distances]

    def widest_clearing(self, *qs: Array) -> SphereClearance | None:
        """The widest level whose grown spheres clear every one of `qs`, None where none does."""
        return next((keep for keep in self.levels if all(keep.clear(q) for q in qs)), None)

    def shortcut_keeps(self, a: Array, b: Array) -> bool:
        """A shortcut must stay as clear as the widest level its two ends are (any, where neither is)."""
        keep = self.widest_clearing(a, b)
        return keep is None or keep.motion_is_clear(a, b)


def sphere_clearance(checker: CollisionChecker, settings: OracleSettings) -> ClearanceLevels | None:
    """The oracle's clearance levels as `settings` asks, None for plain paths."""
    distance = settings.sphere_clearance
    return None if distance is None else ClearanceLevels(checker, distance, settings.sphere_clearance_floor)


def oracle_path(
    spec: EnvironmentSpec, checker: CollisionChecker, keep: ClearanceLevels | SphereClearance | None,
    rng: np.random.Generator, start: Array, goal: Array,
) -> OmplResult:
    """The OMPL oracle's path of one query (`best_ompl_plan`, as `spec.oracle` asks): with the checks of the
    widest of `keep`'s levels that clears both ends, else (or where those find none) the plain ones."""
    settings, space = spec.oracle, checker.space

    def plan(valid: Callable[[Array], bool], segment: Callable[[Array, Array], bool]) -> OmplResult:
        return best_ompl_plan(settings.ompl_tries, rng, space.lo, space.hi, start, goal, is_valid=valid,
                              segment_is_free=segment, algorithm=settings.ompl_planner, time_s=settings.ompl_time_s,
                              simplify=True, continuous=space.continuous)

    level = keep.widest_clearing(start, goal) if isinstance(keep, ClearanceLevels) else keep
    if level is not None and level.clear(start) and level.clear(goal):
        result = plan(level.valid, level.segment_is_free)
        if result.path is not None:
            return result
    return plan(checker.is_valid, checker.segment_is_free)
