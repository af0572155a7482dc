"""The exact distribution of the hitting time tau of i.i.d. digits.

P(tau > t) = e_(x_I) Q^t 1 is computed by repeated sparse vector-matrix products of
the substochastic matrix Q on the transient states (see
:mod:`uniplan.analysis.hitting`), the law of X_t given tau > t renormalized at every
step. The iteration stops once the tail is *bracketed*: after step t0, the ratios
r(x) = (u Q)(x) / u(x) of the last step lie in [lo, hi], and since Q >= 0 they stay
there for every later step, so

    lo^s <= P(tau > t0 + s) / P(tau > t0) <= hi^s    for all s >= 0

(up to floating-point rounding). When the walk is aperiodic the ratios converge to
the Perron root of Q and the bracket closes geometrically; the iteration stops when
(hi - lo) / (1 - hi) <= ``rtol``, when P(tau > t) <= ``tail_eps``, or after
``max_steps`` steps (then quantiles beyond t0 are given as bounds, possibly infinite).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from uniplan import checks
from uniplan.analysis import _hitting_kernels
from uniplan.errors import InputError
from uniplan.limits import DEFAULT_MAX_STEPS

#: Steps per kernel call between checks of the stopping rule.
CHUNK = 4096
DEFAULT_RTOL = 1e-6
DEFAULT_TAIL_EPS = 1e-15

__all__ = ["HittingDistribution", "check_quantiles", "survival_distribution"]


def check_quantiles(qs, name: str = "quantiles") -> np.ndarray:
    """Levels q in (0, 1) (at least one), as a float array, or a one-line InputError."""
    levels = checks.check_quantiles(np.atleast_1d(np.asarray(qs, dtype=object)).tolist(), name)
    if not levels:
        raise InputError(f"{name}: expected at least one level in (0, 1), got {qs!r}")
    return np.asarray(levels, dtype=np.float64)


@dataclass(frozen=True)
class HittingDistribution:
    """P(tau > t) exactly for t <= t0, bracketed geometrically beyond.

    Attributes
    ----------
    log_survival : numpy.ndarray
        log P(tau > t) for t = 0..t0 (``-inf`` once the goal is hit surely).
    lo, hi : float
        Per-step survival ratio bounds valid for every t >= t0.
    exhausted : bool
        True when the iteration stopped at ``max_steps`` before the bracket closed.
    """

    log_survival: np.ndarray = field(repr=False)
    lo: float
    hi: float
    exhausted: bool

    @property
    def t0(self) -> int:
        """Last step computed exactly."""
        return int(self.log_survival.size - 1)

    def log_survival_bounds(self, t) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) bounds of log P(tau > t) for integer steps ``t`` >= 0."""
        t = np.asarray(t, dtype=np.int64)
        if (t < 0).any():
            raise InputError(f"t: expected steps >= 0, got {int(t.min())}")
        inside = np.minimum(t, self.t0)
        exact = self.log_survival[inside]
        s = (t - self.t0).clip(min=0).astype(np.float64)
        with np.errstate(divide="ignore", invalid="ignore"):
            low = np.where(s > 0, exact + s * _log(self.lo), exact)
            up = np.where(s > 0, exact + s * min(_log(self.hi), 0.0), exact)
        return low, up

    def cdf(self, t) -> np.ndarray:
        """P(tau <= t): exact up to t0, the geometric midpoint of the bracket beyond."""
        low, up = self.log_survival_bounds(t)
        with np.errstate(invalid="ignore"):
            mid = np.where(np.isneginf(low), up, 0.5 * (low + up))
        return -np.expm1(mid)

    def cdf_bounds(self, t) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) bounds of P(tau <= t)."""
        low, up = self.log_survival_bounds(t)
        return -np.expm1(up), -np.expm1(low)

    def quantile_bounds(self, qs) -> tuple[np.ndarray, np.ndarray]:
        """Bounds [t_lo, t_hi] of the q-quantile min{t : P(tau <= t) >= q} (inf if unknown)."""
        levels = check_quantiles(qs)
        target = np.log1p(-levels)  # log(1 - q)
        neg = -self.log_survival  # nondecreasing
        lo_t = np.empty(levels.size)
        hi_t = np.empty(levels.size)
        for i, g in enumerate(target):
            if self.log_survival[-1] <= g:
                lo_t[i] = hi_t[i] = float(np.searchsorted(neg, -g, side="left"))
                continue
            excess = g - self.log_survival[-1]  # < 0: decay still needed
            lo_t[i] = self.t0 + _steps_needed(excess, self.lo)
            hi_t[i] = self.t0 + _steps_needed(excess, self.hi)
        return lo_t, hi_t

    def quantiles(self, qs) -> np.ndarray:
        """The q-quantiles: exact where the bracket pins them, else the bracket's midpoint."""
        lo_t, hi_t = self.quantile_bounds(qs)
        return np.where(lo_t == hi_t, lo_t, 0.5 * (lo_t + hi_t))

    def mean(self) -> float:
        """E[tau] = sum_t P(tau > t), the tail summed geometrically (a cross-check)."""
        surv = np.exp(self.log_survival)
        tail = 0.0
        mid = math.sqrt(self.lo * self.hi) if self.hi < 1 else float("inf")
        if surv[-1] > 0:
            tail = surv[-1] * mid / (1 - mid) if mid < 1 else float("inf")
        return float(surv.sum() + tail)


def _log(r: float) -> float:
    return math.log(r) if r > 0 else -math.inf


def _steps_needed(excess: float, ratio: float) -> float:
    """Smallest s >= 1 with s * log(ratio) <= excess (< 0), inf when ratio >= 1."""
    if ratio >= 1.0:
        return math.inf
    if ratio <= 0.0:
        return 1.0
    return float(max(1, math.ceil(excess / math.log(ratio) - 1e-9)))


def survival_distribution(
    q,
    start_index: int,
    *,
    rtol: float = DEFAULT_RTOL,
    tail_eps: float = DEFAULT_TAIL_EPS,
    max_steps: int = DEFAULT_MAX_STEPS,
    progress: Callable[[int, int], None] | None = None,
) -> HittingDistribution:
    """The distribution of tau from transient state ``start_index`` of Q (CSR)."""
    if start_index < 0:  # the start is a goal state: tau = 0
        return HittingDistribution(np.array([-np.inf]), 0.0, 0.0, False)
    m = q.shape[0]
    indptr, indices = q.indptr.astype(np.int64), q.indices.astype(np.int64)
    data = q.data.astype(np.float64)
    rowsum = np.asarray(q.sum(axis=1), dtype=np.float64).ravel()
    u = np.zeros(m)
    u[start_index] = 1.0
    log_surv = np.zeros(CHUNK + 1)
    t, lo, hi, log_eps = 0, 0.0, math.inf, math.log(tail_eps)
    while True:
        steps = min(CHUNK, max_steps - t)
        if log_surv.size < t + steps + 1:
            log_surv = np.concatenate([log_surv, np.zeros(max(log_surv.size, steps))])
        lo, hi = _hitting_kernels.survival_chunk(
            indptr, indices, data, rowsum, u, steps, log_surv, t
        )
        t += steps
        if progress is not None:
            progress(t, max_steps)
        done = log_surv[t] <= log_eps or (hi < 1 and hi - lo <= rtol * (1 - hi))
        if done or t >= max_steps:
            return HittingDistribution(log_surv[: t + 1].copy(), lo, hi, not done)
