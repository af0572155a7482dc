"""Private numba kernel of the capped dynamic plan's automaton (convention 14).

The capped plan ``dynamic:depth=M`` on a world is a finite automaton: state (p, e), p the
coarse lattice point x_I + p * s0 * 2^-M (int64[d], dense index over ``pmin``/``strides``)
and e in 0..M the step exponent; letter (a, b): a the direction digit, b the size digit
(2d - 1 halves, min(e + 1, M); any other doubles, max(e - 1, 0)). A state's index is
``flat(p) * (M + 1) + e``.

Moves are tested by the engine's own kernel (:func:`uniplan.continuous._kernels._try_move`)
on the engine's fine lattice (p << ``shift``, ``shift`` = lattice depth - M), so the
automaton is the engine's walk, bit for bit.

``mark`` uint8[n_states]: bit 1 reached from (x_I, 0) without entering X_G, bit 2 some
letter enters X_G from it (:mod:`uniplan.continuous.automaton`). ``moved``
uint8[n_states, ceil(2d / 8)]: bit a set when the move of digit a is made (and stays out
of X_G), written by the search so that an analysis of the automaton tests nothing.
``ip`` int64[4]: collision (0 endpoint, 1 segment), shift, M, lattice depth.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from uniplan.continuous._kernels import _in_goal, _point_of, _sign, _try_move, _unflatten
from uniplan.continuous._walks import _scratch

REACHED, ENTERS_GOAL = 1, 2


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _move(geo, fp, fs, ip, p, a, e, fine, work):
    """0 if the move of digit a at exponent e from coarse point p is blocked, 1 if it is
    made, 2 if it enters the goal (the engine's test, on its fine lattice)."""
    x, xc, lo, hi, isc, _ = work
    shift = ip[1]
    for k in range(p.shape[0]):
        fine[k] = p[k] * (np.int64(1) << shift)
    _point_of(fp, fs, fine, xc)
    _point_of(fp, fs, fine, x)
    step = np.int64(1) << (ip[3] - e)
    if not _try_move(geo, fp, fs, ip[0], fine, a, step, x, xc, lo, hi, isc):
        return 0
    return 2 if _in_goal(fp, fs, x) else 1


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _push(mark, queue, tail, t):
    if mark[t] & REACHED:
        return tail
    mark[t] |= REACHED
    queue[tail] = t
    return tail + 1


@njit(cache=True, nogil=True)
def forward(geo, fp, fs, ip, pmin, strides, mark, moved, queue, head, tail, pops):
    """Breadth-first search from the states in ``queue[head:tail]`` for at most ``pops``
    states, while ``queue`` has room for their successors; returns (head, tail)."""
    d = pmin.shape[0]
    m1 = ip[2] + 1
    work = _scratch(d)
    p = np.empty(d, dtype=np.int64)
    fine = np.empty(d, dtype=np.int64)
    base = np.ones((3, d), dtype=np.int64)  # p_k = i_k + pmin_k for the flat index i
    for k in range(d):
        base[0, k], base[1, k] = 0, pmin[k]
    while head < tail and pops > 0 and tail + 4 * d <= queue.shape[0]:
        s = queue[head]
        flat, e = s // m1, s % m1
        _unflatten(flat, strides, base, p)  # the coarse point of state s
        down, up = max(e - 1, 0), min(e + 1, ip[2])
        for a in range(2 * d):
            code = _move(geo, fp, fs, ip, p, a, e, fine, work)
            if code == 2:
                mark[s] |= ENTERS_GOAL
                continue
            q = flat
            if code == 1:
                q += _sign(a) * (np.int64(1) << (ip[2] - e)) * strides[a >> 1]
                moved[s, a >> 3] |= np.uint8(1 << (a & 7))
            tail = _push(mark, queue, tail, q * m1 + down)
            tail = _push(mark, queue, tail, q * m1 + up)
        head += 1
        pops -= 1
    return head, tail
