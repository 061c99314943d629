"""The `oraclenet` command line, driven through `main(argv)` on a tiny spec file."""

from __future__ import annotations

import contextlib
import io
import json
from pathlib import Path
from typing import Any

import pytest
import yaml

from oraclenet.builtins import builtin_names
from oraclenet.cli import main
from oraclenet.learning.store import ModelStore
from tests.support import TINY_RAW, tiny_raw

CLI_RAW = tiny_raw(
    name="clitiny",
    oracle={"nodes_per_axis": 20, "paths": 150, "resample_step": 1.0},
    training={"epochs": 2, "batch_size": 32, "threads": 1},
)


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(list(argv))
    return rc, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def trained(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    """A spec file, trained through `oraclenet train` into temporary data and model folders."""
    root = tmp_path_factory.mktemp("cli")
    spec_path = root / "clitiny.yaml"
    spec_path.write_text(yaml.safe_dump(CLI_RAW))
    dirs = ["--data-dir", str(root / "data"), "--models-dir", str(root / "models")]
    rc, out, err = run(*dirs, "train", str(spec_path))
    assert rc == 0, err
    return {"spec": str(spec_path), "root": str(root), "dirs": json.dumps(dirs), "train_out": out}


def _dirs(trained: dict[str, str]) -> list[str]:
    dirs: list[str] = json.loads(trained["dirs"])
    return dirs


def test_envs_lists_the_eight_builtins(tmp_path: Path) -> None:
    rc, out, _ = run("--models-dir", str(tmp_path), "envs")
    assert rc == 0
    lines = out.strip().splitlines()
    assert [line.split()[0] for line in lines] == builtin_names()
    assert all("untrained" in line for line in lines)
    points = [line for line in lines if line.split()[1] == "point"]
    assert len(points) == 8  # the paper's 2D maps; the arms list beside them
    assert all("dof=2" in line for line in points)


def test_train_stores_an_active_model_and_dataset(trained: dict[str, str]) -> None:
    root = Path(trained["root"])
    assert (root / "data" / "datasets" / "clitiny" / "dataset.npz").exists()
    store = ModelStore(root / "models")
    version = store.active_version("clitiny")
    assert version is not None and version in trained["train_out"]
    [info] = store.versions("clitiny")
    assert info["active"] and info["metrics"]["epochs_run"] == 2


def test_train_records_the_command_it_was_given(trained: dict[str, str]) -> None:
    [info] = ModelStore(Path(trained["root"]) / "models").versions("clitiny")
    assert info["command"].startswith("oraclenet ") and " train " in info["command"]
    assert trained["spec"] in info["command"]


def test_train_records_the_code_it_started_from(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # A model's record names the code that trained it: a long run whose checkout moved on while it
    # trained must still name the commit it started from.
    import oraclenet.cli
    import oraclenet.learning.training

    checkout = ["started"]
    train = oraclenet.learning.training.train

    def moving_on(*args: Any, **kwargs: Any) -> Any:
        outcome = train(*args, **kwargs)
        checkout[0] = "moved on"
        return outcome

    monkeypatch.setattr(oraclenet.cli, "_code_version", lambda: checkout[0])
    monkeypatch.setattr(oraclenet.learning.training, "train", moving_on)
    spec_path = tmp_path / "clitiny.yaml"
    spec_path.write_text(yaml.safe_dump(CLI_RAW))
    rc, _, err = run("--data-dir", str(tmp_path / "data"), "--models-dir", str(tmp_path / "models"), "train",
                     str(spec_path))
    assert rc == 0, err
    assert checkout == ["moved on"]
    [info] = ModelStore(tmp_path / "models").versions("clitiny")
    assert info["code"] == "started"


def test_plan_json_prints_one_object(trained: dict[str, str]) -> None:
    rc, out, _ = run(
        *_dirs(trained), "plan", trained["spec"], "--start", "8,2", "--goal", "12,2", "--json", "--seed", "1"
    )
    assert rc == 0
    lines = out.strip().splitlines()
    assert len(lines) == 1
    d = json.loads(lines[0])
    assert {"path", "success", "length", "planner", "stats", "timings"} <= set(d)
    assert d["success"] is True and d["planner"] in ("oraclenet", "rrtconnect")
    assert d["path"][0] == [8.0, 2.0] and d["path"][-1] == [12.0, 2.0]
    assert d["length"] > 24


def test_plan_text_output_and_png(trained: dict[str, str], tmp_path: Path) -> None:
    png = tmp_path / "plan.png"
    rc, out, _ = run(*_dirs(trained), "plan", trained["spec"], "--start", "2,2", "--goal", "5,8", "--png", str(png))
    assert rc == 0
    first, *points = out.strip().splitlines()
    assert first.startswith("success: oraclenet, 2 waypoints")
    assert [p.strip() for p in points] == ["2.0000, 2.0000", "5.0000, 8.0000"]
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_plan_start_in_collision_is_a_clear_error(trained: dict[str, str]) -> None:
    rc, out, err = run(*_dirs(trained), "plan", trained["spec"], "--start", "10,5", "--goal", "2,2", "--json")
    assert rc != 0 and out == ""
    assert "START_STATE_IN_COLLISION" in err and "collision" in err
    rc, _, err = run(*_dirs(trained), "plan", trained["spec"], "--start", "2,2", "--goal", "2,2,2")
    assert rc == 2 and "GOAL_STATE_INVALID" in err


def test_plan_failure_exits_one(trained: dict[str, str]) -> None:
    rc, out, _ = run(
        *_dirs(trained), "plan", trained["spec"], "--start", "8,2", "--goal", "12,2", "--json",
        "--no-fallback", "--max-steps", "1", "--seed", "0",
    )
    assert rc == 1
    d = json.loads(out)
    assert d["success"] is False and d["path"] == []


def test_plan_untrained_environment(tmp_path: Path) -> None:
    spec_path = tmp_path / "tiny.yaml"
    spec_path.write_text(yaml.safe_dump(TINY_RAW))
    dirs = ["--data-dir", str(tmp_path / "data"), "--models-dir", str(tmp_path / "models")]
    rc, _, err = run(*dirs, "plan", str(spec_path), "--start", "2,2", "--goal", "18,2")
    assert rc == 2 and "MODEL_NOT_TRAINED" in err
    rc, out, _ = run(*dirs, "plan", str(spec_path), "--start", "8,2", "--goal", "12,2", "--planner", "astar", "--json")
    assert rc == 0 and json.loads(out)["planner"] == "astar"


def test_bad_arguments_and_specs(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as info:
        main(["plan", "simple1", "--start", "a,b", "--goal", "1,1"])
    assert info.value.code == 2
    assert "comma-separated" in capsys.readouterr().err
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(tiny_raw(bounds=[[5, 0], [0, 20]])))
    rc, _, err = run("--models-dir", str(tmp_path), "plan", str(bad), "--start", "1,1", "--goal", "2,2")
    assert rc == 2 and "INVALID_SPEC" in err and "bounds" in err
    rc, _, err = run("--models-dir", str(tmp_path), "plan", "no-such-env", "--start", "1,1", "--goal", "2,2")
    assert rc == 2 and "neither a built-in" in err


def test_dataset_command_then_train_with_a_changed_spec_is_refused(tmp_path: Path) -> None:
    raw: dict[str, Any] = tiny_raw(oracle={"nodes_per_axis": 20, "paths": 40})
    spec_path = tmp_path / "tiny.yaml"
    spec_path.write_text(yaml.safe_dump(raw))
    dirs = ["--data-dir", str(tmp_path / "data"), "--models-dir", str(tmp_path / "models")]
    rc, out, _ = run(*dirs, "dataset", str(spec_path), "--paths", "30")
    assert rc == 0 and "30 oracle paths" in out
    assert (tmp_path / "data" / "datasets" / "tiny" / "dataset.npz").exists()
    raw["obstacles"][0]["pose"]["xyz"] = [10, 8, 0]
    spec_path.write_text(yaml.safe_dump(raw))
    rc, _, err = run(*dirs, "train", str(spec_path))
    assert rc == 2 and "ARTIFACT_INVALID" in err and "regenerate" in err
    assert not (tmp_path / "models").exists()


def test_train_then_plan_as_shipped(tmp_path: Path) -> None:
    spec_path = tmp_path / "clitiny.yaml"
    spec_path.write_text(yaml.safe_dump(tiny_raw(name="clitiny", oracle={"nodes_per_axis": 20, "paths": 40},
                                                 training={"epochs": 1, "threads": 1})))
    dirs = ["--data-dir", str(tmp_path / "data"), "--models-dir", str(tmp_path / "models")]
    assert run(*dirs, "train", str(spec_path))[0] == 0
    rc, out, err = run(*dirs, "plan", str(spec_path), "--start", "2,2", "--goal", "5,8", "--json")
    assert rc == 0, err
    assert json.loads(out)["success"] is True


def test_plan_an_arm_with_its_shipped_model(tmp_path: Path) -> None:
    models = str(Path(__file__).parents[1] / "models")
    png = tmp_path / "arm.png"
    rc, out, _ = run("--models-dir", models, "plan", "arm3", "--start", "0.3,0.2,-0.4", "--goal", "3.6,-0.5,0.9",
                     "--json", "--png", str(png))
    assert rc == 0
    result = json.loads(out)
    assert result["success"] and len(result["path"][0]) == 3
    assert result["path"][-1] == pytest.approx([3.6, -0.5, 0.9])
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rc, _, err = run("--models-dir", models, "plan", "arm3", "--start", "0.3,0.2", "--goal", "3.6,-0.5,0.9")
    assert rc != 0 and "this c-space has 3" in err


def test_aggregate_records_each_models_own_lineage_and_numbers_rounds_after_it(
    trained: dict[str, str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # A round that was not kept belongs in its own model's record, not in the next kept model's (as the
    # pipeline's jobs write it); a second `aggregate` goes on from the rounds the model already had.
    import shutil

    import oraclenet.imitation.rounds as rounds

    root = Path(trained["root"])
    for folder in ("data", "models"):
        shutil.copytree(root / folder, tmp_path / folder)
    dirs = ["--data-dir", str(tmp_path / "data"), "--models-dir", str(tmp_path / "models")]
    verdicts = iter([(False, "forced: not kept"), (True, "forced: kept"), (True, "forced: kept")])
    monkeypatch.setattr(rounds, "improves", lambda before, after, floor: next(verdicts))
    small = ["--minutes", "0.02", "--queries", "10", "--max-states", "20"]
    rc, out, err = run(*dirs, "aggregate", trained["spec"], "--rounds", "2", *small)
    assert rc == 0, err
    assert "round 1:" in out and "not made active" in out and "round 2:" in out
    store = ModelStore(tmp_path / "models")
    (active,) = [info for info in store.versions("clitiny") if info["active"]]
    assert [(r["round"], r["kept"]) for r in active["aggregation"]] == [(2, True)]
    # the held-apart queries that decide a round, and the fine-tuning's rate, are the operator's to set
    rc, out, err = run(*dirs, "aggregate", trained["spec"], "--rounds", "1", *small, "--eval-queries", "12",
                       "--learning-rate", "3e-4")
    assert rc == 0 and "round 3:" in out, err
    (active,) = [info for info in store.versions("clitiny") if info["active"]]
    assert [r["round"] for r in active["aggregation"]] == [2, 3]
    # DAgger aggregates every round's labels: the first run's two rounds, kept in the data folder, with the third's
    made = {int(info["aggregation"][-1]["round"]): info["aggregation"][-1] for info in store.versions("clitiny")
            if info.get("aggregation")}
    assert "labelled paths of earlier rounds" in out
    assert made[3]["labelled_paths_total"] == sum(made[k]["labelled_paths_this_round"] for k in (1, 2, 3))
    assert active["aggregation"][-1]["after"]["queries"] == 12 != active["aggregation"][0]["after"]["queries"]
    assert active["aggregation"][-1]["finetune"]["learning_rate"] == 3e-4
