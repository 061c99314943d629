"""The step MLP's forward pass, compiled: features, every layer and the step in one call, in float32.

A rollout steps two branches at a time. In numpy that is a dozen small calls a step (features, one
matrix-vector product and one ReLU a layer a row), each paying Python's and numpy's overhead. One
compiled loop has no call overhead between layers. A trained network leaves most hidden units at zero
(the shipped models: 7-37% of a layer's units on, over random states), so each row's layer gathers
its nonzero inputs and adds their weight rows alone: 2 rows of arm6's 3×256 network take some 3 µs
inside compiled code (7 before its layers' sums were written as element loops, 11 for a loop that
read every input's weight row), and 120 µs in numpy's float64 products. From Python it is faster
than BLAS's float32 matrix products at every row count to `FEW_ROWS`; more rows take those instead
(`NumpyPolicy`).

The arithmetic is float32, as training's is. A row's arithmetic does not depend on the other rows of
the call, nor on how many there are: each output is summed in the same order (its row's nonzero
inputs in order, one product at a time), so a query steps the same, bit for bit, alone or among up to
`FEW_ROWS` rows.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from oraclenet.geometry.space import shortest_turn

__all__ = ["FEW_ROWS", "PerceptronWeights", "lengthen", "perceptron_kernel", "perceptron_steps"]

Array = NDArray[np.float64]
Array32 = NDArray[np.float32]

# Up to how many rows the compiled pass takes the place of one float32 matrix product a layer; also
# the most branches the planner's compiled advance steps together (`oraclenet.planners.compiled`), so
# that a batch of up to 64 queries runs compiled, each query stepping as it would alone. The pass
# alone (`benchmarks/perceptron_pass.md`, the shipped 3×256 networks, from Python) wins at every row
# count to 128: 69 µs against 186 at 64 rows on simple1, 147 against 341 at 128; on arm6, 97 against
# 193 and 197 against 363. (Before the layers' element loops it was about even by 128; whole batches
# of 64 queries, compiled against matrix products, gave 3,639 against 3,211 plans/s on simple1, 1,235
# against 1,025 on difficult3.) Past 128 it is not measured.
FEW_ROWS = 128


class PerceptronWeights:
    """An MLP's weights laid out for `perceptron_steps`, in float32: the first layer (inputs, units), the
    hidden layers stacked (layers − 1, units, units), the head (units, dof), and the biases likewise."""

    def __init__(self, layers: list[tuple[Array, Array]], head_w: Array, head_b: Array) -> None:
        (w0, b0), rest = layers[0], layers[1:]
        units = w0.shape[1]
        f32 = np.float32
        self.w0: Array32 = np.ascontiguousarray(w0, dtype=f32)
        self.b0: Array32 = np.ascontiguousarray(b0, dtype=f32)
        self.wh: Array32 = np.ascontiguousarray(np.stack([w for w, _ in rest]) if rest else np.zeros((0, units, units)),
                                                dtype=f32)
        self.bh: Array32 = np.ascontiguousarray(np.stack([b for _, b in rest]) if rest else np.zeros((0, units)),
                                                dtype=f32)
        self.head_w: Array32 = np.ascontiguousarray(head_w, dtype=f32)
        self.head_b: Array32 = np.ascontiguousarray(head_b, dtype=f32)


def perceptron_steps(
    weights: PerceptronWeights, x: Array, goal: Array, lo: Array, half: Array, continuous: NDArray[np.bool_],
    goal_offset: bool, step: float, min_step: float = 0.0,
) -> Array:
    """The next waypoint of each row of `x` (n, dof) aiming at the same row of `goal`: the features of
    `Normalisation.features` (goal − x the shortest way round on `continuous` axes), every layer with
    its ReLU, the linear head, then x + head × `step`; a step shorter than `min_step` is lengthened to
    it along its own direction, but not past the distance to its goal (`lengthen`)."""
    w = weights
    out: Array = _steps(
        np.ascontiguousarray(x, dtype=np.float64), np.ascontiguousarray(goal, dtype=np.float64), lo, half,
        continuous, goal_offset, w.w0, w.b0, w.wh, w.bh, w.head_w, w.head_b, step, min_step,
    )
    return out


@njit(cache=True, nogil=True)
def lengthen(
    x: Array, goal: Array, out: Array, r: int, length: float, min_step: float, continuous: NDArray[np.bool_]
) -> None:
    """Row r's step x → out, of `length`, stretched along its direction to `min_step`, or to the
    distance from x to its goal (the shortest way round on `continuous` axes) where that is shorter;
    never shortened. A network unsure of its way regresses to the mean of its targets and creeps: on
    the 7-DOF shelf a rollout crept 300 steps at a tenth of the step it was trained to take."""
    remaining = 0.0
    for k in range(x.shape[1]):
        d = goal[r, k] - x[r, k]
        if continuous[k]:
            d = shortest_turn(d)
        remaining += d * d
    want = min(min_step, math.sqrt(remaining))
    if length <= 0.0 or want <= length:
        return
    scale = want / length
    for k in range(x.shape[1]):
        out[r, k] = x[r, k] + (out[r, k] - x[r, k]) * scale


@njit(cache=True, nogil=True)
def _layer(z: Array32, w: Array32, b: Array32, relu: bool) -> Array32:
    # Each output row is b + z[r, i0] w[i0] + z[r, i1] w[i1] + ... over the row's nonzero inputs, in order,
    # one product at a time: the innermost loop runs over contiguous outputs with no reduction, so it
    # vectorises without reordering any sum. The nonzero inputs are gathered first without a branch
    # (a zero input adds nothing; a branch on each would be mispredicted at these sparsities). Eight
    # inputs go through each output at once, in their order: the output is loaded and stored once for
    # eight products rather than once for each, the same sums bit for bit (no fused multiply-add:
    # each product is rounded, then added, as one at a time).
    n, inputs, width = z.shape[0], w.shape[0], w.shape[1]
    out = np.empty((n, width), dtype=np.float32)
    nonzero = np.empty(inputs, dtype=np.int64)
    for r in range(n):
        k = 0
        for i in range(inputs):
            nonzero[k] = i
            k += z[r, i] != 0.0
        acc = out[r]  # the row's sums in place; element loops, not slice assignments (`acc[:] = b`), which
        # numba runs through its generic broadcasting code: 0.2 µs each, two fifths of a 2-row pass
        for j in range(width):
            acc[j] = b[j]
        t = 0
        while t + 8 <= k:
            i0, i1, i2, i3 = nonzero[t], nonzero[t + 1], nonzero[t + 2], nonzero[t + 3]
            i4, i5, i6, i7 = nonzero[t + 4], nonzero[t + 5], nonzero[t + 6], nonzero[t + 7]
            z0, z1, z2, z3 = z[r, i0], z[r, i1], z[r, i2], z[r, i3]
            z4, z5, z6, z7 = z[r, i4], z[r, i5], z[r, i6], z[r, i7]
            for j in range(width):
                v = acc[j]
                v += z0 * w[i0, j]
                v += z1 * w[i1, j]
                v += z2 * w[i2, j]
                v += z3 * w[i3, j]
                v += z4 * w[i4, j]
                v += z5 * w[i5, j]
                v += z6 * w[i6, j]
                v += z7 * w[i7, j]
                acc[j] = v
            t += 8
        for rest in range(t, k):
            i = nonzero[rest]
            zi = z[r, i]
            for j in range(width):
                acc[j] += zi * w[i, j]
        if relu:
            for j in range(width):
                if acc[j] < 0.0:
                    acc[j] = np.float32(0.0)
    return out


@njit(cache=True, nogil=True)
def _steps(
    x: Array, goal: Array, lo: Array, half: Array, continuous: NDArray[np.bool_], goal_offset: bool,
    w0: Array32, b0: Array32, wh: Array32, bh: Array32, head_w: Array32, head_b: Array32, step: float,
    min_step: float,
) -> Array:
    n, dof = x.shape
    z = np.empty((n, dof * (3 if goal_offset else 2)), dtype=np.float32)  # computed in float64, then rounded
    for r in range(n):
        for k in range(dof):
            z[r, k] = (x[r, k] - lo[k]) / half[k] - 1.0
            z[r, dof + k] = (goal[r, k] - lo[k]) / half[k] - 1.0
            if goal_offset:
                d = goal[r, k] - x[r, k]
                if continuous[k]:
                    d = shortest_turn(d)
                z[r, 2 * dof + k] = d / half[k]
    h = _layer(z, w0, b0, True)
    for layer in range(wh.shape[0]):
        h = _layer(h, wh[layer], bh[layer], True)
    head = _layer(h, head_w, head_b, False)
    out = np.empty((n, dof))
    for r in range(n):
        length = 0.0
        for k in range(dof):
            d = np.float64(head[r, k]) * step
            out[r, k] = x[r, k] + d
            length += d * d
        if length < min_step * min_step:
            lengthen(x, goal, out, r, math.sqrt(length), min_step, continuous)
    return out


# `perceptron_steps` on its arrays (in `_steps`' argument order), for other compiled code.
perceptron_kernel = _steps
