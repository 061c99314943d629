"""Discs swept along segments (capsules) against a planar footprint, exactly, compiled.

The point robot's every check is one of these: a configuration is a capsule of no length, a straight
motion one of its length. FCL answers one per Python call at some 15-30 µs (an object built, a broad
phase, a narrow phase); numpy answers a batch, but a batch of one costs a dozen numpy calls. Compiled
loops answer either in about a microsecond a capsule, so a plan can check one motion at a time, as
its logic wants, and a batch costs no more a capsule than one alone (the same code decides both).

The test is exact for the capsule's rounded ends and sides. A convex polygon touches the capsule
when the core segment meets it (separating axes: the polygon's edge normals and the segment's own
normal) or, apart, when a polygon vertex lies within the radius of the segment or a segment end within
the radius of an edge (the nearest points of two disjoint convex shapes are a vertex of one and a
point of the other's boundary). A circle touches it when its centre lies within the two radii of the
segment. Callers widen the radius by a hair where FCL rounds the other way at a touch.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from oraclenet.geometry.planar import Footprint

__all__ = ["capsule_hits", "capsule_kernel", "capsules_hit", "discs_valid", "steps_blocked", "steps_blocked_kernel"]

Array = NDArray[np.float64]


def capsule_hits(fp: Footprint, ax: float, ay: float, bx: float, by: float, radius: float) -> bool:
    """Whether the disc of `radius` swept from (ax, ay) to (bx, by) touches an obstacle of `fp`."""
    return bool(capsule_kernel(*fp.kernel_arrays, ax, ay, bx, by, radius))


def capsules_hit(fp: Footprint, a: Array, b: Array, radius: float) -> NDArray[np.bool_]:
    """(n,) `capsule_hits` of every motion a[i] → b[i] (rows of (x, y)), in one compiled loop."""
    a = np.ascontiguousarray(a, dtype=np.float64).reshape(-1, 2)
    b = np.ascontiguousarray(b, dtype=np.float64).reshape(-1, 2)
    out = np.zeros(len(a), dtype=np.bool_)
    _capsules_hit(*fp.kernel_arrays, a, b, radius, out)
    return out


def discs_valid(fp: Footprint, qs: Array, lo: Array, hi: Array, radius: float) -> NDArray[np.bool_]:
    """(n,) whether each disc centre (rows of (x, y)) lies within the bounds [lo, hi] (NaN does not)
    and its disc touches no obstacle: a point robot's whole validity check, in one compiled loop."""
    qs = np.ascontiguousarray(qs, dtype=np.float64).reshape(-1, 2)
    out = np.zeros(len(qs), dtype=np.bool_)
    _discs_valid(*fp.kernel_arrays, qs, lo, hi, radius, out)
    return out


def steps_blocked(fp: Footprint, a: Array, b: Array, lo: Array, hi: Array, radius: float) -> NDArray[np.bool_]:
    """(n,) whether each step a[i] → b[i] from a valid a[i] is blocked: b[i] outside the bounds [lo, hi]
    (NaN is), or the capsule swept from a[i] to b[i] touching an obstacle. The capsule holds both end
    discs, so this is `discs_valid` of b and `capsules_hit` of the motion in one compiled loop."""
    a = np.ascontiguousarray(a, dtype=np.float64).reshape(-1, 2)
    b = np.ascontiguousarray(b, dtype=np.float64).reshape(-1, 2)
    out = np.ones(len(a), dtype=np.bool_)
    _steps_blocked(*fp.kernel_arrays, a, b, lo, hi, radius, out)
    return out


@njit(cache=True, nogil=True)
def _near(px: float, py: float, ax: float, ay: float, bx: float, by: float, r2: float) -> bool:
    """Whether the point p lies within sqrt(r2) of the segment a → b (a point where a == b)."""
    dx, dy = bx - ax, by - ay
    wx, wy = px - ax, py - ay
    dd = dx * dx + dy * dy
    t = 0.0
    if dd > 1e-24:
        t = min(max((wx * dx + wy * dy) / dd, 0.0), 1.0)
    gx, gy = wx - t * dx, wy - t * dy
    return gx * gx + gy * gy <= r2


