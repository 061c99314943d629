"""The shortcuts' random numbers as a pure function of a seed: counter-based uniform draws.

A plan's shortcuts draw a few hundred uniform numbers. numpy's `default_rng(seed)` hashes the seed
through a `SeedSequence` and builds a generator, which took some 40 µs beside a plan (against 10 in a
tight loop: its code and tables are cold by then), a tenth of a 2D plan. Here draw k of a seed is
splitmix64 (Steele, Lea and Flood 2014) of the seed's hashed key plus k times the golden ratio, the
top 53 bits as a double in [0, 1): a microsecond for a plan's draws, and the same numbers however many
are asked for at a time, so the compiled rounds (which draw all at once) and the batched ones (a round
at a time) cut the same way.
"""

from __future__ import annotations

import secrets
from typing import Protocol

import numpy as np
from numba import njit
from numpy.typing import NDArray

__all__ = ["SeededUniforms", "Uniforms"]

Array = NDArray[np.float64]
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)


class Uniforms(Protocol):
    """What the shortcuts draw from: `np.random.Generator` is one, `SeededUniforms` another."""

    def random(self, size: tuple[int, int]) -> Array: ...


class SeededUniforms:
    """Uniform draws in [0, 1) of one seed (None: a fresh random one), in order across calls."""

    def __init__(self, seed: int | None) -> None:
        raw = secrets.randbits(64) if seed is None else int(seed) % (1 << 64)
        self.key = np.uint64(_mix(np.uint64(raw)))
        self.drawn = 0

    def random(self, size: tuple[int, int]) -> Array:
        n = size[0] * size[1]
        out = np.empty(n)
        _uniforms(self.key, np.uint64(self.drawn), out)
        self.drawn += n
        shaped: Array = out.reshape(size)
        return shaped


@njit(cache=True, nogil=True)
def _mix(z: np.uint64) -> np.uint64:
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


@njit(cache=True, nogil=True)
def _uniforms(key: np.uint64, start: np.uint64, out: Array) -> None:
    for i in range(out.shape[0]):
        z = _mix(key + (start + np.uint64(i) + np.uint64(1)) * _GOLDEN)
        out[i] = np.float64(z >> np.uint64(11)) * (1.0 / 9007199254740992.0)
