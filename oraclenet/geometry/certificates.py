"""A free planar arm's clearance, as a certificate for the configurations near it along a motion.

A motion is checked at its resolution, configuration by configuration. Where a configuration is free,
each link's clearance has a lower bound: the distance from its box, grown by its half width, to each
obstacle's box. No point of link i moves more in one step of the motion than the sum over joints
j <= i of |delta_j| / n times its farthest reach from joint j (`link_speeds`), so the configurations
within that clearance either way are free too, and need no test (`steps_certified`). The motion
checks of `oraclenet.geometry.chains` use it; the answer is the one testing each would give.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

__all__ = ["link_speeds", "steps_certified"]

Array = NDArray[np.float64]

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
def steps_certified(
    box_lo: Array, box_hi: Array, circles: Array, base_x: float, base_y: float, lengths: Array, half_widths: Array,
    q: Array, speed: Array, most: int,
) -> int:
    """How many of the next configurations along a motion are certainly free, given that the arm at `q`
    is: each link's clearance (a lower bound: the distance from its box, grown by its half width, to
    each obstacle's box) over the most any point of it moves in one step (`speed`), at most `most`."""
    x, y, theta = base_x, base_y, 0.0
    steps = most
    for i in range(lengths.shape[0]):
        theta += q[i]
        x2, y2 = x + lengths[i] * math.cos(theta), y + lengths[i] * math.sin(theta)
        r = half_widths[i] + _CLEARANCE_MARGIN
        x0, x1, y0, y1 = min(x, x2) - r, max(x, x2) + r, min(y, y2) - r, max(y, y2) + r
        gap2 = math.inf
        for p in range(box_lo.shape[0]):
            gap2 = min(gap2, _box_gap2(x0, y0, x1, y1, box_lo[p, 0], box_lo[p, 1], box_hi[p, 0], box_hi[p, 1]))
        for c in range(circles.shape[0]):
            cx, cy, cr = circles[c, 0], circles[c, 1], circles[c, 2]
            gap2 = min(gap2, _box_gap2(x0, y0, x1, y1, cx - cr, cy - cr, cx + cr, cy + cr))
        clear = math.sqrt(gap2) - _CLEARANCE_MARGIN
        if clear <= 0.0:
            return 0
        if speed[i] > 0.0 and clear < steps * speed[i]:
            steps = int(clear / speed[i])
            if steps == 0:
                return 0
        x, y = x2, y2
    return steps
