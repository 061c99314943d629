"""The records a script under `benchmarks/` leaves: its figures as JSON and as markdown side by side, the
JSON naming the command that made it and the machine it ran on, both written atomically, so a rerun
never leaves half a record where a reader (or the before-stop hook) looks for one."""

from __future__ import annotations

import json
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from oraclenet import atomic
from oraclenet.evaluation.runner import machine

__all__ = ["command_line", "measure_alone", "write_records"]


def command_line(script: str, argv: Sequence[str] | None = None) -> str:
    """How `script` was run, as its records give it: `python benchmarks/NAME.py ARGS`."""
    return " ".join(["python", f"benchmarks/{Path(script).name}", *(sys.argv[1:] if argv is None else argv)])


def measure_alone() -> None:
    """One torch and one BLAS thread, and the compiled kernels built before the first plan is timed: a
    plan measured as a planning process of the service runs one (`oraclenet.threads`)."""
    import torch

    from oraclenet.kernels import compile_kernels
    from oraclenet.threads import limit_blas_threads

    torch.set_num_threads(1)
    limit_blas_threads(1)
    compile_kernels()


def write_records(stem: str | Path, command: str, payload: Mapping[str, Any], markdown: str) -> None:
    """`STEM.json` ({"command", "machine", **payload}) and `STEM.md` (`markdown`)."""
    record = {"command": command, "machine": machine(), **payload}
    atomic.write_text(Path(f"{stem}.json"), json.dumps(record, indent=1) + "\n")
    atomic.write_text(Path(f"{stem}.md"), markdown)
