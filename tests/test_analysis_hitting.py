"""Exact hitting times of i.i.d. digits against dense references, Monte Carlo and the issue."""

from __future__ import annotations

import numpy as np
import pytest

from naive_hitting import moments, survival
from naive_theory import TableWorld, grid_world, random_grid
from uniplan.analysis import _hitting_kernels
from uniplan.analysis.hitting import InfiniteHittingTimeError, hitting_times
from uniplan.analysis.hitting_dist import survival_distribution
from uniplan.errors import InputError, UnreachableGoalError
from uniplan.loading import load_world
from uniplan.problem import Problem


def cyclic_automaton(n: int, k: int, seed: int) -> TableWorld:
    """Random automaton whose action 0 is the cycle x -> x+1 (so every state reaches all)."""
    table = np.random.default_rng(seed).integers(0, n, size=(n, k))
    table[:, 0] = (np.arange(n) + 1) % n
    return TableWorld(table.astype(np.uint32), name=f"cyc{n}")


def _check_against_naive(world, start, goal, probs=None, t_max=60):
    problem = Problem(world, start, goal)
    ht = hitting_times(problem, probs)
    p = ht.probs
    first, second = moments(world.table, problem.start_state, problem.goal_states, p)
    for s, h in first.items():
        assert ht.expectations[s] == pytest.approx(h, rel=1e-9, abs=1e-9)
        std = np.sqrt(max(second[s] - h * h, 0.0))
        assert ht.stds[s] == pytest.approx(std, rel=1e-7, abs=1e-6)
    unreached = np.setdiff1d(np.arange(world.n_states), list(first))
    assert np.isnan(ht.expectations[unreached]).all()
    ref = survival(world.table, problem.start_state, problem.goal_states, p, t_max)
    np.testing.assert_allclose(1 - ht.cdf(np.arange(t_max + 1)), ref, rtol=1e-9, atol=1e-12)
    return ht


@pytest.mark.parametrize("seed", range(3))
def test_random_grid_matches_dense_reference(seed):
    world = random_grid(9, 7, 0.25, seed)
    _check_against_naive(world, world.cells[0], [world.cells[-1]])


@pytest.mark.parametrize("seed", range(3))
def test_automaton_with_given_probs_matches_dense_reference(seed):
    world = cyclic_automaton(15, 3, seed)
    ht = _check_against_naive(world, 0, [5, 11], probs=[0.5, 0.2, 0.3])
    assert not ht.symmetric


def test_three_dimensional_grid_matches_dense_reference():
    world = load_world("grid:4x3x3")
    ht = _check_against_naive(world, (0, 0, 0), (3, 2, 2))
    assert ht.symmetric and ht.method == "direct"


def test_zero_probability_action_restricts_the_reachable_set():
    world = grid_world("....\n....")
    # only left/right: the second row is never reached, the goal on row 0 is
    ht = _check_against_naive(world, (0, 0), [(3, 0)], probs=[0.5, 0.5, 0, 0])
    assert ht.n_reachable == 4
    with pytest.raises(InfiniteHittingTimeError, match=r"state \(0,0\)"):
        hitting_times(Problem(world, (0, 0), [(3, 1)]), [0.5, 0.5, 0, 0])


def test_kernel_matches_naive_survival():
    world = cyclic_automaton(12, 2, 7)
    problem = Problem(world, 0, 6)
    ht = hitting_times(problem)
    q = ht._q
    u = np.zeros(q.shape[0])
    u[ht._start_index] = 1.0
    log_surv = np.zeros(41)
    rowsum = np.asarray(q.sum(axis=1)).ravel()
    args = (q.indptr.astype(np.int64), q.indices.astype(np.int64), q.data, rowsum)
    lo, hi = _hitting_kernels.survival_chunk(*args, u, 40, log_surv, 0)
    ref = survival(world.table, 0, [6], ht.probs, 40)
    np.testing.assert_allclose(np.exp(log_surv), ref, rtol=1e-12)
    assert lo <= ref[40] / ref[39] <= hi
    assert u.sum() == pytest.approx(1.0)


def test_tail_bracket_holds_beyond_the_computed_steps():
    world = random_grid(8, 8, 0.2, 3)
    problem = Problem(world, world.cells[0], [world.cells[-1]])
    ht = hitting_times(problem)
    short = survival_distribution(ht._q, ht._start_index, max_steps=50)
    assert short.exhausted and short.t0 == 50
    ref = survival(world.table, problem.start_state, problem.goal_states, ht.probs, 400)
    lower, upper = short.cdf_bounds(np.arange(401))
    assert (lower <= 1 - ref + 1e-12).all() and (1 - ref <= upper + 1e-12).all()
    full = ht.distribution
    assert not full.exhausted
    assert full.mean() == pytest.approx(ht.expected_steps, rel=1e-6)
    qs = [0.1, 0.5, 0.9, 0.999]
    got = ht.quantiles(qs)
    long_ref = survival(world.table, problem.start_state, problem.goal_states, ht.probs, 5000)
    want = [int(np.argmax(1 - long_ref >= q)) for q in qs]
    assert got.tolist() == want


def test_world_a_of_the_issue_has_expectation_361680():
    world = load_world("random:100x100:density=0.28:seed=226")
    ht = hitting_times(Problem(world, (0, 0), (99, 99)))
    assert round(ht.expected_steps) == 361_680
    assert ht.method == "direct" and ht.residual < 1e-9
    assert 0 < ht.std_steps < ht.expected_steps


