"""The step MLP's forward pass for a few rows, compiled: features, every layer and the step in one call.

A rollout steps two branches at a time. In numpy that is a dozen small calls a step (features, one
matrix-vector product and one ReLU a layer a row), each paying Python's and numpy's overhead, and a
BLAS matrix-vector product reads a layer's weights once a row. One compiled loop reads each layer's
weights once for all its rows and has no call overhead between layers: on 2 rows of a 3×256 network
it takes a third of numpy's time. For many rows (a batch of queries) one matrix product a layer is
faster still, and `NumpyPolicy` takes that instead.

A row's arithmetic does not depend on the other rows of the call, nor on how many there are: each
row is summed in the same order, so a query steps the same in any company of up to `FEW_ROWS` rows.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

__all__ = ["FEW_ROWS", "PerceptronWeights", "perceptron_kernel", "perceptron_steps"]

Array = NDArray[np.float64]

# Up to how many rows the compiled pass beats one matrix product a layer (measured at 3×256 in float64,
# one training job on the other core: 3.4× faster at 2 rows, 1.6× at 12, equal at 16, 0.8× at 64).
FEW_ROWS = 12


class PerceptronWeights:
    """An MLP's weights laid out for `perceptron_steps`: the first layer (inputs, units), the hidden
    layers stacked (layers − 1, units, units), the head (units, dof), and the biases likewise."""

    def __init__(self, layers: list[tuple[Array, Array]], head_w: Array, head_b: Array) -> None:
        (w0, b0), rest = layers[0], layers[1:]
        units = w0.shape[1]
        self.w0 = np.ascontiguousarray(w0, dtype=np.float64)
        self.b0 = np.ascontiguousarray(b0, dtype=np.float64)
        self.wh = np.ascontiguousarray(np.stack([w for w, _ in rest]) if rest else np.zeros((0, units, units)))
        self.bh = np.ascontiguousarray(np.stack([b for _, b in rest]) if rest else np.zeros((0, units)))
        self.head_w = np.ascontiguousarray(head_w, dtype=np.float64)
        self.head_b = np.ascontiguousarray(head_b, dtype=np.float64)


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
def _layer(z: Array, w: Array, b: Array, relu: bool) -> Array:
    # Row-major axpy form: each weight row is read once for every row of z, and the innermost loop
    # runs over contiguous outputs with no reduction, so it vectorises without reordering any sums.
    n, width = z.shape[0], w.shape[1]
    out = np.empty((n, width))
    for r in range(n):
        out[r, :] = b
    for i in range(w.shape[0]):
        wi = w[i]
        for r in range(n):
            zi = z[r, i]
            if zi != 0.0:  # after a ReLU, most inputs are zero
                o = out[r]
                for j in range(width):
                    o[j] += zi * wi[j]
    if relu:
        for r in range(n):
            for j in range(width):
                if out[r, j] < 0.0:
                    out[r, j] = 0.0
    return out


@njit(cache=True, nogil=True)
def _steps(
    x: Array, goal: Array, lo: Array, half: Array, continuous: NDArray[np.bool_], goal_offset: bool,
    w0: Array, b0: Array, wh: Array, bh: Array, head_w: Array, head_b: Array, step: float,
) -> Array:
    n, dof = x.shape
    z = np.empty((n, dof * (3 if goal_offset else 2)))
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
    out = _layer(h, head_w, head_b, False)
    for r in range(n):
        for k in range(dof):
            out[r, k] = x[r, k] + out[r, k] * step
    return out


# `perceptron_steps` on its arrays (in `_steps`' argument order), for other compiled code.
perceptron_kernel = _steps
