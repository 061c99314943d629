"""The robot of a spec: a point (disc) in the plane, a planar arm, or a serial arm described by a URDF."""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field, field_validator

from oraclenet.spec.base import MAX_COORDINATE, Positive, Strict
from oraclenet.spec.obstacles import Pose
from oraclenet.spec.urdf import Chain, parse_chain

__all__ = ["PlanarArmRobot", "PlanarLink", "PointRobot", "Robot", "SerialArmRobot"]


class PointRobot(Strict):
    """A disc (radius 0: a point) translating in the plane; its c-space is (x, y)."""

    kind: Literal["point"] = "point"
    radius: float = Field(default=0.0, ge=0, le=MAX_COORDINATE, allow_inf_nan=False)


class PlanarLink(Strict):
    """One rigid link of a planar arm: it spans `length` from its joint to the next, `width` across."""

    length: Positive
    width: Positive


class PlanarArmRobot(Strict):
    """A serial chain of revolute joints in the plane z = 0, the first at `base`; its c-space is the
    joint angles (radians), one per link. Joint angles accumulate: link i's absolute angle is the sum
    of joints 0..i."""

    kind: Literal["planar_arm"] = "planar_arm"
    base: tuple[float, float] = (0.0, 0.0)
    links: list[PlanarLink] = Field(min_length=1, max_length=12)
    link_shape: Literal["box", "capsule"] = "box"

    @field_validator("base")
    @classmethod
    def _finite_base(cls, v: tuple[float, float]) -> tuple[float, float]:
        if not all(math.isfinite(x) for x in v):
            raise ValueError("must be finite numbers")
        return v

    @property
    def dof(self) -> int:
        return len(self.links)


class SerialArmRobot(Strict):
    """A serial arm described by a URDF: its c-space is the URDF's actuated joints, in order along the
    chain from `base_link` to `tip_link`. Collision geometry comes from the URDF's `<collision>`
    elements: boxes, cylinders, spheres, or meshes.

    `urdf` holds the XML itself and `meshes` the bytes (base64) of every mesh file it names, keyed by
    the filename as written in the URDF. A spec file may give `file` instead: the URDF and the meshes
    it names (relative to it) are then read and inlined when the spec is loaded from disk, so a stored
    spec never points at the filesystem.
    """

    kind: Literal["urdf"] = "urdf"
    urdf: str = Field(min_length=1, max_length=1_000_000)
    meshes: dict[str, str] = Field(default_factory=dict, max_length=64)
    base: Pose = Pose()
    base_link: str | None = None  # None: the URDF's root link
    tip_link: str | None = None  # None: the chain's only leaf
    self_collision: bool = True
    # Link pairs never checked against each other, beyond the adjacent ones (an SRDF's disabled pairs).
    allowed_contacts: list[tuple[str, str]] = Field(default_factory=list, max_length=1000)
    tool_point: tuple[float, float, float] = (0.0, 0.0, 0.0)  # in the tip link's frame: the traced point

    @field_validator("tool_point")
    @classmethod
    def _finite_tool(cls, v: tuple[float, float, float]) -> tuple[float, float, float]:
        if not all(math.isfinite(x) for x in v):
            raise ValueError("must be finite numbers")
        return v

    def chain(self) -> Chain:
        """The URDF parsed into the chain from `base_link` to `tip_link` (cached), or ValueError."""
        return parse_chain(self.urdf, self.meshes, self.base_link, self.tip_link, self.allowed_contacts)

    @property
    def dof(self) -> int:
        return len(self.chain().joints)


Robot = Annotated[PointRobot | PlanarArmRobot | SerialArmRobot, Field(discriminator="kind")]
