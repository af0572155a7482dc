"""Cover times: sampled for a digit plan, and exact-derived bounds for i.i.d. digits.

The cover time of a run from x_I is the number of steps until every state reachable
from x_I has been visited (x_I counts as visited at step 0). :func:`cover_times` runs
trials of a rich plan u~ (trial i reads the digits from ``offset + (i - 1) * spacing``,
convention 5) and records each trial's cover time.

:func:`cover_bounds` gives bounds on the *expected* cover time E_(x_I)[tau_cov] of the
uniform i.i.d.-digit walk (the random walk with stay-put moves), from its exact
pairwise hitting times t(x, y) = E_x[tau_y]:

* Matthews (1988) upper bound: E_x[tau_cov] <= t_hit H(N - 1), t_hit = max t(x, y),
  H(m) = 1 + 1/2 + ... + 1/m, for every start x.
* Matthews lower bound: for any set A containing x_I, E_(x_I)[tau_cov] >= t_min(A)
  H(|A| - 1) with t_min(A) = min over distinct a, b in A of t(a, b) (Levin, Peres,
  Wilmer, *Markov Chains and Mixing Times*, Prop. 11.4). A = all states gives a weak
  bound (neighbours are hit fast); we grow A greedily from x_I, adding the state
  farthest (in min(t(a, y), t(y, a))) from A, and keep the best bound over |A|.
* Aleliunas et al. (1979): for a reversible walk on a d-regular multigraph (blocked
  moves are self-loops), every edge's commute time is at most 2|E| = d N, so
  E_x[tau_cov] <= d N (N - 1) along a spanning tree.

The pairwise hitting times come from the fundamental matrix Z = (I - P + 1 pi^T)^-1:
t(x, y) = (Z[y, y] - Z[x, y]) / pi_y. The walk is symmetric on a grid (uniform digits:
every move is undone by its opposite) so pi is uniform; non-symmetric chains (e.g.
automata) get no bounds (the reason is stated). Z is a dense N x N inverse, so the
Matthews bounds are computed up to ``max_states`` states (N^3 work).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from uniplan.analysis import _cover_kernels as kern
from uniplan.analysis._inputs import table_of
from uniplan.checks import check_int
from uniplan.errors import InputError
from uniplan.limits import DEFAULT_COVER_MAX_STEPS, DEFAULT_SPACING

__all__ = ["MAX_MATTHEWS_STATES", "CoverBounds", "CoverTimes", "cover_bounds", "cover_times"]

#: Default limit of :func:`cover_bounds`' dense N x N fundamental matrix.
MAX_MATTHEWS_STATES = 4096
_FIRST_CHUNK = 1 << 16
_MAX_CHUNK = 1 << 22


@dataclass(frozen=True)
class CoverTimes:
    """Per trial: digit offset and cover time (-1 when not covered within the budget)."""

    offsets: np.ndarray
    steps: np.ndarray
    n_states: int
    max_steps: int

    @property
    def covered(self) -> np.ndarray:
        """bool per trial: covered within ``max_steps``."""
        return self.steps >= 0

    @property
    def mean(self) -> float:
        """Mean cover time; NaN unless every trial covered (censored trials: no mean)."""
        return float(self.steps.mean()) if self.covered.all() else float("nan")

    def to_json(self) -> dict[str, Any]:
        """``{"n_states", "max_steps", "mean", "trials": [{"offset", "steps"}...]}``."""
        mean = self.mean
        return {
            "n_states": self.n_states,
            "max_steps": self.max_steps,
            "mean": mean if np.isfinite(mean) else None,
            "trials": [
                {"offset": int(o), "steps": None if s < 0 else int(s)}
                for o, s in zip(self.offsets, self.steps, strict=True)
            ],
        }


def cover_times(
    problem: Any,
    plan: Any = "pi",
    n: int = 20,
    spacing: int = DEFAULT_SPACING,
    max_steps: int = DEFAULT_COVER_MAX_STEPS,
    *,
    progress: Callable[[int, int], None] | None = None,
) -> CoverTimes:
    """Cover times of ``n`` trials of a rich plan on a discrete problem.

    Parameters
    ----------
    problem : Problem
        Its world (X, U, f) and start x_I (the goal X_G is not used).
    plan : plan or digit source
        A rich plan u~ (``make_plan("rich", source)``), or a digit source name.
    n, spacing : int
        Trials, and the digit-offset spacing between them (convention 5).
    max_steps : int
        Budget per trial.
    progress : callable, optional
        ``progress(done, n)`` after each trial.
    """
    from uniplan.plans import make_plan

    table = table_of(getattr(problem, "world", None))
    if isinstance(plan, str):
        plan = make_plan("rich", plan)
    if not callable(getattr(plan, "actions", None)) or not callable(
        getattr(plan, "with_offset", None)
    ):
        raise InputError(f"plan: expected a rich plan or a digit source, got {plan!r}")
    n = check_int(n, "n", low=1)
    spacing = check_int(spacing, "spacing", low=0)
    max_steps = check_int(max_steps, "max_steps", low=1)
    reach = np.asarray(problem.reachable_mask)
    offsets = plan.offset + spacing * np.arange(n, dtype=np.int64)
    steps = np.empty(n, dtype=np.int64)
    for i, off in enumerate(offsets):
        steps[i] = _one_cover(table, int(problem.start_state), reach, plan.with_offset(int(off)),
                              max_steps)  # fmt: skip
        if progress is not None:
            progress(i + 1, n)
    return CoverTimes(offsets, steps, int(reach.sum()), max_steps)


def _one_cover(table: np.ndarray, start: int, reach: np.ndarray, plan: Any, budget: int) -> int:
    seen = np.where(reach, 0, 1).astype(np.uint8)  # unreachable states count as seen
    seen[start] = 1
    left = np.array([int(reach.sum()) - 1], dtype=np.int64)
    cur = np.array([start], dtype=np.int64)
    if left[0] == 0:
        return 0
    t0, chunk = 0, _FIRST_CHUNK
    while t0 < budget:
        count = min(chunk, budget - t0)
        actions = np.ascontiguousarray(plan.actions(t0, count, table.shape[1]), dtype=np.uint8)
        hit = kern.cover_chunk(table, actions, cur, seen, left)
        if hit > 0:
            return t0 + int(hit)
        t0 += count
        chunk = min(2 * chunk, _MAX_CHUNK)
    return -1


@dataclass(frozen=True)
class CoverBounds:
    """Bounds on E_(x_I)[tau_cov] of the uniform i.i.d.-digit walk (None: not computed).

    Attributes
    ----------
    n_states : int
        N, states reachable from x_I.
    degree : int
        d, the number of actions (blocked moves are self-loops).
    matthews_lower, matthews_upper : float or None
        t_min(A) H(|A| - 1) and t_hit H(N - 1).
    lower_set_size : int or None
        |A| of the best lower bound.
    t_hit : float or None
        max over x, y of E_x[tau_y].
    aleliunas : float or None
        d N (N - 1) (reversible walks only).
    note : str
        Why a bound is missing, or empty.
    """

    n_states: int
    degree: int
    matthews_lower: float | None
    matthews_upper: float | None
    lower_set_size: int | None
    t_hit: float | None
    aleliunas: float | None
    note: str = ""

    def to_json(self) -> dict[str, Any]:
        """The fields as a JSON-ready dict."""
        return dict(self.__dict__)


def harmonic(m: int) -> float:
    """H(m) = 1 + 1/2 + ... + 1/m (0 for m = 0)."""
    return float(np.sum(1.0 / np.arange(1, m + 1))) if m > 0 else 0.0


def _walk_matrix(table: np.ndarray, reach: np.ndarray):
    """P of the uniform walk on the reachable states (sparse CSR) and the state list."""
    import scipy.sparse as sp

    states = np.flatnonzero(reach)
    index = np.full(table.shape[0], -1, dtype=np.int64)
    index[states] = np.arange(states.size)
    k = table.shape[1]
    rows = np.repeat(np.arange(states.size), k)
    cols = index[table[states].astype(np.int64)].ravel()
    p = sp.csr_matrix((np.full(rows.size, 1.0 / k), (rows, cols)), shape=(states.size,) * 2)
    return p, states, index


def cover_bounds(problem: Any, max_states: int = MAX_MATTHEWS_STATES) -> CoverBounds:
    """Matthews' and Aleliunas et al.'s bounds on the i.i.d. walk's expected cover time.

    Parameters
    ----------
    problem : Problem
        World and start x_I (the goal is not used).
    max_states : int
        Largest N for the Matthews bounds (a dense N x N inverse); above it only the
        Aleliunas bound is given.
    """
    table = table_of(getattr(problem, "world", None))
    max_states = check_int(max_states, "max_states", low=1)
    reach = np.asarray(problem.reachable_mask)
    p, _, index = _walk_matrix(table, reach)
    n, d = p.shape[0], table.shape[1]
    if n < 2:
        return CoverBounds(n, d, 0.0, 0.0, 1, 0.0, 0.0, "one state: covered at step 0")
    if abs(p - p.T).max() > 1e-12:
        note = "the walk is not symmetric (no reversible-walk bounds)"
        return CoverBounds(n, d, None, None, None, None, None, note)
    alel = float(d) * n * (n - 1)
    if n > max_states:
        note = f"Matthews bounds computed up to {max_states} states (dense N^3 inverse)"
        return CoverBounds(n, d, None, None, None, None, alel, note)
    hit = _pairwise_hitting(p.toarray())
    lower, size = _matthews_lower(hit, int(index[problem.start_state]))
    t_hit = float(hit.max())
    return CoverBounds(n, d, lower, t_hit * harmonic(n - 1), size, t_hit, alel)


def _pairwise_hitting(p: np.ndarray) -> np.ndarray:
    """t(x, y) = N (Z[y, y] - Z[x, y]) for a symmetric (doubly stochastic) P."""
    n = p.shape[0]
    z = np.linalg.inv(np.eye(n) - p + 1.0 / n)
    return n * (np.diag(z)[None, :] - z)


def _matthews_lower(hit: np.ndarray, start: int) -> tuple[float, int]:
    """max over greedy sets A (from x_I) of t_min(A) H(|A| - 1), and that |A|."""
    sym = np.minimum(hit, hit.T)
    dist = sym[start].copy()
    dist[start] = -np.inf
    t_min, best, best_size = np.inf, 0.0, 1
    for size in range(2, hit.shape[0] + 1):
        y = int(np.argmax(dist))
        t_min = min(t_min, float(dist[y]))
        bound = t_min * harmonic(size - 1)
        if bound > best:
            best, best_size = bound, size
        dist = np.minimum(dist, sym[y])
        dist[y] = -np.inf
    return best, best_size
