"""The environment spec: the one document that defines a static planning problem and how it is learned.

`EnvironmentSpec` is the whole document; `parse_spec` and `load_spec` read one, from data or a file.
The URDF a serial arm carries is parsed by `oraclenet.spec.urdf`.
"""

from oraclenet.spec.base import NAME_PATTERN
from oraclenet.spec.environment import EnvironmentSpec
from oraclenet.spec.loading import format_validation_error, load_spec, parse_spec
from oraclenet.spec.obstacles import (
    BoxObstacle,
    CylinderObstacle,
    MeshObstacle,
    Obstacle,
    PolygonObstacle,
    Pose,
    SphereObstacle,
)
from oraclenet.spec.robots import PlanarArmRobot, PlanarLink, PointRobot, Robot, SerialArmRobot
from oraclenet.spec.settings import (
    AggregationSettings,
    CollisionSettings,
    NetworkSettings,
    OracleSettings,
    PlannerSettings,
    TrainingSettings,
)

__all__ = [
    "NAME_PATTERN",
    "AggregationSettings",
    "BoxObstacle",
    "CollisionSettings",
    "CylinderObstacle",
    "EnvironmentSpec",
    "MeshObstacle",
    "NetworkSettings",
    "Obstacle",
    "OracleSettings",
    "PlanarArmRobot",
    "PlanarLink",
    "PlannerSettings",
    "PointRobot",
    "PolygonObstacle",
    "Pose",
    "Robot",
    "SerialArmRobot",
    "SphereObstacle",
    "TrainingSettings",
    "format_validation_error",
    "load_spec",
    "parse_spec",
]
