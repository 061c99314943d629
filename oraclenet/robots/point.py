"""The point robot: a disc in the plane z = 0, whose straight motions sweep capsules.

One configuration or one motion is checked by FCL (a single FCL call beats numpy's per-call overhead);
batches of them are checked at once in numpy against the obstacles' cross-section with the plane,
conservative by at most the radius at a corner (`oraclenet.geometry.planar.segments_hit`), wherever
the scene has an exact cross-section."""

from __future__ import annotations

import math

import fcl
import numpy as np
from numpy.typing import NDArray

from oraclenet.collision.scene import Scene
from oraclenet.geometry.planar import segments_hit
from oraclenet.spec import PointRobot

__all__ = ["PointRobotModel"]

_SIN45 = math.sqrt(0.5)
# FCL needs a positive radius; this is far below any resolution a spec may set.
_POINT_RADIUS = 1e-6
# The numpy check's disc is this much larger than FCL's: where the two round differently at a touch,
# numpy errs on the side of a collision.
_PAD = 1e-9
_CHUNK = 4096  # motions per numpy call: temporaries of a few MB for a map of a hundred pieces


class PointRobotModel:
    """A disc in the plane z = 0. Its straight motions sweep capsules, which FCL checks exactly."""

    dof = 2
    self_collides_possible = False
    numpy_batches = True

    def __init__(self, robot: PointRobot) -> None:
        self.radius = max(robot.radius, _POINT_RADIUS)
        self._disc = fcl.CollisionObject(fcl.Sphere(self.radius), fcl.Transform())

    def collides(self, scene: Scene, q: NDArray[np.float64]) -> bool:
        x, y, r = float(q[0]), float(q[1]), self.radius
        self._disc.setTranslation(np.array([x, y, 0.0]))
        return scene.collides(self._disc, (x - r, y - r, -r), (x + r, y + r, r))

    def sweep_collides(self, scene: Scene, a: NDArray[np.float64], b: NDArray[np.float64]) -> bool | None:
        ax, ay, bx, by = float(a[0]), float(a[1]), float(b[0]), float(b[1])
        dx, dy = bx - ax, by - ay
        length = math.hypot(dx, dy)
        if length < 1e-12:
            return self.collides(scene, a)
        r = self.radius
        lo = (min(ax, bx) - r, min(ay, by) - r, -r)
        hi = (max(ax, bx) + r, max(ay, by) + r, r)
        # FCL capsules lie along local z: turn z onto the motion direction by 90° about (−dy, dx, 0).
        s = _SIN45 / length
        quat = np.array([_SIN45, -dy * s, dx * s, 0.0])
        centre = np.array([(ax + bx) / 2, (ay + by) / 2, 0.0])
        capsule = fcl.CollisionObject(fcl.Capsule(r, length), fcl.Transform(quat, centre))
        return scene.collides(capsule, lo, hi)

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
        fp = scene.planar_footprint(self.radius, capsules=True)
        if fp is None:
            return None
        out = np.zeros(len(a), dtype=bool)
        if fp.is_empty or not len(a):
            return out
        for i in range(0, len(a), _CHUNK):
            out[i : i + _CHUNK] = segments_hit(fp, a[i : i + _CHUNK], b[i : i + _CHUNK], self.radius + _PAD)
        return out
