"""Self-describing checkpoints: weights, network config, normalisation, the spec and its hash, metrics,
seed and versions, in one dict of plain types and tensors that `torch.load(weights_only=True)` reads."""

from __future__ import annotations

import io
import platform
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch

from oraclenet import __version__, atomic
from oraclenet.errors import ArtifactError
from oraclenet.learning.network import Normalisation, NumpyPolicy
from oraclenet.learning.training import TrainingOutcome
from oraclenet.spec import EnvironmentSpec, NetworkSettings

FORMAT = "oraclenet-checkpoint/1"


@dataclass(frozen=True)
class Checkpoint:
    network: NetworkSettings
    dof: int
    norm: Normalisation
    weights: dict[str, torch.Tensor]
    spec_hash: str
    spec: dict[str, Any]
    metrics: dict[str, Any]
    meta: dict[str, Any]

    def policy(self) -> NumpyPolicy:
        return NumpyPolicy(self.network, self.norm, self.weights)


def to_dict(spec: EnvironmentSpec, outcome: TrainingOutcome, extra: dict[str, Any] | None = None) -> dict[str, Any]:
    return {
        "format": FORMAT,
        "weights": outcome.weights,
        "network": {**outcome.network.model_dump(mode="json"), "dof": outcome.dof},
        "normalisation": outcome.norm.to_dict(),
        "spec_hash": spec.spec_hash(),
        "world_hash": spec.world_hash(),
        "spec": spec.model_dump(mode="json"),
        "metrics": outcome.metrics,
        "meta": {
            "environment": spec.name,
            "seed": spec.training.seed,
            "created_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            "versions": {
                "oraclenet": __version__,
                "torch": str(torch.__version__),
                "numpy": np.__version__,
                "python": platform.python_version(),
            },
            **(extra or {}),
        },
    }


def save(data: dict[str, Any], path: str | Path) -> None:
    buf = io.BytesIO()
    torch.save(data, buf)
    atomic.write_bytes(path, buf.getvalue())


def load(path: str | Path, spec: EnvironmentSpec | None = None) -> Checkpoint:
    """Load with `weights_only=True` (no unpickling of arbitrary objects); with `spec`, refuse a model
    trained on a different spec."""
    try:
        data = torch.load(path, map_location="cpu", weights_only=True)
    except FileNotFoundError as e:
        raise ArtifactError(f"no checkpoint at {path}") from e
    except Exception as e:  # torch raises a variety of errors for corrupt files
        raise ArtifactError(f"checkpoint {path} is unreadable: {e}") from e
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise ArtifactError(f"{path} is not an {FORMAT} file")
    if spec is not None and data.get("world_hash") != spec.world_hash():
        raise ArtifactError(f"checkpoint {path} was trained for a different world than {spec.name!r}")
    try:
        network = dict(data["network"])
        dof = int(network.pop("dof"))
        return Checkpoint(
            network=NetworkSettings(**network),
            dof=dof,
            norm=Normalisation.from_dict(data["normalisation"]),
            weights=data["weights"],
            spec_hash=data["spec_hash"],
            spec=data["spec"],
            metrics=data["metrics"],
            meta=data["meta"],
        )
    except (KeyError, TypeError) as e:
        raise ArtifactError(f"checkpoint {path} is missing {e}") from e
    except ValueError as e:  # pydantic's ValidationError: network settings this code does not know
        raise ArtifactError(f"checkpoint {path} has network settings this version cannot read: {e}") from e
