"""Smoothed-aggregation multigrid for A = I - Q, built on CSR matrices, and its Krylov loops.

pyamg's own ``smoothed_aggregation_solver`` keeps scalar problems in BSR format with
1 x 1 blocks, and scipy's ``bsr_matrix.sum_duplicates`` is a Python loop: on the
10^6-state grid its setup took 11 s, 8 s of them in that loop (py-spy, docs/benchmarks.md).
The hierarchy here uses pyamg's strength, aggregation and candidate-fitting kernels but
forms the prolongator P = (I - omega D^-1 A) T and the Galerkin product R A P with scipy's
CSR products, and weights the Jacobi smoothing of T by a Gershgorin bound instead of
pyamg's eigenvalue estimate (seconds on a 10^6-row matrix): omega = OMEGA_RHO / max_i
sum_j |a_ij| / a_ii, the weight that gave the fewest CG iterations on the open box.

``pcg`` is preconditioned conjugate gradients (A symmetric positive definite: uniform
digits on a grid) stopping at a relative residual *or* at the rounding floor of the
solution, which a relative tolerance alone cannot express: the second moment of a
10^6-state grid is ~10^14, and 1e-10 of the right-hand side lies below its floor.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.linalg as sla

#: omega * rho(D^-1 A) of the prolongation smoother (pyamg's default is 4/3 with an
#: estimated rho; 1.57 with the Gershgorin bound 2 of the fine level measured best).
OMEGA_RHO = 1.57
#: Coarsening stops at this many unknowns (dense LU on the coarsest level).
MAX_COARSE = 500
#: At most this many levels.
MAX_LEVELS = 12

Precond = Callable[[np.ndarray], np.ndarray]


def _level(a: sp.csr_matrix, b: np.ndarray):
    from pyamg.aggregation import fit_candidates, standard_aggregation
    from pyamg.strength import symmetric_strength_of_connection

    strength = symmetric_strength_of_connection(a, 0.0)
    agg = standard_aggregation(strength)[0].tocsr()
    t, b_coarse = fit_candidates(agg, b)
    t = t.tocsr()
    diag = a.diagonal()
    d_inv_a = sp.diags(1.0 / diag) @ a
    gershgorin = float(np.asarray(abs(d_inv_a).sum(axis=1)).max())
    p = (t - (OMEGA_RHO / gershgorin) * (d_inv_a @ t)).tocsr()
    r = p.T.tocsr()
    coarse = (r @ (a @ p)).tocsr()
    coarse.sort_indices()
    return p, r, coarse, b_coarse


class Hierarchy:
    """The levels A_0 = a, A_(l+1) = R_l A_l P_l and the V-cycle over them.

    The cycle is one symmetric Gauss-Seidel sweep (forward then backward) before and
    after each coarse correction and an LU factorization on the coarsest level, so it
    is a symmetric positive definite preconditioner when ``a`` is SPD. Calling it
    applies one cycle from x = 0 (pyamg's ``aspreconditioner`` adds two fine-level
    residual norms per application, a fifth of a cycle's cost).
    """

    def __init__(self, a: sp.csr_matrix):
        self.a = [a]
        self.p: list[sp.csr_matrix] = []
        self.r: list[sp.csr_matrix] = []
        b = np.ones((a.shape[0], 1))
        while a.shape[0] > MAX_COARSE and len(self.a) < MAX_LEVELS:
            p, r, coarse, b = _level(a, b)
            if coarse.shape[0] >= a.shape[0]:  # nothing left to aggregate
                break
            self.p.append(p)
            self.r.append(r)
            self.a.append(coarse)
            a = coarse
        self.coarse = scipy.linalg.lu_factor(self.a[-1].toarray())

    @property
    def operator_complexity(self) -> float:
        """sum of nnz(A_l) / nnz(A_0)."""
        return sum(m.nnz for m in self.a) / max(self.a[0].nnz, 1)

    def __call__(self, b: np.ndarray) -> np.ndarray:
        return self._cycle(0, np.ascontiguousarray(b, dtype=np.float64))

    def _cycle(self, lvl: int, b: np.ndarray) -> np.ndarray:
        from pyamg.relaxation.relaxation import gauss_seidel

        if lvl == len(self.a) - 1:
            return scipy.linalg.lu_solve(self.coarse, b)
        a = self.a[lvl]
        x = np.zeros_like(b)
        gauss_seidel(a, x, b, sweep="symmetric")
        x += self.p[lvl] @ self._cycle(lvl + 1, self.r[lvl] @ (b - a @ x))
        gauss_seidel(a, x, b, sweep="symmetric")
        return x


def pcg(
    a: sp.csr_matrix,
    b: np.ndarray,
    precond: Precond,
    x0: np.ndarray | None,
    rtol: float,
    floor_ulps: float,
    maxiter: int,
) -> np.ndarray:
    """Conjugate gradients until max|r| <= max(rtol max|b|, floor), the rounding floor
    ``floor_ulps * eps * (|a| max|x| + max|b|)`` (|a| the largest absolute row sum)."""
    norm_a = float(abs(a).sum(axis=1).max())
    eps = np.finfo(float).eps
    x = np.zeros_like(b) if x0 is None else np.array(x0, dtype=float)
    r = b - a @ x
    b_max = float(np.abs(b).max())
    z = precond(r)
    d = z.copy()
    rz = float(r @ z)
    for _ in range(maxiter):
        r_max = float(np.abs(r).max())
        if r_max <= max(rtol * b_max, floor_ulps * eps * (norm_a * np.abs(x).max() + b_max)):
            break
        q = a @ d
        step = rz / float(d @ q)
        x += step * d
        r -= step * q
        z = precond(r)
        rz_new = float(r @ z)
        d *= rz_new / rz
        d += z
        rz = rz_new
    return x


def gmres(
    a: sp.csr_matrix,
    b: np.ndarray,
    precond: Precond,
    x0: np.ndarray | None,
    rtol: float,
    maxiter: int,
) -> np.ndarray:
    """scipy's restarted GMRES(50) with a right-hand-side-relative tolerance, at most
    ``maxiter`` inner iterations (scipy's own ``maxiter`` counts restart cycles)."""
    pre = sla.LinearOperator(a.shape, precond)
    cycles = max(1, -(-maxiter // 50))
    x, _ = sla.gmres(a, b, x0=x0, rtol=rtol, atol=0.0, M=pre, restart=50, maxiter=cycles)
    return x
