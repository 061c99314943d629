"""A planar arm's links against the footprint, exactly, with a free arm's clearance as a certificate
for the configurations near it along a motion.

A motion is checked at its resolution, configuration by configuration. Where a configuration is free,
the test that found it so also bounds each link's clearance from below, at next to no cost
(`chain_clearance`): for a box link, the gap its separating axis or bounding box left to each
polygon, and its exact distance to each circle; for a capsule link, the gap between its bounding box
and each polygon's, and its exact distance to each circle. No point of link i moves more in one step of
the motion than the sum over joints j <= i of |delta_j| / n times its farthest reach from joint j
(`link_speeds`), so the configurations within that clearance either way are free too, and need no
test. The motion checks of `oraclenet.geometry.chains` use it; the answer is the one testing each
would give.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from oraclenet.geometry.capsules import capsule_kernel

__all__ = ["BOX_PAD", "chain_clearance", "link_speeds", "rectangle_gap"]

Array = NDArray[np.float64]

# Bounding boxes are padded by this much so that rounding never calls apart a pair the exact test
# calls touching; a capsule link's radius too, where FCL rounds the other way at a touch.
BOX_PAD = 1e-9
# A free configuration's clearance certifies the next ones along a motion only this far inside it: far
# beyond the tests' padding and the rounding of interpolated angles.
_CLEARANCE_MARGIN = 1e-7


@njit(cache=True, nogil=True)
def link_speeds(lengths: Array, half_widths: Array, delta: Array, n: int) -> Array:
    """The most any point of each link moves in one of the n steps of the motion by `delta`."""
    speed = np.empty(lengths.shape[0])
    for i in range(lengths.shape[0]):
        reach, moved = half_widths[i], 0.0
        for j in range(i, -1, -1):
            reach += lengths[j]
            moved += abs(delta[j]) * reach
        speed[i] = moved / n
    return speed


@njit(cache=True, nogil=True)
def _box_gap2(ax0: float, ay0: float, ax1: float, ay1: float, bx0: float, by0: float, bx1: float, by1: float) -> float:
    """The squared distance between the boxes [ax0, ax1] x [ay0, ay1] and [bx0, bx1] x [by0, by1]."""
    dx = max(0.0, bx0 - ax1, ax0 - bx1)
    dy = max(0.0, by0 - ay1, ay0 - by1)
    return dx * dx + dy * dy


@njit(cache=True, nogil=True)
def rectangle_gap(
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    cx: float, cy: float, cos: float, sin: float, a: float, b: float, clearance: bool, boxes: bool = False,
) -> float:
    """A rectangle (centre, direction, half length `a` and half width `b`) against the footprint: −1.0
    where it touches (the separating-axis test of the rectangle's two axes and every polygon edge
    normal, then the nearest point of the rectangle to each circle), else with `clearance` a lower
    bound on its distance to every obstacle (without, 0.0): per polygon, the gap along the axis
    that separated them, or between their bounding boxes; per circle, the exact distance. With
    `boxes`, of a rectangle known free, a polygon whose bounding box meets the rectangle's gives 0.0
    at once, without its separating-axis test."""
    ex = a * abs(cos) + b * abs(sin) + BOX_PAD
    ey = a * abs(sin) + b * abs(cos) + BOX_PAD
    k_max = vertices.shape[1]
    gap = math.inf
    for p in range(vertices.shape[0]):
        if cx - ex > box_hi[p, 0] or cx + ex < box_lo[p, 0] or cy - ey > box_hi[p, 1] or cy + ey < box_lo[p, 1]:
            if clearance:
                gap = min(gap, math.sqrt(_box_gap2(cx - ex, cy - ey, cx + ex, cy + ey, box_lo[p, 0], box_lo[p, 1],
                                                   box_hi[p, 0], box_hi[p, 1])))
            continue
        if boxes:
            return 0.0
        cu, cv = cx * cos + cy * sin, cy * cos - cx * sin
        u_lo, u_hi, v_lo, v_hi = math.inf, -math.inf, math.inf, -math.inf
        for k in range(k_max):
            x, y = vertices[p, k, 0], vertices[p, k, 1]
            u, v = x * cos + y * sin, y * cos - x * sin
            u_lo, u_hi, v_lo, v_hi = min(u_lo, u), max(u_hi, u), min(v_lo, v), max(v_hi, v)
        if u_hi < cu - a or u_lo > cu + a or v_hi < cv - b or v_lo > cv + b:
            if clearance:
                gap = min(gap, max(cu - a - u_hi, u_lo - cu - a, cv - b - v_hi, v_lo - cv - b))
            continue
        separated = False
        for k in range(k_max):
            nx, ny = normals[p, k, 0], normals[p, k, 1]
            if nx == 0.0 and ny == 0.0:
                continue
            centre = nx * cx + ny * cy
            reach = a * abs(nx * cos + ny * sin) + b * abs(ny * cos - nx * sin)
            if centre + reach < extents[p, k, 0] or centre - reach > extents[p, k, 1]:
                separated = True
                if clearance:
                    gap = min(gap, max(extents[p, k, 0] - centre - reach, centre - reach - extents[p, k, 1]))
                break
        if not separated:
            return -1.0
    for c in range(circles.shape[0]):
        x, y, r = circles[c, 0], circles[c, 1], circles[c, 2]
        apart = cx - ex > x + r or cx + ex < x - r or cy - ey > y + r or cy + ey < y - r
        if apart and not clearance:
            continue
        dx, dy = x - cx, y - cy
        du, dv = dx * cos + dy * sin, dy * cos - dx * sin
        ru = du - min(max(du, -a), a)
        rv = dv - min(max(dv, -b), b)
        d2 = ru * ru + rv * rv
        if not apart and d2 <= r * r:
            return -1.0
        if clearance:
            gap = min(gap, math.sqrt(d2) - r)
    return gap if clearance else 0.0


@njit(cache=True, nogil=True)
def _capsule_gap(box_lo: Array, box_hi: Array, circles: Array, ax: float, ay: float, bx: float, by: float,
                 r: float) -> float:
    """A lower bound on the distance from the capsule a → b of radius r, which touches nothing, to every
    obstacle: the gap between bounding boxes for a polygon, the exact distance for a circle."""
    x0, x1, y0, y1 = min(ax, bx) - r, max(ax, bx) + r, min(ay, by) - r, max(ay, by) + r
    gap2 = math.inf
    for p in range(box_lo.shape[0]):
        gap2 = min(gap2, _box_gap2(x0, y0, x1, y1, box_lo[p, 0], box_lo[p, 1], box_hi[p, 0], box_hi[p, 1]))
    gap = math.sqrt(gap2)
    dx, dy = bx - ax, by - ay
    dd = dx * dx + dy * dy
    for c in range(circles.shape[0]):
        wx, wy = circles[c, 0] - ax, circles[c, 1] - ay
        t = min(max((wx * dx + wy * dy) / dd, 0.0), 1.0) if dd > 1e-24 else 0.0
        gx, gy = wx - t * dx, wy - t * dy
        gap = min(gap, math.sqrt(gx * gx + gy * gy) - circles[c, 2] - r)
    return gap


@njit(cache=True, nogil=True)
def chain_clearance(
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    base_x: float, base_y: float, lengths: Array, half_widths: Array, capsule: bool, q: Array, speed: Array,
    most: int, boxes: bool = False,
) -> int:
    """−1 where the arm at `q` touches an obstacle (the test of `oraclenet.geometry.chains.chain_hits`),
    else how many of the next configurations along a motion are certainly free: each link's
    clearance over the most any point of it moves in one step (`speed`), at most `most`. `boxes`: `q`
    is known free, and a box link whose bounding box meets a polygon's has no clearance, without a
    test (`rectangle_gap`): the cheaper bound for a motion's start, where a rollout's short step is
    usually certified whole or not at all (on arm4 and arm6 it took the compiled advance 7–13% less
    time than the separating axes' gaps)."""
    x, y, theta = base_x, base_y, 0.0
    steps = most
    for i in range(lengths.shape[0]):
        theta += q[i]
        c, s = math.cos(theta), math.sin(theta)
        hx, hy = lengths[i] * c / 2, lengths[i] * s / 2
        cx, cy = x + hx, y + hy
        if capsule:
            if capsule_kernel(vertices, normals, extents, box_lo, box_hi, circles, x, y, cx + hx, cy + hy,
                              half_widths[i] + BOX_PAD):
                return -1
            gap = _capsule_gap(box_lo, box_hi, circles, x, y, cx + hx, cy + hy, half_widths[i]) if steps else 0.0
        else:
            gap = rectangle_gap(vertices, normals, extents, box_lo, box_hi, circles, cx, cy, c, s, lengths[i] / 2,
                                half_widths[i], steps > 0, boxes)
            if gap < 0.0:
                return -1
        if steps:
            clear = gap - _CLEARANCE_MARGIN
            if clear <= 0.0:
                steps = 0
            elif speed[i] > 0.0 and clear < steps * speed[i]:
                steps = int(clear / speed[i])
        x, y = cx + hx, cy + hy
    return steps
