"""Operations on waypoint paths: rewiring between waypoints, shortcuts inside segments, and fixed-step
resampling."""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from oraclenet.geometry.cuts import cut_candidates, cut_point, piece_checked, piece_free
from oraclenet.geometry.draws import Uniforms
from oraclenet.geometry.space import ConfigurationSpace

Array = NDArray[np.float64]
SegmentCheck = Callable[[Array, Array], bool]
# Motions a[i] -> b[i] checked at once (a checker's `motions_are_free`, or `segments_are_free`).
MotionsCheck = Callable[[Array, Array], NDArray[np.bool_]]

__all__ = [
    "ROUND_CUTS", "Deadline", "Shortcuts", "never", "resample", "rewire", "rewire_many", "shortcut", "shortcut_many",
    "tidy",
]


class Deadline(Protocol):
    """Whether a deadline has passed, or would have passed `margin_s` seconds from now (the cost of a
    check about to start, which nothing interrupts once it has)."""

    def __call__(self, margin_s: float = 0.0) -> bool: ...


def never(margin_s: float = 0.0) -> bool:
    """The deadline of a plan that has none."""
    return False


@dataclass(frozen=True)
class Shortcuts:
    """The budget of `shortcut` and of the corner cuts after it: at most `attempts` tries and `patience`
    failures in a row, and `sweeps` sweeps, which bound the work and make the result depend on the seed
    alone. `time_s` is a clock of their own, after which they stop wherever they are (a valid path,
    shorter than it was): none by default, since a clock makes a seeded path depend on the machine's
    load too. A plan bounds them by its deadline instead
    (`oraclenet.planners.common.PlanRun.shortcut_budget`)."""

    attempts: int = 40
    patience: int = 10
    time_s: float = math.inf
    # corner cuts (`oraclenet.geometry.corners.tighten`): none by default here; a plan takes its
    # environment's (`PlannerSettings.tighten_sweeps`)
    sweeps: int = 0


def rewire(
    path: Array, segment_is_free: SegmentCheck, bisect: bool = False, motions_free: MotionsCheck | None = None,
    out_of_time: Deadline = never,
) -> Array:
    """Drop every node a straight free segment can skip: from each kept node, jump to the farthest
    node it reaches directly.

    `bisect` finds that node by binary search, which assumes visibility along the path is monotone
    (true for near-optimal paths, where it makes shortening thousands of oracle paths cheap). The
    default first does that, then tries every candidate from the far end inwards on what is left, so
    no node a straight free segment could skip survives, at a fraction of the checks of the exhaustive
    pass alone. Consecutive nodes of a valid path are joined by free segments, so either way the result
    is valid whenever the input was.

    With `motions_free` (a batched check), each kept node checks every later node at once and jumps to
    the farthest it reaches: the exhaustive pass alone, in one batch per kept node. Once `out_of_time`,
    the rest of the path is kept as it is (still valid): a deadline bounds the rewiring too.
    """
    if motions_free is not None and not bisect:
        return rewire_many([path], motions_free, [out_of_time])[0]
    if not bisect:
        once = _hops(path, _farthest_bisected(path, segment_is_free, out_of_time), out_of_time)
        return _hops(once, _farthest_exhaustive(once, segment_is_free, out_of_time), out_of_time)
    return _hops(path, _farthest_bisected(path, segment_is_free, out_of_time), out_of_time)


Farthest = Callable[[int], int]  # from kept node i, the farthest node a free segment reaches


def _hops(path: Array, farthest: Farthest, out_of_time: Deadline) -> Array:
    """Keep node 0, then jump from each kept node to `farthest(i)`; once `out_of_time`, keep the rest."""
    n = len(path)
    if n <= 2:
        return path.copy()
    kept = [0]
    i = 0
    while i < n - 1:
        if out_of_time():
            return path[kept + list(range(i + 1, n))]
        i = farthest(i)
        kept.append(i)
    return path[kept]


def _farthest_bisected(path: Array, segment_is_free: SegmentCheck, out_of_time: Deadline) -> Farthest:
    last = len(path) - 1

    def farthest(i: int) -> int:
        if segment_is_free(path[i], path[last]):
            return last
        lo, hi = i + 1, last - 1  # lo: known reachable; hi: highest candidate left
        while lo < hi and not out_of_time():
            mid = (lo + hi + 1) // 2
            if segment_is_free(path[i], path[mid]):
                lo = mid
            else:
                hi = mid - 1
        return lo

    return farthest


