"""Offline training: teach the step network the oracle's next waypoint, with MSE on the step.

The LSTM's hidden state runs along each whole path (teacher forcing), as it will at planning time.
"""

from __future__ import annotations

import copy
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
import torch
from numpy.typing import NDArray

from oraclenet.geometry.space import ConfigurationSpace
from oraclenet.learning.network import Normalisation, StepNetwork
from oraclenet.oracle.dataset import Dataset
from oraclenet.progress import Progress, ProgressFn, ignore
from oraclenet.spec import EnvironmentSpec, NetworkSettings

Array = NDArray[np.float64]


@dataclass
class TrainingOutcome:
    network: NetworkSettings
    dof: int
    norm: Normalisation
    weights: dict[str, torch.Tensor]
    metrics: dict[str, Any]


def _sequences(paths: list[Array], norm: Normalisation, goal_offset: bool) -> list[tuple[Array, Array]]:
    """(inputs, targets) per path and per reversed path: an oracle path is optimal both ways."""
    out = []
    for p in paths:
        if len(p) < 2:
            continue
        for q in (p, p[::-1]):
            x, goal = q[:-1], np.broadcast_to(q[-1], q[:-1].shape)
            out.append((norm.features(x, goal, goal_offset), norm.difference(q[:-1], q[1:]) / norm.step))
    return out


def _own_steps(model: StepNetwork, seqs: list[tuple[Array, Array]]) -> list[tuple[Array, Array]]:
    """`seqs` with their targets replaced by `model`'s own steps along the same inputs."""
    out = []
    model.eval()
    with torch.no_grad():
        for x, _ in seqs:
            pred, _ = model(torch.from_numpy(np.asarray(x, dtype=np.float32))[None])
            out.append((x, pred[0].numpy().astype(np.float64)))
    return out


def _batches(
    seqs: list[tuple[Array, Array]], batch_size: int, rng: np.random.Generator
) -> list[tuple[torch.Tensor, torch.Tensor, torch.Tensor]]:
    """Batches of similar length (little padding), in random order, with a mask over real steps."""
    lengths = np.array([len(s[0]) for s in seqs])
    order = np.argsort(lengths + rng.uniform(0, 3, len(lengths)))
    chunks = [order[i : i + batch_size] for i in range(0, len(order), batch_size)]
    rng.shuffle(chunks)
    out = []
    f_in, f_out = seqs[0][0].shape[1], seqs[0][1].shape[1]
    for chunk in chunks:
        t_max = int(lengths[chunk].max())
        x = np.zeros((len(chunk), t_max, f_in), np.float32)
        y = np.zeros((len(chunk), t_max, f_out), np.float32)
        m = np.zeros((len(chunk), t_max, 1), np.float32)
        for row, k in enumerate(chunk):
            n = lengths[k]
            x[row, :n], y[row, :n], m[row, :n] = seqs[k][0], seqs[k][1], 1.0
        out.append((torch.from_numpy(x), torch.from_numpy(y), torch.from_numpy(m)))
    return out


