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
from uniplan.errors import InputError

#: ``auto`` factorizes directly up to this many transient states.
DIRECT_MAX = 200_000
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


def resolve_method(method: str, m: int) -> str:
    """The concrete method for ``m`` transient states."""
    if method not in METHODS:
        raise InputError(f"method: expected one of {', '.join(METHODS)}, got {method!r}")
    if method == "auto":
        if m <= DIRECT_MAX:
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
        lu = sla.splu(a.tocsc())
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
    ilu = sla.spilu(a.tocsc(), drop_tol=1e-5, fill_factor=20)
    return lambda b, rtol, x0: _amg.gmres(a, b, ilu.solve, x0, rtol, maxiter)


def residual(a: sp.csr_matrix, x: np.ndarray, b: np.ndarray) -> float:
    """max|b - a x| / max|b|."""
    scale = float(np.abs(b).max()) if b.size else 1.0
    return float(np.abs(b - a @ x).max()) / (scale or 1.0) if b.size else 0.0
