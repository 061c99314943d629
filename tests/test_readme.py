"""Every command the README shows runs, as written: the curl walk-through against a live `oraclenet up`,
the command-line lines, and the viewer's address. A README example that answers an error (as the arm4
start in collision once did) fails here.

The command-line lines that make datasets, train or benchmark run with size caps appended (argparse takes
the last value of an option), so that they take seconds: the command, its options and its outputs are the
README's; only the sizes are smaller."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import urllib.request
from pathlib import Path

import pytest

from tests.workers.test_workers_launcher import _free_port
from tests.workers.test_workers_supervision import _job, _until, _up

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
BIN = Path(sys.executable).parent
ENDED = ("finished", "failed", "canceled", "stopped")
MODELS = ("simple1", "difficult3", "arm3", "arm4", "arm6", "panda_shelf")

pytestmark = pytest.mark.skipif(not all((ROOT / "models" / m).is_dir() for m in MODELS),
                                reason="needs the shipped models")

# Appended to the README's line for each subcommand: the same command at a size that runs in seconds.
CAPS = {
    "dataset": ["--paths", "300"],
    "train": ["--max-minutes", "0.05"],
    "aggregate": ["--rounds", "1", "--minutes", "0.05", "--queries", "20", "--max-states", "40"],
    "benchmark": ["--queries", "3", "--rrtstar-queries", "1", "--astar-queries", "0"],
}


def commands(text: str) -> list[str]:
    """The commands of the README's bash blocks: comments dropped (a `#` outside quotes, as bash reads
    it), a command's continued lines (a trailing backslash, or a quote still open) joined."""
    out: list[str] = []
    for block in re.findall(r"```bash\n(.*?)```", text, flags=re.S):
        pending, quoted = "", False
        for line in block.splitlines():
            kept, quoted = _code(line, quoted)
            if not pending and not kept.strip():
                continue
            pending += kept.rstrip()
            if quoted or pending.endswith("\\"):
                pending += "\n"
                continue
            out.append(pending.strip())
            pending = ""
    return out


def _code(line: str, quoted: bool) -> tuple[str, bool]:
    """The line up to its comment, and whether a single quote is still open at its end."""
    for i, ch in enumerate(line):
        if ch == "'":
            quoted = not quoted
        elif ch == "#" and not quoted and (i == 0 or line[i - 1].isspace()):
            return line[:i], quoted
    return line, quoted


def test_the_readme_lists_the_commands_this_file_runs() -> None:
    found = commands(README)
    assert found[:2] == ["make run", "make test"]
    curls = [c for c in found if c.startswith("curl")]
    cli = [c for c in found if c.startswith(".venv/bin/oraclenet")]
    assert len(curls) >= 9 and len(cli) >= 10
    assert len(found) == 2 + len(curls) + len(cli), [c for c in found if c not in curls + cli][2:]
    assert "http://localhost:8000/" in README  # the viewer's address


def test_the_curl_walk_through_and_the_viewer_address_against_a_live_service(tmp_path: Path) -> None:
    shutil.copytree(ROOT / "models", tmp_path / "models")
    port = _free_port()
    with _up(tmp_path, workers=1, port=port) as (base, _):
        job_id = None
        for command in [c for c in commands(README) if c.startswith("curl")]:
            command = command.replace("localhost:8000", f"127.0.0.1:{port}")
            if "<id>" in command:
                assert job_id is not None, "the README polls a job before it submits one"
                command = command.replace("<id>", job_id)
            done = subprocess.run(["bash", "-c", command], cwd=tmp_path, capture_output=True, text=True, timeout=120)
            assert done.returncode == 0, (command, done.stderr)
            output = done.stdout
            if " -o " in command:
                target = tmp_path / command.rsplit(" -o ", 1)[1].split()[0]
                assert target.read_bytes().startswith(b"\x89PNG"), (command, target.read_bytes()[:300])
            elif command.startswith("curl -si"):
                status = output.splitlines()[0]
                assert re.match(r"HTTP/1.1 2\d\d", status), (command, output)
                found = re.search(r"^location: /jobs/(\S+)", output, flags=re.M | re.I)
                job_id = found.group(1) if found else job_id
            else:
                body = json.loads(output)
                assert body.get("error") is None, (command, body)
                if "/jobs/" in command:  # the walk-through plans on its new environment next
                    polled = str(job_id)
                    _until(lambda: _job(base, polled)["status"] in ENDED, 420, "the README's pipeline")  # noqa: B023
                    assert _job(base, polled)["status"] == "finished", _job(base, polled)
        with urllib.request.urlopen(f"{base}/", timeout=10) as r:  # the README's viewer address
            assert r.url.endswith("/ui/") and b"<title>OracleNet viewer</title>" in r.read()


def test_the_command_line_lines(tmp_path: Path) -> None:
    for name in MODELS:
        shutil.copytree(ROOT / "models" / name, tmp_path / "models" / name)
    shutil.copytree(ROOT / "benchmarks" / "maps", tmp_path / "benchmarks" / "maps",
                    ignore=shutil.ignore_patterns("models", "*.json", "*.md"))
    (tmp_path / ".venv").mkdir()
    (tmp_path / ".venv" / "bin").symlink_to(BIN)
    env = {**os.environ, "ORACLENET_DATA_DIR": str(tmp_path / "data"), "ORACLENET_MODELS_DIR": str(tmp_path / "models"),
           "OMP_NUM_THREADS": "1", "PYTHONPATH": str(ROOT)}
    for command in [c for c in commands(README) if c.startswith(".venv/bin/oraclenet")]:
        words = command.split()
        extra = CAPS.get(words[1], [])
        if words[1] == "benchmark":
            extra = [*extra, "--out", str(tmp_path / "bench")]
        done = subprocess.run(["bash", "-c", " ".join([command, *extra])], cwd=tmp_path, env=env,
                              capture_output=True, text=True, timeout=600)
        assert done.returncode == 0, (command, done.stdout[-2000:], done.stderr[-2000:])
        if "--png" in words:
            assert (tmp_path / words[words.index("--png") + 1]).read_bytes().startswith(b"\x89PNG")
        if "--output" in words:
            assert (tmp_path / words[words.index("--output") + 1]).is_file()
        if "--json" in words:
            assert json.loads(done.stdout)["success"] is True
