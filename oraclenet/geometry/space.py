"""The configuration space: bounds, distance, interpolation and sampling.

Continuous axes (revolute joints without limits) span exactly 2π and wrap around: on them the
displacement between two configurations is the shortest signed angle, in (−π, π].
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

Array = NDArray[np.float64]
TWO_PI = 2.0 * np.pi


def wrap_angle(d: ArrayLike) -> Array:
    """Angles mapped into (−π, π]."""
    d = np.asarray(d, dtype=np.float64)
    out: Array = d - TWO_PI * np.ceil((d - np.pi) / TWO_PI)
    return out


@njit(cache=True, nogil=True)
def shortest_turn(d: float) -> float:
    """`wrap_angle` of one angle, for compiled code: d mapped into (−π, π]."""
    out: float = d - TWO_PI * np.ceil((d - np.pi) / TWO_PI)
    return out


class ConfigurationSpace:
    """An axis-aligned box in R^d, whose `continuous` axes (if any) wrap around."""

    def __init__(self, bounds: ArrayLike, continuous: Sequence[bool] | None = None) -> None:
        b = np.asarray(bounds, dtype=np.float64)
        if b.ndim != 2 or b.shape[1] != 2:
            raise ValueError("bounds must be a list of (lo, hi) pairs")
        self.lo: Array = b[:, 0].copy()
        self.hi: Array = b[:, 1].copy()
        self.dof = len(b)
        flags = np.zeros(self.dof, dtype=bool) if continuous is None else np.asarray(continuous, dtype=bool)
        if flags.shape != (self.dof,):
            raise ValueError(f"continuous needs one flag per axis ({self.dof}), got {flags.size}")
        if np.any(np.abs(self.hi[flags] - self.lo[flags] - TWO_PI) > 1e-9):
            raise ValueError("a continuous axis must span exactly 2π")
        self.continuous: NDArray[np.bool_] = flags
        self.wraps = bool(flags.any())  # False: the plain box, on the fast paths of old
        # Every axis wraps (the planar arms): whole arrays, without a mask (a planner calls these
        # tens of thousands of times a second, and the mask's indexing cost more than the arithmetic).
        self._all_wrap = bool(flags.all())
        self._lo: tuple[float, ...] = tuple(self.lo.tolist())
        self._hi: tuple[float, ...] = tuple(self.hi.tolist())

    def wrap(self, q: ArrayLike) -> Array:
        """`q` with continuous axes mapped back into [lo, hi); other axes as they are."""
        q = np.asarray(q, dtype=np.float64)
        if not self.wraps:
            return q
        if self._all_wrap:
            wrapped: Array = self.lo + np.mod(q - self.lo, TWO_PI)
            return wrapped
        c = self.continuous
        out = q.copy()
        out[..., c] = self.lo[c] + np.mod(q[..., c] - self.lo[c], TWO_PI)
        return out

    @property
    def extent(self) -> Array:
        return self.hi - self.lo

    def contains(self, q: ArrayLike) -> NDArray[np.bool_]:
        """Whether each configuration (last axis) lies within the bounds, edges included."""
        q = np.asarray(q, dtype=np.float64)
        inside: NDArray[np.bool_] = np.all((q >= self.lo) & (q <= self.hi), axis=-1)
        return inside

    def holds(self, q: Array) -> bool:
        """`contains` of one configuration (dof,), in plain Python: numpy's three calls cost more than
        the comparisons of a handful of values. NaN and infinities fail it (the bounds are finite)."""
        return all(lo <= v <= hi for v, lo, hi in zip(q.tolist(), self._lo, self._hi))

    def difference(self, a: ArrayLike, b: ArrayLike) -> Array:
        """The displacement that takes `a` to `b` (the shortest way round on continuous axes)."""
        d: Array = np.asarray(b, dtype=np.float64) - np.asarray(a, dtype=np.float64)
        if self._all_wrap:
            return wrap_angle(d)
        if self.wraps:
            d[..., self.continuous] = wrap_angle(d[..., self.continuous])
        return d

    def distance(self, a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
        d = self.difference(a, b)
        # np.linalg.norm(d, axis=-1)'s own arithmetic for real arrays, the same bits, without its checks
        # (which took twice the sum's time on a path of a dozen points)
        return np.asarray(np.sqrt(np.add.reduce(d * d, axis=-1)))

    def interpolate(self, a: ArrayLike, b: ArrayLike, resolution: float) -> Array:
        """Configurations from `a` to `b` inclusive, at most `resolution` apart."""
        a = np.asarray(a, dtype=np.float64)
        delta = self.difference(a, b)
        n = max(1, math.ceil(math.sqrt(float(delta @ delta)) / resolution))
        t = (np.arange(n + 1, dtype=np.float64) / n)[:, None]  # linspace's checks cost more than this
        if not self.wraps:
            return a + t * delta
        out = self.wrap(a + t * delta)
        out[0], out[-1] = a, np.asarray(b, dtype=np.float64)  # the ends exactly as given
        return out

    def path_length(self, path: ArrayLike) -> float:
        """The sum of `distance` over the path's segments, in one compiled loop (a plan's result asks for
        it once; in numpy calls it cost some 7 µs of a 4-link arm's plan of 0.5 ms)."""
        p = np.ascontiguousarray(path, dtype=np.float64)
        if len(p) < 2:
            return 0.0
        if p.ndim != 2 or p.shape[1] != self.dof:
            raise ValueError(f"a path is (points, {self.dof}), got {p.shape}")
        return float(_path_length(p, self.continuous))

    def sample(self, rng: np.random.Generator, n: int | None = None) -> Array:
        size = (self.dof,) if n is None else (n, self.dof)
        return rng.uniform(self.lo, self.hi, size=size)


@njit(cache=True, nogil=True)
def _path_length(path: Array, continuous: NDArray[np.bool_]) -> float:
    """`ConfigurationSpace.path_length`: each segment's `distance` with its arithmetic (the difference
    wrapped on continuous axes, the root of the squares summed in order), summed in order."""
    total = 0.0
    for t in range(1, path.shape[0]):
        s = 0.0
        for k in range(path.shape[1]):
            d = path[t, k] - path[t - 1, k]
            if continuous[k]:
                d = shortest_turn(d)
            s += d * d
        total += np.sqrt(s)
    return total


# `ConfigurationSpace.path_length` of a path's rows (`path[:n]` for a path in a larger buffer), for
# other compiled code.
path_length_kernel = _path_length