def _farthest_exhaustive(path: Array, segment_is_free: SegmentCheck, out_of_time: Deadline) -> Farthest:
    def farthest(i: int) -> int:
        for candidate in range(len(path) - 1, i + 1, -1):
            if candidate < len(path) - 1 and out_of_time():
                break
            if segment_is_free(path[i], path[candidate]):
                return candidate
        return i + 1

    return farthest


# Candidates a batched rewiring checks at once, from the far end inwards, so that the first batch with a
# free motion holds the farthest: first the far end alone (what a good path usually reaches), then
# batches growing to `most` (default `_CANDIDATES`), the deadline looked at between them (one batch of
# every later node of a long arm path costs tens of milliseconds).
_CANDIDATES = 8


@dataclass
class _Hopping:
    """One path's state across `rewire_many`'s rounds."""

    path: Array
    out_of_time: Deadline
    kept: list[int] = field(default_factory=lambda: [0])
    checked: int = 0  # candidates of the last kept node checked so far
    size: int = 1  # candidates in its next batch
    chunk: NDArray[np.intp] = field(default_factory=lambda: np.zeros(0, np.intp))  # those of this round
    done: bool = False
    stopped: bool = False

    def candidates(self) -> NDArray[np.intp]:
        """The nodes the last kept one might reach directly, farthest first (its successor is reached)."""
        return np.arange(len(self.path) - 1, self.kept[-1] + 1, -1)

    def jump(self, j: int) -> None:
        self.kept.append(j)
        self.checked, self.size = 0, 1
        self.done = j == len(self.path) - 1

    def result(self) -> Array:
        """The kept nodes, then (where the deadline stopped it) the rest of the path as it was."""
        last = self.kept[-1]
        return self.path[self.kept if self.done else self.kept + list(range(last + 1, len(self.path)))]


def rewire_many(
    paths: Sequence[Array], motions_free: MotionsCheck, deadlines: Sequence[Deadline], most: int = _CANDIDATES
) -> list[Array]:
    """`rewire` with a batched check, of many paths at once: from each kept node, jump to the farthest
    node it reaches directly (the exhaustive pass, whose result every kept node's candidates decide).
    Each round checks one batch of candidates of every path's last kept node in one call, so a batch of
    plans pays one check's fixed cost a round, not one per path; each path's result is what it would get
    alone. A path whose deadline would pass within the round (twice the last round's time) stops there,
    and keeps the rest of its path as it was (still valid). `most` caps a path's candidates a round: more
    where a motion's check costs the same at any length (an exact sweep), so that long blocked stretches
    take fewer rounds; the result does not depend on it."""
    states = [_Hopping(p, d, done=len(p) <= 2) for p, d in zip(paths, deadlines)]
    took = 0.0
    while True:
        going: list[_Hopping] = []
        for st in states:
            if not st.done and st.kept[-1] + 2 == len(st.path):
                st.jump(len(st.path) - 1)  # the last node's successor: nothing to check
            if st.done or st.stopped:
                continue
            if st.out_of_time(2 * took):
                st.stopped = True
                continue
            st.chunk = st.candidates()[st.checked : st.checked + st.size]
            going.append(st)
        if not going:
            break
        began = time.perf_counter()
        froms = np.concatenate([np.repeat(st.path[st.kept[-1]][None, :], len(st.chunk), axis=0) for st in going])
        free_all = motions_free(froms, np.concatenate([st.path[st.chunk] for st in going]))
        took = time.perf_counter() - began
        offset = 0
        for st in going:
            free = free_all[offset : offset + len(st.chunk)]
            offset += len(st.chunk)
            if free.any():
                st.jump(int(st.chunk[np.flatnonzero(free)[0]]))
                continue
            st.checked += len(st.chunk)
            st.size = min(2 * st.size, most)
            if st.checked >= len(st.path) - 2 - st.kept[-1]:  # every candidate blocked: on to the successor
                st.jump(st.kept[-1] + 1)
    return [st.path.copy() if len(st.path) <= 2 else st.result() for st in states]


