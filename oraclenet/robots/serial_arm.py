"""The URDF serial arm as a robot model: batched forward kinematics of its chain (`oraclenet.spec.urdf`),
and FCL collision with the scene and with itself."""

from __future__ import annotations

from typing import Any

import fcl
import numpy as np
import trimesh
from numpy.typing import ArrayLike, NDArray

from oraclenet.collision.scene import BOX_PAD, Scene
from oraclenet.geometry.space import ConfigurationSpace
from oraclenet.geometry.transforms import pose_matrix
from oraclenet.robots.sphere_motion import motion_stage
from oraclenet.robots.sphere_stage import ARM_FIELDS, CERTAIN, UNKNOWN, exact_tests, sphere_stage
from oraclenet.robots.spheres import SphereModel
from oraclenet.spec import SerialArmRobot

__all__ = ["SerialArmModel"]


# Configurations per call of the compiled exact stage: its test lists grow with configurations x shapes
# x scene pieces.
_CHUNK = 512
# Boxes are kept as rows (lo, −hi) and (hi, −lo): then "A meets B" is one comparison, low(A) <= high(B).
# They act on homogeneous rows (x, y, z, 1) or (hx, hy, hz, 0).
_PLUS_MINUS = np.vstack([np.hstack([np.eye(3), -np.eye(3)]), np.zeros(6)])
_TWICE = np.vstack([np.hstack([np.eye(3), np.eye(3)]), np.zeros(6)])


