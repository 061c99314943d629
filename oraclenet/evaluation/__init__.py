"""Evaluation: the paper's Tables I and II (`runner`), the figures computed from their plan results
(`metrics`), the Markdown tables (`report`), the paper's figures (`plots`) and the records the scripts
under `benchmarks/` write (`records`)."""

from oraclenet.evaluation.metrics import (
    length_ratio,
    nontrivial,
    nontrivial_targets_missed,
    rate,
    speedup,
    summary,
    targets_missed,
    times,
)
from oraclenet.evaluation.plots import figures, time_vs_dimension, time_vs_length
from oraclenet.evaluation.records import command_line, measure_alone, write_records
from oraclenet.evaluation.report import PAPER, markdown_table, nontrivial_table, offline_table, write_table
from oraclenet.evaluation.runner import machine, random_queries, run_benchmark

__all__ = [
    "PAPER",
    "command_line",
    "figures",
    "length_ratio",
    "machine",
    "markdown_table",
    "measure_alone",
    "nontrivial",
    "nontrivial_table",
    "nontrivial_targets_missed",
    "offline_table",
    "random_queries",
    "rate",
    "run_benchmark",
    "speedup",
    "summary",
    "targets_missed",
    "time_vs_dimension",
    "time_vs_length",
    "times",
    "write_records",
    "write_table",
]
