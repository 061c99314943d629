"""The planner's hot loops compiled, where the robot's checks are compiled kernels: a rollout's usual
steps, rewiring, and the shortcuts.

**Advance.** Most steps of a rollout on a map the network knows take every proposal, and no branch
meets the other: each such step is a network pass, one step check and a few lines of bookkeeping, and
in Python the calls between them cost more than the arithmetic. `compiled_advance` gives
`rollout_many` a piece that runs such steps back to back in one compiled loop until a step where a
proposal is refused or a query's heads join (or a most), and hands every step's proposals back. The
last step it ran, the one that stopped it, is then handled by the rollout as any other: repairs and
endings stay in Python, each query's random draws with them. It is offered only where its kernels are
what the rollout would call: an MLP, and at most `FEW_ROWS` branches (more take float32 matrix
products).

**Rewire.** `compiled_rewire` is `oraclenet.geometry.paths.rewire_many`'s exhaustive pass on one path
(from each kept node, the farthest node it reaches directly), each motion checked as it comes, in one
compiled loop of at most `REWIRE_CHECKS` checks a call, between which the deadline is looked at.

**Shortcuts.** `compiled_shortcut` is `oraclenet.geometry.paths.shortcut_many`'s rounds on one path: the
same draws of the path's generator (drawn at once: nothing else draws from it), the same cuts
(`oraclenet.geometry.cuts`), and of each round's free cuts the one that saves the most. It checks a
round's cuts from the largest saving down and stops at the first free one, which is the cut the
batched round takes, so the path is the same and most rounds check one cut, not eight.

All three call the very kernels the checker's own calls run: `oraclenet.learning.perceptron`'s pass,
the c-space's wrap, and the robot's checks (`oraclenet.geometry.capsules` for a disc, `.chains` for an
arm), so a rollout decides every step exactly as it does without them, and a rewired or shortened path
is the same path.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from oraclenet.collision.checker import CollisionChecker
from oraclenet.geometry.capsules import capsule_kernel, steps_blocked_kernel
from oraclenet.geometry.chains import chain_hits_kernel, chain_motions_kernel
from oraclenet.geometry.cuts import cut_candidates_kernel
from oraclenet.geometry.paths import ROUND_CUTS, Deadline, Shortcuts
from oraclenet.geometry.space import TWO_PI
from oraclenet.learning.network import NumpyPolicy
from oraclenet.learning.perceptron import FEW_ROWS, perceptron_kernel
from oraclenet.planners.rollout import Advance
from oraclenet.robots.planar_arm import PlanarArmModel
from oraclenet.robots.point import PointRobotModel

__all__ = ["REWIRE_CHECKS", "compiled_advance", "compiled_rewire", "compiled_shortcut"]

Array = NDArray[np.float64]
Array32 = NDArray[np.float32]
Mask = NDArray[np.bool_]
Rewire = Callable[[Array, Deadline], Array]  # (path, out of time?) -> the path rewired
Shortcut = Callable[[Array, Shortcuts, np.random.Generator], Array]  # (path, budget, its generator) -> shorter
# Motions a `compiled_rewire` call checks at most before the deadline is looked at again (a few dozen µs).
REWIRE_CHECKS = 64


def compiled_advance(policy: NumpyPolicy, checker: CollisionChecker) -> Advance | None:
    """The compiled advance of `policy`'s rollouts over `checker`, or None where the rollout's own calls
    are not these kernels (an LSTM, a robot or scene that FCL checks, nothing to hit)."""
    network = policy.compiled_pass()
    robot_args = _robot_args(checker)
    if network is None or robot_args is None or not checker.compiled_steps:
        return None
    weights, n_lo, n_half, n_continuous = network
    space = checker.space
    net = (weights.w0, weights.b0, weights.wh, weights.bh, weights.head_w, weights.head_b, n_lo, n_half,
           n_continuous, policy.network.goal_offset, float(policy.norm.step))
    bounds = (space.lo, space.hi, np.asarray(space.continuous, dtype=np.bool_), bool(space.wraps))
    fixed: tuple[Any, ...] = (*net, *bounds, *robot_args)  # `_advance`'s arguments after the step's own

    def advance(heads: Array, most: int) -> tuple[Array, Mask, Mask] | None:
        rows, dof = heads.shape
        if rows > FEW_ROWS or rows % 2 or most < 1:
            return None
        moves = np.empty((most, rows, dof))
        taken = np.empty(rows, dtype=np.bool_)
        joined = np.empty(rows // 2, dtype=np.bool_)
        ran = _advance(np.ascontiguousarray(heads, dtype=np.float64), most, moves, taken, joined, *fixed)
        checker.checks += ran * 2 * (rows + rows // 2)  # as the step checks they stand for count
        return moves[:ran], taken, joined

    return advance


def compiled_rewire(checker: CollisionChecker) -> Rewire | None:
    """`rewire_many` of one path over `checker`'s motion check in compiled loops, or None where that
    check is not a compiled kernel (FCL, nothing to hit)."""
    robot_args = _robot_args(checker)
    if robot_args is None or not (checker.sweeps or checker.compiled_motions):
        return None
    space = checker.space
    fixed: tuple[Any, ...] = (space.lo, space.hi, np.asarray(space.continuous, dtype=np.bool_), *robot_args)

    def rewire(path: Array, out_of_time: Deadline) -> Array:
        n = len(path)
        if n <= 2:
            return path.copy()
        path = np.ascontiguousarray(path, dtype=np.float64)
        kept = np.zeros(n, dtype=np.int64)
        state = np.array([1, n - 1, 0], dtype=np.int64)  # kept nodes, next candidate, checks made
        took = 0.0
        while True:
            if out_of_time(2 * took):  # keep the rest of the path as it was (still valid)
                last = int(kept[state[0] - 1])
                partly: Array = path[np.concatenate([kept[: state[0]], np.arange(last + 1, n)])]
                return partly
            began = time.perf_counter()
            before = int(state[2])
            done = _rewire(path, kept, state, REWIRE_CHECKS, *fixed)
            checker.checks += int(state[2]) - before
            took = time.perf_counter() - began
            if done:
                return path[kept[: state[0]]]

    return rewire


def compiled_shortcut(checker: CollisionChecker) -> Shortcut | None:
    """`shortcut_many` of one path over `checker`'s segment check in compiled loops (the same path, short
    of the time budget), or None where that check is not a compiled kernel (FCL, nothing to hit). The
    result is not tidied (`oraclenet.geometry.paths.tidy`)."""
    robot_args = _robot_args(checker)
    if robot_args is None or not (checker.sweeps or checker.compiled_motions):
        return None
    space = checker.space
    fixed: tuple[Any, ...] = (space.lo, space.hi, np.asarray(space.continuous, dtype=np.bool_), *robot_args)

    def shortcut(path: Array, budget: Shortcuts, rng: np.random.Generator) -> Array:
        n, dof = path.shape
        if n < 3 or budget.attempts <= 0:
            return path.copy()
        deadline = time.perf_counter() + budget.time_s
        draws = rng.random((budget.attempts, 4))  # what the rounds would draw, in the order they draw it
        buffer = np.empty((n + budget.attempts, dof))  # a cut adds a point at most
        buffer[:n] = path
        state = np.array([n, 0, 0, 1, 0], dtype=np.int64)  # points, tries, misses, next round's cuts, checks
        took = 0.0
        while True:
            began = time.perf_counter()
            if began + 2 * took > deadline:  # a call that would end past the budget does not start
                break
            before = int(state[4])
            done = _shortcut(buffer, state, draws, budget.patience, REWIRE_CHECKS, *fixed)
            checker.checks += int(state[4]) - before
            took = time.perf_counter() - began
            if done:
                break
        out: Array = buffer[: state[0]].copy()
        return out

    return shortcut


def _robot_args(checker: CollisionChecker) -> tuple[Any, ...] | None:
    """The robot's compiled-check arguments (`StepKernel`) as the kernels here take them, or None."""
    robot = checker.robot
    if checker.nothing_to_hit or not isinstance(robot, PointRobotModel | PlanarArmModel):
        return None
    kernel = robot.step_kernel(checker.scene)
    if kernel is None:
        return None
    empty = np.zeros(0)
    arm = kernel.lengths is not None
    lengths = kernel.lengths if kernel.lengths is not None else empty
    half_widths = kernel.half_widths if kernel.half_widths is not None else empty
    return (*kernel.footprint.kernel_arrays, float(kernel.radius), float(kernel.base[0]), float(kernel.base[1]),
            lengths, half_widths, bool(kernel.capsule), arm, float(checker.resolution))


