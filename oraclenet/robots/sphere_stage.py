"""The first stage of a URDF arm's collision check, compiled: the forward kinematics of each
configuration, then its covering spheres (`SphereModel`) against the scene's boxes and each other.

Spheres that touch nothing clear the configuration, with no FCL call: on the built-in shelf, nine in
ten of the configurations a plan checks, once the base body's fixed contacts are set aside (they do
not depend on the configuration, so the arm decides them once a scene). A sphere centre strictly
inside a box that is exactly its obstacle, of a shape whose centres lie inside it, is a point of both:
a certain collision; so is an inner ball (`SphereModel.ball_local`) reaching into such a box or into
another shape's inner ball. Everything else is left to FCL, and `exact_tests` says which shape pairs
it must test: those whose world boxes meet and whose spheres touch.

Every kernel takes the arm and its scene as one tuple (`SerialArmModel.stage_arrays`), its fields in
the order of `ARM_FIELDS` and read by the index constants below. Motions through it are
`oraclenet.robots.sphere_motion`'s.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

__all__ = [
    "ARM_FIELDS", "CERTAIN", "CLEAR", "UNKNOWN", "config_verdict", "exact_tests", "most_tests", "sphere_stage",
    "tests_of", "verdict_buffers",
]

Array = NDArray[np.float64]
Index = NDArray[np.intp]
Arm = tuple[Any, ...]  # `SerialArmModel.stage_arrays`

CLEAR, CERTAIN, UNKNOWN = 0, 1, 2
# The spheres are grown by this much, so that rounding never clears a touch the exact test would find.
_PAD = 1e-9

# The arm tuple's fields, in order: each joint's motion a + f b + g c (f, g = sin, cos of a turn; q, 0 of
# a slide) and which joints turn; the base; each shape's body, pose in it, and box (centre, half-extents);
# each sphere's shape, homogeneous centre in its shape's *body* (the shape's pose folded in, so a check
# places spheres straight from the joint frames) and radius, and per shape whether its spheres' centres
# lie inside it; the scene's boxes (padded), which are exactly their piece, and the margin inside them;
# the self pairs' sphere pairs, where each shape pair's begin (and, last, where they end), and the self
# pairs as shapes; the inner balls' homogeneous centres in their shape and radii, and where each shape's
# begin; where each shape's spheres begin (and end); and each shape's bounding sphere (homogeneous
# centre in its body, radius), which holds all its spheres: where it touches no box, or no other
# shape's, none of its spheres does, so most configurations are cleared shape by shape, not sphere by
# sphere.
ARM_FIELDS = (
    "a", "b", "c", "turns", "base", "shape_body", "shape_pose", "shape_center", "shape_half", "sphere_shape",
    "sphere_local", "sphere_radius", "inner", "box_lo", "box_hi", "solid", "margin", "pair_a", "pair_b",
    "pair_start", "pair_sa", "pair_sb", "ball_local", "ball_radius", "ball_start", "sphere_start", "bound_local",
    "bound_radius",
)
(_A, _B, _C, _TURNS, _BASE, _SHAPE_BODY, _SHAPE_POSE, _SHAPE_CENTER, _SHAPE_HALF, _SPHERE_SHAPE, _SPHERE_LOCAL,
 _SPHERE_RADIUS, _INNER, _BOX_LO, _BOX_HI, _SOLID, _MARGIN, _PAIR_A, _PAIR_B, _PAIR_START, _PAIR_SA, _PAIR_SB,
 _BALL_LOCAL, _BALL_RADIUS, _BALL_START, _SPHERE_START, _BOUND_LOCAL, _BOUND_RADIUS) = range(len(ARM_FIELDS))


@njit(cache=True, nogil=True)
def _place(q: Array, arm: Arm, frames: Array, motion: Array, centres: Array, bounds: Array) -> None:
    """Every body's world frame at `q` into `frames`, every sphere's world centre into `centres` and
    every shape's bounding centre into `bounds`. Rows are indexed in place, never sliced (a view in a
    loop this hot costs more than its arithmetic), and a frame's last row, always (0, 0, 0, 1), is
    left as the caller set it."""
    a, b, c, turns = arm[_A], arm[_B], arm[_C], arm[_TURNS]
    shape_body, sphere_shape, sphere_local, bound_local = arm[_SHAPE_BODY], arm[_SPHERE_SHAPE], \
        arm[_SPHERE_LOCAL], arm[_BOUND_LOCAL]
    for i in range(q.shape[0]):
        f, g = (math.sin(q[i]), math.cos(q[i])) if turns[i] else (q[i], 0.0)
        for r in range(4):
            for col in range(4):
                motion[r, col] = a[i, r, col] + f * b[i, r, col] + g * c[i, r, col]
        for r in range(3):
            for col in range(4):
                frames[i + 1, r, col] = (frames[i, r, 0] * motion[0, col] + frames[i, r, 1] * motion[1, col]
                                         + frames[i, r, 2] * motion[2, col] + frames[i, r, 3] * motion[3, col])
    for m in range(sphere_shape.shape[0]):
        k = shape_body[sphere_shape[m]]
        for d in range(3):
            centres[m, d] = (frames[k, d, 0] * sphere_local[m, 0] + frames[k, d, 1] * sphere_local[m, 1]
                             + frames[k, d, 2] * sphere_local[m, 2] + frames[k, d, 3])
    for s in range(shape_body.shape[0]):
        k = shape_body[s]
        for d in range(3):
            bounds[s, d] = (frames[k, d, 0] * bound_local[s, 0] + frames[k, d, 1] * bound_local[s, 1]
                            + frames[k, d, 2] * bound_local[s, 2] + frames[k, d, 3])


@njit(cache=True, nogil=True)
def _place_shapes(arm: Arm, frames: Array, placed: Array) -> None:
    """Every shape's world frame into `placed`, from the body frames `_place` made (its last rows as the
    caller set them): only a configuration the spheres cannot decide needs them."""
    shape_body, shape_pose = arm[_SHAPE_BODY], arm[_SHAPE_POSE]
    for s in range(shape_body.shape[0]):
        k = shape_body[s]
        for r in range(3):
            for col in range(4):
                placed[s, r, col] = (
                    frames[k, r, 0] * shape_pose[s, 0, col] + frames[k, r, 1] * shape_pose[s, 1, col]
                    + frames[k, r, 2] * shape_pose[s, 2, col] + frames[k, r, 3] * shape_pose[s, 3, col]
                )


@njit(cache=True, nogil=True)
def _box_gap(points: Array, m: int, lo: Array, hi: Array, j: int) -> float:
    """The squared distance from point `points[m]` to the box [lo[j], hi[j]] (0 inside). Rows are
    passed by index: a slice in a loop this hot costs more than the arithmetic."""
    gap = 0.0
    for d in range(3):
        below, above = lo[j, d] - points[m, d], points[m, d] - hi[j, d]
        if below > 0.0:
            gap += below * below
        elif above > 0.0:
            gap += above * above
    return gap


@njit(cache=True, nogil=True)
def _gap2(points: Array, i: int, j: int) -> float:
    """The squared distance between points[i] and points[j]."""
    gap = 0.0
    for d in range(3):
        x = points[i, d] - points[j, d]
        gap += x * x
    return gap


@njit(cache=True, nogil=True)
def _spheres_touch(centres: Array, radius: Array, i: int, j: int) -> bool:
    """Whether spheres i and j touch (grown by the padding)."""
    touch: bool = _gap2(centres, i, j) <= (radius[i] + radius[j] + 2 * _PAD) ** 2
    return touch


@njit(cache=True, nogil=True)
def _inner_certain(arm: Arm, placed: Array, balls: Array) -> bool:
    """Whether an inner ball of a moving shape reaches into a solid box, or into an inner ball of a
    shape it may collide with: a contact of both solids, deeper than FCL's tolerances."""
    shape_body, box_lo, box_hi, solid = arm[_SHAPE_BODY], arm[_BOX_LO], arm[_BOX_HI], arm[_SOLID]
    pair_sa, pair_sb = arm[_PAIR_SA], arm[_PAIR_SB]
    ball_local, ball_radius, ball_start = arm[_BALL_LOCAL], arm[_BALL_RADIUS], arm[_BALL_START]
    for s in range(shape_body.shape[0]):
        for m in range(ball_start[s], ball_start[s + 1]):
            for d in range(3):
                balls[m, d] = (placed[s, d, 0] * ball_local[m, 0] + placed[s, d, 1] * ball_local[m, 1]
                               + placed[s, d, 2] * ball_local[m, 2] + placed[s, d, 3])
    for s in range(shape_body.shape[0]):
        if shape_body[s] == 0:
            continue
        for m in range(ball_start[s], ball_start[s + 1]):
            r2 = ball_radius[m] * ball_radius[m]
            for j in range(box_lo.shape[0]):
                if solid[j] and _box_gap(balls, m, box_lo, box_hi, j) < r2:
                    return True
    for t in range(pair_sa.shape[0]):
        sa, sb = pair_sa[t], pair_sb[t]
        for i in range(ball_start[sa], ball_start[sa + 1]):
            for j in range(ball_start[sb], ball_start[sb + 1]):
                if _gap2(balls, i, j) < (ball_radius[i] + ball_radius[j]) ** 2:
                    return True
    return False


