"""Sparse solvers of (I - Q) x = b for the hitting-time moments.

``direct``: SuperLU (scipy.sparse.linalg.splu), one factorization for both moments,
each solve followed by one step of iterative refinement.
``amg``: algebraic multigrid (smoothed aggregation on pyamg's kernels, see
:mod:`uniplan.analysis._amg`) as the preconditioner of conjugate gradients when I - Q
is symmetric positive definite (uniform digits on a grid), of scipy's GMRES otherwise.
``iterative``: scipy's GMRES preconditioned by an incomplete LU factorization
(spilu), for when pyamg is not installed. Every method reports the relative residual
max|b - (I - Q) x| / max|b| of the worst right-hand side it solved.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Callable

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from uniplan.analysis import _amg
from uniplan.errors import InputError, UniplanError

#: ``auto`` factorizes directly up to this many transient states; for a chain that is not
#: symmetric (non-uniform digits) up to ``DIRECT_MAX_NONSYMMETRIC``, since the multigrid
#: preconditioner is built for the symmetric case and GMRES may then stall (a drifting
#: 120x120 world did not converge in 200 s; SuperLU solves 10^6 states in ~27 s).
DIRECT_MAX = 200_000
DIRECT_MAX_NONSYMMETRIC = 1_000_000
#: Largest relative residual accepted from an iterative method (else SolverError).
ACCEPT_RESIDUAL = 1e-6
#: Relative residual of an iterative solve before refinement, and of a refinement solve.
ITER_RTOL = 1e-10
REFINE_RTOL = 1e-6
#: Refinement stops at a residual of this many roundings of |A| |x| + |b|.
FLOOR_ULPS = 64
#: PCG stops at a recursive residual of this many roundings (the true one is larger).
PCG_FLOOR_ULPS = 4
METHODS = ("auto", "direct", "amg", "iterative")

Solve = Callable[..., np.ndarray]
Inner = Callable[[np.ndarray, float, "np.ndarray | None"], np.ndarray]


def has_pyamg() -> bool:
    """Whether the optional pyamg package is importable."""
    return importlib.util.find_spec("pyamg") is not None


class SolverError(UniplanError):
    """An iterative solver stopped at its iteration cap without reaching its tolerance."""


def resolve_method(method: str, m: int, symmetric: bool = True) -> str:
    """The concrete method for ``m`` transient states (of a symmetric chain or not)."""
    if method not in METHODS:
        raise InputError(f"method: expected one of {', '.join(METHODS)}, got {method!r}")
    if method == "auto":
        if m <= (DIRECT_MAX if symmetric else DIRECT_MAX_NONSYMMETRIC):
            return "direct"
        return "amg" if has_pyamg() else "iterative"
    if method == "amg" and not has_pyamg():
        raise InputError("method: 'amg' needs the pyamg package (pip install uniplan[exact])")
    return method


def make_solver(a: sp.csr_matrix, method: str, symmetric: bool, maxiter: int) -> Solve:
    """A function (b, x0=None) -> x with a x ~ b for the concrete ``method``.

    Every solve is followed by iterative refinement (x += solve(b - a x)) until the
    residual reaches the rounding floor ``FLOOR_ULPS * eps * (|a| |x| + |b|)`` (at
    most three rounds): an absolute tolerance an iterative solver cannot be asked for
    directly, since it depends on the solution's size. ``x0`` is a starting guess
    for the iterative methods (ignored by ``direct``).
    """
    if method == "direct":
        lu = _factorize(sla.splu, a.tocsc())
        inner = lambda b, rtol, x0: lu.solve(b)  # noqa: E731
    elif method == "amg":
        inner = _amg_solver(a, symmetric, maxiter)
    else:
        inner = _ilu_solver(a, maxiter)
    norm_a = float(abs(a).sum(axis=1).max())

    def solve(b: np.ndarray, x0: np.ndarray | None = None) -> np.ndarray:
        x = inner(b, ITER_RTOL, x0)
        for _ in range(3):
            r = b - a @ x
            floor = FLOOR_ULPS * np.finfo(float).eps * (norm_a * np.abs(x).max() + np.abs(b).max())
            if np.abs(r).max() <= floor:
                break
            x = x + inner(r, REFINE_RTOL, None)
        return x

    return solve


def _amg_solver(a: sp.csr_matrix, symmetric: bool, maxiter: int) -> Inner:
    pre = _amg.Hierarchy(a)
    if symmetric:
        # PCG's recursive residual drifts below the true one: stop well under the floor
        return lambda b, rtol, x0: _amg.pcg(a, b, pre, x0, rtol, PCG_FLOOR_ULPS, maxiter)
    return lambda b, rtol, x0: _amg.gmres(a, b, pre, x0, rtol, maxiter)


def _ilu_solver(a: sp.csr_matrix, maxiter: int) -> Inner:
    ilu = _factorize(sla.spilu, a.tocsc(), drop_tol=1e-5, fill_factor=20)
    return lambda b, rtol, x0: _amg.gmres(a, b, ilu.solve, x0, rtol, maxiter)


def residual(a: sp.csr_matrix, x: np.ndarray, b: np.ndarray) -> float:
    """max|b - a x| / max|b|."""
    scale = float(np.abs(b).max()) if b.size else 1.0
    return float(np.abs(b - a @ x).max()) / (scale or 1.0) if b.size else 0.0


def check_converged(method: str, res: float, maxiter: int, h: np.ndarray) -> None:
    """Raise :class:`SolverError` when the solve is no exact baseline: a relative residual
    above :data:`ACCEPT_RESIDUAL`, or a negative expectation (rounding on a system too
    ill-conditioned for float64: E[tau] near 1e16 steps or beyond)."""
    if res <= ACCEPT_RESIDUAL and (h.size == 0 or float(h.min()) >= 0.0):
        return
    if method == "direct":
        raise SolverError(
            "exact hitting times: the linear system is too ill-conditioned for float64 "
            f"(relative residual {res:.1e} after a direct solve): E[tau] is too large to "
            "compute in floating point"
        )
    raise SolverError(
        f"exact hitting times: the {method} solver did not converge (relative residual "
        f"{res:.1e} after {maxiter} iterations per solve); try --method direct"
    )


def _factorize(factor, a: sp.csc_matrix, **options):
    """``factor(a)`` (splu or spilu) with a singular factor reported as a SolverError."""
    try:
        return factor(a, **options)
    except RuntimeError as exc:  # "Factor is exactly singular"
        raise SolverError(
            f"exact hitting times: the factorization failed ({exc}): the system is singular "
            "in floating point (E[tau] too large to compute)"
        ) from None
