"""The first stage of a URDF arm's collision check, compiled: the forward kinematics of each
configuration, then its covering spheres (`SphereModel`) against the scene's boxes and each other.

Spheres that touch nothing clear the configuration, with no FCL call: on the built-in shelf, nine in
ten of the configurations a plan checks, once the base body's fixed contacts are set aside (they do
not depend on the configuration, so the arm decides them once a scene). A sphere centre strictly
inside a box that is exactly its obstacle, of a shape whose centres lie inside it, is a point of both:
a certain collision. Everything else is left to the exact stage (boxes, spheres and FCL in numpy).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

__all__ = ["CERTAIN", "CLEAR", "UNKNOWN", "motion_stage", "sphere_stage"]

Array = NDArray[np.float64]
Flags = NDArray[np.bool_]
Index = NDArray[np.intp]

CLEAR, CERTAIN, UNKNOWN = 0, 1, 2
# The spheres are grown by this much, so that rounding never clears a touch the exact test would find.
_PAD = 1e-9
_TWO_PI = 2.0 * math.pi
# As `oraclenet.geometry.chains`: points spread along a motion are checked first.
_SPREAD = 8


@njit(cache=True, nogil=True)
def _matmul4(a: Array, b: Array, out: Array) -> None:
    for i in range(4):
        for j in range(4):
            out[i, j] = a[i, 0] * b[0, j] + a[i, 1] * b[1, j] + a[i, 2] * b[2, j] + a[i, 3] * b[3, j]


@njit(cache=True, nogil=True)
def _verdict(
    q: Array, a: Array, b: Array, c: Array, turns: Flags, base: Array, shape_body: Index, shape_pose: Array,
    sphere_shape: Index, sphere_local: Array, sphere_radius: Array, inner: Flags, box_lo: Array, box_hi: Array,
    solid: Flags, margin: float, pair_a: Index, pair_b: Index, frames: Array, motion: Array, placed: Array,
    centres: Array,
) -> int:
    """One configuration's verdict, with work buffers the caller allocates once."""
    dof = q.shape[0]
    frames[0] = base
    for i in range(dof):
        f, g = (math.sin(q[i]), math.cos(q[i])) if turns[i] else (q[i], 0.0)
        for r in range(4):
            for col in range(4):
                motion[r, col] = a[i, r, col] + f * b[i, r, col] + g * c[i, r, col]
        _matmul4(frames[i], motion, frames[i + 1])
    for s in range(shape_body.shape[0]):
        _matmul4(frames[shape_body[s]], shape_pose[s], placed[s])
    for m in range(sphere_shape.shape[0]):
        p = placed[sphere_shape[m]]
        for d in range(3):
            centres[m, d] = (p[d, 0] * sphere_local[m, 0] + p[d, 1] * sphere_local[m, 1]
                             + p[d, 2] * sphere_local[m, 2] + p[d, 3] * sphere_local[m, 3])
    status = CLEAR
    for m in range(sphere_shape.shape[0]):
        s = sphere_shape[m]
        if shape_body[s] == 0:
            continue
        r2 = (sphere_radius[m] + _PAD) ** 2
        for j in range(box_lo.shape[0]):
            gap = 0.0
            for d in range(3):
                x = centres[m, d]
                below, above = box_lo[j, d] - x, x - box_hi[j, d]
                if below > 0.0:
                    gap += below * below
                elif above > 0.0:
                    gap += above * above
            if gap > r2:
                continue
            status = UNKNOWN
            if solid[j] and inner[s]:
                inside = True
                for d in range(3):
                    if not (box_lo[j, d] + margin < centres[m, d] < box_hi[j, d] - margin):
                        inside = False
                if inside:
                    return CERTAIN
    if status == CLEAR:
        for t in range(pair_a.shape[0]):
            i, j = pair_a[t], pair_b[t]
            gap = 0.0
            for d in range(3):
                x = centres[i, d] - centres[j, d]
                gap += x * x
            if gap <= (sphere_radius[i] + sphere_radius[j] + 2 * _PAD) ** 2:
                return UNKNOWN
    return status