@pytest.mark.parametrize("method", ["amg", "iterative"])
@pytest.mark.parametrize("probs", [None, [0.26, 0.24, 0.24, 0.26]])
def test_iterative_solvers_agree_with_direct(method, probs):
    pytest.importorskip("pyamg") if method == "amg" else None
    problem = Problem(load_world("random:60x60:density=0.25:seed=2"), (0, 0), (59, 59))
    direct = hitting_times(problem, probs, method="direct")
    other = hitting_times(problem, probs, method=method)
    assert other.method == method
    rel = np.nanmax(np.abs(other.expectations - direct.expectations)) / direct.expected_steps
    assert rel <= 1e-8
    assert other.std_steps == pytest.approx(direct.std_steps, rel=1e-7)
    assert other.residual < 1e-9


@pytest.mark.parametrize("method", ["amg", "iterative"])
def test_drifting_digits_converge_within_the_iteration_cap(method):
    """Non-uniform digits on a 120x120 world (E ~ 4.5e7): the GMRES paths used to run
    25,000 inner iterations per solve (scipy counts restart cycles) and took > 200 s."""
    pytest.importorskip("pyamg") if method == "amg" else None
    problem = Problem(load_world("random:120x120:density=0.25:seed=4"), (0, 0), (119, 119))
    probs = [0.26, 0.24, 0.24, 0.26]
    direct = hitting_times(problem, probs, method="direct")
    other = hitting_times(problem, probs, method=method)
    assert other.expected_steps == pytest.approx(direct.expected_steps, rel=1e-8)
    assert other.residual <= 1e-6


def test_an_unconverged_iterative_solve_is_an_error_not_a_number():
    from uniplan.analysis._solvers import SolverError

    pytest.importorskip("pyamg")
    problem = Problem(load_world("random:60x60:density=0.25:seed=2"), (0, 0), (59, 59))
    drift = [0.4, 0.1, 0.1, 0.4]  # up and left, the goal bottom right: E far beyond 1e16
    with pytest.raises(SolverError, match=r"the amg solver did not converge .* --method direct"):
        hitting_times(problem, drift, method="amg", maxiter=1)
    # the direct solve used to return E = -2.7e16 with a residual of 15, silently
    with pytest.raises(SolverError, match=r"too ill-conditioned for float64"):
        hitting_times(problem, drift, method="direct")
    # the incomplete factorization is exactly singular here: one line, no RuntimeError
    with pytest.raises(SolverError, match=r"singular"):
        hitting_times(problem, [0.45, 0.05, 0.05, 0.45], method="iterative")


def test_auto_factorizes_non_symmetric_chains_directly_beyond_the_symmetric_limit():
    from uniplan.analysis import _solvers

    big = _solvers.DIRECT_MAX + 1
    assert _solvers.resolve_method("auto", big, symmetric=False) == "direct"
    assert _solvers.resolve_method("auto", big, symmetric=True) in ("amg", "iterative")


@pytest.mark.slow
def test_monte_carlo_of_random_digits_agrees():
    from uniplan.engine import trials

    world = load_world("random:12x12:density=0.2:seed=3")
    problem = Problem(world, world.cell_of(0), world.cell_of(world.n_states - 1))
    ht = hitting_times(problem)
    ts = trials(problem, "random", n=2000, spacing=10**6)
    steps = ts.steps[ts.reached]
    assert steps.size == 2000
    assert abs(steps.mean() - ht.expected_steps) < 5 * ht.std_steps / np.sqrt(steps.size)
    for q in (0.25, 0.5, 0.75):  # DKW: sup |F_n - F| < 0.05 with prob > 1 - 2e-4
        t = ht.quantiles([q])[0]
        assert abs(np.mean(steps <= t) - ht.cdf(t)) < 0.05


def test_start_in_goal_is_zero_steps():
    world = load_world("grid:3x3")
    ht = hitting_times(Problem(world, (1, 1), (1, 1)))
    assert ht.expected_steps == 0 and ht.std_steps == 0
    assert ht.quantiles([0.5]).tolist() == [0.0]
    assert ht.to_json([0.5])["quantiles"] == {"0.5": 0}


def test_unreachable_goal_is_infinite_and_names_a_state():
    table = np.array([[1, 2], [0, 1], [2, 2]], dtype=np.uint32)  # 2 is a trap
    world = TableWorld(table, name="trap")
    with pytest.raises(InfiniteHittingTimeError, match=r"trap: .*infinite: state 2 ") as err:
        hitting_times(Problem(world, 0, 1))
    assert isinstance(err.value, UnreachableGoalError)
    assert "\n" not in str(err.value)


@pytest.mark.parametrize(
    ("probs", "match"),
    [
        ([0.5, 0.5], "probs: expected 4 probabilities"),
        ([0.5, 0.5, 0.5, -0.5], r"probs\[3\]: expected a real number >= 0"),
        ([0.25, 0.25, 0.25, 0.2], "summing to 1"),
        ("abc", "probs"),
    ],
)
def test_bad_probabilities(probs, match):
    problem = Problem(load_world("grid:3x3"), (0, 0), (2, 2))
    with pytest.raises(InputError, match=match):
        hitting_times(problem, probs)


def test_bad_quantiles_and_method():
    problem = Problem(load_world("grid:3x3"), (0, 0), (2, 2))
    ht = hitting_times(problem)
    for bad in ([0.0], [1.0], [0.5, 1.2], []):
        with pytest.raises(InputError, match="quantiles"):
            ht.quantiles(bad)
    with pytest.raises(InputError, match="method"):
        hitting_times(problem, method="magic")