@njit(cache=True, nogil=True)
def config_verdict(
    q: Array, arm: Arm, frames: Array, motion: Array, placed: Array, centres: Array, balls: Array, bounds: Array,
) -> int:
    """One configuration's verdict, with work buffers the caller allocates once. `placed` is filled
    only where the verdict is `UNKNOWN` (what the exact stage needs)."""
    _place(q, arm, frames, motion, centres, bounds)
    shape_body, sphere_radius, inner = arm[_SHAPE_BODY], arm[_SPHERE_RADIUS], arm[_INNER]
    box_lo, box_hi, solid, margin = arm[_BOX_LO], arm[_BOX_HI], arm[_SOLID], arm[_MARGIN]
    pair_a, pair_b, pair_start, pair_sa, pair_sb = arm[_PAIR_A], arm[_PAIR_B], arm[_PAIR_START], arm[_PAIR_SA], \
        arm[_PAIR_SB]
    sphere_start, bound_radius = arm[_SPHERE_START], arm[_BOUND_RADIUS]
    status = CLEAR
    for s in range(shape_body.shape[0]):
        if shape_body[s] == 0:
            continue
        reach2 = (bound_radius[s] + _PAD) ** 2
        for j in range(box_lo.shape[0]):
            if _box_gap(bounds, s, box_lo, box_hi, j) > reach2:
                continue  # the bounding sphere clears the box: so does every sphere inside it
            for m in range(sphere_start[s], sphere_start[s + 1]):
                if _box_gap(centres, m, box_lo, box_hi, j) > (sphere_radius[m] + _PAD) ** 2:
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
        for t in range(pair_sa.shape[0]):
            sa, sb = pair_sa[t], pair_sb[t]
            if _gap2(bounds, sa, sb) > (bound_radius[sa] + bound_radius[sb] + 2 * _PAD) ** 2:
                continue  # the bounding spheres are apart: so is every pair of spheres inside them
            for u in range(pair_start[t], pair_start[t + 1]):
                if _spheres_touch(centres, sphere_radius, pair_a[u], pair_b[u]):
                    status = UNKNOWN
                    break
            if status == UNKNOWN:
                break
    if status == UNKNOWN:
        _place_shapes(arm, frames, placed)
        if _inner_certain(arm, placed, balls):
            return CERTAIN
    return status


