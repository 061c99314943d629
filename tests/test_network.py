"""The numpy policy used for planning must compute exactly what the torch network trained."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from oraclenet.network import NetworkConfig, Normalisation, NumpyPolicy, StepNetwork

NORM = Normalisation(lo=(0.0, -5.0), hi=(20.0, 15.0), step=1.5)


def _torch_waypoints(model: StepNetwork, xs: np.ndarray, goals: np.ndarray, goal_offset: bool) -> np.ndarray:
    """The network run once over whole sequences: waypoint x(t) + step(t) for every t."""
    feats = NORM.features(xs, goals, goal_offset)  # (batch, time, features)
    with torch.no_grad():
        pred, _ = model(torch.from_numpy(feats).float())
    return xs + pred.double().numpy() * NORM.step


@pytest.mark.parametrize("kind", ["lstm", "mlp"])
@pytest.mark.parametrize(("layers", "goal_offset"), [(1, True), (2, True), (3, False)])
def test_numpy_policy_matches_torch_step_by_step(kind: str, layers: int, goal_offset: bool) -> None:
    torch.manual_seed(layers)
    config = NetworkConfig(kind, 2, layers, 12, goal_offset)
    model = StepNetwork(config).eval()
    rng = np.random.default_rng(layers)
    batch, steps = 3, 7
    xs = rng.uniform([0, -5], [20, 15], size=(batch, steps, 2))
    goals = np.broadcast_to(rng.uniform([0, -5], [20, 15], size=(batch, 1, 2)), xs.shape).copy()
    expected = _torch_waypoints(model, xs, goals, goal_offset)

    policy = NumpyPolicy(config, NORM, model.state_dict())
    policy.reset(batch)
    got = np.stack([policy.step(xs[:, t], goals[:, t]) for t in range(steps)], axis=1)
    assert got.shape == (batch, steps, 2)
    assert np.allclose(got, expected, atol=1e-5)
    # the hidden state matters for the LSTM: a fresh state at the last step gives a different answer
    policy.reset(batch)
    fresh = policy.step(xs[:, -1], goals[:, -1])
    if kind == "lstm":
        assert not np.allclose(fresh, expected[:, -1], atol=1e-4)
        assert np.allclose(fresh, _torch_waypoints(model, xs[:, -1:], goals[:, -1:], goal_offset)[:, 0], atol=1e-5)
    else:
        assert np.allclose(fresh, expected[:, -1], atol=1e-5)


def test_reset_rows_restarts_only_those_rows() -> None:
    torch.manual_seed(0)
    config = NetworkConfig("lstm", 2, 2, 8, True)
    model = StepNetwork(config).eval()
    rng = np.random.default_rng(0)
    xs = rng.uniform(0, 10, size=(2, 5, 2))
    goals = np.full_like(xs, 9.0)
    policy = NumpyPolicy(config, NORM, model.state_dict())
    policy.reset(2)
    for t in range(4):
        policy.step(xs[:, t], goals[:, t])
    policy.reset_rows(np.array([True, False]))
    out = policy.step(xs[:, 4], goals[:, 4])
    whole = _torch_waypoints(model, xs, goals, True)
    fresh = _torch_waypoints(model, xs[:, 4:], goals[:, 4:], True)
    assert np.allclose(out[0], fresh[0, 0], atol=1e-5)  # row 0 starts over
    assert np.allclose(out[1], whole[1, 4], atol=1e-5)  # row 1 carries on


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
        config = NetworkConfig(kind, 2, 2, 16, True)
        assert config.input_size == 6
        out, state = StepNetwork(config)(torch.zeros(4, 9, 6))
        assert out.shape == (4, 9, 2)
        assert (state is None) == (kind == "mlp")
    assert NetworkConfig(**NetworkConfig("lstm", 3, 1, 4, False).to_dict()).input_size == 6
