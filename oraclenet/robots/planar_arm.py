"""The planar n-link arm: forward kinematics in the plane, and an exact compiled check of one configuration
or a batch (`oraclenet.geometry.chains`) wherever the scene has an exact cross-section, FCL per link elsewhere."""

from __future__ import annotations

import math

import fcl
import numpy as np
from numpy.typing import ArrayLike, NDArray

from oraclenet.collision.scene import Scene
from oraclenet.geometry.chains import chain_hits, chain_motions_hit, chain_steps_blocked, chains_hit, chains_valid
from oraclenet.geometry.planar import Footprint, StepKernel
from oraclenet.geometry.space import ConfigurationSpace
from oraclenet.spec import PlanarArmRobot

__all__ = ["PlanarArmModel"]

_SIN45 = math.sqrt(0.5)


# The arm lives in the plane z = 0: its box links are slabs this thick, centred on the plane.
_ARM_THICKNESS = 0.01


class PlanarArmModel:
    """A serial chain of revolute joints in the plane z = 0. Joint angles accumulate; link i spans from
    joint i to joint i + 1. Each link's FCL object is built once and moved for every check. Links do
    not collide with each other (only with the scene), and straight joint-space motions are not swept
    exactly: `sweep_collides` returns None, so the checker tests them at the spec's resolution."""

    self_collides_possible = False
    numpy_batches = True
    batch_from = 1  # one compiled loop checks one configuration or many

    def __init__(self, robot: PlanarArmRobot) -> None:
        self.dof = len(robot.links)
        self.base = (float(robot.base[0]), float(robot.base[1]))
        self.lengths: NDArray[np.float64] = np.array([link.length for link in robot.links], dtype=np.float64)
        self.widths: NDArray[np.float64] = np.array([link.width for link in robot.links], dtype=np.float64)
        self.capsule = robot.link_shape == "capsule"
        self._links = [float(v) for v in self.lengths]
        self._half_widths = [float(v) / 2 for v in self.widths]
        self._half_widths_array = self.widths / 2
        self._objects: list[fcl.CollisionObject] = []
        for length, width in zip(self._links, self.widths.tolist()):
            shape = fcl.Capsule(width / 2, length) if self.capsule else fcl.Box(length, width, _ARM_THICKNESS)
            self._objects.append(fcl.CollisionObject(shape, fcl.Transform()))

    def joint_positions(self, qs: ArrayLike) -> NDArray[np.float64]:
        """(n, links + 1, 2): the base, every joint after it, and the end effector last."""
        qs = np.asarray(qs, dtype=np.float64).reshape(-1, self.dof)
        theta = np.cumsum(qs, axis=1)
        steps = np.stack([np.cos(theta), np.sin(theta)], axis=-1) * self.lengths[None, :, None]
        out = np.zeros((len(qs), self.dof + 1, 2))
        out[:, 0] = self.base
        out[:, 1:] = np.asarray(self.base) + np.cumsum(steps, axis=1)
        return out

    def end_effector(self, qs: ArrayLike) -> NDArray[np.float64]:
        """(n, 2): where the last link ends."""
        ee: NDArray[np.float64] = self.joint_positions(qs)[:, -1]
        return ee

    def link_frames(self, qs: ArrayLike) -> NDArray[np.float64]:
        """(n, links, 3): each link's centre x, y and absolute angle."""
        qs = np.asarray(qs, dtype=np.float64).reshape(-1, self.dof)
        joints = self.joint_positions(qs)
        out = np.empty((len(qs), self.dof, 3))
        out[..., :2] = (joints[:, :-1] + joints[:, 1:]) / 2
        out[..., 2] = np.cumsum(qs, axis=1)
        return out

    def _footprint(self, scene: Scene) -> Footprint | None:
        band = float(self.widths.max()) / 2 if self.capsule else _ARM_THICKNESS / 2
        return scene.planar_footprint(band, self.capsule)

    def collides(self, scene: Scene, q: NDArray[np.float64]) -> bool:
        fp = self._footprint(scene)
        if fp is None:
            return self.collides_fcl(scene, q)
        return chain_hits(fp, self.base, self.lengths, self._half_widths_array, self.capsule, q)

    def collides_fcl(self, scene: Scene, q: NDArray[np.float64]) -> bool:
        """`collides` by FCL, link by link: the reference the 2D tests are compared with, and the
        check wherever the scene has no exact cross-section with the plane."""
        # Plain floats: for one configuration this beats numpy's per-call overhead several times over.
        x, y = self.base
        theta = 0.0
        capsule = self.capsule
        for obj, length, half_width, angle in zip(self._objects, self._links, self._half_widths, q.tolist()):
            theta += angle
            c, s = math.cos(theta), math.sin(theta)
            hx, hy = length * c / 2, length * s / 2
            cx, cy = x + hx, y + hy
            if capsule:
                ex, ey, ez = abs(hx) + half_width, abs(hy) + half_width, half_width
                # Turn the capsule's local z onto the link: Rz(theta) after a quarter turn about y.
                ch, sh = math.cos(theta / 2) * _SIN45, math.sin(theta / 2) * _SIN45
                quat = np.array([ch, -sh, ch, sh])
            else:
                ex = abs(hx) + half_width * abs(s)
                ey = abs(hy) + half_width * abs(c)
                ez = _ARM_THICKNESS / 2
                quat = np.array([math.cos(theta / 2), 0.0, 0.0, math.sin(theta / 2)])
            obj.setTransform(fcl.Transform(quat, np.array([cx, cy, 0.0])))
            if scene.collides(obj, (cx - ex, cy - ey, -ez), (cx + ex, cy + ey, ez)):
                return True
            x, y = cx + hx, cy + hy
        return False

    def sweep_collides(self, scene: Scene, a: NDArray[np.float64], b: NDArray[np.float64]) -> bool | None:
        return None

    def sweeps_collide_many(
        self, scene: Scene, a: NDArray[np.float64], b: NDArray[np.float64]
    ) -> NDArray[np.bool_] | None:
        return None  # no exact sweep: the checker tests motions at the spec's resolution

    def valid_many(
        self, scene: Scene, lo: NDArray[np.float64], hi: NDArray[np.float64], qs: NDArray[np.float64]
    ) -> NDArray[np.bool_] | None:
        fp = self._footprint(scene)
        if fp is None:
            return None
        return chains_valid(fp, self.base, self.lengths, self._half_widths_array, self.capsule, qs, lo, hi)

    def steps_collide(
        self, scene: Scene, space: ConfigurationSpace, resolution: float, a: NDArray[np.float64],
        b: NDArray[np.float64],
    ) -> NDArray[np.bool_] | None:
        fp = self._footprint(scene)
        if fp is None:
            return None
        return chain_steps_blocked(fp, self.base, self.lengths, self._half_widths_array, self.capsule, a, b,
                                   resolution, space.lo, space.hi, space.continuous)

    def segments_collide(
        self, scene: Scene, space: ConfigurationSpace, resolution: float, a: NDArray[np.float64],
        b: NDArray[np.float64],
    ) -> NDArray[np.bool_] | None:
        return None  # a segment is its ends' validity and a step (`CollisionChecker.segments_are_free`)

    def step_kernel(self, scene: Scene) -> StepKernel | None:
        """What `steps_collide`'s compiled loop takes (None where FCL checks): for a compiled rollout."""
        fp = self._footprint(scene)
        return None if fp is None else StepKernel(fp, 0.0, self.base, self.lengths, self._half_widths_array,
                                                  self.capsule)

    def motions_collide(
        self, scene: Scene, space: ConfigurationSpace, resolution: float, a: NDArray[np.float64],
        b: NDArray[np.float64],
    ) -> NDArray[np.bool_] | None:
        """Motions at the resolution, compiled with the links' check (None where the scene has no exact
        cross-section: the checker then checks their configurations one by one with FCL)."""
        fp = self._footprint(scene)
        if fp is None:
            return None
        return chain_motions_hit(fp, self.base, self.lengths, self._half_widths_array, self.capsule, a, b, resolution,
                                 space.lo, space.hi, space.continuous)

    def collides_many(self, scene: Scene, qs: NDArray[np.float64]) -> NDArray[np.bool_] | None:
        """Compiled where the scene's cross-section with the plane is exact (see
        `oraclenet.geometry.planar`); None otherwise, and the caller checks one by one with FCL."""
        fp = self._footprint(scene)
        if fp is None:
            return None
        return chains_hit(fp, self.base, self.lengths, self._half_widths_array, self.capsule, qs)
