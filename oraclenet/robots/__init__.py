"""Robot models: how a configuration becomes geometry in the scene, for the point robot, the planar arm
and the URDF serial arm; and `collision_checker`, the checker of a spec's whole world."""

from oraclenet.robots.factory import collision_checker, robot_model
from oraclenet.robots.planar_arm import PlanarArmModel
from oraclenet.robots.point import PointRobotModel
from oraclenet.robots.serial_arm import SerialArmModel

__all__ = [
    "PlanarArmModel", "PointRobotModel", "SerialArmModel", "collision_checker", "robot_model",
]
