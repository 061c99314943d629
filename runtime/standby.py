"""A warm spare worker. Starting a worker means importing torch and the core first: seconds on an idle
machine, 5 to 20 under load, and a job handed back by a dead worker waits for it when the other workers
are busy. The launcher therefore keeps one spare that has already imported everything and waits on its
stdin for a name; a dead worker's slot is filled by promoting the spare at once, and a new spare is
started behind it."""

from __future__ import annotations

import contextlib
import logging
import subprocess
from collections.abc import Callable

__all__ = ["Standby"]

log = logging.getLogger("oraclenet.up")


class Standby:
    """At most one spare worker process, started by `start` (a `python -m workers --standby`)."""

    def __init__(self, start: Callable[[], subprocess.Popen[bytes]]) -> None:
        self._start = start
        self.process: subprocess.Popen[bytes] | None = None

    def refill(self) -> None:
        """Start a spare where none is waiting (none yet, or the last one died or was promoted)."""
        if self.process is not None and self.process.poll() is None:
            return
        try:
            self.process = self._start()
        except OSError as e:  # no spare this round: a dead worker is then started cold, as without one
            log.warning("the spare worker did not start: %s", e)
            self.process = None

    def promote(self, name: str) -> subprocess.Popen[bytes] | None:
        """The spare, told to run as worker `name` (it goes on as soon as its imports are done), or None
        where no spare is alive. A promoted spare is the caller's to supervise; `refill` starts the next."""
        spare, self.process = self.process, None
        if spare is None or spare.poll() is not None or spare.stdin is None:
            return None
        try:
            spare.stdin.write(f"{name}\n".encode())
            spare.stdin.close()
        except OSError:  # it died in between: start cold
            return None
        log.info("the spare worker (pid %s) takes over as %s", spare.pid, name)
        return spare

    def stop(self, timeout: float = 5.0) -> None:
        spare, self.process = self.process, None
        if spare is None or spare.poll() is not None:
            return
        spare.terminate()  # it is waiting on its stdin, holding no job
        try:
            spare.wait(timeout)
        except subprocess.TimeoutExpired:
            with contextlib.suppress(ProcessLookupError):
                spare.kill()
            spare.wait()