@njit(cache=True, nogil=True)
def _advance(
    heads: Array, most: int, moves: Array, taken: Mask, joined: Mask,
    w0: Array32, b0: Array32, wh: Array32, bh: Array32, head_w: Array32, head_b: Array32, n_lo: Array, n_half: Array,
    n_continuous: Mask, goal_offset: bool, step: float,
    lo: Array, hi: Array, continuous: Mask, wraps: bool,
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    radius: float, base_x: float, base_y: float, lengths: Array, half_widths: Array, capsule: bool, arm: bool,
    resolution: float,
) -> int:
    rows, dof = heads.shape
    pairs = rows // 2
    x = heads.copy()
    aims = np.empty_like(x)
    a = np.empty((rows + pairs, dof))
    b = np.empty((rows + pairs, dof))
    blocked = np.empty(rows + pairs, dtype=np.bool_)
    for s in range(most):
        for i in range(rows):
            aims[i] = x[i ^ 1]  # each branch aims at the other's head
        proposals = perceptron_kernel(x, aims, n_lo, n_half, n_continuous, goal_offset, w0, b0, wh, bh, head_w,
                                      head_b, step)
        if wraps:  # ConfigurationSpace.wrap
            for i in range(rows):
                for d in range(dof):
                    if continuous[d]:
                        proposals[i, d] = lo[d] + (proposals[i, d] - lo[d]) % TWO_PI
        # the proposals' steps, then each query's join of its two proposals (start branch's to goal's)
        for i in range(rows):
            a[i] = x[i]
            b[i] = proposals[i]
        for k in range(pairs):
            a[rows + k] = proposals[2 * k]
            b[rows + k] = proposals[2 * k + 1]
        if arm:
            blocked[:] = False
            chain_motions_kernel(vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y, lengths,
                                 half_widths, capsule, a, b, resolution, lo, hi, continuous, True, blocked)
        else:
            blocked[:] = True
            steps_blocked_kernel(vertices, normals, extents, box_lo, box_hi, circles, a, b, lo, hi, radius, blocked)
        every = True
        for i in range(rows):
            taken[i] = not blocked[i]
            every = every and taken[i]
        met = False
        for k in range(pairs):
            joined[k] = taken[2 * k] and taken[2 * k + 1] and not blocked[rows + k]
            met = met or joined[k]
        moves[s] = proposals
        if not every or met:
            return s + 1
        x[:] = proposals
    return most