def _masked_mse(pred: torch.Tensor, target: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    return ((pred - target) ** 2 * mask).sum() / (mask.sum() * pred.shape[-1])


def step_scale(spec: EnvironmentSpec, paths: list[Array]) -> float:
    if spec.oracle.resample_step is not None:
        return float(spec.oracle.resample_step)
    space = ConfigurationSpace(spec.bounds, spec.continuous)
    steps = np.concatenate([space.distance(p[:-1], p[1:]) for p in paths if len(p) > 1])
    return float(np.median(steps))


def train(
    spec: EnvironmentSpec,
    dataset: Dataset,
    progress: ProgressFn = ignore,
    *,
    start_from: tuple[dict[str, torch.Tensor], Normalisation] | None = None,
    max_minutes: float | None = None,
    learning_rate: float | None = None,
    snapshot: Callable[[float, int, dict[str, torch.Tensor]], None] | None = None,
    snapshot_weights: Literal["best", "last"] = "best",
    clock: Callable[[], float] = time.perf_counter,
    distil: NDArray[np.bool_] | None = None,
) -> TrainingOutcome:
    """Train `spec`'s network on `dataset`, or fine-tune one: `start_from` gives its weights and the
    normalisation they were trained with (kept, so its inputs mean what they meant). `max_minutes` and
    `learning_rate` override the spec's training settings. `snapshot(train_s, epoch, weights)` is
    called after every epoch with what training would return if it stopped there (for learning curves),
    or with `snapshot_weights="last"` the epoch's own weights (to judge each epoch by other means than
    the validation loss); its own time is not counted as training time. `clock` measures the budget: wall time, or e.g.
    `time.process_time` for CPU time, which other processes on a shared machine do not eat into.
    `distil` (a fine-tune's, one flag per dataset path): the flagged training paths are learned as the
    network it starts from steps along them, not as the oracle did (learning without forgetting, Li and
    Hoiem 2016), so that it keeps what it did there while it learns the other paths."""
    settings = spec.training
    budget_minutes = settings.max_minutes if max_minutes is None else max_minutes
    lr0 = settings.learning_rate if learning_rate is None else learning_rate
    torch.manual_seed(settings.seed)
    rng = np.random.default_rng(settings.seed)
    if settings.threads:
        torch.set_num_threads(settings.threads)
    network = spec.network
    lo = tuple(float(b[0]) for b in spec.bounds)
    hi = tuple(float(b[1]) for b in spec.bounds)
    continuous = tuple(spec.continuous) if spec.continuous is not None else ()
    norm = Normalisation(lo, hi, step_scale(spec, dataset.paths), continuous) if start_from is None else start_from[1]
    model = StepNetwork(network, spec.dof)
    if start_from is not None:
        model.load_state_dict(start_from[0])
    if distil is not None and start_from is not None:
        flagged = distil[~dataset.validation]
        learned = [p for p, f in zip(dataset.train_paths, flagged) if not f]
        kept = [p for p, f in zip(dataset.train_paths, flagged) if f]
        train_seqs = _sequences(learned, norm, network.goal_offset) + _own_steps(
            model, _sequences(kept, norm, network.goal_offset))
    else:
        train_seqs = _sequences(dataset.train_paths, norm, network.goal_offset)
    val_seqs = _sequences(dataset.validation_paths, norm, network.goal_offset)
    if not train_seqs or not val_seqs:
        raise ValueError("the dataset needs at least one training and one validation path")
    val_batches = _batches(val_seqs, 256, np.random.default_rng(0))
    optimiser = torch.optim.Adam(model.parameters(), lr=lr0)
    best_val, best_state, best_epoch, stale = math.inf, copy.deepcopy(model.state_dict()), 0, 0
    history: list[dict[str, float]] = []
    started = clock()
    budget_s = budget_minutes * 60
    hook_s = 0.0  # time spent in `snapshot`, taken off the clock
    stopped = "epochs"
    epoch = 0
    for epoch in range(1, settings.epochs + 1):
        model.train()
        batches = _batches(train_seqs, settings.batch_size, rng)
        total, weight = 0.0, 0.0
        for b, (x, y, m) in enumerate(batches):
            # Cosine decay over whichever runs out first, the epochs or the time budget: a budgeted run
            # still ends at a small learning rate, where the loss settles.
            elapsed = clock() - started - hook_s
            done = min(1.0, max((epoch - 1 + b / len(batches)) / settings.epochs, elapsed / budget_s))
            for group in optimiser.param_groups:
                group["lr"] = lr0 * (0.02 + 0.98 * 0.5 * (1 + math.cos(math.pi * done)))
            pred, _ = model(x)
            loss = _masked_mse(pred, y, m)
            optimiser.zero_grad()
            loss.backward()  # type: ignore[no-untyped-call]
            torch.nn.utils.clip_grad_norm_(model.parameters(), 1.0)
            optimiser.step()
            total += loss.item() * float(m.sum())
            weight += float(m.sum())
            if b % 50 == 0 and done > 0:
                eta = elapsed / done * (1 - done)
                progress(Progress("train", done, "training", epoch, settings.epochs, total / weight, None, eta))
        model.eval()
        with torch.no_grad():
            num = sum(float(_masked_mse(model(x)[0], y, m)) * float(m.sum()) for x, y, m in val_batches)
            val = num / sum(float(m.sum()) for _, _, m in val_batches)
        train_loss = total / weight
        history.append({"epoch": epoch, "loss": train_loss, "val_loss": val})
        if val < best_val - 1e-6:
            best_val, best_state, best_epoch, stale = val, copy.deepcopy(model.state_dict()), epoch, 0
        else:
            stale += 1
        elapsed = clock() - started - hook_s
        if snapshot is not None:
            t0 = clock()
            snapshot(elapsed, epoch, copy.deepcopy(best_state if snapshot_weights == "best" else model.state_dict()))
            hook_s += clock() - t0
        done = min(1.0, max(epoch / settings.epochs, elapsed / budget_s))
        eta = elapsed / done * (1 - done)
        progress(Progress("train", done, f"epoch {epoch}", epoch, settings.epochs, train_loss, val, eta))
        if stale >= settings.patience:
            stopped = "early_stopping"
            break
        if elapsed + elapsed / epoch > budget_s:
            stopped = "time_budget"
            break
    metrics = {
        "best_val_loss": best_val,
        "best_epoch": best_epoch,
        "epochs_run": epoch,
        "stopped": stopped,
        "train_time_s": clock() - started - hook_s,
        "train_sequences": len(train_seqs),
        "val_sequences": len(val_seqs),
        "parameters": sum(p.numel() for p in model.parameters()),
        "history": history,
        "threads": torch.get_num_threads(),
    }
    return TrainingOutcome(network, spec.dof, norm, best_state, metrics)