@njit(cache=True, nogil=True)
def verdict_buffers(arm: Arm, dof: int) -> tuple[Array, Array, Array, Array, Array, Array]:
    """Work buffers of `config_verdict`: frames, one joint's motion, placed shapes, sphere and ball centres,
    and the shapes' bounding centres."""
    shapes = arm[_SHAPE_BODY].shape[0]
    frames, placed = np.zeros((dof + 1, 4, 4)), np.zeros((shapes, 4, 4))
    frames[0] = arm[_BASE]
    frames[:, 3, 3] = 1.0  # `_place` leaves the last rows as they are
    placed[:, 3, 3] = 1.0
    centres, balls = np.empty((arm[_SPHERE_SHAPE].shape[0], 3)), np.empty((max(1, arm[_BALL_RADIUS].shape[0]), 3))
    return frames, np.empty((4, 4)), placed, centres, balls, np.empty((shapes, 3))


@njit(cache=True, nogil=True)
def sphere_stage(qs: Array, arm: Arm) -> NDArray[np.int8]:
    """(n,) `CLEAR`, `CERTAIN` or `UNKNOWN` for every configuration of `qs`. Each joint's motion is
    a[i] + f b[i] + g c[i] (f, g = sin, cos of a turn; q, 0 of a slide); body 0 is the base and its
    shapes are not tested against the scene here."""
    frames, motion, placed, centres, balls, bounds = verdict_buffers(arm, qs.shape[1])
    out = np.zeros(qs.shape[0], dtype=np.int8)
    for k in range(qs.shape[0]):
        out[k] = config_verdict(qs[k], arm, frames, motion, placed, centres, balls, bounds)
    return out


@njit(cache=True, nogil=True)
def _world_box(placed: Array, s: int, centre: Array, half: Array, lo: Array, hi: Array) -> None:
    """The world box of shape s's box `centre ± half` placed at placed[s]: |R| half about its placed
    centre (into lo[s], hi[s])."""
    for d in range(3):
        x = placed[s, d, 0] * centre[s, 0] + placed[s, d, 1] * centre[s, 1] + placed[s, d, 2] * centre[s, 2] \
            + placed[s, d, 3]
        h = abs(placed[s, d, 0]) * half[s, 0] + abs(placed[s, d, 1]) * half[s, 1] + abs(placed[s, d, 2]) * half[s, 2]
        lo[s, d], hi[s, d] = x - h - _PAD, x + h + _PAD