@njit(cache=True, nogil=True)
def sphere_stage(
    qs: Array, a: Array, b: Array, c: Array, turns: Flags, base: Array, shape_body: Index, shape_pose: Array,
    sphere_shape: Index, sphere_local: Array, sphere_radius: Array, inner: Flags, box_lo: Array, box_hi: Array,
    solid: Flags, margin: float, pair_a: Index, pair_b: Index,
) -> NDArray[np.int8]:
    """(n,) `CLEAR`, `CERTAIN` or `UNKNOWN` for every configuration of `qs`. Each joint's motion is
    a[i] + f b[i] + g c[i] (f, g = sin, cos of a turn; q, 0 of a slide); body 0 is the base and its
    shapes are not tested against the scene here. `pair_a`, `pair_b`: the sphere pairs of the shape
    pairs that may touch."""
    n, dof = qs.shape
    frames, motion = np.empty((dof + 1, 4, 4)), np.empty((4, 4))
    placed, centres = np.empty((shape_body.shape[0], 4, 4)), np.empty((sphere_shape.shape[0], 3))
    out = np.zeros(n, dtype=np.int8)
    for k in range(n):
        out[k] = _verdict(qs[k], a, b, c, turns, base, shape_body, shape_pose, sphere_shape, sphere_local,
                          sphere_radius, inner, box_lo, box_hi, solid, margin, pair_a, pair_b, frames, motion, placed,
                          centres)
    return out


@njit(cache=True, nogil=True)
def motion_stage(
    starts: Array, ends: Array, resolution: float, lo: Array, hi: Array, continuous: Flags,
    a: Array, b: Array, c: Array, turns: Flags, base: Array, shape_body: Index, shape_pose: Array,
    sphere_shape: Index, sphere_local: Array, sphere_radius: Array, inner: Flags, box_lo: Array, box_hi: Array,
    solid: Flags, margin: float, pair_a: Index, pair_b: Index,
) -> tuple[NDArray[np.int8], Array, Index]:
    """The verdicts of the straight motions starts[i] → ends[i] (ends valid) over the configurations
    `ConfigurationSpace.interpolate` puts along them at `resolution`: `CERTAIN` at the first that
    leaves the bounds or certainly collides (points spread along the motion first), else `UNKNOWN`
    where some configuration is, else `CLEAR`. Also those configurations (k, dof) and their motion."""
    n, dof = starts.shape
    frames, motion = np.empty((dof + 1, 4, 4)), np.empty((4, 4))
    placed, centres = np.empty((shape_body.shape[0], 4, 4)), np.empty((sphere_shape.shape[0], 3))
    delta = np.empty((n, dof))
    steps = np.empty(n, dtype=np.int64)
    for m in range(n):
        total = 0.0
        for d in range(dof):
            dd = ends[m, d] - starts[m, d]
            if continuous[d]:
                dd = dd - _TWO_PI * math.ceil((dd - math.pi) / _TWO_PI)
            delta[m, d] = dd
            total += dd * dd
        steps[m] = max(1, math.ceil(math.sqrt(total) / resolution))
    unknown = np.empty((max(1, int(np.sum(steps - 1))), dof))
    owner = np.empty(unknown.shape[0], dtype=np.intp)
    found = 0
    out = np.zeros(n, dtype=np.int8)
    q = np.empty(dof)
    for m in range(n):
        first = found
        stride = max(1, (steps[m] - 1) // _SPREAD)
        verdict = CLEAR
        for spread in (True, False):
            for i in range(1, steps[m]):
                if (((i - 1) % stride) == stride // 2) != spread:
                    continue
                t = i / steps[m]
                inside = True
                for d in range(dof):
                    v = starts[m, d] + t * delta[m, d]
                    if continuous[d]:
                        v = lo[d] + (v - lo[d]) % _TWO_PI
                    inside = inside and lo[d] <= v <= hi[d]
                    q[d] = v
                status = CERTAIN if not inside else _verdict(
                    q, a, b, c, turns, base, shape_body, shape_pose, sphere_shape, sphere_local, sphere_radius, inner,
                    box_lo, box_hi, solid, margin, pair_a, pair_b, frames, motion, placed, centres)
                if status == CERTAIN:
                    verdict = CERTAIN
                    break
                if status == UNKNOWN:
                    verdict = UNKNOWN
                    unknown[found] = q
                    owner[found] = m
                    found += 1
            if verdict == CERTAIN:
                break
        if verdict == CERTAIN:
            found = first  # its configurations need no exact check
        out[m] = verdict
    return out, unknown[:found].copy(), owner[:found].copy()
