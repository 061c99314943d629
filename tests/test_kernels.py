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