class SerialArmModel:
    """A URDF serial arm placed in the world at `robot.base`. Its FCL objects are built once; a check
    only moves them (so, like the other models, one instance serves one thread). Straight joint-space
    motions are not swept exactly (`sweep_collides` is None): the checker tests them at the spec's
    resolution."""

    # Batches are compiled, but FCL answers for what the spheres leave: planners do better one motion at
    # a time (rewiring a long path in batches checked 4-6x the motions, 150-250 ms against 25-40).
    numpy_batches = False
    batch_from = 2  # one compiled call checks one configuration or many

    def __init__(self, robot: SerialArmRobot) -> None:
        self.chain = chain = robot.chain()
        self.dof = len(chain.joints)
        self.self_collision = robot.self_collision
        self.base: NDArray[np.float64] = pose_matrix(robot.base.xyz, robot.base.rpy)

        # Each joint's motion is origin @ (A + f(q) B + g(q) C) with constant A, B, C: for a turn about
        # the unit axis, Rodrigues' I + sin K + (1 − cos) K²; for a slide, I + q N. So a configuration's
        # joint matrices take a few whole-array operations, and no per-joint matrix building.
        n = self.dof
        self._a, self._b, self._c = np.zeros((n, 4, 4)), np.zeros((n, 4, 4)), np.zeros((n, 4, 4))
        self._turns: NDArray[np.bool_] = np.array([j.type != "prismatic" for j in chain.joints])
        self._all_turn = bool(self._turns.all())
        for i, joint in enumerate(chain.joints):
            x, y, z = joint.axis
            if joint.type == "prismatic":
                slide = np.zeros((4, 4))
                slide[:3, 3] = joint.axis
                self._a[i], self._b[i] = joint.origin, joint.origin @ slide
            else:
                k = np.zeros((4, 4))
                k[:3, :3] = [[0, -z, y], [z, 0, -x], [-y, x, 0]]
                k2 = k @ k
                self._a[i] = joint.origin @ (np.eye(4) + k2)
                self._b[i] = joint.origin @ k
                self._c[i] = -(joint.origin @ k2)
        # One configuration at a time (`collides`): the joint matrices are one small matmul of the
        # coefficients (1, f, g) with the stacked A, B, C, into buffers reused from call to call.
        self._abc = np.stack([self._a, self._b, self._c], axis=1).reshape(n, 3, 16)
        self._coef = np.ones((n, 1, 3))
        self._frames = np.empty((n + 1, 4, 4))
        self._frames[0] = self.base
        self._steps = list(zip(self._frames[:-1], self._frames[1:]))
        tool = chain.tip @ np.array([*robot.tool_point, 1.0])
        self._tool: NDArray[np.float64] = tool[:3].copy()

        shapes = [(body, shape) for body, link in enumerate(chain.links) for shape in link.shapes]
        self._shapes = tuple(shape for _, shape in shapes)
        self._shape_body = np.array([body for body, _ in shapes], dtype=np.intp)
        self._shape_pose: NDArray[np.float64] = np.array([s.pose for s in self._shapes]).reshape(-1, 4, 4)
        # Homogeneous columns: a box's centre (x, y, z, 1) and half-extents (hx, hy, hz, 0) in its shape's frame.
        centres = [(*s.center, 1.0) for s in self._shapes]
        self._center: NDArray[np.float64] = np.array(centres, dtype=np.float64).reshape(-1, 4, 1)
        self._half: NDArray[np.float64] = np.array([(*s.half, 0.0) for s in self._shapes]).reshape(-1, 4, 1)
        self._centred = not self._center[:, :3].any()  # primitives: the box is centred on the shape's origin
        self._objects = [fcl.CollisionObject(s.geometry, fcl.Transform()) for s in self._shapes]
        self._request = fcl.CollisionRequest()

        # Self-collision candidates: shapes of bodies that are not neighbours and not allowed to touch.
        body_of = {name: chain.frames[name][0] for name in chain.frames}
        allowed = {
            frozenset((body_of[a], body_of[b])) for a, b in robot.allowed_contacts if a in body_of and b in body_of
        }
        pairs = [
            (i, j)
            for i in range(len(shapes))
            for j in range(i + 1, len(shapes))
            if abs(shapes[i][0] - shapes[j][0]) > 1 and frozenset((shapes[i][0], shapes[j][0])) not in allowed
        ]
        self.self_pairs: tuple[tuple[int, int], ...] = tuple(pairs) if robot.self_collision else ()
        self.self_collides_possible = bool(self.self_pairs)
        self._pa = np.array([i for i, _ in self.self_pairs], dtype=np.intp)
        self._pb = np.array([j for _, j in self.self_pairs], dtype=np.intp)
        # `collides` tests every box pair in one comparison: shape s against scene piece p (rows of the
        # scene's boxes, appended after the shapes' own), then the self pairs.
        self._scene: Scene | None = None
        self._test_a, self._test_b, self._n_scene_tests = self._pa, self._pb, 0
        self._scene_high = np.zeros((0, 6))
        # Spheres covering each shape's box: with the world boxes, the batched check's numpy stage.
        self.spheres = SphereModel.fit([sh.geometry for sh in self._shapes], self._center[:, :3, 0],
                                       self._half[:, :3, 0], self.self_pairs)
        # Whether the base body's shapes touch the scene: they do not move, so once a scene decides it.
        self._static_hit = False
        self._arrays_scene: Scene | None = None
        self._arrays: tuple[Any, ...] = ()

    # -- kinematics -----------------------------------------------------------------------------------

    def link_transforms(self, qs: ArrayLike) -> NDArray[np.float64]:
        """(n, links, 4, 4): every body's frame in the world, body 0 the base (see `Chain.links`)."""
        qs = np.asarray(qs, dtype=np.float64).reshape(-1, self.dof)
        if self._all_turn:
            f, g = np.sin(qs), np.cos(qs)
        else:
            f = np.where(self._turns, np.sin(qs), qs)
            g = np.where(self._turns, np.cos(qs), 0.0)
        motions = self._a + f[..., None, None] * self._b
        motions += g[..., None, None] * self._c
        out = np.empty((len(qs), self.dof + 1, 4, 4))
        out[:, 0] = self.base
        for i in range(self.dof):
            np.matmul(out[:, i], motions[:, i], out=out[:, i + 1])
        return out

    def end_effector(self, qs: ArrayLike) -> NDArray[np.float64]:
        """(n, 3): the tool point of the tip link, in world coordinates."""
        last = self.link_transforms(qs)[:, -1]
        ee: NDArray[np.float64] = last[:, :3, :3] @ self._tool + last[:, :3, 3]
        return ee

    def shape_transforms(self, qs: ArrayLike) -> NDArray[np.float64]:
        """(n, shapes, 4, 4): every collision shape's frame in the world, shapes in `chain.links` order."""
        placed: NDArray[np.float64] = self.link_transforms(qs)[:, self._shape_body] @ self._shape_pose
        return placed

    def _placed_one(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """`shape_transforms` of one configuration, with as few numpy calls as it takes."""
        coef = self._coef
        if self._all_turn:
            np.sin(q, out=coef[:, 0, 1])
            np.cos(q, out=coef[:, 0, 2])
        else:
            coef[:, 0, 1] = np.where(self._turns, np.sin(q), q)
            coef[:, 0, 2] = np.where(self._turns, np.cos(q), 0.0)
        motions = np.matmul(coef, self._abc).reshape(-1, 4, 4)
        # ndarray.dot and take: for arrays this small their overhead is half matmul's and indexing's.
        for (before, after), motion in zip(self._steps, motions):
            before.dot(motion, out=after)
        placed: NDArray[np.float64] = np.matmul(self._frames.take(self._shape_body, axis=0), self._shape_pose)
        return placed

    def meshes_at(self, q: ArrayLike) -> list[trimesh.Trimesh]:
        """The collision shapes at `q` as world-placed meshes (for drawing)."""
        placed = self.shape_transforms(q)[0]
        out = []
        for shape, matrix in zip(self._shapes, placed):
            mesh = shape.mesh.copy()
            mesh.apply_transform(matrix)
            out.append(mesh)
        return out

    def _boxes(self, placed: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """World boxes of shapes at `placed` (..., shapes, 4, 4), as rows (lo, −hi) and (hi, −lo): a
        box of half-extents h turned by R spans |R| h about its centre."""
        lead = placed.shape[:-2]
        centre = placed[..., :, 3] if self._centred else (placed @ self._center).reshape(*lead, 4)
        signed = centre.dot(_PLUS_MINUS)
        half = (np.abs(placed) @ self._half).reshape(*lead, 4).dot(_TWICE)
        return signed - half, signed + half

    # -- collision ------------------------------------------------------------------------------------

    def _scene_boxes(self, scene: Scene) -> NDArray[np.float64]:
        """The scene's boxes as (hi, −lo) rows; on a new scene, also the box tests `collides` makes."""
        if scene is not self._scene:
            self._scene = scene
            self._scene_high = np.hstack([scene.box_hi, -scene.box_lo]).reshape(-1, 6)
            shapes, pieces = len(self._shapes), len(self._scene_high)
            if scene.is_empty:
                pieces = 0
            grid_s, grid_p = np.divmod(np.arange(shapes * pieces, dtype=np.intp), max(pieces, 1))
            self._test_a = np.concatenate([grid_s, self._pa])
            self._test_b = np.concatenate([shapes + grid_p, self._pb])
            self._n_scene_tests = shapes * pieces
            placed = self._placed_one(np.zeros(self.dof))  # any configuration: the base body stays put
            low, _ = self._boxes(placed)
            moved = [False] * shapes
            fixed = np.flatnonzero(self._shape_body == 0).tolist()
            self._static_hit = not scene.is_empty and any(
                self._scene_collides(scene, k, placed, low[k], moved) for k in fixed
            )
        return self._scene_high

    def _fixed_part_hits(self, scene: Scene) -> bool:
        """Whether the base body touches `scene` (then every configuration collides), decided once a scene."""
        self._scene_boxes(scene)
        return self._static_hit

    def stage_arrays(self, scene: Scene) -> tuple[Any, ...]:
        """The arm and `scene` as the compiled stages take them (`oraclenet.robots.sphere_stage`)."""
        if scene is not self._arrays_scene:
            sp = self.spheres
            self._arrays_scene = scene
            fields = {
                "a": self._a, "b": self._b, "c": self._c, "turns": self._turns, "base": self.base,
                "shape_body": self._shape_body, "shape_pose": self._shape_pose,
                "shape_center": np.ascontiguousarray(self._center[:, :3, 0]),
                "shape_half": np.ascontiguousarray(self._half[:, :3, 0]), "sphere_shape": sp.shape,
                # the stages place spheres straight from the body frames: their centres in their bodies
                "sphere_local": self._in_bodies(sp.local, sp.shape), "sphere_radius": sp.radius, "inner": sp.inner,
                "box_lo": scene.box_lo, "box_hi": scene.box_hi, "solid": scene.solid_box, "margin": 2 * BOX_PAD,
                "pair_a": sp.pair_a, "pair_b": sp.pair_b, "pair_start": sp.pair_start, "pair_sa": self._pa,
                "pair_sb": self._pb, "ball_local": sp.ball_local, "ball_radius": sp.ball_radius,
                "ball_start": sp.ball_start, "sphere_start": sp.shape_start,
                "bound_local": self._in_bodies(np.hstack([sp.bound_center, np.ones((len(sp.bound_center), 1))]),
                                               np.arange(len(self._shapes))),
                "bound_radius": sp.bound_radius,
            }
            self._arrays = tuple(fields[name] for name in ARM_FIELDS)
        return self._arrays

    def _in_bodies(self, local: NDArray[np.float64], shape: NDArray[np.intp]) -> NDArray[np.float64]:
        """Homogeneous points (k, 4) in shapes `shape` (k,), in those shapes' bodies' frames."""
        return np.ascontiguousarray(np.einsum("kij,kj->ki", self._shape_pose[shape], local))

    def _stage(self, scene: Scene, qs: NDArray[np.float64]) -> NDArray[np.int8]:
        """The compiled sphere stage's verdict on every row of `qs` (see `oraclenet.robots.sphere_stage`)."""
        return sphere_stage(qs, self.stage_arrays(scene))

    def collides(self, scene: Scene, q: NDArray[np.float64]) -> bool:
        if self._fixed_part_hits(scene):
            return True
        # contiguous: a strided row would make numba compile the stage again for its layout
        return bool(self._exact_stage(scene, np.ascontiguousarray(q, dtype=np.float64).reshape(1, -1))[0])

    def collides_fcl(self, scene: Scene, q: NDArray[np.float64]) -> bool:
        """`collides` by the world boxes and FCL alone: the reference the sphere stages are tested against."""
        placed = self._placed_one(np.asarray(q, dtype=np.float64))
        low, high = self._boxes(placed)
        boxes = np.concatenate([high, self._scene_boxes(scene)])
        hits = np.flatnonzero((low.take(self._test_a, axis=0) <= boxes.take(self._test_b, axis=0)).all(axis=1))
        shapes, n_scene = len(self._shapes), self._n_scene_tests
        one = self._test_a[hits].tolist()
        other = [int(b) if k >= n_scene else shapes - 1 - int(b) for k, b in zip(hits.tolist(), self._test_b[hits])]
        return self._exact(scene, placed, one, other)

    def sweeps_collide_many(
        self, scene: Scene, a: NDArray[np.float64], b: NDArray[np.float64]
    ) -> NDArray[np.bool_] | None:
        return None  # no exact sweep: the checker tests motions at the spec's resolution

    def valid_many(
        self, scene: Scene, lo: NDArray[np.float64], hi: NDArray[np.float64], qs: NDArray[np.float64]
    ) -> NDArray[np.bool_] | None:
        return None  # its exact stage is numpy and FCL: the checker batches it only from a few dozen

    def steps_collide(
        self, scene: Scene, space: ConfigurationSpace, resolution: float, a: NDArray[np.float64],
        b: NDArray[np.float64],
    ) -> NDArray[np.bool_] | None:
        """A planner's steps a[i] → b[i]: b[i] first, then the motion there, in one compiled call."""
        return self._motions(scene, space, resolution, a, b, 1)

    def segments_collide(
        self, scene: Scene, space: ConfigurationSpace, resolution: float, a: NDArray[np.float64],
        b: NDArray[np.float64],
    ) -> NDArray[np.bool_] | None:
        """Segments a[i] → b[i], ends included (checked first), in one compiled call."""
        return self._motions(scene, space, resolution, a, b, 2)

    def motions_collide(
        self, scene: Scene, space: ConfigurationSpace, resolution: float, a: NDArray[np.float64],
        b: NDArray[np.float64],
    ) -> NDArray[np.bool_] | None:
        return self._motions(scene, space, resolution, a, b, 0)

    def _motions(
        self, scene: Scene, space: ConfigurationSpace, resolution: float, a: NDArray[np.float64],
        b: NDArray[np.float64], ends: int,
    ) -> NDArray[np.bool_]:
        """Every motion's configurations at the resolution (and `ends` of its ends: `motion_stage`)
        through the compiled sphere stage in one call, which also lists the FCL tests of those it
        cannot decide, of motions it does not find blocked; FCL then makes them, stopping at a motion's
        first colliding configuration (a blocked motion is usually blocked at its first)."""
        a = np.ascontiguousarray(a, dtype=np.float64).reshape(-1, self.dof)
        b = np.ascontiguousarray(b, dtype=np.float64).reshape(-1, self.dof)
        if self._fixed_part_hits(scene):
            return np.ones(len(a), dtype=bool)
        verdicts, unknown, owner, placed, config, one, other = motion_stage(
            a, b, resolution, space.lo, space.hi, space.continuous, self.stage_arrays(scene), ends
        )
        out: NDArray[np.bool_] = verdicts == CERTAIN
        if len(unknown):
            self._decide(scene, np.zeros(len(unknown), dtype=bool), placed, config, one, other, owner, out)
        return out

    def collides_many(self, scene: Scene, qs: NDArray[np.float64]) -> NDArray[np.bool_]:
        """`collides` for every row of `qs`: the compiled sphere stage, then for the configurations it
        cannot decide, FCL on just the shape pairs whose world boxes meet and whose spheres touch."""
        qs = np.ascontiguousarray(qs, dtype=np.float64).reshape(-1, self.dof)
        if self._fixed_part_hits(scene):
            return np.ones(len(qs), dtype=bool)
        status = self._stage(scene, qs)
        out: NDArray[np.bool_] = status == CERTAIN
        unknown = np.flatnonzero(status == UNKNOWN)
        if unknown.size:
            out[unknown] = self._exact_stage(scene, qs[unknown])
        return out

    def _exact_stage(self, scene: Scene, qs: NDArray[np.float64]) -> NDArray[np.bool_]:
        """Whether each row of `qs` collides: the compiled stage lists the pair tests only FCL can
        decide (`exact_tests`), and FCL makes them, stopping at a configuration's first contact."""
        if len(qs) > _CHUNK:  # the tests' arrays grow with (configurations x shapes x pieces)
            return np.concatenate([self._exact_stage(scene, qs[i : i + _CHUNK]) for i in range(0, len(qs), _CHUNK)])
        certain, placed, config, one, other = exact_tests(qs, self.stage_arrays(scene))
        return self._decide(scene, certain, placed, config, one, other)

    def _decide(
        self, scene: Scene, certain: NDArray[np.bool_], placed: NDArray[np.float64], config: NDArray[np.intp],
        one: NDArray[np.intp], other: NDArray[np.intp], owner: NDArray[np.intp] | None = None,
        blocked: NDArray[np.bool_] | None = None,
    ) -> NDArray[np.bool_]:
        """Whether each configuration collides, given whether it certainly does and its FCL tests
        (grouped by configuration, in order: `tests_of`), which FCL makes. With `owner` (each undecided
        configuration's motion), a motion is marked in `blocked` at its first colliding configuration,
        and the rest of a blocked motion's are not tested."""
        bounds = np.searchsorted(config, np.arange(len(certain) + 1)).tolist()
        first, second = one.tolist(), other.tolist()
        motions = owner.tolist() if owner is not None and blocked is not None else None
        for k in range(len(certain)):
            if motions is not None and blocked is not None and blocked[motions[k]]:
                continue
            begin, end = bounds[k], bounds[k + 1]
            if begin < end and self._exact(scene, placed[k], first[begin:end], second[begin:end]):
                certain[k] = True
                if motions is not None and blocked is not None:
                    blocked[motions[k]] = True
        return certain

    def self_collides(self, q: ArrayLike) -> list[tuple[str, str]]:
        """The URDF link pairs that touch each other at `q` (for choosing a spec's allowed_contacts)."""
        placed = self.shape_transforms(q)[0]
        low, high = self._boxes(placed)
        moved = [False] * len(self._objects)
        found: list[tuple[str, str]] = []
        for a, b in self.self_pairs:
            if np.all(low[a] <= high[b]) and self._pair_collides(a, b, placed, moved):
                pair = (self._shapes[a].link, self._shapes[b].link)
                if pair not in found:
                    found.append(pair)
        return found

    def sweep_collides(self, scene: Scene, a: NDArray[np.float64], b: NDArray[np.float64]) -> bool | None:
        return None

    def _exact(self, scene: Scene, placed: NDArray[np.float64], one: list[int], other: list[int]) -> bool:
        """FCL on one configuration's tests: shape one[i] against shape other[i], or against scene piece
        −1 − other[i] where that is negative; the first contact ends it."""
        moved = [False] * len(self._objects)
        for s, t in zip(one, other):
            if t >= 0:
                if self._pair_collides(s, t, placed, moved):
                    return True
                continue
            self._move(s, placed, moved)
            if fcl.collide(self._objects[s], scene.pieces[-1 - t], self._request, fcl.CollisionResult()):
                return True
        return False

    def _move(self, s: int, placed: NDArray[np.float64], moved: list[bool]) -> None:
        # Setting an FCL transform costs about as much as a collision query: only for shapes tested.
        if not moved[s]:
            self._objects[s].setTransform(fcl.Transform(placed[s, :3, :3], placed[s, :3, 3]))
            moved[s] = True

    def _scene_collides(
        self, scene: Scene, s: int, placed: NDArray[np.float64], low: NDArray[np.float64], moved: list[bool]
    ) -> bool:
        self._move(s, placed, moved)
        x0, y0, z0, x1, y1, z1 = low.tolist()
        return scene.collides(self._objects[s], (x0, y0, z0), (-x1, -y1, -z1))

    def _pair_collides(self, a: int, b: int, placed: NDArray[np.float64], moved: list[bool]) -> bool:
        self._move(a, placed, moved)
        self._move(b, placed, moved)
        return bool(fcl.collide(self._objects[a], self._objects[b], self._request, fcl.CollisionResult()))