def shortcut(
    path: Array,
    segment_is_free: SegmentCheck,
    space: ConfigurationSpace,
    budget: Shortcuts,
    rng: np.random.Generator,
    grid: float | None = None,
) -> Array:
    """Partial shortcuts (as OMPL's simplifier and Geraerts & Overmars): join two random points inside two
    different segments of the path by a straight motion wherever it is free and shorter, replacing what
    lay between. `rewire` only joins waypoints; this also cuts the corners a waypoint sits on.
    `segment_is_free` must check both ends too: a point inside a segment checked at a resolution was
    never checked itself, nor were the pieces the cut leaves at its ends, so all three new motions are
    checked, and a valid path stays valid. Given `grid`, where `segment_is_free` checks motions (the
    checker's `motion_grid`), the points snap to its steps and the pieces are known free without a
    check (`oraclenet.geometry.cuts`), for a path whose every segment passes it. It only gets shorter,
    within `budget`, so a plan's time stays bounded too. One motion is checked at a time;
    `shortcut_many` checks each round's cuts at once."""
    if len(path) < 3 or budget.attempts <= 0:
        return path.copy()
    out = [q for q in path]
    deadline = time.perf_counter() + budget.time_s
    misses = 0
    took = 0.0  # the last attempt's time: one that would end past the deadline does not start
    for _ in range(budget.attempts):
        began = time.perf_counter()
        if misses >= budget.patience or began + took > deadline or len(out) < 3:
            break
        i, j = sorted(rng.choice(len(out) - 1, size=2, replace=False).tolist())
        a, b = rng.random(2)
        p, first, _ = cut_point(out[i], out[i + 1], a, grid or 0.0, space.lo, space.continuous)
        q, _, last = cut_point(out[j], out[j + 1], b, grid or 0.0, space.lo, space.continuous)
        section = [p, *out[i + 1 : j + 1], q]
        before = float(np.sum(space.distance(np.asarray(section[:-1]), np.asarray(section[1:]))))
        shorter = float(space.distance(p, q)) < before - 1e-9
        if shorter and segment_is_free(p, q) and piece_free(segment_is_free, out[i], p, first, grid, space.continuous) \
                and piece_free(segment_is_free, q, out[j + 1], last, grid, space.continuous):
            out = [*out[: i + 1], p, q, *out[j + 1 :]]
            misses = 0
        else:
            misses += 1
        took = time.perf_counter() - began
    return tidy(out, space)


# The most cuts a round of `shortcut_many` tries; a path's first round tries one, and each next round twice
# as many up to this.
ROUND_CUTS = 8


def shortcut_many(
    paths: Sequence[Array],
    segments_free: MotionsCheck,
    space: ConfigurationSpace,
    budgets: Sequence[Shortcuts],
    rngs: Sequence[Uniforms],
    grid: float | None = None,
) -> list[Array]:
    """`shortcut` of many paths with a batched check (`segments_free`, which checks the ends too): the tries
    go in rounds of up to `ROUND_CUTS` cuts a path, of which the one that saves the most is taken, and each
    round checks every path's cuts (their three motions each, or with `grid` as in `shortcut`, the cut
    and the pieces not known free) in one call
    (a batch of plans pays one check's fixed cost a round, not one per path). Each path takes its own
    draws (`oraclenet.geometry.draws`) exactly as it would alone, so short of its time budget (which the
    rounds' time counts against), its result does not depend on the batch."""
    out = [p.copy() for p in paths]
    todo = [i for i, (p, b) in enumerate(zip(paths, budgets)) if len(p) >= 3 and b.attempts > 0]
    cut = _shortcut_rounds([paths[i] for i in todo], segments_free, space, [budgets[i] for i in todo],
                           [rngs[i] for i in todo], grid)
    for i, kept in zip(todo, cut):
        out[i] = tidy(kept, space)
    return out


@dataclass
class _Cutting:
    """One path's state across `_shortcut_rounds`."""

    path: Array
    budget: Shortcuts
    rng: Uniforms
    deadline: float
    misses: int = 0
    tried: int = 0
    size: int = 1  # cuts in its next round: from one to `ROUND_CUTS`, so the first, of unknown cost, is cheap
    stopped: bool = False

    def going(self) -> bool:
        return (not self.stopped and self.tried < self.budget.attempts and self.misses < self.budget.patience
                and len(self.path) >= 3)


