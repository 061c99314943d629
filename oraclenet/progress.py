"""Progress reports: the one shape in which long work (dataset, training) says how far it is."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass
from typing import Any


@dataclass(frozen=True)
class Progress:
    stage: str  # what is running: "grid", "oracle", "shorten", "train", ...
    fraction: float  # 0..1 within the stage
    message: str = ""
    epoch: int | None = None
    epochs: int | None = None
    loss: float | None = None
    val_loss: float | None = None
    eta_s: float | None = None

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


ProgressFn = Callable[[Progress], None]


def ignore(_: Progress) -> None:
    """The default progress sink."""
