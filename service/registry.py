"""Planners for the API: the active model of each environment loaded on first use and cached, reloaded
when a newer version becomes active (no restart), and one `Environment` per thread (FCL objects are
not thread-safe), all sharing the read-only model weights and A* grid."""

from __future__ import annotations

import gc
import hashlib
import logging
import threading
import weakref
from dataclasses import dataclass

from oraclenet.environment import Environment
from oraclenet.errors import ArtifactError
from oraclenet.learning import checkpoint
from oraclenet.learning.checkpoint import Checkpoint
from oraclenet.oracle.grid import GridGraph, grid_key, grid_path, load_grid
from oraclenet.spec import EnvironmentSpec
from runtime.catalog import Catalog
from service.errors import ApiError

log = logging.getLogger("oraclenet.service")


@dataclass
class _Cached:
    version: str
    model: Checkpoint


class PlannerRegistry:
    def __init__(self, catalog: Catalog) -> None:
        self.catalog = catalog
        self._lock = threading.Lock()
        self._models: dict[str, _Cached] = {}
        self._grids: dict[str, GridGraph] = {}
        self._local = threading.local()
        self._keys: dict[int, tuple[EnvironmentSpec, str, str]] = {}
        self._planned: weakref.WeakKeyDictionary[Environment, set[str]] = weakref.WeakKeyDictionary()

    def keys(self, spec: EnvironmentSpec) -> tuple[str, str]:
        """(model key, environment key) of a spec, hashed once per spec object (the catalog hands out
        one object per version of a spec); the object is held so its id is never reused. The
        environment key hashes every field: `spec_hash` leaves out settings at a hash-neutral value
        (a spec saved with the old `shortcut_time_s` 0.02 keeps its hash), and a spec replaced by one
        that differs only there would have gone on planning with the old settings."""
        known = self._keys.get(id(spec))
        if known is None or known[0] is not spec:
            full = hashlib.sha256(spec.model_dump_json().encode()).hexdigest()[:16]
            known = (spec, f"{spec.name}:{spec.world_hash()}", f"{spec.name}:{full}")
            self._keys[id(spec)] = known
        return known[1], known[2]

    def model(self, spec: EnvironmentSpec) -> Checkpoint | None:
        """The active model, reloaded when ACTIVE names a new version; None when untrained.

        A new version that cannot be loaded (corrupt, or made for another world) does not replace a
        model already serving: that one goes on, and the failure is logged.
        """
        version = self.catalog.store.active_version(spec.name)
        if version is None:
            return None
        key = self.keys(spec)[0]
        cached = self._models.get(key)
        if cached is not None and cached.version == version:
            return cached.model
        with self._lock:
            cached = self._models.get(key)
            if cached is None or cached.version != version:
                try:
                    model = checkpoint.load(self.catalog.store.path(spec.name, version), spec)
                except ArtifactError:
                    if cached is None:
                        raise
                    log.warning("model %s of %s cannot be loaded; still serving %s", version, spec.name, cached.version)
                    return cached.model
                cached = _Cached(version, model)
                self._models[key] = cached
        return cached.model

    def grid(self, spec: EnvironmentSpec) -> GridGraph:
        """The environment's A* grid, read from the data folder where a job saved it. A request never
        builds one (a 40⁴ arm grid takes a minute and a gigabyte): 409 GRID_NOT_BUILT until a
        `dataset` or `pipeline` job has. Grids read are kept, least recently used first out, within
        `grid_cache_bytes`."""
        key = f"{spec.name}:{grid_key(spec)}"
        with self._lock:
            graph = self._grids.pop(key, None)
            if graph is None:
                graph = load_grid(grid_path(self.catalog.settings.data_dir, spec.name), grid_key(spec))
                if graph is None:
                    raise ApiError("GRID_NOT_BUILT", f"environment {spec.name!r} has no A* grid yet: it is built by a "
                                   "`dataset` or `pipeline` job")
            self._grids[key] = graph  # most recently used last
            budget = self.catalog.settings.grid_cache_bytes
            while len(self._grids) > 1 and sum(grid_bytes(g) for g in self._grids.values()) > budget:
                self._grids.pop(next(iter(self._grids)))
            return graph

    def environment(self, spec: EnvironmentSpec, need_grid: bool = False) -> Environment:
        """This thread's `Environment` for the spec, with the current model."""
        model = self.model(spec)
        envs: dict[str, Environment] = getattr(self._local, "envs", None) or {}
        self._local.envs = envs
        key = self.keys(spec)[1]  # the whole spec: planner settings live in the Environment
        env = envs.get(key)
        if env is None or env.model is not model:
            env = Environment(spec, model, self.grid(spec) if need_grid else None)
            envs[key] = env
        elif need_grid and not env.has_grid:
            env.use_grid(self.grid(spec))
        return env

    def planned(self, env: Environment, planner: str) -> None:
        """After a plan. A planner's first plan in an environment loads what the next plans reuse (its
        checker's geometry, compiled kernels, OMPL's spaces): tens of thousands of objects, which every
        full collection of the garbage collector would otherwise walk again, while the event loop waits
        (150 ms and more with the libraries' own objects, `settle`). Moved out of its reach once."""
        done = self._planned.setdefault(env, set())
        if planner not in done:
            done.add(planner)
            settle()

    def forget(self, name: str) -> None:
        """Drop what is cached for a deleted environment (other threads drop theirs on next use, as
        their model no longer matches)."""
        with self._lock:
            for cache in (self._models, self._grids):
                for key in [k for k in cache if k.split(":")[0] == name]:
                    del cache[key]
        envs: dict[str, Environment] = getattr(self._local, "envs", None) or {}
        for key in [k for k in envs if k.split(":")[0] == name]:
            del envs[key]


def grid_bytes(graph: GridGraph) -> int:
    """What a grid holds in memory: its free mask and its adjacency's arrays."""
    a = graph.adjacency
    return int(graph.free.nbytes + a.data.nbytes + a.indices.nbytes + a.indptr.nbytes)


def settle() -> None:
    """Move every object alive now out of the garbage collector's reach (`gc.freeze`), as a long-lived
    server's startup and its first plans leave them: imports, app, models, planners. A full collection
    then walks only what requests made since. Measured under 32 clients on simple1: collections of the
    oldest generation took up to 179 ms each, and after a freeze about 1 ms. No collection first, which
    would stall every request for as long: what little garbage is frozen with the rest is kept, once."""
    gc.freeze()
