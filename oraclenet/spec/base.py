"""What every part of a spec shares: frozen models that refuse unknown fields, and the name pattern."""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

__all__ = ["MAX_COORDINATE", "MIN_EXTENT", "NAME_PATTERN", "Coordinate", "Positive", "Strict"]

NAME_PATTERN = r"^[a-z0-9][a-z0-9_-]{0,62}$"


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


# Every length and coordinate of a spec lies within ±1e6 (a million of its units: ample for metres or
# radians), and an extent is at least 1e-6: beyond those, geometry libraries overflow or assert, and a
# grid or a collision resolution means nothing.
MAX_COORDINATE = 1e6
MIN_EXTENT = 1e-6

Positive = Annotated[float, Field(gt=0, le=MAX_COORDINATE, allow_inf_nan=False)]
Coordinate = Annotated[float, Field(ge=-MAX_COORDINATE, le=MAX_COORDINATE, allow_inf_nan=False)]
