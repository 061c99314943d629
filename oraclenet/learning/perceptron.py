"""The step MLP's forward pass, compiled: features, every layer and the step in one call, in float32.

A rollout steps two branches at a time. In numpy that is a dozen small calls a step (features, one
matrix-vector product and one ReLU a layer a row), each paying Python's and numpy's overhead. One
compiled loop has no call overhead between layers. Each unit's output is a dot product of its weight
row (weights are kept as torch keeps them, (outputs, inputs)) with the row's inputs, for two rows at
a time, so that every weight is read once a pair: at 2 rows of a 3×256 network a pass takes some
14 µs, against 21 for the loop of one row's inputs at a time it replaces and 120 in numpy's float64
products. Many rows (a batch of queries) take BLAS's matrix products instead (`NumpyPolicy`), which
are faster there.

The arithmetic is float32, as training's is: a layer's weights are half the bytes, which is what a
pass at a few rows waits on. A dot product's sum is left to the compiler to reorder (`_SUMS`), which
lets it sum eight lanes at once; the order it picks is fixed in the compiled code, and a row is summed
by the same code wherever it lies (rows go in pairs, an odd one beside a row of zeros) and whatever
its partner, so a query steps the same, bit for bit, alone or among up to `FEW_ROWS` rows.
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
# 89 µs against 148 at 16 rows, 155 against 175 at 24, even at 32); also the most branches the
# planner's compiled advance steps together (`oraclenet.planners.compiled`).
FEW_ROWS = 16
# What the compiler may do to a dot product's sum: reassociate it (sum in vector lanes) and fuse a
# multiply with its add. Nothing that depends on the values (no-NaN assumptions and the like).
_SUMS = {"reassoc", "contract"}


class PerceptronWeights:
    """An MLP's weights laid out for `perceptron_steps`, in float32, each layer (outputs, inputs) as torch
    keeps them: the first layer (units, inputs), the hidden layers stacked (layers − 1, units, units),
    the head (dof, units), and the biases. Built from (inputs, outputs) matrices, as `x @ w` takes them."""

    def __init__(self, layers: list[tuple[Array, Array]], head_w: Array, head_b: Array) -> None:
        (w0, b0), rest = layers[0], layers[1:]
        units = w0.shape[1]
        f32 = np.float32
        self.w0: Array32 = np.ascontiguousarray(w0.T, dtype=f32)
        self.b0: Array32 = np.ascontiguousarray(b0, dtype=f32)
        hidden = np.stack([w.T for w, _ in rest]) if rest else np.zeros((0, units, units))
        self.wh: Array32 = np.ascontiguousarray(hidden, dtype=f32)
        self.bh: Array32 = np.ascontiguousarray(np.stack([b for _, b in rest]) if rest else np.zeros((0, units)),
                                                dtype=f32)
        self.head_w: Array32 = np.ascontiguousarray(head_w.T, dtype=f32)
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


@njit(cache=True, nogil=True, fastmath=_SUMS)
def _layer(z: Array32, w: Array32, b: Array32, relu: bool) -> Array32:
    # Rows in pairs (`z` has an even number), each weight row read once for both; the two sums of a
    # pair are the same code, so a row's output does not depend on its partner's.
    n, width, inputs = z.shape[0], w.shape[0], w.shape[1]
    out = np.empty((n, width), dtype=np.float32)
    for r in range(0, n, 2):
        z0, z1 = z[r], z[r + 1]
        for j in range(width):
            wj = w[j]
            s0 = np.float32(0.0)
            s1 = np.float32(0.0)
            for i in range(inputs):
                s0 += z0[i] * wj[i]
                s1 += z1[i] * wj[i]
            s0 += b[j]
            s1 += b[j]
            if relu:
                s0 = max(s0, np.float32(0.0))
                s1 = max(s1, np.float32(0.0))
            out[r, j] = s0
            out[r + 1, j] = s1
    return out


@njit(cache=True, nogil=True)
def _steps(
    x: Array, goal: Array, lo: Array, half: Array, continuous: NDArray[np.bool_], goal_offset: bool,
    w0: Array32, b0: Array32, wh: Array32, bh: Array32, head_w: Array32, head_b: Array32, step: float,
) -> Array:
    n, dof = x.shape
    # computed in float64, then rounded; an odd row count gets a row of zeros to pair with
    z = np.zeros((n + (n & 1), dof * (3 if goal_offset else 2)), dtype=np.float32)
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
