"""The step MLP's forward pass, compiled: features, every layer and the step in one call, in float32.

A rollout steps two branches at a time. In numpy that is a dozen small calls a step (features, one
matrix-vector product and one ReLU a layer a row), each paying Python's and numpy's overhead. One
compiled loop has no call overhead between layers, and reads each layer's weights once for every
four rows: at 2 rows of a 3×256 network it takes 15 µs, against 120 µs in numpy's float64 products.
Many rows (a batch of queries) take BLAS's matrix products instead (`NumpyPolicy`), which are faster
there.

The arithmetic is float32, as training's is: a layer's weights are half the bytes, which is what a
pass at a few rows waits on (2 rows: 17 µs against 38 for this loop in float64, measured beside a busy
core). And a row's arithmetic does not depend on the other rows of the call, nor on how many there
are: each row is summed in the same order (inputs in order, one product at a time), so a query steps
the same, bit for bit, alone or among up to `FEW_ROWS` rows.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

__all__ = ["FEW_ROWS", "PerceptronWeights", "perceptron_kernel", "perceptron_steps"]

Array = NDArray[np.float64]
Array32 = NDArray[np.float32]

# Up to how many rows the compiled pass beats one float32 matrix product a layer (measured at 3×256:
# 151 µs against 115 at 16 rows; at 8 rows 79 µs); also the most branches the planner's compiled
# advance steps together (`oraclenet.planners.compiled`).
FEW_ROWS = 12
# Rows a layer's weights are read for at once (`_layer` is written out for four).
_BLOCK = 4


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
    goal_offset: bool, step: float,
) -> Array:
    """The next waypoint of each row of `x` (n, dof) aiming at the same row of `goal`: the features of
    `Normalisation.features` (goal − x the shortest way round on `continuous` axes), every layer with
    its ReLU, the linear head, then x + head × `step`."""
    w = weights
    out: Array = _steps(
        np.ascontiguousarray(x, dtype=np.float64), np.ascontiguousarray(goal, dtype=np.float64), lo, half,
        continuous, goal_offset, w.w0, w.b0, w.wh, w.bh, w.head_w, w.head_b, step,
    )
    return out


@njit(cache=True, nogil=True)
def _layer(z: Array32, w: Array32, b: Array32, relu: bool) -> Array32:
    # Each output row is b + z[r, 0] w[0] + z[r, 1] w[1] + ..., one product at a time in that order, for
    # every row alike (a zero input adds nothing either way); the innermost loops run over contiguous
    # outputs with no reduction, so they vectorise without reordering any sum.
    n, inputs, width = z.shape[0], w.shape[0], w.shape[1]
    out = np.empty((n, width), dtype=np.float32)
    acc = np.empty((_BLOCK, width), dtype=np.float32)
    a0, a1, a2, a3 = acc[0], acc[1], acc[2], acc[3]
    r = 0
    while r + _BLOCK <= n:  # four rows a read of the weights
        for k in range(_BLOCK):
            acc[k, :] = b
        for i in range(inputs):
            z0, z1, z2, z3 = z[r, i], z[r + 1, i], z[r + 2, i], z[r + 3, i]
            for j in range(width):
                wij = w[i, j]
                a0[j] += z0 * wij
                a1[j] += z1 * wij
                a2[j] += z2 * wij
                a3[j] += z3 * wij
        for k in range(_BLOCK):
            out[r + k, :] = acc[k]
        r += _BLOCK
    while r < n:  # the rows left over, one at a time
        a0[:] = b
        for i in range(inputs):
            zi = z[r, i]
            if zi != 0.0:  # after a ReLU, most inputs are zero
                for j in range(width):
                    a0[j] += zi * w[i, j]
        out[r, :] = a0
        r += 1
    if relu:
        for r in range(n):
            for j in range(width):
                if out[r, j] < 0.0:
                    out[r, j] = 0.0
    return out


@njit(cache=True, nogil=True)
def _steps(
    x: Array, goal: Array, lo: Array, half: Array, continuous: NDArray[np.bool_], goal_offset: bool,
    w0: Array32, b0: Array32, wh: Array32, bh: Array32, head_w: Array32, head_b: Array32, step: float,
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
                    d = d - 2.0 * math.pi * math.ceil((d - math.pi) / (2.0 * math.pi))
                z[r, 2 * dof + k] = d / half[k]
    h = _layer(z, w0, b0, True)
    for layer in range(wh.shape[0]):
        h = _layer(h, wh[layer], bh[layer], True)
    head = _layer(h, head_w, head_b, False)
    out = np.empty((n, dof))
    for r in range(n):
        for k in range(dof):
            out[r, k] = x[r, k] + np.float64(head[r, k]) * step
    return out


# `perceptron_steps` on its arrays (in `_steps`' argument order), for other compiled code.
perceptron_kernel = _steps
