"""The planning routes' JSON, encoded by orjson straight from the core's results.

A plan's path leaves as its numpy array and its stats as their dataclass, with no `tolist()` and
no pass through the response model (the routes build what the schema says, and a test holds them
to `PlanResult.to_dict`'s JSON). On a batch of 64 simple1 plans that is 0.08 ms against 1.4 ms for
`to_dict` and `json.dumps`, and FastAPI's validation of the body against `PlanBatchOut`, another
0.7 ms, is not run (`benchmarks/ab_batch_encoding.md`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import orjson
from fastapi.responses import JSONResponse

from oraclenet.planners import PlanResult

__all__ = ["PlanJSONResponse", "plan_content"]


def plan_content(result: PlanResult) -> dict[str, Any]:
    """`PlanResult.to_dict`'s keys, with the path and the stats as they are, for `PlanJSONResponse`."""
    return {
        "path": result.path,
        "success": result.success,
        "length": result.length,
        "planner": result.planner,
        "stats": result.stats,
        "timings": result.timings,
        "message": result.message,
    }


def _fallback(value: object) -> object:
    # what orjson's numpy support passes on: a path that is not one C-contiguous float array
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")


class PlanJSONResponse(JSONResponse):
    """JSON by orjson, numpy arrays and dataclasses included. A float that is not finite goes out as
    null, where Starlette's `JSONResponse` refuses it (a 500)."""

    def render(self, content: Any) -> bytes:
        return orjson.dumps(content, default=_fallback, option=orjson.OPT_SERIALIZE_NUMPY)
