"""The c-space grid the oracle searches: nodes at cell centres, edges between free neighbours."""

from __future__ import annotations

import hashlib
import itertools
import json
import queue
import zipfile
import zlib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike, NDArray

from oraclenet import atomic
from oraclenet.collision.checker import CollisionChecker
from oraclenet.progress import Progress, ProgressFn, ignore
from oraclenet.robots import collision_checker
from oraclenet.spec import EnvironmentSpec


def entry_node(
    graph: GridGraph,
    q: NDArray[np.float64],
    motion_is_free: Callable[[NDArray[np.float64], NDArray[np.float64]], bool],
    neighbours: int = 8,
) -> int | None:
    """The nearest of `q`'s `neighbours` nearest free nodes that a free straight motion reaches from `q`:
    where a continuous configuration enters (or leaves) the grid."""
    for node in graph.nearest_nodes(q, neighbours):
        if motion_is_free(q, graph.coordinates(node)):
            return int(node)
    return None


def neighbour_offsets(dof: int, connectivity: str) -> NDArray[np.int64]:
    """Half of the neighbour offsets (the other half are their negatives): each undirected edge once."""
    if connectivity == "orthogonal":
        offsets = np.eye(dof, dtype=np.int64)
    else:
        every = np.array(list(itertools.product((-1, 0, 1), repeat=dof)), dtype=np.int64)
        nonzero = every[np.any(every != 0, axis=1)]
        first = nonzero[np.arange(len(nonzero)), np.argmax(nonzero != 0, axis=1)]
        offsets = nonzero[first > 0]  # lexicographically positive
    return offsets


