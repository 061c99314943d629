"""A benchmark's records (`oraclenet.evaluation.records`): a reader of `benchmarks/` finds, beside each
table, the command that remakes it and the machine that measured it."""

from __future__ import annotations

import json
from pathlib import Path

from oraclenet.evaluation import command_line, machine, write_records


def test_the_records_name_their_command_and_machine_beside_the_figures(tmp_path: Path) -> None:
    command = command_line("/somewhere/benchmarks/worst_paths.py", ["arm3", "--queries", "10"])
    assert command == "python benchmarks/worst_paths.py arm3 --queries 10"
    write_records(tmp_path / "worst_paths", command, {"results": [{"environment": "arm3"}]}, "# table\n")
    record = json.loads((tmp_path / "worst_paths.json").read_text())
    assert record == {"command": command, "machine": machine(), "results": [{"environment": "arm3"}]}
    assert (tmp_path / "worst_paths.md").read_text() == "# table\n"
    assert not [p.name for p in tmp_path.iterdir() if p.suffix not in (".json", ".md")]  # no temporary left
