"""Occupancy maps as 2D users already have them: ROS `map_server` maps (a PGM or PNG image with its
YAML) and MovingAI `.map` grids. Either becomes an `OccupancyMap`: a boolean grid, row 0 at the top as
in the files, with the size of a cell and the world position of the map's lower-left corner."""

from __future__ import annotations

import io
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import yaml
from numpy.typing import NDArray

from oraclenet.errors import SpecError

__all__ = ["MAX_CELLS", "MOVINGAI_BLOCKED", "OccupancyMap", "load_map", "read_map", "read_movingai", "read_ros"]

MAX_CELLS = 4096 * 4096  # a map larger than this is refused before it is decoded
MOVINGAI_BLOCKED = frozenset("@OTW")  # out of bounds, trees and water block; '.', 'G', 'S' are passable


@dataclass(frozen=True)
class OccupancyMap:
    """`occupied[r, c]`: the cell in row r from the top and column c from the left is blocked."""

    occupied: NDArray[np.bool_]
    resolution: float = 1.0  # metres (or map units) per cell
    origin: tuple[float, float] = (0.0, 0.0)  # the world position of the lower-left corner

    @property
    def shape(self) -> tuple[int, int]:
        rows, cols = self.occupied.shape
        return int(rows), int(cols)

    def world(self, col: float, row: float) -> tuple[float, float]:
        """The world point at (fractional) cell coordinates: column from the left, row from the top
        (y grows upwards in the world). A cell's centre is `world(c + 0.5, r + 0.5)`."""
        x0, y0 = self.origin
        return x0 + col * self.resolution, y0 + (self.shape[0] - row) * self.resolution

    @property
    def bounds(self) -> list[tuple[float, float]]:
        rows, cols = self.shape
        x0, y0 = self.origin
        return [(x0, x0 + cols * self.resolution), (y0, y0 + rows * self.resolution)]


def _check_size(rows: int, cols: int) -> None:
    if rows < 1 or cols < 1:
        raise SpecError(f"the map has {rows} × {cols} cells; it needs at least one")
    if rows * cols > MAX_CELLS:
        raise SpecError(f"the map has {rows} × {cols} cells; at most {MAX_CELLS} are accepted")


def read_movingai(text: str) -> OccupancyMap:
    """A MovingAI benchmark map: `type octile`, `height H`, `width W`, `map`, then H rows of W
    characters. `@`, `O`, `T` and `W` are blocked; every other character is passable."""
    lines = text.replace("\r\n", "\n").split("\n")
    header: dict[str, str] = {}
    i = 0
    while i < len(lines) and lines[i].strip().lower() != "map":
        parts = lines[i].split()
        if len(parts) == 2:
            header[parts[0].lower()] = parts[1]
        elif parts:
            raise SpecError(f"line {i + 1} of the map header is not `key value`: {lines[i][:40]!r}")
        i += 1
    if i == len(lines):
        raise SpecError("no `map` line: this is not a MovingAI .map file")
    try:
        rows, cols = int(header["height"]), int(header["width"])
    except (KeyError, ValueError):
        raise SpecError("the header needs integer `height` and `width`") from None
    _check_size(rows, cols)
    body = [line.rstrip("\n") for line in lines[i + 1 : i + 1 + rows]]
    if len(body) < rows or any(len(line) < cols for line in body):
        raise SpecError(f"the map has fewer than {rows} rows of {cols} characters")
    chars = np.frombuffer("".join(line[:cols] for line in body).encode("latin-1", "replace"), dtype=np.uint8)
    blocked = np.isin(chars, np.frombuffer("".join(sorted(MOVINGAI_BLOCKED)).encode(), dtype=np.uint8))
    return OccupancyMap(blocked.reshape(rows, cols))


