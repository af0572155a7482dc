"""Private numba kernel of the planar feedback plan ``bump-halve`` (no validation).

Run state, ``fp`` and ``ip`` as in :mod:`uniplan.planar._walks`: state = int64[8] with
0 i, 1 j, 2 steps n, 3 depth d, 5 outcome, 6 distinct positions, 7 digits consumed.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from uniplan.planar._kernels import _grow, _insert

# _insert (and its _slot hash) is inlined here: numba's cache of this file is not
# invalidated when _kernels.py changes, so a change of the visited-set hash must change
# this file too (last: the splitmix64 finalizer of 2026-12-17), or stale code would
# insert with the old hash into sets that _grow rehashes with the new one.
from uniplan.planar._walks import _DX, _DY, BUDGET, DEPTH, REACHED, RUNNING, _in_goal, _try_move


@njit(cache=True, nogil=True, _nrt=False)
def _bump_steps(geo, fp, ip, digits, t, i, j, n, d, keys, count, traj):
    gp, dims, cs, ci, cf, sh, pv = geo
    depth_max, max_steps, mode, record, count_visited = ip[0], ip[1], ip[2], ip[3], ip[4]
    limit = keys.shape[0] // 2 - 1
    outcome = RUNNING
    while t < digits.shape[0] and outcome == RUNNING and count < limit:
        if d > depth_max:
            outcome = DEPTH
            break
        step = np.int64(1) << (depth_max - d)
        a = digits[t]
        ni = i + _DX[a] * step
        nj = j + _DY[a] * step
        ok, x, y = _try_move(gp, dims, cs, ci, cf, sh, pv, fp, mode, i, j, ni, nj)
        n += 1
        e = d
        if ok:
            i, j = ni, nj
            d = max(d - 1, 0)
            if count_visited:
                count = _insert(keys, count, i, j)
            if _in_goal(fp, x, y):
                outcome = REACHED
        else:
            d += 1
        if record:
            traj[t, 0], traj[t, 1], traj[t, 2] = i, j, e
        t += 1
        if outcome == RUNNING and n >= max_steps:
            outcome = BUDGET
    return t, i, j, n, d, count, outcome


@njit(cache=True, nogil=True)
def walk_bump_halve(geo, fp, ip, digits, state, keys, traj):
    """Advance ``bump-halve`` over a chunk of digits (one digit per step).

    Step n reads one digit for the direction and tries a move of 2^(M - d) lattice
    units; a blocked move increments d (halves the step), a free move decrements it
    (doubles the step, never above s0: d >= 0). ``traj[t]`` = (i, j) after step t and
    the depth d that step used.
    Returns ``keys`` (possibly regrown).
    """
    i, j, n, d, count = state[0], state[1], state[2], state[3], state[6]
    t = 0
    while True:
        t, i, j, n, d, count, outcome = _bump_steps(
            geo, fp, ip, digits, t, i, j, n, d, keys, count, traj
        )
        if outcome != RUNNING or t >= digits.shape[0]:
            break
        keys = _grow(keys)
    state[0], state[1], state[2], state[3], state[6] = i, j, n, d, count
    state[5] = outcome
    state[7] += t
    return keys
