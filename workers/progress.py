"""Progress of the running job, written into its rq meta so that the API can show it while it runs.

`report()` is a no-op outside an rq job, so the job functions can also be called directly.
"""

from __future__ import annotations

import math
import time
from typing import Any

from rq import get_current_job

from oraclenet.progress import Progress, ProgressFn

THROTTLE_S = 0.5
FIELDS = ("message", "epoch", "epochs", "loss", "val_loss", "eta_s")

# Where each oraclenet stage lies within the dataset (or training) part of a job: a dataset reports
# "grid", then "oracle", then "shorten", each 0..1 on its own.
STAGE_SPANS: dict[str, tuple[float, float]] = {
    "grid": (0.0, 0.1),
    "oracle": (0.1, 0.85),
    "shorten": (0.85, 1.0),
    "train": (0.0, 1.0),
}

# Per job id: (time of the last write, stage of the last write, highest progress written).
_state: dict[str, tuple[float, str, float]] = {}


def _clean(value: Any) -> Any:
    """JSON-safe: NaN and infinities become None."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def report(stage: str, fraction: float, *, force: bool = False, **fields: Any) -> None:
    """Record `stage` and `fraction` (0..1 over the whole job) and the given fields (message, epoch,
    epochs, loss, val_loss, eta_s; None leaves a field as it was) in the current job's meta.

    Writes at most every THROTTLE_S seconds, except on a change of stage, at fraction 1.0, or with
    `force`. Progress never goes backwards.
    """
    job = get_current_job()
    if job is None:
        return
    now = time.monotonic()
    last_t, last_stage, last_progress = _state.get(job.id, (-math.inf, "", 0.0))
    fraction = max(last_progress, min(1.0, max(0.0, float(fraction))))
    final = fraction >= 1.0
    if not (force or final or stage != last_stage or now - last_t >= THROTTLE_S):
        return
    _state[job.id] = (now, stage, fraction)
    job.meta["stage"] = stage
    job.meta["progress"] = fraction
    for key, value in fields.items():
        if key in FIELDS and value is not None:
            job.meta[key] = _clean(value)
    job.save_meta()  # type: ignore[no-untyped-call]


def as_progress_fn(weight_start: float, weight_end: float) -> ProgressFn:
    """An oraclenet progress sink that maps a stage's 0..1 onto [weight_start, weight_end] of the job
    (sub-stages of a dataset onto their part of it, see STAGE_SPANS)."""

    def sink(p: Progress) -> None:
        lo, hi = STAGE_SPANS.get(p.stage, (0.0, 1.0))
        within = lo + (hi - lo) * min(1.0, max(0.0, p.fraction))
        fraction = weight_start + (weight_end - weight_start) * within
        report(
            p.stage,
            # A stage that ends does not end the job: only the job itself reports 1.0.
            min(fraction, 0.999) if weight_end >= 1.0 else fraction,
            force=p.val_loss is not None,  # an epoch ended: always worth showing
            message=p.message,
            epoch=p.epoch,
            epochs=p.epochs,
            loss=p.loss,
            val_loss=p.val_loss,
            eta_s=p.eta_s,
        )

    return sink
