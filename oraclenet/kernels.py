"""Every compiled (numba) kernel of the core, compiled ahead of the first plan."""

from __future__ import annotations

import time
from collections.abc import Sequence
from functools import cache
from pathlib import Path

import numpy as np
import scipy.sparse as sp
from numba.core import config

from oraclenet.builtins import builtin_spec
from oraclenet.geometry.corners import corner_cut
from oraclenet.geometry.cuts import cut_candidates, cut_point, piece_checked
from oraclenet.geometry.draws import SeededUniforms
from oraclenet.geometry.paths import Shortcuts, never
from oraclenet.learning.network import Normalisation, NumpyPolicy, StepNetwork
from oraclenet.learning.perceptron import PerceptronWeights, perceptron_steps
from oraclenet.oracle.grid import GridGraph
from oraclenet.oracle.search import astar_many
from oraclenet.planners.compiled import compiled_advance
from oraclenet.planners.rollout import RepairDraws
from oraclenet.planners.smoothing import compiled_polish, compiled_rewire, compiled_shortcut
from oraclenet.planners.tightening import compiled_tighten
from oraclenet.robots import collision_checker
from oraclenet.spec import NetworkSettings

__all__ = ["clear_kernel_caches", "compile_kernels", "kernel_modules", "warm_kernels"]

# One built-in world of each robot kind: their checkers use every compiled collision kernel, with the
# argument types every other world's checker passes them.
_KERNEL_WORLDS = ("simple1", "arm3", "panda_shelf")


def kernel_modules() -> list[Path]:
    """The package's modules that compile kernels (those that import numba's `njit`)."""
    package = Path(__file__).resolve().parent
    return sorted(p for p in package.rglob("*.py") if "from numba import njit" in p.read_text())


def clear_kernel_caches(roots: Sequence[Path] | None = None) -> int:
    """Delete numba's cached kernels of the package's kernel modules (index and code files) under
    `roots` (default: the package, where numba caches beside each module, and `NUMBA_CACHE_DIR` if set);
    how many files went.

    numba keys a kernel's cache on its own source file alone, so a kernel that compiles another
    module's into itself (the compiled advance, the rewiring, the shortcuts) goes on running the old one
    after that module changes, or fails on its arrays. `make run` and `make test` clear the caches and
    compile again whenever a kernel module changes."""
    if roots is None:
        elsewhere = getattr(config, "CACHE_DIR", "")  # NUMBA_CACHE_DIR (numba's config has no types)
        roots = [Path(__file__).resolve().parent] + ([Path(elsewhere)] if elsewhere else [])
    stems = {p.stem for p in kernel_modules()}
    gone = 0
    for root in roots:
        for cached in [*root.rglob("*.nbi"), *root.rglob("*.nbc")]:
            if cached.name.split(".")[0] in stems:
                cached.unlink(missing_ok=True)
                gone += 1
    return gone


def compile_kernels() -> float:
    """Compile every compiled kernel, or load it from numba's cache (seconds taken): the collision
    kernels, the step network's forward pass (`oraclenet.learning.perceptron`), the shortcuts' cuts
    (`oraclenet.geometry.cuts`), a path's length (`oraclenet.geometry.space`), the grid oracle's A*
    (`oraclenet.oracle.search`) and the rollout's compiled advance (`oraclenet.planners.compiled`, with
    its rewiring and shortcuts, apart and in one call). A fresh install's first check of each robot
    kind, and its first plan, would otherwise wait for them (some 25 s cold, on 2 cores, against half a
    second from the cache). `make setup` and the image build run it."""
    began = time.perf_counter()
    weights = PerceptronWeights([(np.zeros((3, 2)), np.zeros(2)), (np.zeros((2, 2)), np.zeros(2))], np.zeros((2, 1)),
                                np.zeros(1))
    one = np.ones((1, 1))
    perceptron_steps(weights, one, one, one[0], one[0], np.zeros(1, dtype=bool), True, 1.0)
    cut_candidates(np.eye(3), np.full((1, 4), 0.5), np.zeros(3), np.zeros(3, dtype=bool))
    SeededUniforms(0).random((1, 4))
    edge = sp.csr_matrix(np.array([[0.0, 1.0], [1.0, 0.0]]))
    astar_many(GridGraph(np.zeros(1), np.ones(1), (2,), np.ones(2, dtype=bool), edge), [(0, 1)])
    for name in _KERNEL_WORLDS:
        checker = collision_checker(builtin_spec(name))  # its constructor probes each kernel once
        q = checker.space.lo[None, :].copy()
        checker.are_valid(q)
        checker.motions_are_free(q, q)
        checker.is_valid(q[0])
        checker.motion_is_free(q[0], q[0] + np.float64(1e-3))
        checker.space.path_length(np.concatenate([q, q]))
        # the shortcuts' cuts as the Python polish (the 7-DOF arm's, and every baseline's) calls them
        cut_point(q[0], q[0], 0.5, 0.1, checker.space.lo, checker.space.continuous)
        piece_checked(q[0], q[0], 1, 0.1, checker.space.continuous)
        space, network = checker.space, NetworkSettings(kind="mlp", layers=2, units=4)
        norm = Normalisation(tuple(space.lo.tolist()), tuple(space.hi.tolist()), 1.0, tuple(space.continuous))
        advance = compiled_advance(NumpyPolicy(network, norm, StepNetwork(network, space.dof).state_dict()), checker)
        if advance is not None:
            draws = RepairDraws([np.random.default_rng(0)], space.dof, 0.1)
            advance(np.concatenate([q, q]), np.zeros(1, dtype=np.intp), 1, draws, 4, False, False)
        rewire = compiled_rewire(checker)
        if rewire is not None:
            rewire(np.concatenate([q, q, q]), never)
        shortcut = compiled_shortcut(checker)
        if shortcut is not None:
            shortcut(np.concatenate([q, q, q]), Shortcuts(attempts=1), np.random.default_rng(0))
        polish = compiled_polish(checker)
        if polish is not None:
            polish(np.concatenate([q, q, q]), never, Shortcuts(attempts=1, sweeps=1), SeededUniforms(0))
        corners = compiled_tighten(checker)
        if corners is not None:
            corners(np.concatenate([q, q, q]), Shortcuts(sweeps=1))
        # the corner cuts' points, as the Python sweeps (the 7-DOF arm's) call them
        corner_cut(q[0], q[0], q[0], 0.5, 0.1, checker.space.lo, checker.space.continuous, q[0].copy(), q[0].copy())
    return time.perf_counter() - began


@cache
def warm_kernels() -> float:
    """`compile_kernels` once in this process (seconds the first call took). numba loads a cached kernel
    into a process the first time it is called there: a server's first plan of each robot kind would
    otherwise load them inside its deadline (`benchmarks/first_request.md`: a 30 ms panda_shelf request
    timed out on the first try)."""
    return compile_kernels()
