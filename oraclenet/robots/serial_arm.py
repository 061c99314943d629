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
from oraclenet.robots.sphere_stage import CERTAIN, UNKNOWN, motion_stage, sphere_stage
from oraclenet.robots.spheres import SphereModel
from oraclenet.spec import SerialArmRobot

__all__ = ["SerialArmModel"]


# From how many undecided configurations the batched exact stage beats FCL one at a time (its fixed
# cost is about a millisecond, one configuration's about 30 µs).
_EXACT_BATCH_FROM = 32
# Configurations per chunk in `collides_many`: keeps the (configurations × shapes × pieces) temporaries small.
_CHUNK = 256
# Boxes are kept as rows (lo, −hi) and (hi, −lo): then "A meets B" is one comparison, low(A) <= high(B).
# They act on homogeneous rows (x, y, z, 1) or (hx, hy, hz, 0).
_PLUS_MINUS = np.vstack([np.hstack([np.eye(3), -np.eye(3)]), np.zeros(6)])
_TWICE = np.vstack([np.hstack([np.eye(3), np.eye(3)]), np.zeros(6)])


class SerialArmModel:
    """A URDF serial arm placed in the world at `robot.base`. Its FCL objects are built once; a check
    only moves them (so, like the other models, one instance serves one thread). Straight joint-space
    motions are not swept exactly (`sweep_collides` is None): the checker tests them at the spec's
    resolution."""

    numpy_batches = False  # batched kinematics and box tests, but FCL wherever boxes meet
    batch_from = 32  # numpy's fixed cost pays from a few dozen configurations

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

    def _stage_arrays(self, scene: Scene) -> tuple[Any, ...]:
        """What the compiled sphere stages take after their queries, in their order: the joints' motion
        coefficients, the base, the shapes, their spheres, the scene's boxes and the self pairs."""
        sp = self.spheres
        return (self._a, self._b, self._c, self._turns, self.base, self._shape_body, self._shape_pose, sp.shape,
                sp.local, sp.radius, sp.inner, scene.box_lo, scene.box_hi, scene.solid_box, 2 * BOX_PAD, sp.pair_a,
                sp.pair_b)

    def _stage(self, scene: Scene, qs: NDArray[np.float64]) -> NDArray[np.int8]:
        """The compiled sphere stage's verdict on every row of `qs` (see `oraclenet.robots.sphere_stage`)."""
        return sphere_stage(qs, *self._stage_arrays(scene))

    def collides(self, scene: Scene, q: NDArray[np.float64]) -> bool:
        q = np.asarray(q, dtype=np.float64)
        if self._fixed_part_hits(scene):
            return True
        status = self._stage(scene, q.reshape(1, -1))[0]
        if status != UNKNOWN:
            return bool(status == CERTAIN)
        return self.collides_fcl(scene, q)

    def collides_fcl(self, scene: Scene, q: NDArray[np.float64]) -> bool:
        """`collides` by the world boxes and FCL alone: the reference the sphere stages are tested against."""
        placed = self._placed_one(np.asarray(q, dtype=np.float64))
        low, high = self._boxes(placed)
        boxes = np.concatenate([high, self._scene_boxes(scene)])
        hits = np.flatnonzero((low.take(self._test_a, axis=0) <= boxes.take(self._test_b, axis=0)).all(axis=1))
        return self._exact(scene, placed, low, hits.tolist())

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
        return None  # its validity and motion checks are separate calls

    def motions_collide(
        self, scene: Scene, space: ConfigurationSpace, resolution: float, a: NDArray[np.float64],
        b: NDArray[np.float64],
    ) -> NDArray[np.bool_] | None:
        """Every motion's configurations at the resolution through the compiled sphere stage in one
        call; those it cannot decide, of motions it does not find blocked, then go to the exact stage:
        a few one at a time, stopping at the first that collides (a blocked motion is usually blocked
        at its first), many in one batch."""
        a = np.ascontiguousarray(a, dtype=np.float64).reshape(-1, self.dof)
        b = np.ascontiguousarray(b, dtype=np.float64).reshape(-1, self.dof)
        if self._fixed_part_hits(scene):
            return np.ones(len(a), dtype=bool)
        verdicts, unknown, owner = motion_stage(
            a, b, resolution, space.lo, space.hi, space.continuous, *self._stage_arrays(scene)
        )
        out: NDArray[np.bool_] = verdicts == CERTAIN
        if len(unknown) >= _EXACT_BATCH_FROM:
            out[owner[self._exact_many(scene, unknown)]] = True
        else:
            for q, m in zip(unknown, owner.tolist()):
                if not out[m] and self.collides_fcl(scene, q):
                    out[m] = True
        return out

    def collides_many(self, scene: Scene, qs: NDArray[np.float64]) -> NDArray[np.bool_]:
        """`collides` for every row of `qs`: the compiled sphere stage, then for the configurations it
        cannot decide kinematics, box tests and sphere tests batched, FCL only for the pairs that
        neither the boxes nor the spheres clear."""
        qs = np.ascontiguousarray(qs, dtype=np.float64).reshape(-1, self.dof)
        if self._fixed_part_hits(scene):
            return np.ones(len(qs), dtype=bool)
        status = self._stage(scene, qs)
        out: NDArray[np.bool_] = status == CERTAIN
        unknown = np.flatnonzero(status == UNKNOWN)
        if unknown.size:
            out[unknown] = self._exact_many(scene, qs[unknown])
        return out

    def _exact_many(self, scene: Scene, qs: NDArray[np.float64]) -> NDArray[np.bool_]:
        out = np.zeros(len(qs), dtype=bool)
        scene_high = self._scene_boxes(scene)
        box_lo, box_hi = scene.box_lo, scene.box_hi
        for start in range(0, len(qs), _CHUNK):
            placed = self.shape_transforms(qs[start : start + _CHUNK])
            low, high = self._boxes(placed)
            # A pair needs FCL only where both cheap tests meet: the world boxes, and the spheres. The
            # same tests, in the same order, as `collides` makes; broadcasting beats `take` at this size.
            near = _all_le(low[:, :, None], scene_high).reshape(len(low), -1)[:, : self._n_scene_tests]
            pairs = _all_le(low[:, self._pa], high[:, self._pb])
            certain = self._refine(placed, near, pairs, box_lo, box_hi, scene.solid_box)
            out[start : start + len(certain)] = certain
            meet = np.concatenate([near, pairs], axis=1)
            for i in np.flatnonzero(meet.any(axis=1) & ~certain).tolist():
                out[start + i] = self._exact(scene, placed[i], low[i], np.flatnonzero(meet[i]).tolist())
        return out

    def _refine(
        self, placed: NDArray[np.float64], near: NDArray[np.bool_], pairs: NDArray[np.bool_],
        box_lo: NDArray[np.float64], box_hi: NDArray[np.float64], solid: NDArray[np.bool_],
    ) -> NDArray[np.bool_]:
        """Clear, in place, the pairs whose world boxes meet but whose spheres do not touch; return the
        configurations certainly in collision: a sphere centre inside a shape and inside a scene piece
        that is exactly its box (`Scene.solid_box`) is a point of both, and needs no FCL."""
        shapes = len(self._shapes)
        certain = np.zeros(len(placed), dtype=bool)
        if not (near.any() or pairs.any()):
            return certain
        world = self.spheres.world(placed)
        if near.shape[1]:
            config, flat = np.nonzero(near)
            shape, piece = np.divmod(flat, near.shape[1] // shapes)
            touch = self.spheres.shapes_touch_boxes(world, config, shape, box_lo[piece], box_hi[piece])
            near[config[~touch], flat[~touch]] = False
            ask = np.flatnonzero(touch & solid[piece])
            if ask.size:
                # The boxes are padded: inside the padded box by more than the padding is inside the piece.
                margin = 2 * BOX_PAD
                inside = self.spheres.centres_inside_boxes(
                    world, config[ask], shape[ask], box_lo[piece[ask]] + margin, box_hi[piece[ask]] - margin
                )
                certain[config[ask[inside]]] = True
        if pairs.shape[1]:
            config, pair = np.nonzero(pairs)
            touch = self.spheres.pairs_touch(world, config, pair)
            pairs[config[~touch], pair[~touch]] = False
        return certain

    def _exact(self, scene: Scene, placed: NDArray[np.float64], low: NDArray[np.float64], hits: list[int]) -> bool:
        """FCL on the box tests that met (indices into the tests of `_scene_boxes`)."""
        moved = [False] * len(self._objects)
        tested = -1
        n_scene = self._n_scene_tests
        # Scene tests come first (usually the cheapest way out), shape by shape; then the self pairs.
        for k in hits:
            if k < n_scene:
                s = int(self._test_a[k])
                if s != tested:
                    tested = s
                    if self._scene_collides(scene, s, placed, low[s], moved):
                        return True
            elif self._pair_collides(self._test_a[k], self._test_b[k], placed, moved):
                return True
        return False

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


def _all_le(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.bool_]:
    """`(a <= b).all(axis=-1)` for the 6 box columns, one column at a time: numpy reduces a short last
    axis slowly, and this is the batched check's largest array."""
    out: NDArray[np.bool_] = a[..., 0] <= b[..., 0]
    for k in range(1, a.shape[-1]):
        out &= a[..., k] <= b[..., k]
    return out
