"""The numpy policy used for planning must compute exactly what the torch network trained."""

from __future__ import annotations

from typing import Literal

import numpy as np
import pytest
import torch
from numpy.typing import NDArray

from oraclenet.learning.network import Normalisation, NumpyPolicy, StepNetwork, input_size
from oraclenet.learning.perceptron import FEW_ROWS
from oraclenet.spec import NetworkSettings

NORM = Normalisation(lo=(0.0, -5.0), hi=(20.0, 15.0), step=1.5)


def _torch_waypoints(
    model: StepNetwork, xs: NDArray[np.float64], goals: NDArray[np.float64], goal_offset: bool
) -> NDArray[np.float64]:
    """The network run once over whole sequences: waypoint x(t) + step(t) for every t."""
    feats = NORM.features(xs, goals, goal_offset)  # (batch, time, features)
    with torch.no_grad():
        pred, _ = model(torch.from_numpy(feats).float())
    out: NDArray[np.float64] = xs + pred.double().numpy() * NORM.step
    return out


@pytest.mark.parametrize("kind", ["lstm", "mlp"])
@pytest.mark.parametrize(("layers", "goal_offset"), [(1, True), (2, True), (3, False)])
def test_numpy_policy_matches_torch_step_by_step(kind: Literal["lstm", "mlp"], layers: int, goal_offset: bool) -> None:
    torch.manual_seed(layers)
    network = NetworkSettings(kind=kind, layers=layers, units=12, goal_offset=goal_offset)
    model = StepNetwork(network, 2).eval()
    rng = np.random.default_rng(layers)
    batch, steps = 3, 7
    xs = rng.uniform([0, -5], [20, 15], size=(batch, steps, 2))
    goals = np.broadcast_to(rng.uniform([0, -5], [20, 15], size=(batch, 1, 2)), xs.shape).copy()
    expected = _torch_waypoints(model, xs, goals, goal_offset)

    policy = NumpyPolicy(network, NORM, model.state_dict())
    step = policy.stepper(batch)
    got = np.stack([step(xs[:, t], goals[:, t]) for t in range(steps)], axis=1)
    assert got.shape == (batch, steps, 2)
    assert np.allclose(got, expected, atol=1e-5)
    # the hidden state matters for the LSTM: a fresh state at the last step gives a different answer
    fresh = policy.stepper(batch)(xs[:, -1], goals[:, -1])
    if kind == "lstm":
        assert not np.allclose(fresh, expected[:, -1], atol=1e-4)
        assert np.allclose(fresh, _torch_waypoints(model, xs[:, -1:], goals[:, -1:], goal_offset)[:, 0], atol=1e-5)
    else:
        assert np.allclose(fresh, expected[:, -1], atol=1e-5)


def _lstm(seed: int, branches: int) -> tuple[StepNetwork, NumpyPolicy, NDArray[np.float64], NDArray[np.float64]]:
    """A small random LSTM, its numpy policy, and 5 waypoints of `branches` sequences aiming at (9, 9)."""
    torch.manual_seed(seed)
    network = NetworkSettings(kind="lstm", layers=2, units=8)
    model = StepNetwork(network, 2).eval()
    xs = np.random.default_rng(seed).uniform(0, 10, size=(branches, 5, 2))
    return model, NumpyPolicy(network, NORM, model.state_dict()), xs, np.full_like(xs, 9.0)


def test_steppers_of_one_policy_keep_their_own_state() -> None:
    # One policy serves every thread: two rollouts interleaved must each get what it would alone.
    model, policy, xs, goals = _lstm(0, 2)
    first, second = policy.stepper(1), policy.stepper(1)
    for t in range(5):
        a = first(xs[:1, t], goals[:1, t])
        b = second(xs[1:, t], goals[1:, t])
    whole = _torch_waypoints(model, xs, goals, True)
    assert np.allclose(a[0], whole[0, 4], atol=1e-5)
    assert np.allclose(b[0], whole[1, 4], atol=1e-5)


def test_features_map_the_bounds_onto_minus_one_one() -> None:
    x = np.array([[0.0, -5.0], [20.0, 15.0], [10.0, 5.0]])
    goal = np.array([[20.0, 15.0]] * 3)
    f = NORM.features(x, goal, True)
    assert f.shape == (3, 6)
    assert np.allclose(f[:, :2], [[-1, -1], [1, 1], [0, 0]])
    assert np.allclose(f[:, 2:4], 1.0)
    assert np.allclose(f[:, 4:], [[2, 2], [0, 0], [1, 1]])
    assert NORM.features(x, goal, False).shape == (3, 4)
    assert Normalisation.from_dict(NORM.to_dict()) == NORM


def test_network_shapes() -> None:
    for kind in ("lstm", "mlp"):
        network = NetworkSettings(kind=kind, layers=2, units=16)
        assert input_size(network, 2) == 6
        out, state = StepNetwork(network, 2)(torch.zeros(4, 9, 6))
        assert out.shape == (4, 9, 2)
        assert (state is None) == (kind == "mlp")
    assert input_size(NetworkSettings(kind="lstm", layers=1, units=4, goal_offset=False), 3) == 6


