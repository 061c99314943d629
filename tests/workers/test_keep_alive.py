"""The launcher's supervision round: a child killed by a signal comes back at once, every time, while a
child that keeps exiting on its own (a crash loop) is restarted ever more slowly."""

from __future__ import annotations

import pytest

from runtime.launcher import BACKOFF_S, KILLED_RESTART_S, _keep_alive, _Supervised


class _Exited:
    """A child process that has already exited with `code` (negative: killed by that signal)."""

    def __init__(self, code: int) -> None:
        self.returncode = code
        self.pid = 1

    def poll(self) -> int:
        return self.returncode


def _delays(code: int, deaths: int, monkeypatch: pytest.MonkeyPatch) -> list[float]:
    """The wait before each restart of a child that dies with `code` right after every start."""
    now = [100.0]
    monkeypatch.setattr("runtime.launcher.time.monotonic", lambda: now[0])
    child = _Supervised("worker 0", lambda _restarts: _Exited(code))  # type: ignore[arg-type, return-value]
    child.process = _Exited(code)  # type: ignore[assignment]
    child.started = now[0]
    waits = []
    for _ in range(deaths):
        _keep_alive([child], lambda _c: None)
        assert child.due is not None
        waits.append(round(child.due - now[0], 3))
        now[0] = child.due
        _keep_alive([child], lambda _c: None)  # restarted: it dies again at once
    return waits


def test_a_child_killed_by_a_signal_comes_back_at_once_every_time(monkeypatch: pytest.MonkeyPatch) -> None:
    assert _delays(-9, 5, monkeypatch) == [KILLED_RESTART_S] * 5


def test_a_child_that_keeps_exiting_on_its_own_backs_off(monkeypatch: pytest.MonkeyPatch) -> None:
    assert _delays(1, 5, monkeypatch) == list(BACKOFF_S[:5])
