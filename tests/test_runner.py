"""`run_benchmark`, the Tables' row, over real plans of a shipped model."""

from __future__ import annotations

from pathlib import Path

from oraclenet.cli import load_environment
from oraclenet.evaluation import run_benchmark

MODELS = str(Path(__file__).resolve().parents[1] / "models")


def test_each_query_that_needs_the_network_is_timed_over_every_try() -> None:
    env = load_environment("difficult1", MODELS)
    row, raw = run_benchmark(env, 16, rrtstar_queries=0, astar_queries=0, tries=2)
    nt = row["nontrivial"]
    assert nt["queries"] == sum(not r.stats.direct for r in raw["records"]["oraclenet"]) > 0
    fastest, own, first = nt["time_s_fastest"], nt["time_s"], nt["time_s_interleaved"]
    assert fastest["tries"] == 2 and nt["time_s_pass"] == "own"
    # each query's fastest try is no slower than either pass, whatever the host did meanwhile
    for t in (own, first):
        assert fastest["median"] <= t["median"] and fastest["max"] <= t["max"]
    # the first pass is the records' own: the plans interleaved with the baselines
    assert first["max"] == max(r.timings["total_s"] for r in raw["records"]["oraclenet"] if not r.stats.direct)
    one_try, _ = run_benchmark(env, 16, rrtstar_queries=0, astar_queries=0, tries=1)
    assert "time_s_fastest" not in one_try["nontrivial"] and one_try["nontrivial"]["time_s_pass"] == "first"
    assert one_try["nontrivial"]["queries"] == nt["queries"]


def test_the_same_queries_give_the_same_length_ratios_run_after_run() -> None:
    # A*'s path is shortcut at random after its rewiring: unseeded, its worst ratio to OracleNet's moved
    # by a few hundredths from one run of the table to the next.
    env = load_environment("difficult1", MODELS)
    first, _ = run_benchmark(env, 12, rrtstar_queries=0, astar_queries=12, tries=1)
    again, _ = run_benchmark(env, 12, rrtstar_queries=0, astar_queries=12, tries=1)
    assert first["length_ratio"]["astar"]["n"] > 0
    assert first["length_ratio"]["astar"] == again["length_ratio"]["astar"]
