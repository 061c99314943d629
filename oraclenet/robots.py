"""Robot models: how a configuration becomes collision geometry placed in the scene."""

from __future__ import annotations

from typing import Protocol

import fcl
import numpy as np
from numpy.typing import NDArray

from oraclenet.spec import EnvironmentSpec, PointRobot

# FCL needs a positive radius; this is far below any resolution a spec may set.
_POINT_RADIUS = 1e-6


class RobotModel(Protocol):
    dof: int

    def collides(self, manager: fcl.DynamicAABBTreeCollisionManager, q: NDArray[np.float64]) -> bool:
        """Whether the robot at `q` touches anything registered in `manager`."""
        ...

    def sweep_collides(
        self, manager: fcl.DynamicAABBTreeCollisionManager, a: NDArray[np.float64], b: NDArray[np.float64]
    ) -> bool | None:
        """Exact check of the straight motion a → b, or None where the model cannot sweep exactly."""
        ...


def _collides(manager: fcl.DynamicAABBTreeCollisionManager, obj: fcl.CollisionObject) -> bool:
    data = fcl.CollisionData(request=fcl.CollisionRequest())
    manager.collide(obj, data, fcl.defaultCollisionCallback)
    return bool(data.result.is_collision)


class PointRobotModel:
    """A disc in the plane z = 0. Its straight motions sweep capsules, which FCL checks exactly."""

    dof = 2

    def __init__(self, robot: PointRobot) -> None:
        self.radius = max(robot.radius, _POINT_RADIUS)
        self._disc = fcl.CollisionObject(fcl.Sphere(self.radius), fcl.Transform())

    def collides(self, manager: fcl.DynamicAABBTreeCollisionManager, q: NDArray[np.float64]) -> bool:
        self._disc.setTranslation(np.array([q[0], q[1], 0.0]))
        return _collides(manager, self._disc)

    def sweep_collides(
        self, manager: fcl.DynamicAABBTreeCollisionManager, a: NDArray[np.float64], b: NDArray[np.float64]
    ) -> bool | None:
        dx, dy = float(b[0] - a[0]), float(b[1] - a[1])
        length = float(np.hypot(dx, dy))
        if length < 1e-12:
            return self.collides(manager, a)
        # FCL capsules lie along local z: rotate z onto the motion direction (about the axis z × d).
        ux, uy = dx / length, dy / length
        half = np.pi / 4  # 90° about an axis in the xy plane
        axis = np.array([-uy, ux, 0.0])
        quat = np.array([np.cos(half), *(np.sin(half) * axis)])
        centre = np.array([(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, 0.0])
        capsule = fcl.CollisionObject(fcl.Capsule(self.radius, length), fcl.Transform(quat, centre))
        return _collides(manager, capsule)


def robot_model(spec: EnvironmentSpec) -> RobotModel:
    if isinstance(spec.robot, PointRobot):
        return PointRobotModel(spec.robot)
    raise NotImplementedError(f"robot kind {spec.robot.kind!r}")