@njit(cache=True, nogil=True)
def _rewire(
    path: Array, kept: NDArray[np.int64], state: NDArray[np.int64], checks: int,
    lo: Array, hi: Array, continuous: Mask,
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    radius: float, base_x: float, base_y: float, lengths: Array, half_widths: Array, capsule: bool, arm: bool,
    resolution: float,
) -> bool:
    """Go on with the exhaustive pass from `state` (kept nodes so far, the kept node's next candidate,
    checks made), at most `checks` motion checks; whether the path's end was reached."""
    n, dof = path.shape
    a = np.empty((1, dof))
    b = np.empty((1, dof))
    hit = np.empty(1, dtype=np.bool_)
    used = 0
    while True:
        k = kept[state[0] - 1]
        if k == n - 1:
            return True
        j = state[1]
        while j >= k + 2:  # farthest first; the successor is reached anyway
            if used >= checks:
                state[1] = j
                return False
            used += 1
            state[2] += 1
            if arm:
                a[0] = path[k]
                b[0] = path[j]
                hit[0] = False
                chain_motions_kernel(vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y, lengths,
                                     half_widths, capsule, a, b, resolution, lo, hi, continuous, False, hit)
                blocked = hit[0]
            else:
                blocked = capsule_kernel(vertices, normals, extents, box_lo, box_hi, circles, path[k, 0], path[k, 1],
                                         path[j, 0], path[j, 1], radius)
            if not blocked:
                break
            j -= 1
        kept[state[0]] = j if j >= k + 2 else k + 1
        state[0] += 1
        state[1] = n - 1


