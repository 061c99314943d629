"""Planar arms (chains of box or capsule links from a base in the plane z = 0) against a planar
footprint, exactly, compiled.

Separating axes decide a box link against a polygon, and its nearest point to a circle; a capsule
link is the capsule test of `oraclenet.geometry.capsules`. With the forward kinematics, they run as
loops that stop at the first link that touches: one configuration costs about a microsecond a link,
and a batch no more a configuration, so a planner checks one configuration as cheaply as a grid
checks millions.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from oraclenet.geometry.capsules import capsule_kernel
from oraclenet.geometry.certificates import BOX_PAD, chain_clearance, link_speeds, rectangle_gap
from oraclenet.geometry.planar import Footprint
from oraclenet.geometry.space import shortest_turn

__all__ = [
    "MIDDLE_FIRST", "bisection_order", "chain_hits", "chain_hits_kernel", "chain_motion_hit_at",
    "chain_motions_hit", "chain_motions_kernel", "chain_steps_blocked", "chains_hit", "chains_valid",
]

Array = NDArray[np.float64]

_TWO_PI = 2.0 * math.pi
# A motion of under twice this many configurations between its ends is short: tested in
# `MIDDLE_FIRST` order, only its start's clearance certifying (a rollout's step, mostly); a longer one
# in bisection order, every tested configuration's clearance certifying (`_certified_motion_hit_at`).
_SPREAD = 8


def _middle_first(count: int) -> NDArray[np.int64]:
    """0 .. count − 1 with the middle first, then the middles of the halves, and so on (breadth-first
    bisection): the order a motion's points are tested in. An obstacle that blocks a motion tends to sit
    inside it, not at its ends, so this finds it sooner (on the shipped arms' rewiring, 3.6 points
    against 4.9 in order, of the blocked motions' spread points), and a motion's verdict is the same
    in any order."""
    order: list[int] = []
    spans = [(0, count - 1)]
    while spans:
        below: list[tuple[int, int]] = []
        for lo, hi in spans:
            if lo <= hi:
                mid = (lo + hi) // 2
                order.append(mid)
                below += [(lo, mid - 1), (mid + 1, hi)]
        spans = below
    return np.array(order, dtype=np.int64)


# `_middle_first(m)` in row m (padded with −1), for every count a motion's points come in: a short
# motion's n − 1 < 2 _SPREAD configurations (a long one's take `bisection_order`, as the 7-DOF arm's
# motions do, `oraclenet.robots.sphere_stage`).
MIDDLE_FIRST = np.full((2 * _SPREAD + 1, 2 * _SPREAD), -1, dtype=np.int64)
for _m in range(1, 2 * _SPREAD + 1):
    MIDDLE_FIRST[_m, :_m] = _middle_first(_m)


def chain_hits(
    fp: Footprint, base: tuple[float, float], lengths: Array, half_widths: Array, capsule: bool, q: Array
) -> bool:
    """Whether the arm at joint angles `q` (angles accumulate from the base) touches an obstacle."""
    q = np.ascontiguousarray(q, dtype=np.float64)
    return bool(_chain_hits(*fp.kernel_arrays, base[0], base[1], lengths, half_widths, capsule, q))


def chains_hit(
    fp: Footprint, base: tuple[float, float], lengths: Array, half_widths: Array, capsule: bool, qs: Array
) -> NDArray[np.bool_]:
    """(n,) `chain_hits` of every row of `qs`, in one compiled loop."""
    qs = np.ascontiguousarray(qs, dtype=np.float64).reshape(-1, len(lengths))
    out = np.zeros(len(qs), dtype=np.bool_)
    _chains_hit(*fp.kernel_arrays, base[0], base[1], lengths, half_widths, capsule, qs, out)
    return out


def chains_valid(
    fp: Footprint, base: tuple[float, float], lengths: Array, half_widths: Array, capsule: bool, qs: Array,
    lo: Array, hi: Array,
) -> NDArray[np.bool_]:
    """(n,) whether each row of `qs` lies within the bounds [lo, hi] (NaN does not) and the arm there
    touches no obstacle: the arm's whole validity check, in one compiled loop."""
    qs = np.ascontiguousarray(qs, dtype=np.float64).reshape(-1, len(lengths))
    out = np.zeros(len(qs), dtype=np.bool_)
    _chains_valid(*fp.kernel_arrays, base[0], base[1], lengths, half_widths, capsule, qs, lo, hi, out)
    return out


def chain_motions_hit(
    fp: Footprint, base: tuple[float, float], lengths: Array, half_widths: Array, capsule: bool,
    a: Array, b: Array, resolution: float, lo: Array, hi: Array, continuous: NDArray[np.bool_],
) -> NDArray[np.bool_]:
    """(n,) whether the straight joint-space motion a[i] → b[i] (ends already valid) touches an
    obstacle or leaves the bounds at some configuration of `ConfigurationSpace.interpolate`'s (at most
    `resolution` apart, the shortest way round on `continuous` axes), in one compiled loop that stops
    each motion at its first touch."""
    return _motions_hit(fp, base, lengths, half_widths, capsule, a, b, resolution, lo, hi, continuous, False)


def chain_steps_blocked(
    fp: Footprint, base: tuple[float, float], lengths: Array, half_widths: Array, capsule: bool,
    a: Array, b: Array, resolution: float, lo: Array, hi: Array, continuous: NDArray[np.bool_],
) -> NDArray[np.bool_]:
    """(n,) whether each step a[i] → b[i] from a valid a[i] is blocked: b[i] outside the bounds (NaN is)
    or touching an obstacle, else `chain_motions_hit` of the motion; `chains_valid` of b and the motion
    check in one compiled loop."""
    return _motions_hit(fp, base, lengths, half_widths, capsule, a, b, resolution, lo, hi, continuous, True)


def _motions_hit(
    fp: Footprint, base: tuple[float, float], lengths: Array, half_widths: Array, capsule: bool,
    a: Array, b: Array, resolution: float, lo: Array, hi: Array, continuous: NDArray[np.bool_], ends: bool,
) -> NDArray[np.bool_]:
    dof = len(lengths)
    a = np.ascontiguousarray(a, dtype=np.float64).reshape(-1, dof)
    b = np.ascontiguousarray(b, dtype=np.float64).reshape(-1, dof)
    out = np.zeros(len(a), dtype=np.bool_)
    _chain_motions_hit(*fp.kernel_arrays, base[0], base[1], lengths, half_widths, capsule, a, b, resolution, lo, hi,
                       continuous, ends, out)
    return out


@njit(cache=True, nogil=True)
def _chain_hits(
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    base_x: float, base_y: float, lengths: Array, half_widths: Array, capsule: bool, q: Array,
) -> bool:
    x, y, theta = base_x, base_y, 0.0
    for i in range(lengths.shape[0]):
        theta += q[i]
        c, s = math.cos(theta), math.sin(theta)
        hx, hy = lengths[i] * c / 2, lengths[i] * s / 2
        cx, cy = x + hx, y + hy
        if capsule:
            hit = capsule_kernel(vertices, normals, extents, box_lo, box_hi, circles, x, y, cx + hx, cy + hy,
                                half_widths[i] + BOX_PAD)
        else:
            hit = rectangle_gap(vertices, normals, extents, box_lo, box_hi, circles, cx, cy, c, s, lengths[i] / 2,
                                half_widths[i], False) < 0.0
        if hit:
            return True
        x, y = cx + hx, cy + hy
    return False


@njit(cache=True, nogil=True)
def _chains_hit(
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    base_x: float, base_y: float, lengths: Array, half_widths: Array, capsule: bool, qs: Array,
    out: NDArray[np.bool_],
) -> None:
    for n in range(qs.shape[0]):
        out[n] = _chain_hits(vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y, lengths,
                             half_widths, capsule, qs[n])


@njit(cache=True, nogil=True)
def _at(a: Array, delta: Array, t: float, lo: Array, hi: Array, continuous: NDArray[np.bool_], q: Array) -> bool:
    """The configuration a + t delta into `q` (wrapped on continuous axes); whether it is in the bounds."""
    for d in range(a.shape[0]):
        v = a[d] + t * delta[d]
        if continuous[d]:
            v = lo[d] + (v - lo[d]) % _TWO_PI
        if not (lo[d] <= v <= hi[d]):
            return False
        q[d] = v
    return True


@njit(cache=True, nogil=True)
def _motion_hit_at(
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    base_x: float, base_y: float, lengths: Array, half_widths: Array, capsule: bool, a: Array, b: Array,
    resolution: float, lo: Array, hi: Array, continuous: NDArray[np.bool_], delta: Array, q: Array, hint: float,
    end: bool = False,
) -> float:
    """Where along the motion a → b (a valid; b too, or with `end` within the bounds, and tested here)
    a configuration leaves the bounds or touches, as the fraction i / n of the one found (1.0: b), or
    −1.0 where none does. The configuration nearest `hint` (a
    fraction; −1.0 for none) is tested first: where a caller checks motions that fan out from one
    point (rewiring's candidates from a kept node), the last one's hit usually blocks the next too.
    Then the rest, the middle first, in breadth-first bisection order (a long motion,
    `_certified_motion_hit_at`; a short one, `MIDDLE_FIRST`). The verdict does not depend on the order."""
    dof = a.shape[0]
    total = 0.0
    for d in range(dof):
        dd = b[d] - a[d]
        if continuous[d]:
            dd = shortest_turn(dd)
        delta[d] = dd
        total += dd * dd
    n = max(1, math.ceil(math.sqrt(total) / resolution))
    if hint > 0.0 and n > 1:
        i = min(n - 1, max(1, int(hint * n + 0.5)))
        if not _at(a, delta, i / n, lo, hi, continuous, q) or _chain_hits(
            vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y, lengths, half_widths, capsule, q
        ):
            return i / n
    if n - 1 >= 2 * _SPREAD:  # a long motion
        if end and _chain_hits(vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y, lengths,
                               half_widths, capsule, b):
            return 1.0
        return _certified_motion_hit_at(vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y, lengths,
                                        half_widths, capsule, a, lo, hi, continuous, delta, q, n)
    # A short motion: every configuration is a spread point, the middle first (and b, with `end`). The
    # start is free (every caller knows it): its clearance certifies those near it, often all of a
    # rollout's step (55% of arm6's, 71% of arm4's with the boxes of the links' segments, a looser
    # bound than this), which then costs one clearance, not n checks.
    points = n if end else n - 1
    if points == 0:  # shorter than the resolution: nothing between its ends to test
        return -1.0
    certified = max(0, chain_clearance(vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y, lengths,
                                       half_widths, capsule, a, link_speeds(lengths, half_widths, delta, n), n, True))
    for t in range(points):
        i = 1 + int(MIDDLE_FIRST[points, t])
        if i == n:
            q[:] = b  # the end as it is given, not as interpolated
        elif not _at(a, delta, i / n, lo, hi, continuous, q):
            return i / n
        if i > certified and _chain_hits(vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y,
                                         lengths, half_widths, capsule, q):
            return i / n
    return -1.0


@njit(cache=True, nogil=True)
def _bisection_step(odd: int, level: int, n: int) -> int:
    """The step of a motion of n nearest the fraction odd / level of it (level a power of two)."""
    return (2 * odd * n + level) // (2 * level)


@njit(cache=True, nogil=True)
def bisection_order(n: int) -> NDArray[np.int64]:
    """The configurations 1 .. n − 1 inside a motion of n steps in breadth-first bisection order: the
    middle, then the middles of the halves, and so on (at level L, the steps nearest the fractions
    j / 2^L of the motion, j odd, each step once; by 2^L ≥ 2n they are under half a step apart, so
    every step has come). The order long motions are tested in: an obstacle a blocked motion
    crosses for w of its configurations is met within about n / w tests."""
    order = np.empty(max(0, n - 1), dtype=np.int64)
    seen = np.zeros(n + 1, dtype=np.bool_)
    k, level = 0, 2
    while k < n - 1 and level < 4 * n:
        for odd in range(1, level, 2):
            i = _bisection_step(odd, level, n)
            if 1 <= i < n and not seen[i]:
                seen[i] = True
                order[k] = i
                k += 1
        level *= 2
    return order


@njit(cache=True, nogil=True)
def _certified_motion_hit_at(
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    base_x: float, base_y: float, lengths: Array, half_widths: Array, capsule: bool, a: Array, lo: Array,
    hi: Array, continuous: NDArray[np.bool_], delta: Array, q: Array, n: int,
) -> float:
    """A long motion's `_motion_hit_at` (n steps of `delta` from a): its configurations 1 .. n − 1 in
    `bisection_order`'s order (the middle, then the middles of the halves, and so on), each free
    one's clearance certifying those within it either way, which are not tested (`chain_clearance`;
    their bounds still are): no point of link i moves more in a step than the sum over joints j <= i
    of |delta_j| / n times its farthest reach from joint j, so the answer is the one testing each of
    them would give. An obstacle that a blocked motion only grazes, a few configurations wide, is
    found within about n / width tests, where eight points spread along it, then a scan in order,
    often took half the motion (13–18% of the shipped arms' blocked shortcuts); a free motion's
    clearances certify either way, not only forward."""
    speed = link_speeds(lengths, half_widths, delta, n)
    done = np.zeros(n + 1, dtype=np.bool_)  # tested, or certified free by a tested one's clearance
    level = 2
    while level < 4 * n:
        for odd in range(1, level, 2):
            i = _bisection_step(odd, level, n)
            if i < 1 or i >= n or done[i]:
                continue
            if not _at(a, delta, i / n, lo, hi, continuous, q):
                return i / n
            reach = chain_clearance(vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y, lengths,
                                    half_widths, capsule, q, speed, n)
            if reach < 0:
                return i / n
            for j in range(max(1, i - reach), min(n - 1, i + reach) + 1):
                done[j] = True
        level *= 2
    for i in range(1, n):  # the bounds of every configuration a clearance passed over (none is untested)
        if not _at(a, delta, i / n, lo, hi, continuous, q) or not done[i] and _chain_hits(
            vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y, lengths, half_widths, capsule, q
        ):
            return i / n
    return -1.0


@njit(cache=True, nogil=True)
def _chain_motions_hit(
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    base_x: float, base_y: float, lengths: Array, half_widths: Array, capsule: bool, a: Array, b: Array,
    resolution: float, lo: Array, hi: Array, continuous: NDArray[np.bool_], ends: bool, out: NDArray[np.bool_],
) -> None:
    """Each motion a[m] → b[m] (with `ends`, b[m]'s bounds and links too: a step's check)."""
    delta = np.empty(a.shape[1])
    q = np.empty(a.shape[1])
    for m in range(a.shape[0]):
        inside = True
        if ends:
            for d in range(b.shape[1]):
                if not (lo[d] <= b[m, d] <= hi[d]):
                    inside = False
        out[m] = not inside or _motion_hit_at(vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y,
                                              lengths, half_widths, capsule, a[m], b[m], resolution, lo, hi,
                                              continuous, delta, q, -1.0, ends) >= 0.0


@njit(cache=True, nogil=True)
def _chains_valid(
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    base_x: float, base_y: float, lengths: Array, half_widths: Array, capsule: bool, qs: Array, lo: Array,
    hi: Array, out: NDArray[np.bool_],
) -> None:
    for n in range(qs.shape[0]):
        inside = True
        for d in range(qs.shape[1]):
            if not (lo[d] <= qs[n, d] <= hi[d]):
                inside = False
        if inside:
            out[n] = not _chain_hits(vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y, lengths,
                                     half_widths, capsule, qs[n])


# `chain_motions_hit` (or with `ends`, `chain_steps_blocked`) on the footprint's arrays (`out` starts all
# False), and `chain_hits` on them, for other compiled code; and one motion's `_motion_hit_at`.
chain_motions_kernel = _chain_motions_hit
chain_motion_hit_at = _motion_hit_at
chain_hits_kernel = _chain_hits
