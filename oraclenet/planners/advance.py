"""A rollout's usual steps in one compiled call: the network's proposals, their checks and the joins.

Most steps of a rollout on a map the network knows take every proposal, and no branch meets the
other: each such step is a network pass, one step check and a few lines of bookkeeping, and in Python
the calls between them cost more than the arithmetic. `compiled_advance` gives `rollout_many` a
piece that runs such steps back to back in one compiled loop until a step where a proposal is refused
or a query's heads join (or a most), and hands every step's proposals back. The last step it ran, the
one that stopped it, is then handled by the rollout as any other: repairs and endings stay in Python,
each query's random draws with them.

It calls the very kernels the rollout's own calls run: `oraclenet.learning.perceptron`'s pass, the
c-space's wrap, and the robot's step check (`oraclenet.geometry.capsules` for a disc, `.chains` for an
arm, joins in the same check), so a rollout decides every step exactly as it does without it.
It is offered only where those are what the rollout would call: an MLP, a robot with a compiled step
check (`StepKernel`), and at most `FEW_ROWS` branches (more take numpy's matrix products).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from oraclenet.collision.checker import CollisionChecker
from oraclenet.geometry.capsules import steps_blocked_kernel
from oraclenet.geometry.chains import chain_motions_kernel
from oraclenet.geometry.space import TWO_PI
from oraclenet.learning.network import NumpyPolicy
from oraclenet.learning.perceptron import FEW_ROWS, perceptron_kernel
from oraclenet.planners.rollout import Advance
from oraclenet.robots.planar_arm import PlanarArmModel
from oraclenet.robots.point import PointRobotModel

__all__ = ["compiled_advance"]

Array = NDArray[np.float64]
Mask = NDArray[np.bool_]


def compiled_advance(policy: NumpyPolicy, checker: CollisionChecker) -> Advance | None:
    """The compiled advance of `policy`'s rollouts over `checker`, or None where the rollout's own calls
    are not these kernels (an LSTM, a robot or scene that FCL checks, nothing to hit)."""
    network = policy.compiled_pass()
    robot = checker.robot
    if network is None or checker.nothing_to_hit or not checker.compiled_steps:
        return None
    if not isinstance(robot, PointRobotModel | PlanarArmModel):
        return None
    kernel = robot.step_kernel(checker.scene)
    if kernel is None:
        return None
    weights, n_lo, n_half, n_continuous = network
    space = checker.space
    arm = kernel.lengths is not None
    empty = np.zeros(0)
    lengths = kernel.lengths if kernel.lengths is not None else empty
    half_widths = kernel.half_widths if kernel.half_widths is not None else empty
    net = (weights.w0, weights.b0, weights.wh, weights.bh, weights.head_w, weights.head_b, n_lo, n_half,
           n_continuous, policy.network.goal_offset, float(policy.norm.step))
    robot_args = (*kernel.footprint.kernel_arrays, float(kernel.radius), float(kernel.base[0]),
                  float(kernel.base[1]), lengths, half_widths, bool(kernel.capsule), arm, float(checker.resolution))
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


@njit(cache=True, nogil=True)
def _advance(
    heads: Array, most: int, moves: Array, taken: Mask, joined: Mask,
    w0: Array, b0: Array, wh: Array, bh: Array, head_w: Array, head_b: Array, n_lo: Array, n_half: Array,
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