def test_a_branch_stepped_alone_continues_its_own_lstm_state() -> None:
    # A rollout steps only the branches still searching: branch 1 skips steps 2-3 while the others
    # go on, and must then continue from its own state of step 1, as the sequence without those steps.
    model, policy, xs, goals = _lstm(1, 3)
    step = policy.stepper(3)
    some = np.array([0, 2])
    step(xs[:, 0], goals[:, 0])
    step(xs[some, 1], goals[some, 1], some)
    step(xs[some, 2], goals[some, 2], some)
    last = step(xs[:, 3], goals[:, 3])
    whole = _torch_waypoints(model, xs[:, :4], goals[:, :4], True)
    skipped = _torch_waypoints(model, xs[1:2, [0, 3]], goals[1:2, [0, 3]], True)
    assert np.allclose(last[some], whole[some, 3], atol=1e-5)
    assert np.allclose(last[1], skipped[0, 1], atol=1e-5)
    assert not np.allclose(last[1], whole[1, 3], atol=1e-4)  # its skipped steps would have changed it


@pytest.mark.parametrize("goal_offset", [True, False])
def test_an_mlp_steps_a_row_alike_among_few_rows_and_many(goal_offset: bool) -> None:
    # A query must step the same, bit for bit, alone (two rows) or among a rollout's few rows, whoever
    # its neighbours, since a rollout amplifies last bits; in a batch's many rows (BLAS's products) the
    # same to float32 rounding; and as the trained torch network does, the shortest way
    # round on a continuous (joint angle) axis included.
    torch.manual_seed(5)
    norm = Normalisation(lo=(-np.pi, -2.0, 0.0), hi=(np.pi, 2.0, 1.0), step=0.1, continuous=(True, False, False))
    network = NetworkSettings(kind="mlp", layers=3, units=24, goal_offset=goal_offset)
    model = StepNetwork(network, 3).eval()
    policy = NumpyPolicy(network, norm, model.state_dict())
    rng = np.random.default_rng(5)
    many = FEW_ROWS + 9
    xs = rng.uniform(norm.lo, norm.hi, size=(many, 3))
    goals = rng.uniform(norm.lo, norm.hi, size=(many, 3))
    xs[0, 0], goals[0, 0] = 3.0, -3.0  # 0.28 rad apart across ±π, not 6 rad the long way
    batch = policy.stepper(many)(xs, goals)
    few = np.concatenate([policy.stepper(2)(xs[i : i + 2], goals[i : i + 2]) for i in range(0, many - 1, 2)])
    assert np.allclose(few, batch[: len(few)], rtol=0, atol=1e-5)
    among = policy.stepper(FEW_ROWS)(xs[:FEW_ROWS], goals[:FEW_ROWS])
    for size in (1, 3, 5, 8):
        assert np.array_equal(policy.stepper(size)(xs[:size], goals[:size]), among[:size])
    partnered = policy.stepper(2)(xs[[0, 7]], goals[[0, 7]])
    assert np.array_equal(partnered[0], among[0]) and np.array_equal(partnered[1], among[7])
    with torch.no_grad():
        pred, _ = model(torch.from_numpy(norm.features(xs, goals, goal_offset)).float()[:, None])
    assert np.allclose(batch, xs + pred[:, 0].double().numpy() * norm.step, atol=1e-5)
    assert not np.allclose(few[:2], policy.stepper(2)(xs[:2], goals[:2] + 0.5), atol=1e-3)  # it reads the goal


@pytest.mark.parametrize("kind", ["lstm", "mlp"])
@pytest.mark.parametrize("rows", [2, FEW_ROWS + 4])  # the compiled pass, and a batch's matrix products
def test_a_step_shorter_than_min_step_is_lengthened_along_its_own_direction(
    kind: Literal["lstm", "mlp"], rows: int
) -> None:
    # A network unsure of its way creeps; the planner lengthens such a step to `min_step`, keeping the
    # network's direction, never past the head it aims at, and leaves every longer step as it was.
    torch.manual_seed(3)
    network = NetworkSettings(kind=kind, layers=2, units=16)
    policy = NumpyPolicy(network, NORM, StepNetwork(network, 2).state_dict())
    rng = np.random.default_rng(3)
    xs = rng.uniform([0, -5], [20, 15], size=(rows, 2))
    goals = rng.uniform([0, -5], [20, 15], size=(rows, 2))
    goals[0] = xs[0] + [0.05, 0.0]  # its aim is nearer than min_step
    raw = policy.stepper(rows)(xs, goals)
    raw_len = np.linalg.norm(raw - xs, axis=1)
    min_step = float(np.median(raw_len))  # half the steps are shorter
    out = policy.stepper(rows, min_step)(xs, goals)
    out_len = np.linalg.norm(out - xs, axis=1)
    short = raw_len < min_step
    assert 0 < short.sum() < rows
    np.testing.assert_array_equal(out[~short], raw[~short])
    want = np.minimum(min_step, np.linalg.norm(goals - xs, axis=1))
    assert np.allclose(out_len[short], np.maximum(want[short], raw_len[short]))
    cosine = ((out - xs) * (raw - xs)).sum(axis=1) / (out_len * raw_len)
    assert np.allclose(cosine[short], 1.0)
