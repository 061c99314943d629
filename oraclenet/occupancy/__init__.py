"""Occupancy maps (ROS map_server, MovingAI) turned into environments: read, cover with rectangles,
write a spec; and MovingAI scenarios as a benchmark."""

from oraclenet.occupancy.cover import MAX_RECTANGLES, import_map, rectangles, spec_from_map
from oraclenet.occupancy.formats import OccupancyMap, load_map, read_map, read_movingai, read_ros

__all__ = [
    "MAX_RECTANGLES", "OccupancyMap", "import_map", "load_map", "read_map", "read_movingai", "read_ros", "rectangles",
    "spec_from_map",
]
