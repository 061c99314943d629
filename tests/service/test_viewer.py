"""The browser viewer, in a real headless Chromium (Debian's package, driven by playwright) against a live
`oraclenet up`: what it draws is what the API answers, its errors are the API's, arms are drawn along
their path, and an environment drawn in the page trains through the pipeline and plans."""

from __future__ import annotations

import json
import os
import shutil
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from benchmarks.viewer import CHROMIUM, browser_page, click_plan, click_world, open_environment
from tests.workers.test_workers_supervision import _call, _up

ROOT = Path(__file__).resolve().parents[2]
MODELS = ("difficult3", "arm4", "panda_shelf")

try:
    import playwright  # noqa: F401
except ImportError:  # pragma: no cover
    HAVE_PLAYWRIGHT = False
else:
    HAVE_PLAYWRIGHT = True

# CI installs the browser (.ci/run), so there a missing one is a failure, not a skip.
_missing = CHROMIUM is None or not HAVE_PLAYWRIGHT
if _missing and os.environ.get("CI") == "true":
    raise RuntimeError("the viewer tests need chromium and playwright: .ci/run installs them")
pytestmark = [
    pytest.mark.skipif(_missing, reason="needs Debian's chromium and playwright (requirements-dev.txt)"),
    pytest.mark.skipif(not all((ROOT / "models" / m).is_dir() for m in MODELS), reason="needs the shipped models"),
]

PATH_RGB = (0xD6, 0x27, 0x28)  # the first view's path colour


