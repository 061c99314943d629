"""The planner's compiled loops (`oraclenet.planners.compiled`): the steps the advance runs in one call must
be the steps the rollout would have run in numpy calls, and the compiled rewiring the same rewiring, on the
shipped networks and their robots."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from oraclenet.cli import load_environment
from oraclenet.geometry.paths import Deadline
from oraclenet.imitation import nontrivial_queries
from oraclenet.learning.perceptron import FEW_ROWS
from oraclenet.planners import OracleNetPlanner
from oraclenet.planners.compiled import compiled_advance
from oraclenet.planners.rollout import Advance, RepairDraws, RolloutSettings, rollout_many
from oraclenet.planners.smoothing import compiled_polish, compiled_rewire, compiled_shortcut
from oraclenet.planners.tightening import compiled_tighten

MODELS = str(Path(__file__).resolve().parents[1] / "models")


def _rollouts(planner: OracleNetPlanner, queries: list[Any], repair: bool, advance: Advance | None,
              bidirectional: bool = True, min_step: float = 0.0, max_repairs: int | None = None) -> list[Any]:
    checker = planner.checker
    settings = RolloutSettings(max_steps=150, epsilon=planner.epsilon, repair_tries=50, repair=repair,
                               joins_with_steps=True, bidirectional=bidirectional, max_repairs=max_repairs)
    out = []
    for i, (s, g) in enumerate(queries):  # one query at a time: two rows (or one, one way), as a single plan steps
        before = checker.checks
        (r,) = rollout_many(
            s[None], g[None], step=planner.policy.stepper(2 if bidirectional else 1, min_step),
            are_valid=checker.are_valid,
            motions_are_free=checker.motions_are_free, wrap=checker.space.wrap, settings=settings,
            rngs=[np.random.default_rng(i)], steps_free=checker.steps_are_free, advance=advance,
        )
        path = None if r.path is None else r.path.tobytes()
        out.append((r.steps, r.proposals, r.repairs, r.timed_out, r.direct, path, checker.checks - before))
    return out


def _direct_queries(checker: Any, count: int, rng: np.random.Generator) -> list[Any]:
    """Random valid pairs that one free straight motion joins (the rollout's direct answers)."""
    found: list[Any] = []
    while len(found) < count:
        s = rng.uniform(checker.space.lo, checker.space.hi)
        g = checker.space.wrap(s + rng.normal(size=s.shape) * 0.1)
        if checker.is_valid(s) and checker.is_valid(g) and checker.motion_is_free(s, g):
            found.append((s, g))
    return found


# difficult3: the point robot; arm4: a planar arm; arm6: one whose base joint wraps around; and arm4's
# steps lengthened to half the trained step where the network's are shorter (`min_step_fraction`).
@pytest.mark.parametrize(("name", "fraction"), [("difficult3", 0.0), ("arm4", 0.0), ("arm6", 0.0), ("arm4", 0.5)])
def test_the_compiled_advance_changes_no_rollout(name: str, fraction: float) -> None:
    env = load_environment(name, MODELS)
    planner = env.planner("oraclenet")
    assert isinstance(planner, OracleNetPlanner)
    min_step = fraction * planner.policy.norm.step
    advance = compiled_advance(planner.policy, env.checker, min_step)
    assert advance is not None
    runs: list[int] = []
    repaired: list[int] = []

    def counted(heads: Any, queries: Any, most: int, draws: Any, tries: int, one_way: bool, join_first: bool) -> Any:
        ran = advance(heads, queries, most, draws, tries, one_way, join_first)
        runs.append(0 if ran is None else ran.steps)
        repaired.append(0 if ran is None else int(ran.repaired.sum()))
        return ran

    # and a few that one straight motion joins, which the advance's first call finds (`join_first`)
    queries = nontrivial_queries(env.checker, 25, np.random.default_rng(11)) + _direct_queries(
        env.checker, 3, np.random.default_rng(12))
    # Both ways, and one way (the planner's other routes: `PlannerSettings.other_routes_above`)
    for bidirectional in (True, False):
        runs.clear()
        repaired.clear()
        plain = {repair: _rollouts(planner, queries, repair, None, bidirectional, min_step) for repair in (True, False)}
        for repair in (True, False):
            # bit for bit: the same proposals, repairs, endings and collision-check counts
            assert _rollouts(planner, queries, repair, counted, bidirectional, min_step) == plain[repair]
        if min_step:  # and the lengthened steps made other rollouts than the network's own steps
            assert _rollouts(planner, queries, True, None, bidirectional) != plain[True]
        assert max(runs) > 1 and sum(runs) > 2 * len(runs)  # it did run several steps a call
        assert sum(repaired) > 0  # and repaired in its own loop
        assert any(r > 0 for _, _, r, *_ in plain[True])  # repairs were exercised
        assert any(p is None for *_, p, _ in plain[False])  # and no-repair failures
        assert [d for *_, d, _, _ in plain[True]] == [False] * 25 + [True] * 3  # and direct answers


@pytest.mark.parametrize("name", ["arm3", "arm6"])
def test_a_rollout_past_its_repair_cap_gives_up_and_one_within_it_is_unchanged(name: str) -> None:
    # A plan's other routes on the arms give up past `other_routes_repairs`: a route within the cap
    # must be the very route it was uncapped (so capping costs those plans nothing), and one past it
    # must end unconnected with every refusal up to then counted, compiled advance or not.
    env = load_environment(name, MODELS)
    planner = env.planner("oraclenet")
    assert isinstance(planner, OracleNetPlanner)
    advance = compiled_advance(planner.policy, env.checker)
    queries = nontrivial_queries(env.checker, 40, np.random.default_rng(3))
    uncapped = _rollouts(planner, queries, True, advance, bidirectional=False)
    cap = 2
    capped = _rollouts(planner, queries, True, advance, bidirectional=False, max_repairs=cap)
    # the compiled advance caps as the numpy steps do: the same steps, repairs, endings and checks
    assert _rollouts(planner, queries, True, None, bidirectional=False, max_repairs=cap) == capped
    for free, held in zip(uncapped, capped):
        if free[2] <= cap:
            assert held == free  # steps, proposals, repairs, endings, path and checks
        else:  # it gave up at its refusal past the cap, unless it joined on that very step
            assert held[2] == cap + 1 and (held[5] is None and held[1] < free[1] or held == free)
    assert sum(free[2] > cap for free in uncapped) >= 3 and sum(0 < free[2] <= cap for free in uncapped) >= 1


def test_no_compiled_advance_where_the_rollout_would_not_call_those_kernels() -> None:
    # The 7-DOF arm is checked with spheres and FCL, and more rows than the compiled pass takes go
    # through numpy's matrix products: neither may take the compiled path.
    panda = load_environment("panda_shelf", MODELS)
    assert compiled_advance(panda.planner("oraclenet").policy, panda.checker) is None
    env = load_environment("difficult3", MODELS)
    advance = compiled_advance(env.planner("oraclenet").policy, env.checker)
    assert advance is not None
    queries = FEW_ROWS // 2 + 1
    many = np.tile(env.checker.space.lo + 1.0, (2 * queries, 1))
    draws = RepairDraws([np.random.default_rng(0)] * queries, 2, 0.5)
    assert advance(many, np.arange(queries), 4, draws, 10, False, False) is None
    assert advance(many[:4], np.arange(2), 4, draws, 10, False, False) is not None


def _cage(x: float, y: float) -> list[dict[str, Any]]:
    """Four walls 0.2 thick closing a square of 1.2 around (x, y)."""
    return [{"type": "box", "size": list(size), "pose": {"xyz": [x + dx, y + dy, 0]}}
            for size, dx, dy in (((1.4, 0.2, 2), 0, 0.6), ((1.4, 0.2, 2), 0, -0.6), ((0.2, 1.4, 2), 0.6, 0),
                                 ((0.2, 1.4, 2), -0.6, 0))]


def test_an_advance_short_of_repair_steps_runs_nothing_of_that_step() -> None:
    # Both branches boxed in: every proposal is refused and every repair of 2.0 hits a wall, so a step
    # needs 2 x 40 repair steps, more than the query holds. The advance must then leave the step to
    # the rollout untouched, none of its draws used and no check counted, or the rollout's own repairs
    # would start from other draws than a plan without the advance, and plans would differ.
    from oraclenet.robots import collision_checker
    from oraclenet.spec import parse_spec
    from tests.support import tiny_raw

    policy = load_environment("difficult3", MODELS).planner("oraclenet").policy
    checker = collision_checker(parse_spec(tiny_raw(obstacles=_cage(5.0, 5.0) + _cage(15.0, 15.0))))
    advance = compiled_advance(policy, checker)
    assert advance is not None
    heads = np.array([[5.0, 5.0], [15.0, 15.0]])
    draws = RepairDraws([np.random.default_rng(0)], 2, 2.0)
    draws.read_ahead(np.zeros(1, dtype=np.intp), every=True)
    held, before = int(draws.last[0] - draws.first[0]), checker.checks
    run = advance(heads, np.zeros(1, dtype=np.intp), 8, draws, 40, False, False)
    assert run is not None and run.steps == 0 and run.short.tolist() == [True]
    assert int(draws.last[0] - draws.first[0]) == held and checker.checks == before
    # With few enough tries to go round, the same boxed-in branches repair in the advance's own loop:
    # every step refused and repaired, no branch moving, and the draws used up to what it held.
    run = advance(heads, np.zeros(1, dtype=np.intp), 8, draws, 4, False, False)
    assert run is not None and run.steps >= 1 and run.repaired.all() and not run.moved.any()
    assert np.array_equal(run.moves[-1], heads) and not run.joined.any()
    assert draws.first[0] == 8 * run.steps and checker.checks > before


def test_a_policy_that_steps_its_own_way_is_not_bypassed() -> None:
    # The advance runs the compiled pass of the policy's weights: a policy whose stepper differs (a
    # test's stand-in for the network, zeros or noise) must get none, or its stand-in would not plan.
    from oraclenet.learning import NumpyPolicy, PolicyStep

    env = load_environment("difficult3", MODELS)
    real = env.planner("oraclenet").policy

    class StandStill(NumpyPolicy):
        def stepper(self, batch: int, min_step: float = 0.0) -> PolicyStep:
            return lambda x, goal, rows=None: x.copy()

    still = StandStill(real.network, real.norm, env.model.weights)
    assert real.compiled_pass() is not None and still.compiled_pass() is None
    assert compiled_advance(still, env.checker) is None


@pytest.mark.parametrize("name", ["difficult3", "arm4", "arm6"])
def test_the_compiled_rewiring_gives_the_same_paths(name: str) -> None:
    # Rewiring in compiled loops must keep the very nodes the batched numpy pass keeps (the farthest
    # each kept node reaches), on the network's unrewired paths; and a deadline already past keeps the
    # path as it was, as the numpy pass does.
    from oraclenet.geometry.paths import never, rewire_many
    from oraclenet.planners import PlanOptions

    env = load_environment(name, MODELS)
    checker, planner = env.checker, env.planner("oraclenet")
    rewire = compiled_rewire(checker)
    assert rewire is not None
    shortened = 0
    for i, (s, g) in enumerate(nontrivial_queries(checker, 30, np.random.default_rng(3))):
        path = planner.plan(s, g, PlanOptions(seed=i, rewire=False)).path
        (expected,) = rewire_many([path], checker.motions_are_free, [never], most=8)
        got = rewire(path, never)
        assert got.shape == expected.shape and np.array_equal(got, expected)
        assert np.array_equal(rewire(path, lambda margin=0.0: True), path)
        shortened += len(got) < len(path)
    assert shortened >= 10


@pytest.mark.parametrize("name", ["simple1", "difficult3", "arm4", "arm6"])
def test_the_compiled_shortcuts_give_the_same_paths(name: str) -> None:
    # The compiled rounds must take the very cuts the batched numpy rounds take (the same draws, the free
    # cut that saves most), on the network's rewired paths, short of the time budget; and a budget
    # already spent leaves the path as it was.
    from oraclenet.geometry.paths import Shortcuts, never, shortcut_many, tidy
    from oraclenet.planners import PlanOptions

    env = load_environment(name, MODELS)
    checker, planner = env.checker, env.planner("oraclenet")
    shortcut, rewire = compiled_shortcut(checker), compiled_rewire(checker)
    assert shortcut is not None and rewire is not None
    budget = Shortcuts(attempts=40, patience=10, time_s=10.0)
    cut = 0
    for i, (s, g) in enumerate(nontrivial_queries(checker, 30, np.random.default_rng(5))):
        path = rewire(planner.plan(s, g, PlanOptions(seed=i, rewire=False)).path, never)
        (expected,) = shortcut_many([path], checker.segments_are_free, checker.space, [budget],
                                    [np.random.default_rng(i)], checker.motion_grid)
        got = tidy(shortcut(path, budget, np.random.default_rng(i)), checker.space)
        assert got.shape == expected.shape and np.array_equal(got, expected)
        assert checker.path_is_free(got)
        spent = shortcut(path, Shortcuts(time_s=0.0), np.random.default_rng(i))
        assert np.array_equal(spent, path)
        cut += checker.space.path_length(got) < checker.space.path_length(path) - 1e-9
    assert cut >= 10


@pytest.mark.parametrize("name", ["arm4", "panda_shelf"])
def test_shortcuts_at_the_checks_steps_keep_paths_valid_and_check_less(name: str) -> None:
    # Snapped to the motion check's steps, a cut's pieces go unchecked (`oraclenet.geometry.cuts`): every
    # rewired path (as a plan's) must still pass the checker segment by segment, and be about as short,
    # for fewer checks.
    from oraclenet.geometry.paths import Shortcuts, rewire, shortcut
    from oraclenet.planners import PlanOptions

    env = load_environment(name, MODELS)
    checker, planner = env.checker, env.planner("oraclenet")
    budget = Shortcuts(attempts=40, patience=10, time_s=10.0)
    checks = {None: 0, checker.motion_grid: 0}
    lengths: dict[float | None, list[float]] = {None: [], checker.motion_grid: []}
    for i, (s, g) in enumerate(nontrivial_queries(checker, 12, np.random.default_rng(5))):
        path = rewire(planner.plan(s, g, PlanOptions(seed=i, rewire=False)).path, checker.motion_is_free)
        for grid in checks:
            before = checker.checks  # as a plan's stats count them
            out = shortcut(path, checker.segment_is_free, checker.space, budget, np.random.default_rng(i), grid)
            checks[grid] += checker.checks - before
            assert checker.path_is_free(out)
            lengths[grid].append(checker.space.path_length(out))
    assert checker.motion_grid == checker.resolution
    assert checks[checker.motion_grid] < 0.9 * checks[None]
    assert np.mean(lengths[checker.motion_grid]) < 1.02 * np.mean(lengths[None])


def _out_of_time_at(look: int) -> Deadline:
    """A deadline that has passed from its `look`-th look on."""
    looks = iter(range(1, 1_000_000))

    def past(margin_s: float = 0.0) -> bool:
        return next(looks) >= look

    return past


@pytest.mark.parametrize("name", ["simple1", "arm3", "arm6"])
def test_the_polish_is_the_rewiring_then_the_shortcuts_then_tidy(name: str) -> None:
    # A plan's path is rewired, cut, tidied and its corners cut in one compiled call: it must give the
    # path (and count the checks) the steps give one after the other, with or without shortcuts and
    # corner cuts; a deadline past
    # before it starts leaves the path as it was, and one that ends it midway leaves a free path.
    from oraclenet.geometry.draws import SeededUniforms
    from oraclenet.geometry.paths import Shortcuts, never, tidy
    from oraclenet.planners import PlanOptions

    env = load_environment(name, MODELS)
    checker, planner = env.checker, env.planner("oraclenet")
    polish, shortcut, rewire = compiled_polish(checker), compiled_shortcut(checker), compiled_rewire(checker)
    corners = compiled_tighten(checker)
    assert polish is not None and shortcut is not None and rewire is not None and corners is not None
    shortened = 0
    for i, (s, g) in enumerate(nontrivial_queries(checker, 30, np.random.default_rng(5))):
        path = planner.plan(s, g, PlanOptions(seed=i, rewire=False)).path
        for budget in (Shortcuts(), Shortcuts(attempts=3, patience=1), Shortcuts(sweeps=8),
                       Shortcuts(attempts=0, sweeps=2), Shortcuts(time_s=0.0, sweeps=8), None):
            before = checker.checks
            expected = rewire(path, never)
            if budget is not None:
                expected = tidy(shortcut(expected, budget, SeededUniforms(i)), checker.space)
                expected = corners(expected, budget) if budget.sweeps else expected
            middle = checker.checks
            got = polish(path, never, budget, None if budget is None else SeededUniforms(i))
            assert got.shape == expected.shape and np.array_equal(got, expected)
            assert checker.checks - middle == middle - before
        assert np.array_equal(polish(path, _out_of_time_at(1), Shortcuts(), SeededUniforms(i)), path)
        cut_short = polish(path, _out_of_time_at(2), Shortcuts(), SeededUniforms(i))  # after one call's checks
        assert checker.path_is_free(cut_short) and np.array_equal(cut_short[[0, -1]], path[[0, -1]])
        shortened += checker.space.path_length(got) < checker.space.path_length(path) - 1e-9
    assert shortened >= 10


def test_no_compiled_rewiring_where_fcl_checks() -> None:
    panda = load_environment("panda_shelf", MODELS)
    assert compiled_rewire(panda.checker) is None
    assert compiled_shortcut(panda.checker) is None
    assert compiled_polish(panda.checker) is None


@pytest.mark.parametrize("name", ["simple1", "difficult3", "arm4", "arm6"])
def test_the_compiled_corner_cuts_give_the_python_paths(name: str) -> None:
    # The compiled sweeps must take the very cuts `tighten` takes over the checker's own segment check
    # (the same points, the same lengths), on the network's rewired and shortcut paths; each path stays
    # free, and most get shorter.
    from oraclenet.geometry.corners import tighten
    from oraclenet.geometry.draws import SeededUniforms
    from oraclenet.geometry.paths import Shortcuts, never, tidy
    from oraclenet.planners import PlanOptions

    env = load_environment(name, MODELS)
    checker, planner = env.checker, env.planner("oraclenet")
    corners, shortcut, rewire = compiled_tighten(checker), compiled_shortcut(checker), compiled_rewire(checker)
    assert corners is not None and shortcut is not None and rewire is not None
    budget = Shortcuts(sweeps=8)
    shortened = 0
    for i, (s, g) in enumerate(nontrivial_queries(checker, 30, np.random.default_rng(6))):
        path = planner.plan(s, g, PlanOptions(seed=i, rewire=False)).path
        path = tidy(shortcut(rewire(path, never), budget, SeededUniforms(i)), checker.space)
        expected = tighten(path, checker.segment_is_free, checker.space, budget, checker.motion_grid)
        got = corners(path, budget)
        assert got.shape == expected.shape and np.array_equal(got, expected)
        assert checker.path_is_free(got) and np.array_equal(got[[0, -1]], path[[0, -1]])
        shortened += checker.space.path_length(got) < checker.space.path_length(path) - 1e-9
    assert shortened >= 10
