"""Exact hitting times of i.i.d. digits: the baseline a universal plan is measured by.

With digits drawn i.i.d. with probabilities p_0..p_(k-1) (uniform by default), the
blind robot of a discrete problem is a Markov chain on X, absorbed in X_G. Restricted
to the transient states T (reachable from x_I, not in X_G) with substochastic matrix
Q, the expected hitting times h and the second moments m2 solve

    (I - Q) h = 1,        (I - Q) m2 = 2 h - 1,

(first-step analysis: tau = 1 + tau' gives E tau^2 = 1 + 2 Q h + Q m2 and Q h = h - 1),
so Var tau = m2 - h^2. The distribution P(tau <= t) and its quantiles come from
:mod:`uniplan.analysis.hitting_dist`. When some state reachable from x_I cannot reach
X_G, tau is infinite with positive probability and :class:`InfiniteHittingTimeError`
names such a state.

Example
-------
>>> from uniplan.worlds.problem import Problem
>>> from uniplan.loading import load_world
>>> ht = hitting_times(Problem(load_world("grid:5x5"), (0, 0), (4, 4)))
>>> round(ht.expected_steps, 3), ht.method
(..., 'direct')
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
import scipy.sparse as sp

from uniplan.analysis import _solvers
from uniplan.analysis._chain import Chain, build_chain, check_probs
from uniplan.analysis._inputs import cell_of
from uniplan.analysis.hitting_dist import HittingDistribution, survival_distribution
from uniplan.errors import UnreachableGoalError

__all__ = [
    "HittingTimes",
    "InfiniteHittingTimeError",
    "check_probs",
    "hitting_times",
    "iid_law_probabilities",
]

#: Iteration cap of the iterative solvers (per right-hand side).
DEFAULT_MAXITER = 500


class InfiniteHittingTimeError(UnreachableGoalError):
    """Some state reachable from the start cannot reach the goal: E[tau] is infinite."""


@dataclass(frozen=True)
class HittingTimes:
    """Exact hitting-time statistics of i.i.d. digits on one problem.

    Attributes
    ----------
    expected_steps, std_steps : float
        E[tau] and its standard deviation from x_I.
    expectations, stds : numpy.ndarray
        Per state of X (float64): E[tau] and std from that state, 0 on X_G, NaN on the
        states not reachable from x_I.
    probs : tuple of float
        p_0..p_(k-1).
    method : str
        ``direct``, ``amg`` or ``iterative`` (the concrete solver).
    residual : float
        Worst relative residual max|b - (I - Q) x| / max|b| of the two solves.
    n_states, n_reachable, n_transient : int
    symmetric : bool
        Whether I - Q was symmetric (uniform digits on a grid).
    """

    expected_steps: float
    std_steps: float
    expectations: np.ndarray = field(repr=False)
    stds: np.ndarray = field(repr=False)
    probs: tuple[float, ...]
    method: str
    residual: float
    n_states: int
    n_reachable: int
    n_transient: int
    symmetric: bool
    world: str = ""
    start: Any = None
    goal: Any = None
    _q: sp.csr_matrix | None = field(default=None, repr=False, compare=False)
    _start_index: int = field(default=-1, repr=False, compare=False)

    @cached_property
    def distribution(self) -> HittingDistribution:
        """The law of tau from x_I (computed on first use; see :meth:`compute_distribution`)."""
        return self.compute_distribution()

    def compute_distribution(self, **options: Any) -> HittingDistribution:
        """The law of tau from x_I; ``options`` go to
        :func:`~uniplan.analysis.hitting_dist.survival_distribution` (rtol, tail_eps,
        max_steps, progress)."""
        return survival_distribution(self._q, self._start_index, **options)

    def cdf(self, t) -> np.ndarray:
        """P(tau <= t) for integer steps ``t``."""
        return self.distribution.cdf(t)

    def quantiles(self, qs: Sequence[float]) -> np.ndarray:
        """The q-quantiles min{t : P(tau <= t) >= q} for levels q in (0, 1)."""
        return self.distribution.quantiles(qs)

    def summary(self) -> str:
        """One human line."""
        return (
            f"{self.world}: E[tau] = {self.expected_steps:,.1f} steps, std "
            f"{self.std_steps:,.1f} ({self.n_transient} transient states, {self.method}, "
            f"residual {self.residual:.1e})"
        )

    def to_json(self, quantiles: Sequence[float] | None = None) -> dict[str, Any]:
        """JSON keys of ``uniplan expect`` (``quantiles`` as {level: step} when given)."""
        out: dict[str, Any] = {
            "world": self.world,
            "start": self.start,
            "goal": self.goal,
            "probs": list(self.probs),
            "expected_steps": self.expected_steps,
            "std_steps": self.std_steps,
            "method": self.method,
            "residual": self.residual,
            "n_states": self.n_states,
            "n_reachable": self.n_reachable,
            "n_transient": self.n_transient,
            "symmetric": self.symmetric,
            "quantiles": None,
        }
        if quantiles is not None:
            dist = self.distribution
            lo_t, hi_t = dist.quantile_bounds(quantiles)
            vals = dist.quantiles(quantiles)
            out["quantiles"] = {_level(q): _num(v) for q, v in zip(quantiles, vals, strict=True)}
            out["quantile_bounds"] = {
                _level(q): [_num(a), _num(b)] for q, a, b in zip(quantiles, lo_t, hi_t, strict=True)
            }
            out["distribution_steps"] = dist.t0
            out["tail_ratio_bounds"] = [dist.lo, dist.hi]
        return out


def _level(q: float) -> str:
    return f"{float(q):g}"


def _num(v: float) -> float | int | None:
    if not np.isfinite(v):
        return None
    return int(v) if float(v).is_integer() else float(v)


def hitting_times(
    problem: Any,
    probs: Sequence[float] | None = None,
    method: str = "auto",
    *,
    maxiter: int = DEFAULT_MAXITER,
    progress: Callable[[int, int], None] | None = None,
) -> HittingTimes:
    """Exact E[tau] and std of tau (from x_I and every state) for i.i.d. digits.

    Parameters
    ----------
    problem : Problem
        A discrete problem (grid of any dimension, automaton).
    probs : sequence of float, optional
        p_0..p_(k-1), one per action, >= 0, summing to 1 within 1e-9; uniform by default.
    method : {"auto", "direct", "amg", "iterative"}
        ``auto``: SuperLU up to ``DIRECT_MAX`` transient states (``DIRECT_MAX_NONSYMMETRIC``
        when the chain is not symmetric, i.e. non-uniform digits), else AMG-preconditioned
        CG/GMRES (pyamg), else ILU-preconditioned GMRES.
    maxiter : int
        Iteration cap of the iterative solvers (per solve).
    progress : callable, optional
        ``progress(done, 3)`` after the chain, the first and the second solve.

    Returns
    -------
    HittingTimes

    Raises
    ------
    InfiniteHittingTimeError
        When a state reachable from x_I cannot reach X_G (named in the message).
    InputError
        Bad probabilities or method.
    SolverError
        An iterative method left a relative residual above 1e-6 (``method="direct"`` is
        the way out), or the system is too ill-conditioned for float64 (E[tau] near 1e16
        steps or beyond): the answer would be no exact baseline.
    """
    world = problem.world
    p = check_probs(probs, int(world.n_actions))
    chain = build_chain(problem, p)
    if chain.bad.size:
        raise _infinite(problem, chain)
    _tick(progress, 1)
    m = chain.transient.size
    concrete = _solvers.resolve_method(method, m, chain.symmetric)
    h = m2 = np.zeros(0)
    res = 0.0
    if m:
        a = (sp.identity(m, format="csr") - chain.q).tocsr()
        solve = _solvers.make_solver(a, concrete, chain.symmetric, maxiter)
        ones = np.ones(m)
        h = solve(ones)
        _tick(progress, 2)
        rhs = 2.0 * h - 1.0
        m2 = solve(rhs, _guess(h, rhs))
        res = max(_solvers.residual(a, h, ones), _solvers.residual(a, m2, rhs))
        _solvers.check_converged(concrete, res, maxiter, h)
    _tick(progress, 3)
    return _result(problem, chain, p, concrete, res, h, m2)


def _guess(h: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """c h with c minimizing the energy error of the second solve given (I - Q) h = 1,
    c = h . rhs / h . 1: far from X_G, tau is nearly geometric and m2 nearly
    proportional to h (three fewer CG iterations on the 10^6-state box)."""
    total = float(h.sum())
    return h * (float(h @ rhs) / total) if total > 0 else np.zeros_like(h)


def _tick(progress, done: int) -> None:
    if progress is not None:
        progress(done, 3)


def _result(problem, chain: Chain, p, method, res, h, m2) -> HittingTimes:
    n = chain.n_states
    exp = np.full(n, np.nan)
    std = np.full(n, np.nan)
    exp[chain.reachable] = std[chain.reachable] = 0.0
    exp[chain.transient] = h
    std[chain.transient] = np.sqrt(np.clip(m2 - h * h, 0.0, None))
    exp.setflags(write=False)
    std.setflags(write=False)
    world = problem.world
    s = problem.start_state
    return HittingTimes(
        expected_steps=float(exp[s]),
        std_steps=float(std[s]),
        expectations=exp,
        stds=std,
        probs=tuple(float(x) for x in p),
        method=method,
        residual=res,
        n_states=n,
        n_reachable=int(chain.reachable.sum()),
        n_transient=int(chain.transient.size),
        symmetric=chain.symmetric,
        world=str(getattr(world, "name", "")),
        start=cell_of(world, s),
        goal=[cell_of(world, g) for g in problem.goal_states[:16]],
        _q=chain.q,
        _start_index=chain.start_index,
    )


def _infinite(problem, chain: Chain) -> InfiniteHittingTimeError:
    world = problem.world
    first = int(chain.bad[0])
    return InfiniteHittingTimeError(
        f"{getattr(world, 'name', 'world')}: expected hitting time is infinite: state "
        f"{_cell_text(cell_of(world, first))} is reachable from start "
        f"{_cell_text(cell_of(world, problem.start_state))} but cannot reach the goal "
        f"({chain.bad.size} such states)"
    )


def _cell_text(cell: Any) -> str:
    if isinstance(cell, list):
        return "(" + ",".join(str(c) for c in cell) + ")"
    return str(cell)


def iid_law_probabilities(problem: Any, plan: Any) -> np.ndarray | None:
    """The action probabilities p under which ``plan`` on ``problem`` is the chain of
    :func:`hitting_times` when its digits are i.i.d. uniform, or None when it is not one.

    A plan is such a chain when every step applies one action read from one digit
    through a fixed map (the rich plan: ``plan.iid_action_probabilities``); feedback and
    continuous plans are not, nor are problems without a finite transition table.
    """
    probabilities = getattr(plan, "iid_action_probabilities", None)
    n_actions = getattr(getattr(problem, "world", None), "n_actions", None)
    if probabilities is None or n_actions is None:
        return None
    return np.asarray(probabilities(int(n_actions)), dtype=np.float64)
