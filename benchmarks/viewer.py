"""The browser viewer in a real headless Chromium (Debian's `chromium`, driven by playwright): click a
start and a goal on `difficult3`, time each click until the path is drawn, and take the README's
screenshot. `tests/service/test_viewer.py` drives the same page through the helpers here.

    python -m benchmarks.viewer --clicks 40     # -> benchmarks/viewer.md, viewer.json, docs/viewer.png

It starts its own `oraclenet up` (embedded Redis, 1 worker) on a temporary data folder, with copies of
the shipped models it needs.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import statistics
import subprocess
import tempfile
import time
import urllib.request
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.chaos import Service, free_port

ROOT = Path(__file__).resolve().parents[1]
# Debian's package; playwright's own browser download cannot run here (closed network).
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
# Without the background-networking flags Chromium keeps dialling out, and the closed network refuses it.
FLAGS = [
    "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
    "--disable-component-update", "--disable-sync",
]
VIEWPORT: Any = {"width": 1500, "height": 960}  # playwright's ViewportSize


@contextmanager
def browser_page(base: str, env: str) -> Iterator[Any]:
    """A Chromium page on the viewer, opened on `env`, once the page says it is ready."""
    from playwright.sync_api import sync_playwright

    if CHROMIUM is None:
        raise RuntimeError("no chromium on PATH: `apt-get install chromium` (the tests' .ci/run does)")
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
        try:
            page = browser.new_page(viewport=VIEWPORT)
            open_environment(page, base, env)
            yield page
        finally:
            browser.close()


def open_environment(page: Any, base: str, env: str) -> None:
    page.goto(f"{base}/?env={env}")  # / redirects to /ui/, keeping the query
    page.wait_for_selector("body[data-ready=true]", timeout=20_000)


def click_world(page: Any, point: tuple[float, float]) -> None:
    """Click a world point of a 2D map on the viewer's first view."""
    where = page.evaluate("([x, y]) => window.oraclenetViewer.cssPoint(x, y)", list(point))
    page.locator("#view-a").click(position=where)


def click_plan(page: Any, start: tuple[float, float], goal: tuple[float, float]) -> tuple[dict[str, Any], Any, float]:
    """Click a start, then a goal, and wait for the path to be drawn: the request the page sent, the
    API's answer (JSON), and the page's own time from the goal's click to the drawn path (ms)."""
    click_world(page, start)
    page.evaluate("window.oraclenetViewer.clickToPathMs = null")
    with page.expect_response(lambda r: r.url.endswith("/plan") and r.request.method == "POST") as answer:
        click_world(page, goal)
    page.wait_for_function("window.oraclenetViewer.clickToPathMs !== null", timeout=30_000)
    response = answer.value
    ms = float(page.evaluate("window.oraclenetViewer.clickToPathMs"))
    return response.request.post_data_json, response.json(), ms


@contextmanager
def service(models: list[str], workers: int = 1) -> Iterator[str]:
    """`oraclenet up` on a temporary folder, with copies of the named shipped models."""
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        for name in models:
            shutil.copytree(ROOT / "models" / name, root / "models" / name)
        launcher = Service(root / "data", root / "models", free_port(), workers=workers)
        launcher.start()
        base = f"http://127.0.0.1:{launcher.port}"
        try:
            deadline = time.monotonic() + 60
            while True:
                try:
                    with urllib.request.urlopen(f"{base}/health", timeout=2):
                        break
                except OSError:
                    if time.monotonic() > deadline or launcher.process is None or launcher.process.poll() is not None:
                        raise RuntimeError("oraclenet up did not answer within 60 s") from None
                    time.sleep(0.3)
            yield base
        finally:
            launcher.stop()


