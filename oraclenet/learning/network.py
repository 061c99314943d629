"""The step network: given [x(t), x_goal, x_goal − x(t)], predict the step to x(t+1).

Training uses torch (`StepNetwork`). Planning uses `NumpyPolicy`, the same arithmetic outside torch,
whose per-call overhead would dominate the plan time: for an MLP's few rows (a rollout's branches)
one compiled float32 pass (`oraclenet.learning.perceptron`), for a batch's many float32 matrix
products, and for an LSTM numpy's float64 matrix products.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any, Protocol

import numpy as np
import torch
from numpy.typing import NDArray
from torch import nn

from oraclenet.geometry.space import wrap_angle
from oraclenet.learning.perceptron import FEW_ROWS, PerceptronWeights, lengthen, perceptron_steps
from oraclenet.spec import NetworkSettings

Array = NDArray[np.float64]
State = tuple[torch.Tensor, torch.Tensor] | None
Rows = NDArray[np.intp]


class PolicyStep(Protocol):
    """One step of a policy for a batch of branches: (heads, targets) -> next waypoints, carrying any
    state. `rows`, if given, says which of the stepper's branches the rows of `heads` are: a rollout
    steps only the branches still searching, so branches that are done cost no network time."""

    def __call__(self, x: Array, goal: Array, rows: Rows | None = None) -> Array: ...


__all__ = ["Normalisation", "NumpyPolicy", "PolicyStep", "StepNetwork", "input_size"]


def input_size(network: NetworkSettings, dof: int) -> int:
    """Features per step: x, goal and (with `goal_offset`) goal − x, each `dof` wide."""
    return dof * (3 if network.goal_offset else 2)


@dataclass(frozen=True)
class Normalisation:
    """Inputs map the bounds onto [-1, 1]; outputs are steps in units of `step`.

    On `continuous` axes (default: none) the goal offset and the steps are the shortest way round."""

    lo: tuple[float, ...]
    hi: tuple[float, ...]
    step: float
    continuous: tuple[bool, ...] = ()

    def __post_init__(self) -> None:
        if not self.continuous:
            object.__setattr__(self, "continuous", (False,) * len(self.lo))
        elif len(self.continuous) != len(self.lo):
            raise ValueError(f"continuous needs one flag per axis ({len(self.lo)}), got {len(self.continuous)}")

    @cached_property
    def _arrays(self) -> tuple[Array, Array, NDArray[np.bool_] | None]:
        """lo, half the extent, and the continuous axes (None: none), as arrays: a planner asks for
        features every step, and converting the tuples each time cost more than the arithmetic."""
        lo, hi = np.asarray(self.lo, dtype=np.float64), np.asarray(self.hi, dtype=np.float64)
        continuous = np.asarray(self.continuous, dtype=bool)
        return lo, (hi - lo) / 2, continuous if continuous.any() else None

    def difference(self, a: Array, b: Array) -> Array:
        """b − a, the shortest signed angle on continuous axes."""
        d: Array = b - a
        c = self._arrays[2]
        if c is not None:
            d = np.array(d, dtype=np.float64, copy=True)
            d[..., c] = wrap_angle(d[..., c])
        return d

    def features(self, x: Array, goal: Array, goal_offset: bool) -> Array:
        lo, half, _ = self._arrays
        xn = (x - lo) / half - 1.0
        gn = (goal - lo) / half - 1.0
        parts = [xn, gn, self.difference(x, goal) / half] if goal_offset else [xn, gn]
        return np.concatenate(parts, axis=-1)

    def to_dict(self) -> dict[str, Any]:
        return {"lo": list(self.lo), "hi": list(self.hi), "step": self.step, "continuous": list(self.continuous)}

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Normalisation:
        # Checkpoints from before continuous axes existed have none.
        continuous = tuple(bool(v) for v in d.get("continuous") or ())
        return cls(tuple(d["lo"]), tuple(d["hi"]), float(d["step"]), continuous)


class StepNetwork(nn.Module):
    """Stacked LSTM (or MLP) with a linear output layer on the last hidden layer."""

    def __init__(self, network: NetworkSettings, dof: int) -> None:
        super().__init__()
        self.network = network
        self.dof = dof
        if network.kind == "lstm":
            self.body: nn.Module = nn.LSTM(input_size(network, dof), network.units, network.layers, batch_first=True)
        else:
            blocks: list[nn.Module] = []
            size = input_size(network, dof)
            for _ in range(network.layers):
                blocks += [nn.Linear(size, network.units), nn.ReLU()]
                size = network.units
            self.body = nn.Sequential(*blocks)
        self.head = nn.Linear(network.units, dof)

    def forward(self, inputs: torch.Tensor, state: State = None) -> tuple[torch.Tensor, State]:
        """`inputs` is (batch, time, features); the LSTM state runs along the time axis."""
        if self.network.kind == "lstm":
            hidden, state = self.body(inputs, state)
        else:
            hidden = self.body(inputs)
        return self.head(hidden), state


class NumpyPolicy:
    """A trained network's weights as numpy arrays, for planning. The policy holds no rollout state:
    `stepper` gives each rollout its own, so one policy serves any number of threads."""

    def __init__(self, network: NetworkSettings, norm: Normalisation, weights: dict[str, torch.Tensor]) -> None:
        self.network = network
        self.norm = norm
        w = {k: v.detach().cpu().double().numpy() for k, v in weights.items()}
        self.head_w = w["head.weight"].T.copy()
        self.head_b = w["head.bias"].copy()
        self.layers: list[tuple[Array, Array, Array]] = []  # an LSTM's, in float64
        self._perceptron: PerceptronWeights | None = None
        if network.kind == "lstm":
            for i in range(network.layers):
                self.layers.append(
                    (
                        w[f"body.weight_ih_l{i}"].T.copy(),
                        w[f"body.weight_hh_l{i}"].T.copy(),
                        w[f"body.bias_ih_l{i}"] + w[f"body.bias_hh_l{i}"],
                    )
                )
        else:
            # An MLP's weights in float32 only, for the compiled pass (`oraclenet.learning.perceptron`)
            # and a batch's matrix products alike.
            body = [(w[f"body.{2 * i}.weight"].T, w[f"body.{2 * i}.bias"]) for i in range(network.layers)]
            self._perceptron = PerceptronWeights(body, self.head_w, self.head_b)
        lo, half, _ = norm._arrays
        self._perceptron_norm = (lo, half, np.asarray(norm.continuous, dtype=bool))  # the pass's every axis flagged

    def compiled_pass(self) -> tuple[PerceptronWeights, Array, Array, NDArray[np.bool_]] | None:
        """What `perceptron_steps` takes of this policy (weights, and the features' lo, half-range and
        continuous axes), for compiled code that steps a few rows itself; None for an LSTM, and for a
        policy that steps some other way (a subclass's own `stepper`: a test's stand-in network)."""
        own = type(self).stepper is NumpyPolicy.stepper and type(self)._step is NumpyPolicy._step
        perceptron = getattr(self, "_perceptron", None)
        if not own or perceptron is None:
            return None
        return (perceptron, *self._perceptron_norm)

    def stepper(self, batch: int, min_step: float = 0.0) -> PolicyStep:
        """A step function for `batch` branches, with its LSTM state starting at zero and carried from
        call to call: row i of its input continues row i of the previous call (or branch `rows[i]`'s
        state, where the call names its rows; the other branches' state waits). A step shorter than
        `min_step` is lengthened to it along its own direction, not past its goal
        (`oraclenet.learning.perceptron.lengthen`).

        An MLP's arithmetic is float32, as training's. Up to `FEW_ROWS` rows (a rollout's branches, or
        a batch of up to 64 queries) take the compiled pass (`oraclenet.learning.perceptron`), whose
        rows do not depend on each other: a query steps the same, bit for bit, alone or among them.
        More rows take one float32 matrix product a layer, whose sums BLAS orders its own way: a
        query's step there differs from its step alone in the last float32 bits (a few 1e-6 of a unit;
        carried along a rollout of a hundred steps, up to 1.4e-4 of a unit on difficult3's 100-unit
        map), which can, rarely, turn a collision check the other way. It costs half of a float64
        product (128 rows of a 3×256 network: 0.51 ms against 0.94), and about what the compiled pass
        does from 96 rows on (`benchmarks/perceptron_pass.md`). An LSTM takes numpy's float64 matrix
        products."""
        units = self.network.units
        h = [np.zeros((batch, units)) for _ in self.layers]
        c = [np.zeros((batch, units)) for _ in self.layers]

        def step(x: Array, goal: Array, rows: Rows | None = None) -> Array:
            return self._step(x, goal, h, c, slice(None) if rows is None else rows, min_step)

        return step

    def _step(
        self, x: Array, goal: Array, h: list[Array], c: list[Array], rows: Rows | slice, min_step: float = 0.0
    ) -> Array:
        """The next waypoint for each row of `x` (batch, dof), aiming at the same row of `goal`."""
        p = self._perceptron
        if p is not None and len(x) <= FEW_ROWS:
            lo, half, continuous = self._perceptron_norm
            return perceptron_steps(p, x, goal, lo, half, continuous, self.network.goal_offset, self.norm.step,
                                    min_step)
        stepped = self._network_step(x, goal, h, c, rows)
        if min_step > 0.0:
            x, goal = np.ascontiguousarray(x, dtype=np.float64), np.ascontiguousarray(goal, dtype=np.float64)
            squared = ((stepped - x) ** 2).sum(axis=1)
            for r in np.flatnonzero(squared < min_step * min_step).tolist():
                lengthen(x, goal, stepped, r, float(np.sqrt(squared[r])), min_step, self._perceptron_norm[2])
        return stepped

    def _network_step(self, x: Array, goal: Array, h: list[Array], c: list[Array], rows: Rows | slice) -> Array:
        p = self._perceptron
        z = self.norm.features(x, goal, self.network.goal_offset)
        if p is not None:  # a batch's many rows, in float32 as the compiled pass
            y = np.maximum(z.astype(np.float32) @ p.w0 + p.b0, np.float32(0.0))
            for w_, b_ in zip(p.wh, p.bh):
                y = np.maximum(y @ w_ + b_, np.float32(0.0))
            stepped: Array = x + (y @ p.head_w + p.head_b).astype(np.float64) * self.norm.step
            return stepped
        units = self.network.units
        for i, (w_ih, w_hh, b) in enumerate(self.layers):
            gates = z @ w_ih + h[i][rows] @ w_hh + b
            ig = _sigmoid(gates[:, :units])
            fg = _sigmoid(gates[:, units : 2 * units])
            gg = np.tanh(gates[:, 2 * units : 3 * units])
            og = _sigmoid(gates[:, 3 * units :])
            cell = fg * c[i][rows] + ig * gg
            z = og * np.tanh(cell)
            c[i][rows], h[i][rows] = cell, z
        out: Array = z @ self.head_w + self.head_b
        return x + out * self.norm.step


def _sigmoid(x: Array) -> Array:
    return 0.5 * (np.tanh(0.5 * x) + 1.0)