def _shortcut_rounds(
    paths: Sequence[Array], segments_free: MotionsCheck, space: ConfigurationSpace, budgets: Sequence[Shortcuts],
    rngs: Sequence[Uniforms], grid: float | None,
) -> list[Array]:
    now = time.perf_counter()
    states = [_Cutting(np.array(p, dtype=np.float64), b, r, now + b.time_s) for p, b, r in zip(paths, budgets, rngs)]
    # The last checked round's time: a round that would end past a path's deadline does not start.
    took = 0.0
    while True:
        began = time.perf_counter()
        active = []
        for st in states:
            if st.going():
                if began + took * 2 > st.deadline:
                    st.stopped = True
                else:
                    active.append(st)
        if not active:
            break
        tries = []  # (state, its cuts this round, their segments i and j, ends p and q, savings)
        froms: list[Array] = []
        tos: list[Array] = []
        for st in active:
            k = min(st.size, st.budget.attempts - st.tried)
            st.size = min(2 * st.size, ROUND_CUTS)
            st.tried += k
            # the cuts that save length, and their three motions each (p -> q and the pieces at its ends)
            i, j, p, q, saving, a, b, steps = cut_candidates(st.path, st.rng.random((k, 4)), space.lo,
                                                             space.continuous, grid or 0.0)
            if not len(i):
                st.misses += k
                continue
            # the cuts themselves, and the pieces not known free
            check = np.ones(3 * len(i), dtype=bool)
            if grid is not None:
                check[len(i) :] = [not piece_checked(x, y, n, grid, space.continuous)
                                   for x, y, n in zip(a[len(i) :], b[len(i) :], steps)]
            tries.append((st, k, i, j, p, q, saving, check))
            froms.append(a[check])
            tos.append(b[check])
        if not tries:
            continue
        free_all = segments_free(np.concatenate(froms), np.concatenate(tos))
        took = time.perf_counter() - began
        offset = 0
        for st, k, i, j, p, q, saving, check in tries:
            m = len(i)
            checked = int(check.sum())
            motions = np.ones(3 * m, dtype=bool)
            motions[check] = free_all[offset : offset + checked]
            free = motions.reshape(3, m).all(axis=0)
            offset += checked
            if not free.any():
                st.misses += k
                continue
            best = int(np.flatnonzero(free)[np.argmax(saving[free])])
            st.path = np.concatenate([st.path[: i[best] + 1], p[best : best + 1], q[best : best + 1],
                                      st.path[j[best] + 1 :]])
            st.misses = 0
    return [st.path for st in states]


def tidy(out: list[Array] | Array, space: ConfigurationSpace) -> Array:
    """The path without points on top of their neighbour (as a cut at a segment's very end leaves), both
    ends kept."""
    path = np.asarray(out, dtype=np.float64)
    if len(path) >= 2 and bool(np.all(space.distance(path[:-1], path[1:]) > 1e-12)):
        return path  # the usual case, decided in one call: no point sits on its neighbour
    kept = [path[0]]
    for q in path[1:-1]:
        if float(space.distance(kept[-1], q)) > 1e-12:
            kept.append(q)
    if len(kept) > 1 and float(space.distance(kept[-1], path[-1])) <= 1e-12:
        kept.pop()
    kept.append(path[-1])
    return np.asarray(kept)


def resample(path: Array, step: float, space: ConfigurationSpace) -> Array:
    """The same polyline in steps of at most `step`: each segment cut into equal pieces, its vertices
    kept. Steps of (nearly) equal length, which the network learns far better than a grid's mix of 1
    and √2 moves; and every point stays on the path, so a free path stays free (points placed by arc
    length alone would cut its corners)."""
    if len(path) < 2:
        return path.copy()
    delta = space.difference(path[:-1], path[1:])
    moving = np.linalg.norm(delta, axis=1) > 0  # a repeated vertex adds no point
    if not moving.any():
        return path[[0, -1]].copy()
    path = np.vstack([path[:-1][moving], path[-1:]])
    delta = delta[moving]
    pieces = np.maximum(1, np.ceil(np.linalg.norm(delta, axis=1) / step - 1e-9)).astype(np.int64)
    k = np.repeat(np.arange(len(delta)), pieces)
    t = (np.arange(int(pieces.sum())) - np.repeat(np.cumsum(pieces) - pieces, pieces)) / np.repeat(pieces, pieces)
    out: Array = np.vstack([space.wrap(path[k] + t[:, None] * delta[k]), path[-1:]])
    return out
