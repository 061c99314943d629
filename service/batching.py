"""Micro-batching of concurrent `POST /plan` requests: while planning threads are busy, OracleNet
requests for the same environment and options join one open batch, which is planned by one
`plan_many` call (one network call per step for all its rollouts, batched collision checks) as soon
as its window (2 ms by default) has passed and a planning thread is free. Until then every request
that arrives joins it, so a busy service plans everything that queued up behind one plan at once: a
batch closed at the window's end, still waiting for its thread, would hold only the few requests of
those 2 ms (measured: 32 clients on `simple1` then gave fewer plans/s than no batching at all).
An idle service plans a request at once: batching never adds the window to a lone request's latency.
"""

from __future__ import annotations

import asyncio
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import anyio
import anyio.to_thread

from oraclenet.planners import PlanResult
from oraclenet.spec import EnvironmentSpec
from service.planning import run_plan_many
from service.registry import PlannerRegistry
from service.schemas import PlanOptionsIn

__all__ = ["MicroBatcher"]


@dataclass
class _Open:
    spec: EnvironmentSpec
    options: PlanOptionsIn
    queries: list[tuple[list[float], list[float], int | None]] = field(default_factory=list)
    futures: list[asyncio.Future[PlanResult]] = field(default_factory=list)


class MicroBatcher:
    def __init__(
        self, registry: PlannerRegistry, limiter: Callable[[], anyio.CapacityLimiter], window_s: float, max_batch: int
    ) -> None:
        self.registry = registry
        self.limiter = limiter
        self.window_s = window_s
        self.max_batch = max_batch
        self._open: dict[tuple[str, str, str], _Open] = {}  # the batch still taking requests, per key
        self._pending: set[asyncio.Task[None]] = set()  # the loop holds its tasks weakly
        self.batches = 0  # batches planned, and the requests in them: what batching achieved
        self.batched_requests = 0

    async def plan(
        self, spec: EnvironmentSpec, start: list[float], goal: list[float], options: PlanOptionsIn
    ) -> PlanResult:
        """The request's plan, or the error it gets (raised), as `run_plan` would give it alone."""
        limiter = self.limiter()
        # the spec's hash as the registry keeps it per spec object: hashing a spec anew costs more than
        # the rest of a request's handling (py-spy: 11% of the event loop's time at 32 clients)
        key = (spec.name, self.registry.keys(spec)[1], options.model_dump_json(exclude={"seed"}))
        batch = self._open.get(key)
        if batch is None and limiter.borrowed_tokens < limiter.total_tokens:
            alone: PlanResult = (await self._run(_Open(spec, options, [(start, goal, options.seed)])))[0]
            return alone
        loop = asyncio.get_running_loop()
        future: asyncio.Future[PlanResult] = loop.create_future()
        if batch is None:
            batch = self._open[key] = _Open(spec, options)
            task = asyncio.ensure_future(self._deliver(key, batch, limiter))
            self._pending.add(task)
            task.add_done_callback(self._pending.discard)
        batch.queries.append((start, goal, options.seed))
        batch.futures.append(future)
        if len(batch.queries) >= self.max_batch:
            self._close(key, batch)  # full: it waits for its thread, and newcomers open the next
        return await future

    def waiting(self) -> int:
        """Requests in batches still taking more (not yet planning)."""
        return sum(len(batch.queries) for batch in self._open.values())

    def _close(self, key: tuple[str, str, str], batch: _Open) -> None:
        if self._open.get(key) is batch:
            del self._open[key]

    async def _deliver(self, key: tuple[str, str, str], batch: _Open, limiter: anyio.CapacityLimiter) -> None:
        await asyncio.sleep(self.window_s)
        try:
            async with limiter:  # a free planning thread, held for the batch's plan
                self._close(key, batch)
                answers = await self._plan(batch, None)
        except Exception as e:  # noqa: BLE001 - handed to every waiting request, which raises it
            for future in batch.futures:
                if not future.done():
                    future.set_exception(e)
            return
        for future, answer in zip(batch.futures, answers):
            if future.done():  # the client went away
                continue
            if isinstance(answer, BaseException):
                future.set_exception(answer)
            else:
                future.set_result(answer)

    async def _run(self, batch: _Open) -> list[Any]:
        """A lone request's plan, at once, in a planning thread of the lane."""
        answers = await self._plan(batch, self.limiter())
        if isinstance(answers[0], BaseException):
            raise answers[0]
        return answers

    async def _plan(self, batch: _Open, limiter: anyio.CapacityLimiter | None) -> list[Any]:
        """`run_plan_many` in a thread; `limiter` None where the caller already holds the lane's token."""
        self.batches += 1
        self.batched_requests += len(batch.queries)
        answers: list[Any] = await anyio.to_thread.run_sync(
            run_plan_many, self.registry, batch.spec, batch.queries, batch.options, limiter=limiter
        )
        return answers