def _queries(n: int, seed: int) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """Random free start and goal pairs on difficult3 that one straight motion does not join."""
    from oraclenet.builtins import builtin_spec
    from oraclenet.robots import collision_checker

    checker = collision_checker(builtin_spec("difficult3"))
    rng = np.random.default_rng(seed)
    out: list[tuple[tuple[float, float], tuple[float, float]]] = []
    while len(out) < n:
        a, b = np.round(rng.uniform(0, 100, size=(2, 2)), 1)
        if checker.is_valid(a) and checker.is_valid(b) and not checker.motion_is_free(a, b):
            out.append(((float(a[0]), float(a[1])), (float(b[0]), float(b[1]))))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--clicks", type=int, default=40)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks")
    parser.add_argument("--screenshot", type=Path, default=ROOT / "docs" / "viewer.png")
    args = parser.parse_args()

    page_ms: list[float] = []
    wall_ms: list[float] = []
    server_ms: list[float] = []
    errors: list[dict[str, Any]] = []
    shipped = sorted(p.name for p in (ROOT / "models").iterdir() if p.is_dir())  # as `make run` lists them
    with service(shipped) as base, browser_page(base, "difficult3") as page:
        click_plan(page, (5, 5), (95, 95))  # warm-up: the first plan loads the model
        for start, goal in _queries(args.clicks, args.seed):
            t0 = time.perf_counter()
            sent, answer, ms = click_plan(page, start, goal)
            wall_ms.append((time.perf_counter() - t0) * 1e3)
            page_ms.append(ms)
            if "error" in answer:  # drawn as the error's code and message, timed the same
                errors.append({"request": sent, "error": answer["error"]})
            else:
                server_ms.append(answer["timings"]["total_s"] * 1e3)
        # The README's picture: the corner-to-corner query, OracleNet beside RRT-Connect.
        page.select_option("#planner-b", "rrtconnect")
        click_plan(page, (5, 5), (95, 95))
        page.wait_for_selector("#results tbody tr[data-planner=rrtconnect]")
        args.screenshot.parent.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(args.screenshot))

    def summary(xs: list[float]) -> dict[str, float]:
        return {"median": statistics.median(xs), "p99": float(np.percentile(xs, 99)), "max": max(xs)}

    result = {
        "command": f"python -m benchmarks.viewer --clicks {args.clicks} --seed {args.seed}",
        "machine": f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores",
        "chromium": subprocess.run([CHROMIUM or "chromium", "--version"], capture_output=True,
                                   text=True).stdout.strip(),
        "clicks": args.clicks,
        "click_to_drawn_ms": summary(page_ms),
        "python_click_to_drawn_ms": summary(wall_ms),
        "server_plan_ms": summary(server_ms),
        "errors": errors,
        "target_ms": 1000.0,
    }
    (args.out / "viewer.json").write_text(json.dumps(result, indent=2) + "\n")
    p, w, s = result["click_to_drawn_ms"], result["python_click_to_drawn_ms"], result["server_plan_ms"]
    met = "met" if p["max"] < 1000 else "MISSED"
    (args.out / "viewer.md").write_text(f"""# The viewer: from a click to a drawn path on difficult3

`{result["command"]}` ({result["machine"]}; {result["chromium"]}, headless, driven by playwright; the
service is `oraclenet up` with its embedded Redis and 1 worker, on the same machine).

{args.clicks} random free start and goal pairs that one straight motion does not join. Each is two clicks
on the map; the time runs from the goal's click to the path drawn on the canvas.

| | median | p99 | max |
|---|---|---|---|
| click → drawn path, in the page (ms) | {p["median"]:.1f} | {p["p99"]:.1f} | {p["max"]:.1f} |
| the same from the driving script, clicks included (ms) | {w["median"]:.1f} | {w["p99"]:.1f} | {w["max"]:.1f} |
| of which the server's planning (`timings.total_s`, ms) | {s["median"]:.1f} | {s["p99"]:.1f} | {s["max"]:.1f} |

Answered with an error (shown in the page as its code and message): {len(errors)} of {args.clicks}{
"".join(f"; `{e['error']['code']}` for {e['request']['start']} → {e['request']['goal']}" for e in errors)}.

Target: under 1 s from a click to a drawn path: **{met}** (max {p["max"]:.0f} ms).
The screenshot in the README (`docs/viewer.png`) is this run's last view: OracleNet beside RRT-Connect.
""")
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