@dataclass
class GridGraph:
    """Nodes of a `shape` grid over the bounds; `free` per node; `adjacency` weighted by c-space length."""

    lo: NDArray[np.float64]
    spacing: NDArray[np.float64]
    shape: tuple[int, ...]
    free: NDArray[np.bool_]
    adjacency: sp.csr_matrix
    continuous: NDArray[np.bool_] | None = None  # axes that wrap around (None: none do)
    connectivity: str = "full"  # "orthogonal": edges along one axis only
    edge_resolution: float | None = None  # the step its edges were checked at (None: the checker's)
    # Arrays the size of the grid that searches on it borrow and hand back as they found them
    # (`oraclenet.oracle.search`): filling them costs more than a short search on an arm's grid. A
    # queue, as planning threads share a grid; a copy of the grid (`dataclasses.replace`) starts empty.
    scratch: queue.SimpleQueue[tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.bool_]]] = field(
        default_factory=queue.SimpleQueue, init=False, repr=False, compare=False
    )

    @property
    def wraps(self) -> bool:
        return self.continuous is not None and bool(self.continuous.any())

    def difference(self, a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
        """b − a, the shortest way round on continuous axes (whose period is the grid's extent)."""
        d: NDArray[np.float64] = np.asarray(b, dtype=np.float64) - np.asarray(a, dtype=np.float64)
        if self.wraps:
            assert self.continuous is not None
            c = self.continuous
            period = (self.spacing * np.asarray(self.shape))[c]
            d[..., c] = d[..., c] - period * np.ceil(d[..., c] / period - 0.5)
        return d

    @property
    def size(self) -> int:
        return int(np.prod(self.shape))

    def coordinates(self, nodes: ArrayLike) -> NDArray[np.float64]:
        idx = np.stack(np.unravel_index(np.asarray(nodes), self.shape), axis=-1)
        return self.lo + (idx + 0.5) * self.spacing

    def nearest_nodes(self, q: ArrayLike, k: int) -> NDArray[np.int64]:
        """Up to `k` free nodes nearest to `q`, nearest first, searched in the cells around it."""
        q = np.asarray(q, dtype=np.float64)
        centre = np.floor((q - self.lo) / self.spacing).astype(np.int64)
        dof = len(self.shape)
        wraps: NDArray[np.bool_] = np.zeros(dof, dtype=bool)
        if self.continuous is not None:
            wraps = self.continuous
        for radius in (1, 2, 4, 8):
            ranges = [
                np.unique(np.mod(np.arange(c - radius, c + radius + 1), n)) if w
                else np.arange(max(0, c - radius), min(n, c + radius + 1))
                for c, n, w in zip(centre, self.shape, wraps)
            ]
            cells = np.stack(np.meshgrid(*ranges, indexing="ij"), axis=-1).reshape(-1, dof)
            nodes = np.ravel_multi_index(tuple(cells.T), self.shape)
            nodes = nodes[self.free[nodes]]
            if len(nodes) >= k or radius == 8:
                d = np.linalg.norm(self.difference(q, self.coordinates(nodes)), axis=1)
                return np.asarray(nodes[np.argsort(d)[:k]], dtype=np.int64)
        return np.empty(0, dtype=np.int64)


def build_grid(
    checker: CollisionChecker, nodes_per_axis: int, connectivity: str, edge_resolution: float | None = None
) -> GridGraph:
    """Occupancy of every node, then every edge between free neighbours whose straight motion is free.

    A diagonal edge also needs the nodes at the corners it passes to be free, so no path cuts a corner
    of an obstacle between grid nodes.

    On continuous axes the grid also joins the last node to the first (the seam), by the same rules.
    Edges are checked at `edge_resolution` (default: the checker's resolution).
    """
    space = checker.space
    shape = (nodes_per_axis,) * space.dof
    spacing = space.extent / nodes_per_axis
    continuous = space.continuous.copy() if space.wraps else None
    graph = GridGraph(
        space.lo.copy(), spacing, shape, np.zeros(0, bool), sp.csr_matrix((0, 0)), continuous, connectivity,
        edge_resolution,
    )
    size = graph.size
    free = checker.are_valid(graph.coordinates(np.arange(size)))
    graph.free = free
    free_grid = free.reshape(shape)
    rows, cols, weights = [], [], []
    index = np.arange(size).reshape(shape)
    for offset in neighbour_offsets(space.dof, connectivity):
        src = tuple(slice(max(0, -o), n - max(0, o)) for o, n in zip(offset, shape))
        dst = tuple(slice(max(0, o), n - max(0, -o)) for o, n in zip(offset, shape))
        ok = free_grid[src] & free_grid[dst]
        moving = np.flatnonzero(offset)
        for k in range(1, len(moving)):  # corners of the sub-cube the diagonal crosses
            for axes in itertools.combinations(moving, k):
                partial = np.zeros_like(offset)
                partial[list(axes)] = offset[list(axes)]
                mid = tuple(slice(max(0, -o) + p, n - max(0, o) + p) for o, p, n in zip(offset, partial, shape))
                ok &= free_grid[mid]
        u = index[src][ok]
        v = index[dst][ok]
        keep = motions_are_free(checker, graph.coordinates(u), graph.coordinates(v), edge_resolution)
        rows.append(u[keep])
        cols.append(v[keep])
        weights.append(np.full(int(keep.sum()), float(np.linalg.norm(offset * spacing))))
        if graph.wraps:
            u, v = _seam_candidates(graph, free_grid, offset)
            a, b = graph.coordinates(u), graph.coordinates(v)
            keep = motions_are_free(checker, a, b, edge_resolution)
            rows.append(u[keep])
            cols.append(v[keep])
            weights.append(np.linalg.norm(space.difference(a[keep], b[keep]), axis=1).reshape(-1))
    r, c, w = (np.concatenate(x) if x else np.zeros(0) for x in (rows, cols, weights))
    adjacency = sp.coo_matrix((np.r_[w, w], (np.r_[r, c], np.r_[c, r])), shape=(size, size)).tocsr()
    graph.adjacency = adjacency
    return graph


def motions_are_free(
    checker: CollisionChecker,
    a: NDArray[np.float64],
    b: NDArray[np.float64],
    resolution: float | None = None,
    chunk: int = 65_536,
) -> NDArray[np.bool_]:
    """For motions whose ends are known valid: whether each straight motion a[i] → b[i] is free at the
    checker's resolution, with the configurations of many motions checked in one batch (the same
    points `CollisionChecker.motion_is_free` checks, so a grid edge is free exactly when it says so)."""
    space = checker.space
    free: NDArray[np.bool_] = np.ones(len(a), dtype=bool)
    if len(a) == 0 or checker.nothing_to_hit:
        return free
    if checker.robot.sweep_collides(checker.scene, a[0], b[0]) is not None:  # exact sweeps: one by one
        return np.array([checker.motion_is_free(x, y) for x, y in zip(a, b)], dtype=bool)
    delta = space.difference(a, b)
    step = resolution or checker.resolution
    steps = np.maximum(1, np.ceil(np.linalg.norm(delta, axis=1) / step).astype(np.int64))
    for n in np.unique(steps):
        if n == 1:
            continue  # no configuration strictly between the ends
        which = np.flatnonzero(steps == n)
        t = (np.arange(1, n) / n)[None, :, None]
        for start in range(0, len(which), max(1, chunk // int(n - 1))):
            rows = which[start : start + max(1, chunk // int(n - 1))]
            points = space.wrap(a[rows, None, :] + t * delta[rows, None, :]).reshape(-1, space.dof)
            free[rows] = checker.are_valid(points).reshape(len(rows), int(n - 1)).all(axis=1)
    return free


def _seam_candidates(
    graph: GridGraph, free_grid: NDArray[np.bool_], offset: NDArray[np.int64]
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Free node pairs `offset` apart that cross the seam of at least one continuous axis (and leave
    no other axis's bounds), with the corner rule applied as for the other edges. Axes of fewer than
    three nodes get no seam edges: their ends are neighbours already."""
    assert graph.continuous is not None
    shape = np.asarray(graph.shape)
    idx = np.stack(np.unravel_index(np.arange(graph.size), graph.shape), axis=-1)
    seam = graph.continuous & (shape >= 3)
    raw = idx + offset
    outside = (raw < 0) | (raw >= shape)
    ok = np.any(outside & seam, axis=1) & ~np.any(outside & ~seam, axis=1)
    idx = idx[ok]
    ok = np.ones(len(idx), dtype=bool)

    def nodes(partial: NDArray[np.int64]) -> NDArray[np.int64]:
        cells = np.mod(idx + partial, shape)
        return np.asarray(np.ravel_multi_index(tuple(cells.T), graph.shape), dtype=np.int64)

    u, v = nodes(np.zeros_like(offset)), nodes(offset)
    ok &= graph.free[u] & graph.free[v]
    moving = np.flatnonzero(offset)
    for k in range(1, len(moving)):
        for axes in itertools.combinations(moving, k):
            partial = np.zeros_like(offset)
            partial[list(axes)] = offset[list(axes)]
            ok &= graph.free[nodes(partial)]
    return u[ok], v[ok]


GRID_FORMAT = "oraclenet-grid/1"


def save_grid(graph: GridGraph, path: str | Path, key: str) -> None:
    """Write the grid (occupancy and edges) atomically, tagged with `key`, the hash of what it depends on."""
    adjacency = graph.adjacency.tocsr()
    with atomic.atomic_path(path) as tmp, open(tmp, "wb") as f:
        np.savez(
            f,
            lo=graph.lo,
            spacing=graph.spacing,
            shape=np.asarray(graph.shape, dtype=np.int64),
            free=graph.free,
            continuous=graph.continuous if graph.continuous is not None else np.zeros(0, dtype=bool),
            indptr=adjacency.indptr,
            indices=adjacency.indices,
            data=adjacency.data,
            meta=np.array(json.dumps({
                "format": GRID_FORMAT, "key": key, "connectivity": graph.connectivity,
                "edge_resolution": graph.edge_resolution,
            })),
        )


def load_grid(path: str | Path, key: str) -> GridGraph | None:
    """The grid saved at `path` if it was built for `key`, else None (missing, stale or unreadable:
    the caller builds it again)."""
    try:
        with np.load(path, allow_pickle=False) as z:
            meta = json.loads(str(z["meta"]))
            if meta.get("format") != GRID_FORMAT or meta.get("key") != key:
                return None
            shape = tuple(int(v) for v in z["shape"])
            size = int(np.prod(shape))
            continuous = z["continuous"].astype(bool)
            return GridGraph(
                lo=z["lo"].astype(np.float64),
                spacing=z["spacing"].astype(np.float64),
                shape=shape,
                free=z["free"].astype(bool),
                adjacency=sp.csr_matrix((z["data"], z["indices"], z["indptr"]), shape=(size, size)),
                continuous=continuous if continuous.size else None,
                connectivity=str(meta.get("connectivity", "full")),
                edge_resolution=meta.get("edge_resolution"),
            )
    except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile, zlib.error):
        return None


def grid_key(spec: EnvironmentSpec) -> str:
    """What the oracle's grid depends on: the world, the grid's resolution and its connectivity."""
    o = spec.oracle
    blob = json.dumps([spec.world_hash(), o.nodes_per_axis, o.connectivity, o.edge_resolution, GRID_FORMAT])
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def make_grid(
    spec: EnvironmentSpec, checker: CollisionChecker | None = None, progress: ProgressFn = ignore
) -> GridGraph:
    checker = checker or collision_checker(spec)
    progress(Progress("grid", 0.0, "building the c-space grid"))
    o = spec.oracle
    graph = build_grid(checker, o.nodes_per_axis, o.connectivity, o.edge_resolution)
    progress(Progress("grid", 1.0, f"{int(graph.free.sum())} of {graph.size} nodes free"))
    return graph


def cached_grid(
    spec: EnvironmentSpec, path: str | Path, checker: CollisionChecker | None = None, progress: ProgressFn = ignore
) -> GridGraph:
    """The spec's grid from `path` if it was saved for this world and grid, else built and saved there:
    a large grid (a 40⁴ arm grid is about a minute) is built once for every shard, the A* baseline and
    the service."""
    key = grid_key(spec)
    graph = load_grid(path, key)
    if graph is None:
        graph = make_grid(spec, checker, progress)
        save_grid(graph, path, key)
    return graph


def grid_path(data_dir: str | Path, env: str) -> Path:
    return Path(data_dir) / "datasets" / env / "grid.npz"