@njit(cache=True, nogil=True)
def _segment_free(
    p: Array, q: Array, a: Array, b: Array, hit: Mask, lo: Array, hi: Array, continuous: Mask,
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    radius: float, base_x: float, base_y: float, lengths: Array, half_widths: Array, capsule: bool, arm: bool,
    resolution: float,
) -> bool:
    """`CollisionChecker.segment_is_free(p, q)`: both ends within bounds and free, and the motion."""
    for d in range(len(p)):
        if not (lo[d] <= p[d] <= hi[d] and lo[d] <= q[d] <= hi[d]):
            return False
    if not arm:  # one capsule holds both end discs
        return not capsule_kernel(vertices, normals, extents, box_lo, box_hi, circles, p[0], p[1], q[0], q[1], radius)
    for end in (p, q):
        if chain_hits_kernel(vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y, lengths,
                             half_widths, capsule, end):
            return False
    a[0] = p
    b[0] = q
    hit[0] = False
    chain_motions_kernel(vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y, lengths, half_widths,
                         capsule, a, b, resolution, lo, hi, continuous, False, hit)
    return not hit[0]


@njit(cache=True, nogil=True)
def _shortcut(
    path: Array, state: NDArray[np.int64], draws: Array, patience: int, checks: int,
    lo: Array, hi: Array, continuous: Mask,
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    radius: float, base_x: float, base_y: float, lengths: Array, half_widths: Array, capsule: bool, arm: bool,
    resolution: float,
) -> bool:
    """Go on with the rounds from `state` (points of `path` in use, tries, misses in a row, the next
    round's cuts, segment checks made), until the budget ends (whether it did) or `checks` checks."""
    dof = path.shape[1]
    attempts = len(draws)
    a = np.empty((1, dof))
    b = np.empty((1, dof))
    hit = np.empty(1, dtype=np.bool_)
    used = 0
    while True:
        n = state[0]
        if state[1] >= attempts or state[2] >= patience or n < 3:
            return True
        if used >= checks:
            return False
        k = min(state[3], attempts - state[1])
        state[3] = min(2 * state[3], ROUND_CUTS)
        first = state[1]
        state[1] += k
        ii, jj, ps, qs, saving = cut_candidates_kernel(path[:n], draws[first : first + k], lo, continuous)
        m = len(ii)
        checked = np.zeros(m, dtype=np.bool_)
        best = -1
        for _ in range(m):  # the largest saving first (the first of equals): the cut a batched round takes
            c = -1
            for t in range(m):
                if not checked[t] and (c < 0 or saving[t] > saving[c]):
                    c = t
            checked[c] = True
            free = True
            for p, q in ((ps[c], qs[c]), (path[ii[c]], ps[c]), (qs[c], path[jj[c] + 1])):
                used += 1
                state[4] += 1
                if not _segment_free(p, q, a, b, hit, lo, hi, continuous, vertices, normals, extents, box_lo, box_hi,
                                     circles, radius, base_x, base_y, lengths, half_widths, capsule, arm, resolution):
                    free = False
                    break
            if free:
                best = c
                break
        if best < 0:
            state[2] += k
            continue
        i, j = ii[best], jj[best]
        tail = path[j + 1 : n].copy()  # path[: i + 1], p, q, path[j + 1 :]
        path[i + 1] = ps[best]
        path[i + 2] = qs[best]
        path[i + 3 : i + 3 + len(tail)] = tail
        state[0] = i + 3 + len(tail)
        state[2] = 0