@pytest.fixture(scope="module")
def live(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    root = tmp_path_factory.mktemp("viewer")
    for name in MODELS:
        shutil.copytree(ROOT / "models" / name, root / "models" / name)
    with _up(root, workers=1) as (base, _):
        yield base


@pytest.fixture
def page(live: str) -> Iterator[Any]:
    with browser_page(live, "difficult3") as p:
        yield p


def _pixel(page: Any, canvas: str, u: float, v: float) -> tuple[int, int, int]:
    rgba = page.evaluate(
        "([sel, u, v]) => Array.from(document.querySelector(sel).getContext('2d')"
        ".getImageData(Math.round(u), Math.round(v), 1, 1).data)", [canvas, u, v])
    return int(rgba[0]), int(rgba[1]), int(rgba[2])


def test_clicking_a_start_and_a_goal_draws_the_path_the_api_answers(page: Any, live: str) -> None:
    sent, answer, ms = click_plan(page, (5, 5), (95, 95))
    assert sent["environment"] == "difficult3" and sent["planner"] == "oraclenet"
    assert sent["start"] == pytest.approx([5, 5], abs=0.6) and sent["goal"] == pytest.approx([95, 95], abs=0.6)
    assert answer["success"] and not answer["stats"]["direct"]

    # The same request, made directly: the seed makes it the same path, so the page shows the API's answer.
    status, again = _call("POST", f"{live}/plan", sent)
    assert status == 200 and again["path"] == answer["path"]

    drawn = page.evaluate("window.oraclenetViewer.drawn.a")
    assert drawn["planner"] == "oraclenet" and len(drawn["pixels"]) == len(answer["path"]) > 2
    # Every segment is really on the canvas, in the path's colour, where the waypoints map to.
    for (u0, v0), (u1, v1) in zip(drawn["pixels"], drawn["pixels"][1:]):
        r, g, b = _pixel(page, "#view-a", (u0 + u1) / 2, (v0 + v1) / 2)
        assert abs(r - PATH_RGB[0]) < 40 and g < 90 and b < 90, ((u0, v0), (u1, v1), (r, g, b))
    row = page.locator("#results tbody tr[data-planner=oraclenet] td")
    cells = row.all_inner_texts()
    assert cells[1] == "yes" and cells[2] == f"{answer['length']:.3f}"
    assert cells[4] == str(answer["stats"]["steps"]) and cells[5] == str(answer["stats"]["repairs"])
    assert cells[6] == "no" and cells[7] == "no"
    print(f"click to drawn path: {ms:.0f} ms (benchmarks/viewer.md measures it)")


def test_two_planners_side_by_side(page: Any) -> None:
    page.select_option("#planner-b", "rrtconnect")
    click_plan(page, (5, 5), (95, 95))
    page.wait_for_selector("#results tbody tr[data-planner=rrtconnect]")
    assert page.locator("#figure-b").is_visible()
    plans = page.evaluate("window.oraclenetViewer.plans")
    assert plans["a"]["planner"] == "oraclenet" and plans["b"]["planner"] == "rrtconnect"
    drawn = page.evaluate("window.oraclenetViewer.drawn")
    assert len(drawn["b"]["pixels"]) == len(plans["b"]["path"])


def test_an_error_shows_the_apis_code_and_message(page: Any, live: str) -> None:
    click_world(page, (47, 20))  # inside difficult3's first wall
    with page.expect_response(lambda r: r.url.endswith("/plan")) as refused:
        click_world(page, (95, 95))
    page.wait_for_selector("#error:not([hidden])")
    assert refused.value.status == 422
    assert page.inner_text("#error-code") == "START_STATE_IN_COLLISION"
    status, direct = _call("POST", f"{live}/plan", refused.value.request.post_data_json)  # made directly
    assert status == 422 and direct["error"]["message"] in page.inner_text("#error-message")
    assert page.locator("#results tbody tr").count() == 0


@pytest.mark.parametrize("env", ["arm4", "panda_shelf"])
def test_an_arm_is_drawn_along_its_path(page: Any, live: str, env: str) -> None:
    open_environment(page, live, env)
    assert page.locator("#config-inputs").is_visible() and page.locator("#slider-row").is_visible()
    page.click("#random-query")  # configurations the service itself found free
    page.wait_for_function("document.querySelector('#goal').value !== ''", timeout=30_000)
    start = [float(v) for v in page.input_value("#start").split(",")]
    assert len(start) == {"arm4": 4, "panda_shelf": 7}[env]
    page.click("#plan")
    page.wait_for_selector("#results tbody tr", timeout=60_000)
    plan = page.evaluate("window.oraclenetViewer.plans.a")
    assert plan["success"] and plan["path"][0] == pytest.approx(start)
    before = page.evaluate("document.querySelector('#view-a').toDataURL()")
    page.fill("#along", "1000")
    page.dispatch_event("#along", "input")
    # At the slider's end the arm stands at the goal.
    shown = [float(v) for v in page.inner_text("#along-config").split(",")]
    assert shown == pytest.approx(plan["path"][-1], abs=0.006)
    assert page.evaluate("document.querySelector('#view-a').toDataURL()") != before


def test_a_drawn_environment_trains_with_live_progress_and_plans(page: Any, live: str) -> None:
    name = f"drawn-{int(time.time())}"
    page.fill("#new-name", name)
    page.fill("#new-paths", "300")
    page.fill("#new-minutes", "0.1")
    box = page.locator("#draw").bounding_box()
    assert box is not None

    def at(x: float, y: float) -> tuple[float, float]:
        where = page.evaluate("([x, y]) => window.oraclenetViewer.cssPoint(x, y, true)", [x, y])
        return box["x"] + where["x"], box["y"] + where["y"]

    # One wall across the middle, from x = 10 to 70, y = 48 to 52, dragged in a few moves.
    page.mouse.move(*at(10, 52))
    page.mouse.down()
    page.mouse.move(*at(40, 50), steps=4)
    page.mouse.move(*at(70, 48), steps=4)
    page.mouse.up()
    with page.expect_response(lambda r: r.url.endswith("/environments") and r.request.method == "POST") as created:
        page.click("#create")
    spec = created.value.request.post_data_json
    assert created.value.status == 201 and len(spec["obstacles"]) == 1
    assert spec["obstacles"][0]["size"][:2] == pytest.approx([60, 4], abs=0.5)
    assert spec["obstacles"][0]["pose"]["xyz"][:2] == pytest.approx([40, 50], abs=0.5)
    page.wait_for_function(f"window.oraclenetViewer.environment === {json.dumps(name)}")
    click_world(page, (20, 20))
    click_world(page, (20, 80))  # before its pipeline has made a model
    page.wait_for_selector("#error:not([hidden])")
    assert page.inner_text("#error-code") == "MODEL_NOT_TRAINED"

    # The pipeline's jobs appear with their progress while they run, then the model is trained.
    page.wait_for_selector(f"#jobs tbody tr[data-status=started] >> text={name}", timeout=120_000)
    page.wait_for_function(
        f"[...document.querySelectorAll('#environments li')].some(li => li.dataset.name === {json.dumps(name)}"
        " && li.textContent.includes('trained') && !li.textContent.includes('not trained'))", timeout=240_000)
    page.locator(f"#environments li[data-name={json.dumps(name)}]").click()
    page.wait_for_function(f"window.oraclenetViewer.environment === {json.dumps(name)}")
    _, answer, _ = click_plan(page, (20, 20), (20, 80))
    assert answer["success"]
    assert page.locator("#error").is_hidden()
