"""Collision: a spec's obstacles as FCL geometry (`Scene`), and the checker of configurations and
straight motions for one robot in one scene (`CollisionChecker`)."""

from oraclenet.collision.checker import CollisionChecker, RobotModel
from oraclenet.collision.footprint import footprint
from oraclenet.collision.scene import ObstacleGeometry, Scene, build_obstacle

__all__ = ["CollisionChecker", "ObstacleGeometry", "RobotModel", "Scene", "build_obstacle", "footprint"]