@njit(cache=True, nogil=True)
def capsule_kernel(
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    ax: float, ay: float, bx: float, by: float, r: float,
) -> bool:
    """`capsule_hits` on the footprint's arrays, for other compiled code (a capsule link of an arm)."""
    x0, x1 = min(ax, bx) - r, max(ax, bx) + r
    y0, y1 = min(ay, by) - r, max(ay, by) + r
    r2 = r * r
    dx, dy = bx - ax, by - ay
    length = math.hypot(dx, dy)
    polygons, k_max = vertices.shape[0], vertices.shape[1]
    for p in range(polygons):
        # boxes apart: the capsule lies within its segment's box grown by r
        if x0 > box_hi[p, 0] or x1 < box_lo[p, 0] or y0 > box_hi[p, 1] or y1 < box_lo[p, 1]:
            continue
        separated = False
        for k in range(k_max):
            nx, ny = normals[p, k, 0], normals[p, k, 1]
            if nx == 0.0 and ny == 0.0:  # a padding edge
                continue
            pa, pb = nx * ax + ny * ay, nx * bx + ny * by
            if min(pa, pb) > extents[p, k, 1] or max(pa, pb) < extents[p, k, 0]:
                separated = True
                break
        if not separated and length > 1e-12:
            mx, my = -dy / length, dx / length
            pm = mx * ax + my * ay
            v_lo, v_hi = math.inf, -math.inf
            for k in range(k_max):
                v = mx * vertices[p, k, 0] + my * vertices[p, k, 1]
                v_lo, v_hi = min(v_lo, v), max(v_hi, v)
            separated = pm > v_hi or pm < v_lo
        if not separated:
            return True  # the core segment meets the polygon
        for k in range(k_max):
            vx, vy = vertices[p, k, 0], vertices[p, k, 1]
            wx, wy = vertices[p, (k + 1) % k_max, 0], vertices[p, (k + 1) % k_max, 1]
            if _near(vx, vy, ax, ay, bx, by, r2) or _near(ax, ay, vx, vy, wx, wy, r2):
                return True
            if _near(bx, by, vx, vy, wx, wy, r2):
                return True
    for c in range(circles.shape[0]):
        cx, cy, reach = circles[c, 0], circles[c, 1], circles[c, 2] + r
        if cx + reach < x0 + r or cx - reach > x1 - r or cy + reach < y0 + r or cy - reach > y1 - r:
            continue
        if _near(cx, cy, ax, ay, bx, by, reach * reach):
            return True
    return False


@njit(cache=True, nogil=True)
def _capsules_hit(
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    a: Array, b: Array, r: float, out: NDArray[np.bool_],
) -> None:
    for i in range(a.shape[0]):
        ax, ay, bx, by = a[i, 0], a[i, 1], b[i, 0], b[i, 1]
        out[i] = capsule_kernel(vertices, normals, extents, box_lo, box_hi, circles, ax, ay, bx, by, r)


@njit(cache=True, nogil=True)
def _discs_valid(
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    qs: Array, lo: Array, hi: Array, r: float, out: NDArray[np.bool_],
) -> None:
    for i in range(qs.shape[0]):
        x, y = qs[i, 0], qs[i, 1]
        if lo[0] <= x <= hi[0] and lo[1] <= y <= hi[1]:
            out[i] = not capsule_kernel(vertices, normals, extents, box_lo, box_hi, circles, x, y, x, y, r)


@njit(cache=True, nogil=True)
def _steps_blocked(
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    a: Array, b: Array, lo: Array, hi: Array, r: float, out: NDArray[np.bool_],
) -> None:
    for i in range(a.shape[0]):
        x, y = b[i, 0], b[i, 1]
        if lo[0] <= x <= hi[0] and lo[1] <= y <= hi[1]:
            out[i] = capsule_kernel(vertices, normals, extents, box_lo, box_hi, circles, a[i, 0], a[i, 1], x, y, r)


# `steps_blocked` on the footprint's arrays (`out` starts all True), for other compiled code.
steps_blocked_kernel = _steps_blocked
