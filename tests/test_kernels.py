"""The compiled kernels' cache: what `make run` and `make test` clear when a kernel module changes."""

from __future__ import annotations

from pathlib import Path

from oraclenet.kernels import clear_kernel_caches, kernel_modules


def test_the_kernel_modules_are_those_that_compile_kernels() -> None:
    names = {p.name for p in kernel_modules()}
    # the compiled advance compiles the pass and the arm checks into itself: all of them must be found
    assert {"perceptron.py", "chains.py", "capsules.py", "compiled.py", "smoothing.py"} <= names
    assert "rollout.py" not in names


def test_clearing_removes_every_cached_kernel_of_the_package_and_nothing_else(tmp_path: Path) -> None:
    # A stale cache of the advance (its own file unchanged) would run the old network pass: every
    # kernel module's cached index and code must go, in numba's own layout and in NUMBA_CACHE_DIR's.
    beside = tmp_path / "planners" / "__pycache__"
    elsewhere = tmp_path / "cache" / "learning_1a2b3c"
    beside.mkdir(parents=True)
    elsewhere.mkdir(parents=True)
    stale = [beside / "compiled._advance-138.py311.nbi", beside / "compiled._advance-138.py311.1.nbc",
             elsewhere / "perceptron._steps-100.py311.nbi"]
    kept = [beside / "rollout.cpython-311.pyc", elsewhere / "other_library.kernel-1.py311.nbi"]
    for path in stale + kept:
        path.write_bytes(b"x")
    assert clear_kernel_caches([tmp_path / "planners", tmp_path / "cache"]) == len(stale)
    assert not any(p.exists() for p in stale)
    assert all(p.exists() for p in kept)


def _signatures() -> dict[str, int]:
    """How many compiled signatures each of the package's kernels holds, by module and name."""
    import importlib

    from numba.core.registry import CPUDispatcher

    package = Path(__file__).resolve().parents[1]
    counts: dict[str, int] = {}
    for path in kernel_modules():
        module = importlib.import_module(".".join(path.relative_to(package).with_suffix("").parts))
        for name, value in vars(module).items():
            if isinstance(value, CPUDispatcher):
                counts[f"{module.__name__}.{name}"] = len(value.signatures)
    return counts


def test_plans_after_compile_kernels_compile_nothing_more() -> None:
    # A kernel handed an array of another type (read-only, strided, another dtype) than `compile_kernels`
    # compiled it for is compiled again inside the plan, for seconds: the first plan of a fresh service
    # then times out. So a plan, a batch and the other planners must find every signature they need.
    import numpy as np

    from oraclenet.cli import load_environment
    from oraclenet.imitation import nontrivial_queries
    from oraclenet.kernels import compile_kernels
    from oraclenet.planners import PlanOptions

    models = str(Path(__file__).resolve().parents[1] / "models")
    compile_kernels()
    environments = [load_environment(name, models) for name in ("simple1", "arm3", "panda_shelf")]
    before = _signatures()
    for env in environments:
        queries = nontrivial_queries(env.checker, 3, np.random.default_rng(1))
        planner = env.planner("oraclenet")
        for i, (start, goal) in enumerate(queries):
            planner.plan(start, goal, PlanOptions(seed=i))
            env.planner("rrtconnect").plan(start, goal, PlanOptions(seed=i))
        planner.plan_many(queries, PlanOptions(), seeds=[0, 1, 2])
    after = _signatures()
    assert {k: v for k, v in after.items() if v != before.get(k)} == {}
