"""The point robot: a disc in the plane z = 0, whose straight motions sweep capsules.

Wherever the scene has an exact cross-section with the plane (every obstacle a prism or cylinder
through it), every check, one configuration, one motion or a batch, is the same compiled capsule test
(`oraclenet.geometry.capsules`), exact to a hair of padding. Elsewhere (a tilted box, a mesh) FCL
checks them one at a time."""

from __future__ import annotations

import math

import fcl
import numpy as np
from numpy.typing import NDArray

from oraclenet.collision.scene import Scene
from oraclenet.geometry.capsules import capsule_hits, capsules_hit, discs_valid, steps_blocked
from oraclenet.geometry.planar import Footprint, StepKernel
from oraclenet.geometry.space import ConfigurationSpace
from oraclenet.spec import PointRobot

__all__ = ["PointRobotModel"]

_SIN45 = math.sqrt(0.5)
# FCL needs a positive radius; this is far below any resolution a spec may set.
_POINT_RADIUS = 1e-6
# The compiled check's disc is this much larger than FCL's: where the two round differently at a
# touch, it errs on the side of a collision.
_PAD = 1e-9


class PointRobotModel:
    """A disc in the plane z = 0. Its straight motions sweep capsules."""

    dof = 2
    self_collides_possible = False
    numpy_batches = True
    batch_from = 1  # one compiled loop checks one capsule or many

    def __init__(self, robot: PointRobot) -> None:
        self.radius = max(robot.radius, _POINT_RADIUS)
        self._disc = fcl.CollisionObject(fcl.Sphere(self.radius), fcl.Transform())

    def _footprint(self, scene: Scene) -> Footprint | None:
        """The scene's cross-section the disc is checked against, or None where FCL must check it."""
        return scene.planar_footprint(self.radius, capsules=True)

    def collides(self, scene: Scene, q: NDArray[np.float64]) -> bool:
        fp = self._footprint(scene)
        if fp is not None:
            x, y = float(q[0]), float(q[1])
            return capsule_hits(fp, x, y, x, y, self.radius + _PAD)
        return self.collides_fcl(scene, q)

    def collides_fcl(self, scene: Scene, q: NDArray[np.float64]) -> bool:
        """`collides` by FCL, in any scene: the reference the compiled check is tested against."""
        x, y, r = float(q[0]), float(q[1]), self.radius
        self._disc.setTranslation(np.array([x, y, 0.0]))
        return scene.collides(self._disc, (x - r, y - r, -r), (x + r, y + r, r))

    def sweep_collides(self, scene: Scene, a: NDArray[np.float64], b: NDArray[np.float64]) -> bool | None:
        fp = self._footprint(scene)
        if fp is not None:
            return capsule_hits(fp, float(a[0]), float(a[1]), float(b[0]), float(b[1]), self.radius + _PAD)
        return self.sweep_collides_fcl(scene, a, b)

    def sweep_collides_fcl(self, scene: Scene, a: NDArray[np.float64], b: NDArray[np.float64]) -> bool:
        """`sweep_collides` by FCL, in any scene (the reference, as `collides_fcl`)."""
        ax, ay, bx, by = float(a[0]), float(a[1]), float(b[0]), float(b[1])
        dx, dy = bx - ax, by - ay
        length = math.hypot(dx, dy)
        if length < 1e-12:
            return self.collides_fcl(scene, a)
        r = self.radius
        lo = (min(ax, bx) - r, min(ay, by) - r, -r)
        hi = (max(ax, bx) + r, max(ay, by) + r, r)
        # FCL capsules lie along local z: turn z onto the motion direction by 90° about (−dy, dx, 0).
        s = _SIN45 / length
        quat = np.array([_SIN45, -dy * s, dx * s, 0.0])
        centre = np.array([(ax + bx) / 2, (ay + by) / 2, 0.0])
        capsule = fcl.CollisionObject(fcl.Capsule(r, length), fcl.Transform(quat, centre))
        return scene.collides(capsule, lo, hi)

    def valid_many(
        self, scene: Scene, lo: NDArray[np.float64], hi: NDArray[np.float64], qs: NDArray[np.float64]
    ) -> NDArray[np.bool_] | None:
        fp = self._footprint(scene)
        return None if fp is None else discs_valid(fp, qs, lo, hi, self.radius + _PAD)

    def motions_collide(
        self, scene: Scene, space: ConfigurationSpace, resolution: float, a: NDArray[np.float64],
        b: NDArray[np.float64],
    ) -> NDArray[np.bool_] | None:
        return None  # no compiled motion check at the resolution: its motions are swept exactly

    def steps_collide(
        self, scene: Scene, space: ConfigurationSpace, resolution: float, a: NDArray[np.float64],
        b: NDArray[np.float64],
    ) -> NDArray[np.bool_] | None:
        fp = self._footprint(scene)
        return None if fp is None else steps_blocked(fp, a, b, space.lo, space.hi, self.radius + _PAD)

    def segments_collide(
        self, scene: Scene, space: ConfigurationSpace, resolution: float, a: NDArray[np.float64],
        b: NDArray[np.float64],
    ) -> NDArray[np.bool_] | None:
        return None  # a segment is its ends' validity and a step (`CollisionChecker.segments_are_free`)

    def step_kernel(self, scene: Scene) -> StepKernel | None:
        """What `steps_collide`'s compiled loop takes (None where FCL checks): for a compiled rollout."""
        fp = self._footprint(scene)
        return None if fp is None else StepKernel(fp, self.radius + _PAD)

    def collides_many(self, scene: Scene, qs: NDArray[np.float64]) -> NDArray[np.bool_] | None:
        """Every row of `qs` at once: a disc is a capsule of no length. None where the scene has no
        exact cross-section (a tilted box, a mesh): the caller then checks one by one with FCL."""
        qs = np.asarray(qs, dtype=np.float64).reshape(-1, 2)
        return self._capsules_hit(scene, qs, qs)

    def sweeps_collide_many(
        self, scene: Scene, a: NDArray[np.float64], b: NDArray[np.float64]
    ) -> NDArray[np.bool_] | None:
        """Exact checks of the motions a[i] → b[i] at once (each sweeps a capsule), or None as above."""
        a = np.asarray(a, dtype=np.float64).reshape(-1, 2)
        return self._capsules_hit(scene, a, np.asarray(b, dtype=np.float64).reshape(-1, 2))

    def _capsules_hit(self, scene: Scene, a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.bool_] | None:
        fp = self._footprint(scene)
        if fp is None:
            return None
        return capsules_hit(fp, a, b, self.radius + _PAD)
