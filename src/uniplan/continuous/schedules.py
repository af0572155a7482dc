"""Step-size schedules of the scale-free plan (paper Section 4.2, convention 6).

Paper symbols map one-to-one to functions:

* ``L_w(n, w)``: L_w(1) = 1, L_w(n) = ceil(w * (L_w(1) + ... + L_w(n-1))) for n >= 2;
* ``beta(n)``: beta_n = max{k : k(k+1)/2 <= n};
* ``phi(n)``: phi(n) = n - beta_n(beta_n + 1)/2;
* ``eta_w(n, w)``: eta_w(n) = max{k : L_w(1) + ... + L_w(k) <= n}. The paper prints the
  summand as L_w(k); we read it as L_w(j) (a typo, convention 6 of docs/conventions.md).

Stage n (n = 1, 2, ...) of the scale-free plan uses the step s0 * 2^-phi(eta_w(n)) and the
digit alpha_n. Segment k = eta_w(n) therefore covers the stages
L_w(1)+...+L_w(k) <= n < L_w(1)+...+L_w(k+1), i.e. L_w(k+1) stages.

All arithmetic is exact: the weight w is converted to the exact rational value of the
given float (``fractions.Fraction``), so ceil(w * S) never suffers a rounding error.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

from uniplan.checks import check_int, check_positive_real

__all__ = ["L_w", "beta", "eta_w", "phi", "segment_table", "validate_w"]


def validate_w(w: float) -> Fraction:
    """Return w as an exact fraction; raise InputError unless 0 < w < inf."""
    return Fraction(check_positive_real(w, "w"))


def _check_stage(n: int, what: str = "n") -> int:
    return check_int(n, what, low=1)


def _segment_lengths(w: Fraction, until_sum: int | None = None, count: int | None = None):
    """Yield L_w(1), L_w(2), ... until the partial sum exceeds until_sum or count terms."""
    total = 0
    k = 0
    while True:
        k += 1
        length = 1 if k == 1 else math.ceil(w * total)
        yield length
        total += length
        if count is not None and k >= count:
            return
        if until_sum is not None and total > until_sum:
            return


def L_w(n: int, w: float = 1.0) -> int:
    """Length L_w(n) of the n-th step-size segment, paper eq. (Def. length of segment).

    Parameters
    ----------
    n : int
        Segment index, n >= 1.
    w : float
        Weight w > 0: the ratio of a segment's length to all steps taken before it.
    """
    n = _check_stage(n)
    *_, last = _segment_lengths(validate_w(w), count=n)
    return last


def beta(n: int) -> int:
    """beta_n = max{k : k(k+1)/2 <= n}, for n >= 1 (beta_1..9 = 1,1,2,2,2,3,3,3,3)."""
    n = _check_stage(n)
    return (math.isqrt(8 * n + 1) - 1) // 2


def phi(n: int) -> int:
    """phi(n) = n - beta_n(beta_n+1)/2, for n >= 1 (phi(1..9) = 0,1,0,1,2,0,1,2,3)."""
    b = beta(n)
    return int(n) - b * (b + 1) // 2


def eta_w(n: int, w: float = 1.0) -> int:
    """eta_w(n) = max{k : L_w(1) + ... + L_w(k) <= n}: the segment of stage n >= 1."""
    n = _check_stage(n)
    total = 0
    k = 0
    for length in _segment_lengths(validate_w(w), until_sum=n):
        if total + length > n:
            break
        total += length
        k += 1
    return k


def segment_table(w: float, max_stage: int) -> tuple[np.ndarray, np.ndarray]:
    """First stage and step exponent of every segment that starts at or before max_stage.

    Returns
    -------
    first_stage : np.ndarray[int64]
        first_stage[k-1] = L_w(1) + ... + L_w(k), the first stage of segment k.
    exponent : np.ndarray[int64]
        exponent[k-1] = phi(k): stages of segment k use the step s0 * 2^-phi(k).
    """
    max_stage = _check_stage(max_stage, "max_stage")
    starts = []
    total = 0
    for length in _segment_lengths(validate_w(w), until_sum=max_stage):
        total += length
        if total > max_stage:
            break
        starts.append(total)
    exps = [phi(k) for k in range(1, len(starts) + 1)]
    return np.asarray(starts, dtype=np.int64), np.asarray(exps, dtype=np.int64)
