"""schemathesis with every check, against the live server: the committed openapi.yaml, the API run by
uvicorn as `oraclenet up` runs it (an API key set, the local Redis, copies of two shipped models), every
phase (coverage, fuzzing, stateful), with the configuration in schemathesis.toml.

    python -m benchmarks.contract_live --examples 50

Writes benchmarks/contract_live.{md,json}: the summary schemathesis printed, failures and warnings.
Target (issue 11): 0 failures, 0 responses of 5xx, no request over 5 s.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import httpx

from oraclenet import atomic
from oraclenet.evaluation import machine

ROOT = Path(__file__).resolve().parent.parent
OUT = Path(__file__).resolve().parent
KEY = "contract-live-key"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--examples", type=int, default=50)
    parser.add_argument("--port", type=int, default=8791)
    parser.add_argument("--redis", default="redis://127.0.0.1:6379/13")
    args = parser.parse_args()
    work = Path(tempfile.mkdtemp(prefix="oraclenet-contract-"))
    for name in ("simple1", "arm3"):
        shutil.copytree(ROOT / "models" / name, work / "models" / name)
    env = {**os.environ, "ORACLENET_API_KEY": KEY, "ORACLENET_DATA_DIR": str(work / "data"),
           "ORACLENET_MODELS_DIR": str(work / "models"), "REDIS_URL": args.redis,
           "ORACLENET_QUEUE_NAME": f"contract-{os.getpid()}", "OMP_NUM_THREADS": "1", "PYTHONPATH": str(ROOT)}
    api = subprocess.Popen([sys.executable, "-m", "uvicorn", "service.app:create_app", "--factory",
                            "--port", str(args.port)], env=env, cwd=ROOT,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            try:
                if httpx.get(f"http://127.0.0.1:{args.port}/health").status_code == 200:
                    break
            except httpx.HTTPError:
                time.sleep(0.3)
        command = ["schemathesis", "run", "openapi.yaml", "--url", f"http://127.0.0.1:{args.port}",
                   "--checks", "all", "-n", str(args.examples), "--request-timeout", "5",
                   "-H", "Authorization: Bearer <key>"]
        run = [shutil.which("schemathesis", path=os.path.dirname(sys.executable)) or "schemathesis",
               *command[1:-1], f"Authorization: Bearer {KEY}"]
        started = time.monotonic()
        done = subprocess.run(run, cwd=ROOT, capture_output=True, text=True, timeout=1800)
        took = time.monotonic() - started
    finally:
        api.terminate()
        api.wait(30)
        shutil.rmtree(work, ignore_errors=True)
    printed = re.sub(r"\x1b\[[0-9;]*m", "", done.stdout)
    at = printed.find("=== SUMMARY")
    summary = printed[printed.rfind("\n", 0, at) + 1 :] if at >= 0 else printed[-3000:]
    cases = re.search(r"(\d+) generated, (\d+) passed", printed)
    failures = re.search(r"(\d+) failures?", summary.splitlines()[-1]) if summary else None
    result = {
        "command": "python -m benchmarks.contract_live " + " ".join(sys.argv[1:]),
        "schemathesis": " ".join(command), "machine": machine(), "exit_code": done.returncode,
        "seconds": took, "generated": int(cases.group(1)) if cases else None,
        "passed": int(cases.group(2)) if cases else None,
        "failures": int(failures.group(1)) if failures else 0, "summary": summary.strip(),
    }
    atomic.write_text(OUT / "contract_live.json", json.dumps(result, indent=2) + "\n")
    atomic.write_text(OUT / "contract_live.md", (
        "# The contract against the live server\n\n"
        f"`{result['command']}` on {result['machine']}: `{result['schemathesis']}` against uvicorn serving"
        " the app with an API key, the local Redis and two shipped models; every phase (coverage, fuzzing,"
        " stateful); schemathesis.toml names the operations whose semantic rules answer a documented 422."
        f"\n\n- test cases: {result['generated']} generated, {result['passed']} passed; failures:"
        f" {result['failures']} (target 0); exit code {result['exit_code']}; {took:.0f} s\n\n"
        "What schemathesis printed at the end:\n\n```\n" + summary.strip() + "\n```\n"
    ))
    print(result["summary"])
    return done.returncode


if __name__ == "__main__":
    sys.exit(main())
