"""The step network: given [x(t), x_goal, x_goal − x(t)], predict the step to x(t+1).

Training uses torch (`StepNetwork`). Planning uses `NumpyPolicy`, the same arithmetic written with
numpy: one step for two branches is a handful of small matrix products, where torch's per-call
overhead would dominate the plan time.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import torch
from numpy.typing import NDArray
from torch import nn

from oraclenet.space import wrap_angle

Array = NDArray[np.float64]
State = tuple[torch.Tensor, torch.Tensor] | None


@dataclass(frozen=True)
class NetworkConfig:
    kind: str  # "lstm" (the paper's) or "mlp" (memoryless, measured beside it)
    dof: int
    layers: int
    units: int
    goal_offset: bool

    @property
    def input_size(self) -> int:
        return self.dof * (3 if self.goal_offset else 2)

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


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

    def difference(self, a: Array, b: Array) -> Array:
        """b − a, the shortest signed angle on continuous axes."""
        d: Array = b - a
        if any(self.continuous):
            c = np.asarray(self.continuous)
            d = np.array(d, dtype=np.float64, copy=True)
            d[..., c] = wrap_angle(d[..., c])
        return d

    def features(self, x: Array, goal: Array, goal_offset: bool) -> Array:
        lo, hi = np.asarray(self.lo), np.asarray(self.hi)
        half = (hi - lo) / 2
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

    def __init__(self, config: NetworkConfig) -> None:
        super().__init__()
        self.config = config
        if config.kind == "lstm":
            self.body: nn.Module = nn.LSTM(config.input_size, config.units, config.layers, batch_first=True)
        else:
            blocks: list[nn.Module] = []
            size = config.input_size
            for _ in range(config.layers):
                blocks += [nn.Linear(size, config.units), nn.ReLU()]
                size = config.units
            self.body = nn.Sequential(*blocks)
        self.head = nn.Linear(config.units, config.dof)

    def forward(self, inputs: torch.Tensor, state: State = None) -> tuple[torch.Tensor, State]:
        """`inputs` is (batch, time, features); the LSTM state runs along the time axis."""
        if self.config.kind == "lstm":
            hidden, state = self.body(inputs, state)
        else:
            hidden = self.body(inputs)
        return self.head(hidden), state


class NumpyPolicy:
    """Steps a trained network one waypoint at a time for a batch of branches, carrying LSTM state."""

    def __init__(self, config: NetworkConfig, norm: Normalisation, weights: dict[str, torch.Tensor]) -> None:
        self.config = config
        self.norm = norm
        w = {k: v.detach().cpu().double().numpy() for k, v in weights.items()}
        self.head_w = w["head.weight"].T.copy()
        self.head_b = w["head.bias"].copy()
        self.layers: list[tuple[Array, Array, Array]] = []
        if config.kind == "lstm":
            for i in range(config.layers):
                self.layers.append(
                    (
                        w[f"body.weight_ih_l{i}"].T.copy(),
                        w[f"body.weight_hh_l{i}"].T.copy(),
                        w[f"body.bias_ih_l{i}"] + w[f"body.bias_hh_l{i}"],
                    )
                )
        else:
            for i in range(config.layers):
                self.layers.append((w[f"body.{2 * i}.weight"].T.copy(), np.zeros(0), w[f"body.{2 * i}.bias"]))
        self._h: list[Array] = []
        self._c: list[Array] = []

    def reset(self, batch: int) -> None:
        units = self.config.units
        self._h = [np.zeros((batch, units)) for _ in self.layers]
        self._c = [np.zeros((batch, units)) for _ in self.layers]

    def reset_rows(self, rows: NDArray[np.bool_]) -> None:
        for h, c in zip(self._h, self._c):
            h[rows] = 0.0
            c[rows] = 0.0

    def step(self, x: Array, goal: Array) -> Array:
        """The next waypoint for each row of `x` (batch, dof), aiming at the same row of `goal`."""
        z = self.norm.features(x, goal, self.config.goal_offset)
        if self.config.kind == "lstm":
            units = self.config.units
            for i, (w_ih, w_hh, b) in enumerate(self.layers):
                gates = z @ w_ih + self._h[i] @ w_hh + b
                ig = _sigmoid(gates[:, :units])
                fg = _sigmoid(gates[:, units : 2 * units])
                gg = np.tanh(gates[:, 2 * units : 3 * units])
                og = _sigmoid(gates[:, 3 * units :])
                self._c[i] = fg * self._c[i] + ig * gg
                self._h[i] = og * np.tanh(self._c[i])
                z = self._h[i]
        else:
            for w_, _, b in self.layers:
                z = np.maximum(z @ w_ + b, 0.0)
        out: Array = z @ self.head_w + self.head_b
        return x + out * self.norm.step


def _sigmoid(x: Array) -> Array:
    return 0.5 * (np.tanh(0.5 * x) + 1.0)
