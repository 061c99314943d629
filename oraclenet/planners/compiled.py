"""A rollout's steps compiled, where the robot's checks are compiled kernels (the point robot and the
planar arms in scenes with an exact cross-section).

A rollout's step is a network pass, one step check, perhaps a repair, and a few lines of bookkeeping,
and in Python the calls between them cost more than the arithmetic. `compiled_advance` gives
`rollout_many` a piece that runs whole steps back to back in one compiled loop: the proposals, their
checks, the repair of every refused one from its query's drawn repair steps (`RepairDraws`, in the
order `repair_steps` would take them), and the joins, until a query's heads join, a most, or a step
it cannot run as the rollout would (repair off, or too few repair steps drawn), which the rollout then
runs itself. It is offered only where its kernels are what the rollout would call: an MLP, and at most
`FEW_ROWS` branches (more take float32 matrix products).

It calls the very kernels the checker's own calls run: `oraclenet.learning.perceptron`'s pass, the
c-space's wrap, and the robot's checks (`oraclenet.geometry.capsules` for a disc, `.chains` for an arm),
so a rollout decides every step exactly as it does without it. `oraclenet.planners.smoothing` compiles
rewiring and the shortcuts over the same checks (`robot_kernel_args`, `valid_kernel`, `motion_free_kernel`).

numba keys a cached kernel on its own file alone: `_advance` compiles those modules' kernels into
itself, and its cache does not notice when one of them changes. `make run` and `make test` clear the
package's kernel caches whenever a kernel module changes (`oraclenet.kernels.clear_kernel_caches`);
elsewhere, clear them after such a change, or a checkout runs the old kernel, or fails on its arrays.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from oraclenet.collision.checker import CollisionChecker
from oraclenet.geometry.capsules import capsule_kernel, steps_blocked_kernel
from oraclenet.geometry.chains import chain_hits_kernel, chain_motion_hit_at, chain_motions_kernel
from oraclenet.geometry.space import TWO_PI
from oraclenet.learning.network import NumpyPolicy
from oraclenet.learning.perceptron import FEW_ROWS, perceptron_kernel
from oraclenet.planners.rollout import Advance, AdvanceRun, RepairDraws
from oraclenet.robots.planar_arm import PlanarArmModel
from oraclenet.robots.point import PointRobotModel

__all__ = ["REPAIR_CHECKS", "compiled_advance", "motion_free_kernel", "robot_kernel_args", "valid_kernel"]

Array = NDArray[np.float64]
Array32 = NDArray[np.float32]
Mask = NDArray[np.bool_]
# Repair checks an advance call makes at most (two a candidate: 64 candidates; it ends with the step it
# reaches this in), so that the deadline is looked at within a few hundred µs on a map whose proposals
# keep being refused.
REPAIR_CHECKS = 128


def compiled_advance(policy: NumpyPolicy, checker: CollisionChecker, min_step: float = 0.0) -> Advance | None:
    """The compiled advance of `policy`'s rollouts over `checker` (its steps lengthened to `min_step`, as
    `NumpyPolicy.stepper`'s), or None where the rollout's own calls are not these kernels (an LSTM, a
    robot or scene that FCL checks, nothing to hit)."""
    network = policy.compiled_pass()
    robot_args = robot_kernel_args(checker)
    if network is None or robot_args is None or not checker.compiled_steps:
        return None
    weights, n_lo, n_half, n_continuous = network
    space = checker.space
    net = (weights.w0, weights.b0, weights.wh, weights.bh, weights.head_w, weights.head_b, n_lo, n_half,
           n_continuous, policy.network.goal_offset, float(policy.norm.step), float(min_step))
    bounds = (space.lo, space.hi, np.asarray(space.continuous, dtype=np.bool_), bool(space.wraps))
    fixed: tuple[Any, ...] = (*net, *bounds, *robot_args)  # `_advance`'s arguments after the step's own

    def advance(heads: Array, queries: NDArray[np.intp], most: int, draws: RepairDraws, tries: int,
                one_way: bool = False, join_first: bool = False) -> AdvanceRun | None:
        rows, dof = heads.shape
        if rows > FEW_ROWS or rows % 2 or most < 1:
            return None
        moves = np.empty((most, rows, dof))
        moved = np.empty((most, rows), dtype=np.bool_)
        repaired = np.zeros((most, rows), dtype=np.bool_)
        joined = np.zeros(rows // 2, dtype=np.bool_)
        short = np.zeros(rows // 2, dtype=np.bool_)
        checks = np.zeros(1, dtype=np.int64)
        ran = _advance(np.ascontiguousarray(heads, dtype=np.float64), np.asarray(queries, dtype=np.int64), most,
                       tries, REPAIR_CHECKS, one_way, join_first, moves, moved, repaired, joined, short, checks,
                       draws.steps,
                       draws.first, draws.last, *fixed)
        # the step checks count as the checker's would (`steps_are_free`: two a step, the joins checked
        # with them, and a repair candidate), the re-checked joins one a check; one way, only the
        # searching branch steps, and its join to the goal is a motion check after the step (one)
        pairs = rows // 2
        checker.checks += ran * (2 * pairs + pairs if one_way else 2 * (rows + pairs)) + int(checks[0])
        return AdvanceRun(ran, moves[:ran], moved[:ran], repaired[:ran], joined, short)

    return advance


def robot_kernel_args(checker: CollisionChecker) -> tuple[Any, ...] | None:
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
def valid_kernel(
    q: Array, lo: Array, hi: Array,
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    radius: float, base_x: float, base_y: float, lengths: Array, half_widths: Array, capsule: bool, arm: bool,
) -> bool:
    """`CollisionChecker.are_valid` of one configuration: within bounds and free."""
    for d in range(len(q)):
        if not (lo[d] <= q[d] <= hi[d]):
            return False
    if arm:
        return not chain_hits_kernel(vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y, lengths,
                                     half_widths, capsule, q)
    return not capsule_kernel(vertices, normals, extents, box_lo, box_hi, circles, q[0], q[1], q[0], q[1], radius)


@njit(cache=True, nogil=True)
def motion_free_kernel(
    p: Array, q: Array, a: Array, b: Array, hit: Mask, lo: Array, hi: Array, continuous: Mask,
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    radius: float, base_x: float, base_y: float, lengths: Array, half_widths: Array, capsule: bool, arm: bool,
    resolution: float,
) -> bool:
    """`CollisionChecker.motion_is_free(p, q)`, both ends valid (`a`, `b`, `hit`: scratch)."""
    if not arm:
        return not capsule_kernel(vertices, normals, extents, box_lo, box_hi, circles, p[0], p[1], q[0], q[1], radius)
    a[0] = p
    b[0] = q
    hit[0] = False
    chain_motions_kernel(vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y, lengths, half_widths,
                         capsule, a, b, resolution, lo, hi, continuous, False, hit)
    return not hit[0]


@njit(cache=True, nogil=True)
def _one_way_proposals(
    x: Array, n_lo: Array, n_half: Array, n_continuous: Mask, goal_offset: bool, w0: Array32, b0: Array32,
    wh: Array32, bh: Array32, head_w: Array32, head_b: Array32, step: float, min_step: float,
) -> Array:
    """`_advance`'s proposals of a one-way step: each pair's first row's network step toward its goal
    (the second row, which stays: it takes no pass)."""
    pairs, dof = len(x) // 2, x.shape[1]
    ahead = np.empty((pairs, dof))
    goal = np.empty((pairs, dof))
    for k in range(pairs):
        ahead[k] = x[2 * k]
        goal[k] = x[2 * k + 1]
    stepped = perceptron_kernel(ahead, goal, n_lo, n_half, n_continuous, goal_offset, w0, b0, wh, bh, head_w, head_b,
                                step, min_step)
    proposals = np.empty_like(x)
    for k in range(pairs):
        proposals[2 * k] = stepped[k]
        proposals[2 * k + 1] = goal[k]
    return proposals


@njit(cache=True, nogil=True)
def _one_way_checks(
    x: Array, proposals: Array, a: Array, b: Array, blocked: Mask, hints: Array, delta: Array, q: Array,
    lo: Array, hi: Array, continuous: Mask,
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    radius: float, base_x: float, base_y: float, lengths: Array, half_widths: Array, capsule: bool, arm: bool,
    resolution: float,
) -> None:
    """`_advance`'s checks of a one-way step into `blocked` (rows, then joins), as its two-way checks
    decide them, of the searching rows alone: each pair's first row's step (`a`, `b` hold every row's),
    and its join to the goal (the second row, which stays, and is not blocked)."""
    rows = len(x)
    pairs = rows // 2
    moving_a = np.empty((pairs, a.shape[1]))
    moving_b = np.empty((pairs, a.shape[1]))
    for k in range(pairs):
        moving_a[k] = a[2 * k]
        moving_b[k] = b[2 * k]
        blocked[2 * k + 1] = False
    if arm:
        stepped = np.zeros(pairs, dtype=np.bool_)
        chain_motions_kernel(vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y, lengths,
                             half_widths, capsule, moving_a, moving_b, resolution, lo, hi, continuous, True, stepped)
        for k in range(pairs):
            blocked[2 * k] = stepped[k]
            blocked[rows + k] = True  # a repaired branch's join is checked after, from its new head
            if not stepped[k]:
                at = chain_motion_hit_at(vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y,
                                         lengths, half_widths, capsule, a[rows + k], b[rows + k], resolution, lo, hi,
                                         continuous, delta, q, hints[k])
                blocked[rows + k] = at >= 0.0
                if at >= 0.0:
                    hints[k] = at
        return
    both_a = np.concatenate((moving_a, a[rows:]))
    both_b = np.concatenate((moving_b, b[rows:]))
    hit = np.ones(2 * pairs, dtype=np.bool_)
    steps_blocked_kernel(vertices, normals, extents, box_lo, box_hi, circles, both_a, both_b, lo, hi, radius, hit)
    for k in range(pairs):
        blocked[2 * k] = hit[k]
        blocked[rows + k] = hit[pairs + k]


@njit(cache=True, nogil=True)
def _heads_join(
    x: Array, k: int, hints: Array, delta: Array, q: Array, a1: Array, b1: Array, hit: Mask, lo: Array, hi: Array,
    continuous: Mask, vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array,
    circles: Array, radius: float, base_x: float, base_y: float, lengths: Array, half_widths: Array,
    capsule: bool, arm: bool, resolution: float,
) -> bool:
    """Whether one free motion joins pair k's heads (rows 2k and 2k + 1 of `x`). An arm's is tested first
    where the pair's last join was blocked (`hints[k]`, a fraction of it; −1.0 for none), which it
    updates: the heads move a step at a time, and so, mostly, does what lies between them."""
    if arm:
        at = chain_motion_hit_at(vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y, lengths,
                                 half_widths, capsule, x[2 * k], x[2 * k + 1], resolution, lo, hi, continuous, delta,
                                 q, hints[k])
        if at >= 0.0:
            hints[k] = at
        return at < 0.0
    return motion_free_kernel(x[2 * k], x[2 * k + 1], a1, b1, hit, lo, hi, continuous, vertices, normals, extents,
                              box_lo, box_hi, circles, radius, base_x, base_y, lengths, half_widths, capsule, arm,
                              resolution)


@njit(cache=True, nogil=True)
def _advance(
    heads: Array, queries: NDArray[np.int64], most: int, tries: int, repair_checks: int, one_way: bool,
    join_first: bool, moves: Array, moved: Mask,
    repaired: Mask, joined: Mask, short: Mask, checks: NDArray[np.int64],
    draws: Array, first: NDArray[np.int64], last: NDArray[np.int64],
    w0: Array32, b0: Array32, wh: Array32, bh: Array32, head_w: Array32, head_b: Array32, n_lo: Array, n_half: Array,
    n_continuous: Mask, goal_offset: bool, step: float, min_step: float,
    lo: Array, hi: Array, continuous: Mask, wraps: bool,
    vertices: Array, normals: Array, extents: Array, box_lo: Array, box_hi: Array, circles: Array,
    radius: float, base_x: float, base_y: float, lengths: Array, half_widths: Array, capsule: bool, arm: bool,
    resolution: float,
) -> int:
    """Whole steps of `rollout_many` from `heads` (rows in pairs, pair k of query `queries[k]`): how many
    it ran. A refused proposal is repaired as `repair_steps` does (rounds over the refused rows in
    order, each round one candidate a row, from its query's `draws[first:last]`), `tries` candidates
    at most (0: no repair, and the step is not run). A step that would need more draws than a query
    holds is not run either (`short`). `checks[0]` counts the repairs' checks and the joins re-checked.
    `one_way`: each pair's second row is its query's goal, which stays where it is; the first aims at it
    (the one-way rollout, `RolloutSettings.bidirectional` off). `join_first`: each pair's rows are
    first checked for a join (a rollout's direct motion, start to goal); where one joins, no step runs
    (0), and `joined` says which (counted in `checks[0]`, a check a pair)."""
    rows, dof = heads.shape
    pairs = rows // 2
    x = heads.copy()
    aims = np.empty_like(x)
    a = np.empty((rows + pairs, dof))
    b = np.empty((rows + pairs, dof))
    blocked = np.empty(rows + pairs, dtype=np.bool_)
    taken = np.empty(rows, dtype=np.bool_)
    found = np.empty(rows, dtype=np.bool_)
    used = np.empty(pairs, dtype=np.int64)  # each pair's query's draws used in this step
    candidate = np.empty(dof)
    a1 = np.empty((1, dof))
    b1 = np.empty((1, dof))
    hit = np.empty(1, dtype=np.bool_)
    hints = np.full(pairs, -1.0)  # where each pair's join was last blocked, as a fraction of it
    delta = np.empty(dof)
    q = np.empty(dof)
    repair_made = 0
    if join_first:
        met = False
        for k in range(pairs):
            joined[k] = _heads_join(x, k, hints, delta, q, a1, b1, hit, lo, hi, continuous, vertices, normals, extents,
                                    box_lo, box_hi, circles, radius, base_x, base_y, lengths, half_widths, capsule, arm,
                                    resolution)
            met = met or joined[k]
        checks[0] += pairs
        if met:
            return 0
    for s in range(most):
        if one_way:
            proposals = _one_way_proposals(x, n_lo, n_half, n_continuous, goal_offset, w0, b0, wh, bh, head_w,
                                           head_b, step, min_step)
        else:
            for i in range(rows):
                aims[i] = x[i ^ 1]  # each branch aims at the other's head
            proposals = perceptron_kernel(x, aims, n_lo, n_half, n_continuous, goal_offset, w0, b0, wh, bh, head_w,
                                          head_b, step, min_step)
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
        if one_way:
            _one_way_checks(x, proposals, a, b, blocked, hints, delta, q, lo, hi, continuous, vertices, normals,
                            extents, box_lo, box_hi, circles, radius, base_x, base_y, lengths, half_widths, capsule,
                            arm, resolution)
        elif arm:
            # An arm's joins apart, only where both proposals were taken (so both ends are valid), each
            # tested first where the pair's last join was blocked (`chain_motion_hit_at`): the heads
            # move a step at a time, and so, mostly, does what lies between them.
            blocked[:] = False
            chain_motions_kernel(vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y, lengths,
                                 half_widths, capsule, a[:rows], b[:rows], resolution, lo, hi, continuous, True,
                                 blocked[:rows])
            for k in range(pairs):
                blocked[rows + k] = True  # a repaired pair's join is checked below, from its new heads
                if not (blocked[2 * k] or blocked[2 * k + 1]):
                    at = chain_motion_hit_at(vertices, normals, extents, box_lo, box_hi, circles, base_x, base_y,
                                             lengths, half_widths, capsule, a[rows + k], b[rows + k], resolution,
                                             lo, hi, continuous, delta, q, hints[k])
                    blocked[rows + k] = at >= 0.0
                    if at >= 0.0:
                        hints[k] = at
        else:
            blocked[:] = True
            steps_blocked_kernel(vertices, normals, extents, box_lo, box_hi, circles, a, b, lo, hi, radius, blocked)
        every = True
        for i in range(rows):
            taken[i] = not blocked[i]
            found[i] = taken[i]
            every = every and taken[i]
        made = 0
        if not every:
            if tries == 0:
                return s
            used[:] = 0
            for _ in range(tries):  # repair_steps' rounds: every row still looking tries one candidate
                looking = False
                for i in range(rows):
                    if found[i]:
                        continue
                    looking = True
                    k = i // 2
                    # both rows of a pair draw from their query's steps; a pair sits at index k
                    at = first[queries[k]] + used[k]
                    if at >= last[queries[k]]:
                        short[k] = True
                        return s
                    used[k] += 1
                    for d in range(dof):
                        candidate[d] = x[i, d] + draws[queries[k], at, d]
                        if wraps and continuous[d]:
                            candidate[d] = lo[d] + (candidate[d] - lo[d]) % TWO_PI
                    made += 2  # a repair candidate is a step: `repair_steps` checks it with `steps_are_free`
                    if valid_kernel(candidate, lo, hi, vertices, normals, extents, box_lo, box_hi, circles, radius,
                                    base_x, base_y, lengths, half_widths, capsule, arm) and motion_free_kernel(
                                        x[i], candidate, a1, b1, hit, lo, hi, continuous, vertices, normals, extents,
                                        box_lo, box_hi, circles, radius, base_x, base_y, lengths, half_widths, capsule,
                                        arm, resolution):
                        found[i] = True
                        proposals[i] = candidate
                if not looking:
                    break
            for k in range(pairs):
                first[queries[k]] += used[k]
        for i in range(rows):
            moved[s, i] = found[i]
            repaired[s, i] = not taken[i]
            if found[i]:
                x[i] = proposals[i]
        met = False
        for k in range(pairs):
            if taken[2 * k] and taken[2 * k + 1]:
                joined[k] = not blocked[rows + k]
                met = met or joined[k]
                continue
            if not one_way:  # one way, a query's join is one check a step however its step went
                made += 1
            # a repaired pair's join is checked from its new heads
            joined[k] = _heads_join(x, k, hints, delta, q, a1, b1, hit, lo, hi, continuous, vertices, normals, extents,
                                    box_lo, box_hi, circles, radius, base_x, base_y, lengths, half_widths, capsule, arm,
                                    resolution)
            met = met or joined[k]
        checks[0] += made
        repair_made += made
        moves[s] = x
        if met or repair_made >= repair_checks:
            return s + 1
    return most


