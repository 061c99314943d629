"""The examples the OpenAPI document carries: request and response bodies a client can send or expect.

The plans are real: `scripts/make_examples.py` planned them with the shipped models and wrote
`examples.json` beside this module (a plan's timings are those of that run). The error messages are the
server's own wording. `tests/service/test_contract.py` validates every example against its schema, and
checks that the README's curl bodies are among them.
"""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path
from typing import Any

from service.errors import ErrorCode, error_body

__all__ = ["ERROR_MESSAGES", "error_example", "example", "examples", "json_content"]

EXAMPLES_FILE = Path(__file__).with_name("examples.json")

ERROR_MESSAGES: dict[ErrorCode, tuple[str, str | None]] = {
    ErrorCode.START_STATE_INVALID: ("start has 3 values; this c-space has 2", None),
    ErrorCode.GOAL_STATE_INVALID: (
        "goal [120.0, 50.0] is outside the bounds [[0.0, 100.0], [0.0, 100.0]]: axis 0 (a joint, for an arm) is "
        "120.0, beyond its limits [0.0, 100.0]", None,
    ),
    ErrorCode.START_STATE_IN_COLLISION: ("start [0.3, 0.5, -0.4, 0.2] is in collision", None),
    ErrorCode.GOAL_STATE_IN_COLLISION: ("goal [50.0, 50.0] is in collision", None),
    ErrorCode.PLANNING_FAILED: ("astar found no path: start and goal are not connected on the grid", None),
    ErrorCode.TIMED_OUT: ("no path within 5 ms (deadline reached)", None),
    ErrorCode.MODEL_NOT_TRAINED: (
        "environment 'corridor' has no trained model yet: submit a `pipeline` job, or use planner `astar`", None,
    ),
    ErrorCode.GRID_NOT_BUILT: (
        "environment 'corridor' has no A* grid yet: it is built by a `dataset` or `pipeline` job", None,
    ),
    ErrorCode.PLANNER_UNAVAILABLE: (
        "A* plans on a grid oracle's grid, and environment 'panda_shelf' has an OMPL oracle: use planner "
        "`oraclenet`, `rrtconnect` or `rrtstar`", "planner",
    ),
    ErrorCode.UNKNOWN_ENVIRONMENT: ("no environment named 'corridor'", None),
    ErrorCode.UNKNOWN_JOB: ("no job with id '6f1c2a8e-3b7d-4e52-9a10-2c4d5e6f7a8b'", None),
    ErrorCode.ENVIRONMENT_EXISTS: ("an environment named 'corridor' exists already", None),
    ErrorCode.BUILTIN_ENVIRONMENT: ("'simple1' is a built-in environment and cannot be deleted", None),
    ErrorCode.INVALID_SPEC: (
        "none of 2000 random configurations is free: the obstacles (or the robot itself) fill the space",
        "obstacles",
    ),
    ErrorCode.VALIDATION_ERROR: ("start: Field required", "start"),
    ErrorCode.LIMIT_EXCEEDED: ("paths is 5000000; at most 2000000", "paths"),
    ErrorCode.JOB_NOT_CANCELLABLE: ("job 6f1c2a8e-3b7d-4e52-9a10-2c4d5e6f7a8b has already ended (finished)", None),
    ErrorCode.JOB_CONFLICT: (
        "'corridor' already has a dataset, training or pipeline under way (job "
        "6f1c2a8e-3b7d-4e52-9a10-2c4d5e6f7a8b); wait for it or cancel it", "kind",
    ),
    ErrorCode.QUOTA_EXCEEDED: ("environment 'corridor' has 60 jobs not ended yet; at most 60", None),
    ErrorCode.UNAUTHORIZED: ("this route needs `Authorization: Bearer <ORACLENET_API_KEY>`", None),
    ErrorCode.PAYLOAD_TOO_LARGE: ("request bodies are limited to 2000000 bytes", None),
    ErrorCode.QUEUE_UNAVAILABLE: ("Redis does not answer (ConnectionError)", None),
    ErrorCode.ARTIFACT_INVALID: ("model 20261216T091322-a937b3-b0243407 of 'corridor' does not load", None),
    ErrorCode.NOT_FOUND: ("Not Found", None),
    ErrorCode.METHOD_NOT_ALLOWED: ("Method Not Allowed", None),
    ErrorCode.NOT_ACCEPTABLE: ("this route answers application/json or image/png", None),
    ErrorCode.INTERNAL_ERROR: ("unexpected ValueError; see the server log", None),
    ErrorCode.HTTP_ERROR: ("Bad Request", None),
}


def error_example(code: ErrorCode) -> dict[str, Any]:
    """An OpenAPI Example object for an error body of `code`."""
    message, field = ERROR_MESSAGES[code]
    return {"summary": code.value, "value": error_body(code.value, message, field)}


@cache
def _stored() -> dict[str, dict[str, Any]]:
    if not EXAMPLES_FILE.exists():  # only while scripts/make_examples.py makes it for the first time
        return {}
    loaded: dict[str, dict[str, Any]] = json.loads(EXAMPLES_FILE.read_text())
    return loaded


def example(name: str) -> dict[str, Any]:
    """One stored example: `{"summary": ..., "value": ...}`."""
    return dict(_stored()[name])


def examples(*names: str) -> dict[str, dict[str, Any]]:
    """OpenAPI Example objects by name, for `openapi_examples=` or a response's `examples` (those the
    file holds: the contract test fails where one is missing)."""
    return {name: example(name) for name in names if name in _stored()}


def json_content(*names: str) -> dict[str, Any]:
    """A response's `content` entry: JSON bodies with these stored examples."""
    return {"application/json": {"examples": examples(*names)}}
