"""The oracle: optimal (or, where a grid is too big, sampled and simplified) paths that the network learns
to imitate. `grid` is the c-space grid, `search` its Dijkstra and A*, `ompl` the sampling planners, and
`dataset` turns their paths into training data, in shards."""

from oraclenet.oracle.dataset import (
    Dataset,
    aggregation_path,
    dataset_path,
    generate_dataset,
    generate_shard,
    keep_labels,
    load_dataset,
    merge_shards,
    run_folder,
    save_dataset,
    shard_path,
    shard_sizes,
    stored_labels,
)
from oraclenet.oracle.grid import (
    GridGraph,
    build_grid,
    cached_grid,
    grid_key,
    grid_path,
    load_grid,
    make_grid,
    save_grid,
)
from oraclenet.oracle.ompl import OmplResult, best_ompl_plan, ompl_plan
from oraclenet.oracle.search import astar, sample_node_pairs, sample_source_targets, shortest_paths

__all__ = [
    "Dataset",
    "aggregation_path",
    "GridGraph",
    "OmplResult",
    "astar",
    "build_grid",
    "cached_grid",
    "dataset_path",
    "generate_dataset",
    "generate_shard",
    "grid_key",
    "grid_path",
    "keep_labels",
    "load_dataset",
    "load_grid",
    "make_grid",
    "merge_shards",
    "best_ompl_plan",
    "ompl_plan",
    "sample_node_pairs",
    "sample_source_targets",
    "save_dataset",
    "save_grid",
    "run_folder",
    "shard_path",
    "shard_sizes",
    "stored_labels",
    "shortest_paths",
]