def read_ros(image: bytes, meta: str | dict[str, Any]) -> OccupancyMap:
    """A ROS `map_server` map: the image (PGM or PNG) and its YAML (`resolution`, `origin`,
    `occupied_thresh`, `free_thresh`, `negate`). As map_server reads it: p = (255 - v) / 255 (or v / 255
    with `negate`); occupied where p > occupied_thresh, free where p < free_thresh, and the cells in
    between, unknown, count as occupied (a planner must not cross what nobody has seen)."""
    from PIL import Image, UnidentifiedImageError

    info = yaml.safe_load(meta) if isinstance(meta, str) else dict(meta)
    if not isinstance(info, dict):
        raise SpecError("the map YAML must be a mapping")
    try:
        resolution = float(info["resolution"])
        origin = [float(v) for v in info.get("origin", [0.0, 0.0, 0.0])]
        occupied_thresh = float(info.get("occupied_thresh", 0.65))
        free_thresh = float(info.get("free_thresh", 0.196))
        negate = bool(int(info.get("negate", 0)))
    except (KeyError, TypeError, ValueError) as e:
        raise SpecError(f"the map YAML needs a numeric `resolution` and valid thresholds ({e})") from None
    if not (math.isfinite(resolution) and 1e-4 <= resolution <= 1e3):
        raise SpecError(f"resolution {resolution} is outside [0.0001, 1000]")
    if len(origin) < 2 or not all(math.isfinite(v) and abs(v) <= 1e5 for v in origin):
        raise SpecError("origin must be [x, y, yaw] with finite values within ±100000")
    if len(origin) > 2 and origin[2] != 0.0:
        raise SpecError("a rotated map origin (yaw ≠ 0) is not supported")
    if not 0.0 <= free_thresh < occupied_thresh <= 1.0:
        raise SpecError("thresholds must satisfy 0 <= free_thresh < occupied_thresh <= 1")
    try:
        picture = Image.open(io.BytesIO(image))
        cols, rows = picture.size
        _check_size(rows, cols)
        values = np.asarray(picture.convert("L"), dtype=np.float64)
    except (UnidentifiedImageError, OSError, ValueError) as e:
        raise SpecError(f"the map image cannot be read as PGM or PNG ({type(e).__name__})") from None
    p = values / 255.0 if negate else (255.0 - values) / 255.0
    occupied = ~(p < free_thresh)  # occupied and unknown alike
    return OccupancyMap(occupied, resolution, (origin[0], origin[1]))


def read_map(data: bytes, format: str, meta: str | dict[str, Any] | None = None) -> OccupancyMap:
    """A map from its file's bytes: `movingai` (the `.map` text), or `ros` (the image, with `meta`, its
    YAML's text or values). The one place a format's name picks its reader (files, the API)."""
    if format == "movingai":
        return read_movingai(data.decode("latin-1"))
    if format == "ros":
        if meta is None:
            raise SpecError("a ROS map image needs its YAML (resolution, origin, thresholds)")
        return read_ros(data, meta)
    raise SpecError(f"unknown map format {format!r}: movingai or ros")


def load_map(path: str, meta_path: str | None = None) -> OccupancyMap:
    """A map file: MovingAI where it ends in `.map`, else a ROS image with its YAML (`meta_path`, or the
    YAML itself given as `path`, whose `image` is read beside it)."""
    from pathlib import Path

    file = Path(path)
    try:
        if file.suffix.lower() == ".map":
            return read_map(file.read_bytes(), "movingai")
        if file.suffix.lower() in (".yaml", ".yml"):
            info = yaml.safe_load(file.read_text())
            if not isinstance(info, dict) or "image" not in info:
                raise SpecError(f"{file.name} names no `image`")
            return read_map((file.parent / str(info["image"])).read_bytes(), "ros", info)
        if meta_path is None:
            raise SpecError("a ROS map image needs its YAML (--yaml)")
        return read_map(file.read_bytes(), "ros", Path(meta_path).read_text())
    except OSError as e:
        raise SpecError(f"cannot read {e.filename}: {e.strerror}") from None