@njit(cache=True, nogil=True)
def _boxes_meet(a_lo: Array, a_hi: Array, i: int, b_lo: Array, b_hi: Array, j: int) -> bool:
    """Whether box i of (a_lo, a_hi) and box j of (b_lo, b_hi) overlap (touching counts)."""
    for d in range(3):  # noqa: SIM110 - numba compiles this loop; `all` over a generator it does not
        if a_lo[i, d] > b_hi[j, d] or a_hi[i, d] < b_lo[j, d]:
            return False
    return True


@njit(cache=True, nogil=True)
def most_tests(arm: Arm) -> int:
    """Room for the FCL tests `tests_of` lists for one configuration, at most: each shape against each scene
    piece, and each self pair."""
    most: int = arm[_SHAPE_BODY].shape[0] * arm[_BOX_LO].shape[0] + arm[_PAIR_SA].shape[0]
    return most


@njit(cache=True, nogil=True)
def tests_of(
    k: int, here: Array, arm: Arm, centres: Array, wlo: Array, whi: Array, cfg: Index, one: Index, other: Index,
    found: int,
) -> int:
    """Append configuration k's FCL tests to (cfg, one, other) from `found` (which they must have room
    for: `most_tests` more), given its shapes' world frames `here` and sphere centres
    `centres` as `config_verdict` left them; the new count. A test is made where the two world boxes meet and
    some of their spheres touch; scene pieces first, shape by shape, then the self pairs."""
    shape_body, shape_center, shape_half = arm[_SHAPE_BODY], arm[_SHAPE_CENTER], arm[_SHAPE_HALF]
    sphere_radius, box_lo, box_hi, sphere_start = arm[_SPHERE_RADIUS], arm[_BOX_LO], arm[_BOX_HI], arm[_SPHERE_START]
    pair_a, pair_b, pair_start, pair_sa, pair_sb = arm[_PAIR_A], arm[_PAIR_B], arm[_PAIR_START], arm[_PAIR_SA], \
        arm[_PAIR_SB]
    shapes = shape_body.shape[0]
    for s in range(shapes):
        _world_box(here, s, shape_center, shape_half, wlo, whi)
    for s in range(shapes):
        if shape_body[s] == 0:
            continue
        for j in range(box_lo.shape[0]):
            if not _boxes_meet(wlo, whi, s, box_lo, box_hi, j):
                continue
            for m in range(sphere_start[s], sphere_start[s + 1]):
                if _box_gap(centres, m, box_lo, box_hi, j) <= (sphere_radius[m] + _PAD) ** 2:
                    cfg[found], one[found], other[found] = k, s, -1 - j
                    found += 1
                    break
    for t in range(pair_sa.shape[0]):
        sa, sb = pair_sa[t], pair_sb[t]
        if not _boxes_meet(wlo, whi, sa, wlo, whi, sb):
            continue
        for u in range(pair_start[t], pair_start[t + 1]):
            if _spheres_touch(centres, sphere_radius, pair_a[u], pair_b[u]):
                cfg[found], one[found], other[found] = k, sa, sb
                found += 1
                break
    return found


@njit(cache=True, nogil=True)
def exact_tests(qs: Array, arm: Arm) -> tuple[NDArray[np.bool_], Array, Index, Index, Index]:
    """What FCL must decide for every configuration of `qs`: (whether it certainly collides, its
    shapes' world frames (n, shapes, 4, 4), and the tests, grouped by configuration in order: rows
    (configuration, shape, other) where other ≥ 0 is another shape and other < 0 is scene piece
    −1 − other: `tests_of`). A configuration the spheres clear has none."""
    n, shapes = qs.shape[0], arm[_SHAPE_BODY].shape[0]
    frames, motion, _, centres, balls, bounds = verdict_buffers(arm, qs.shape[1])
    certain = np.zeros(n, dtype=np.bool_)
    placed = np.zeros((n, shapes, 4, 4))
    placed[:, :, 3, 3] = 1.0  # `_place` fills the other rows
    cap = n * most_tests(arm)
    cfg, one, other = np.empty(cap, dtype=np.intp), np.empty(cap, dtype=np.intp), np.empty(cap, dtype=np.intp)
    wlo, whi = np.empty((shapes, 3)), np.empty((shapes, 3))
    found = 0
    for k in range(n):
        status = config_verdict(qs[k], arm, frames, motion, placed[k], centres, balls, bounds)
        if status != UNKNOWN:
            certain[k] = status == CERTAIN
            continue
        found = tests_of(k, placed[k], arm, centres, wlo, whi, cfg, one, other, found)
    return certain, placed, cfg[:found].copy(), one[:found].copy(), other[:found].copy()
