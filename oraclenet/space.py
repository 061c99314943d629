"""The configuration space: bounds, distance, interpolation and sampling."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

Array = NDArray[np.float64]


class ConfigurationSpace:
    """An axis-aligned box in R^d."""

    def __init__(self, bounds: ArrayLike) -> None:
        b = np.asarray(bounds, dtype=np.float64)
        if b.ndim != 2 or b.shape[1] != 2:
            raise ValueError("bounds must be a list of (lo, hi) pairs")
        self.lo: Array = b[:, 0].copy()
        self.hi: Array = b[:, 1].copy()
        self.dof = len(b)

    @property
    def extent(self) -> Array:
        return self.hi - self.lo

    def contains(self, q: ArrayLike) -> NDArray[np.bool_]:
        """Whether each configuration (last axis) lies within the bounds, edges included."""
        q = np.asarray(q, dtype=np.float64)
        inside: NDArray[np.bool_] = np.all((q >= self.lo) & (q <= self.hi), axis=-1)
        return inside

    def difference(self, a: ArrayLike, b: ArrayLike) -> Array:
        """The displacement that takes `a` to `b`."""
        return np.asarray(b, dtype=np.float64) - np.asarray(a, dtype=np.float64)

    def distance(self, a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
        return np.asarray(np.linalg.norm(self.difference(a, b), axis=-1))

    def interpolate(self, a: ArrayLike, b: ArrayLike, resolution: float) -> Array:
        """Configurations from `a` to `b` inclusive, at most `resolution` apart."""
        a = np.asarray(a, dtype=np.float64)
        delta = self.difference(a, b)
        n = max(1, int(np.ceil(float(np.linalg.norm(delta)) / resolution)))
        t = np.linspace(0.0, 1.0, n + 1)[:, None]
        return a + t * delta

    def path_length(self, path: ArrayLike) -> float:
        p = np.asarray(path, dtype=np.float64)
        if len(p) < 2:
            return 0.0
        return float(np.sum(self.distance(p[:-1], p[1:])))

    def sample(self, rng: np.random.Generator, n: int | None = None) -> Array:
        size = (self.dof,) if n is None else (n, self.dof)
        return rng.uniform(self.lo, self.hi, size=size)

    def normalise(self, q: ArrayLike) -> Array:
        """Map the bounds onto [-1, 1] on every axis."""
        return 2.0 * (np.asarray(q, dtype=np.float64) - self.lo) / self.extent - 1.0
