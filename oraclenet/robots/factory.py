"""A robot model for a spec's robot, and the collision checker of a spec's whole world."""

from __future__ import annotations

from oraclenet.collision.checker import CollisionChecker, RobotModel
from oraclenet.collision.scene import Scene
from oraclenet.geometry.space import ConfigurationSpace
from oraclenet.robots.planar_arm import PlanarArmModel
from oraclenet.robots.point import PointRobotModel
from oraclenet.robots.serial_arm import SerialArmModel
from oraclenet.spec import EnvironmentSpec, PlanarArmRobot, PointRobot, SerialArmRobot

__all__ = ["collision_checker", "robot_model"]

def robot_model(spec: EnvironmentSpec) -> RobotModel:
    if isinstance(spec.robot, PointRobot):
        return PointRobotModel(spec.robot)
    if isinstance(spec.robot, PlanarArmRobot):
        return PlanarArmModel(spec.robot)
    if isinstance(spec.robot, SerialArmRobot):
        return SerialArmModel(spec.robot)
    raise NotImplementedError(f"robot kind {spec.robot.kind!r}")


def collision_checker(spec: EnvironmentSpec) -> CollisionChecker:
    """The checker of `spec`'s world: its c-space, scene, robot and resolution, FCL objects built once."""
    space = ConfigurationSpace(spec.bounds, spec.continuous)
    return CollisionChecker(space, Scene(spec), robot_model(spec), spec.collision.resolution)
