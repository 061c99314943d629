"""Repair: a proposal that lands in collision, or that no free motion reaches, is replaced by a random
step of ε from the branch's last valid waypoint (the paper's Algorithm 1), drawn from the query's own
generator so that a query's plan does not depend on the others planned beside it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import overload

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "REPAIR_CHUNK", "MotionsCheck", "RepairDraws", "StepsCheck", "ValidityBatch", "Wrap", "repair_steps",
    "seeded_generators",
]

Array = NDArray[np.float64]
Mask = NDArray[np.bool_]
Index = NDArray[np.intp]
# Repair steps a query draws from its generator at once: always this many, so that what a repair gets
# does not depend on who asks (a compiled advance reads ahead, Python's repairs take one at a time).
REPAIR_CHUNK = 32
ValidityBatch = Callable[[Array], Mask]  # (n, dof) -> (n,)
MotionsCheck = Callable[[Array, Array], Mask]  # rows a[i] -> b[i], ends already known valid
StepsCheck = Callable[[Array, Array], Mask]  # rows a[i] -> b[i]: b[i] valid and the motion free, a[i] known valid
Wrap = Callable[[Array], Array]  # onto the c-space's continuous axes


class RepairDraws:
    """Every query's repair steps: ε times a unit direction, each direction `dof` standard normal draws of
    the query's own generator, in the order it makes them. A query draws `REPAIR_CHUNK` steps at a time
    and holds what it has not used (`steps[i, first[i]:last[i]]`): Python's repairs `take` them one
    by one, a compiled advance reads them where they lie and moves `first` past what it used. Either way
    a query's repairs get the same steps, and a query that never repairs never touches its generator
    (`seeded_generators` builds one only then)."""

    def __init__(self, rngs: Sequence[np.random.Generator], dof: int, epsilon: float) -> None:
        self.rngs = rngs
        self.dof = dof
        self.epsilon = epsilon
        self.steps: Array = np.empty((len(rngs), 0, dof))  # room for two chunks a query, from the first draw
        self.first: NDArray[np.int64] = np.zeros(len(rngs), dtype=np.int64)
        self.last: NDArray[np.int64] = np.zeros(len(rngs), dtype=np.int64)
        self.drawn: Mask = np.zeros(len(rngs), dtype=np.bool_)  # whether the query's generator was used

    def take(self, query: int, k: int) -> Array:
        """The query's next `k` (at most `REPAIR_CHUNK`) repair steps, (k, dof)."""
        while self.last[query] - self.first[query] < k:
            self.draw(query)
        i = int(self.first[query])
        self.first[query] = i + k
        taken: Array = self.steps[query, i : i + k].copy()
        return taken

    def draw(self, query: int) -> None:
        """One chunk more for `query`, after what it still holds."""
        held = int(self.last[query] - self.first[query])
        if not self.steps.shape[1]:
            self.steps = np.empty((len(self.rngs), 2 * REPAIR_CHUNK, self.dof))
        row = self.steps[query]
        row[:held] = row[self.first[query] : self.last[query]]
        directions = self.rngs[query].normal(size=(REPAIR_CHUNK, self.dof))
        # np.linalg.norm(directions, axis=-1, keepdims=True)'s own arithmetic, the same bits, without its
        # checks (which took 10 of a draw's 25 µs)
        norms = np.sqrt(np.add.reduce(directions * directions, axis=-1))[:, None]
        row[held : held + REPAIR_CHUNK] = self.epsilon * directions / norms
        self.first[query], self.last[query] = 0, held + REPAIR_CHUNK
        self.drawn[query] = True

    def read_ahead(self, queries: Index, every: bool = False) -> None:
        """Draw a chunk for each of `queries` that holds less than one, of those that have drawn before
        (`every`: of all of them): what a compiled advance then repairs from."""
        for i in queries.tolist():
            if (every or self.drawn[i]) and self.last[i] - self.first[i] < REPAIR_CHUNK:
                self.draw(i)


class _Seeded(Sequence[np.random.Generator]):
    def __init__(self, seeds: Sequence[int | None]) -> None:
        self.seeds = list(seeds)
        self.made: dict[int, np.random.Generator] = {}

    def __len__(self) -> int:
        return len(self.seeds)

    @overload
    def __getitem__(self, i: int) -> np.random.Generator: ...
    @overload
    def __getitem__(self, i: slice) -> Sequence[np.random.Generator]: ...
    def __getitem__(self, i: int | slice) -> np.random.Generator | Sequence[np.random.Generator]:
        if isinstance(i, slice):
            return [self[j] for j in range(len(self))[i]]
        if i not in self.made:  # np.random.default_rng's very generator, without its checks (31 µs -> 22)
            self.made[i] = np.random.Generator(np.random.PCG64(self.seeds[i]))
        return self.made[i]


def seeded_generators(seeds: Sequence[int | None]) -> Sequence[np.random.Generator]:
    """`[np.random.default_rng(s) for s in seeds]`, each built the first time it is asked for: a rollout
    only draws from a query's generator where it repairs, and building one costs some 15 µs, a
    fortieth of a plan on a 2D map."""
    return _Seeded(seeds)


def repair_steps(
    lasts: Array,
    draws: RepairDraws,
    owners: Sequence[int],
    *,
    steps_free: StepsCheck,
    wrap: Wrap,
    tries: int,
    batch: int = 1,
    out_of_time: Callable[[], bool] = lambda: False,
) -> tuple[Array, Mask]:
    """For each valid row of `lasts`, a random configuration at distance `draws.epsilon` from it that a
    free motion reaches (`steps_free`: the candidate valid and the motion to it free, one call where
    the checker has one), drawn from its query's steps (`owners[i]`); (configurations, found) where
    `found[i]` is False when `tries` candidates all failed, or time ran out (that row of the result is
    then `lasts[i]`)."""
    n, dof = lasts.shape
    out = lasts.copy()
    found = np.zeros(n, dtype=bool)
    pending = np.arange(n)
    tried = 0
    while pending.size and tried < tries and not (tried and out_of_time()):
        k = min(max(1, batch), tries - tried, REPAIR_CHUNK)
        steps = np.stack([draws.take(owners[i], k) for i in pending.tolist()])  # (p, k, dof)
        candidates = wrap((lasts[pending, None, :] + steps).reshape(-1, dof))
        ok = steps_free(np.repeat(lasts[pending], k, axis=0), candidates).reshape(-1, k)
        hit = ok.any(axis=1)
        first = ok.argmax(axis=1)
        out[pending[hit]] = candidates.reshape(-1, k, dof)[hit, first[hit]]
        found[pending[hit]] = True
        pending = pending[~hit]
        tried += k
    return out, found
