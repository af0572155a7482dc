"""Private numba kernel of universality certificates: all starts at once, with merging.

Layout of the state arrays (built and read by :mod:`uniplan.analysis.certify`; starts
are the states 0..n-1, and a *class* is named after the start it began with):

``per_start[HIT|COVER|MISSING|NEXT, s]``
    hitting time (-1 not yet), cover time (-1 not yet), number of states start ``s``
    has not visited, next start in its class's list of starts that have not hit.
``per_class[STATE|ROOT|HEAD|TAIL, c]``
    current state, root node of the class's merge tree, head/tail of its list of
    starts that have not hit the goal (-1 when empty).
``alive[0]`` number of live classes, ``alive[1:1 + alive[0]]`` their ids.
``nodes[LEFT|RIGHT|STACK, v]``
    the merge tree: nodes 0..n-1 are leaves (one per start), later nodes join two
    classes that met; row STACK is scratch space.
``bits[v, :]``
    bit set of the states visited by *every* start below node ``v``.
``owner[CLASS|STAMP, x]`` which class stands on x at step STAMP.
``counters[N_NODES|N_PENDING|N_UNCOVERED|SYNC_AT|STEP]`` (STEP: last step simulated).
``profile[j]`` number of live classes after step 2^j (-1 until reached).
"""

from __future__ import annotations

import numpy as np
from numba import njit

HIT, COVER, MISSING, NEXT = 0, 1, 2, 3
STATE, ROOT, HEAD, TAIL = 0, 1, 2, 3
LEFT, RIGHT, STACK = 0, 1, 2
CLASS, STAMP = 0, 1
N_NODES, N_PENDING, N_UNCOVERED, SYNC_AT, STEP = 0, 1, 2, 3, 4


@njit(cache=True)
def _has(bits, v, z):
    return (bits[v, z >> 6] >> np.uint64(z & 63)) & np.uint64(1)


@njit(cache=True)
def _visit(per_start, nodes, bits, counters, root, z, t):
    """Mark state z visited at step t for every start below ``root`` lacking it.

    Descends only into subtrees whose common bit set lacks z, so each (node, state)
    pair is handled once over the whole run: O(|nodes| |X|) in total.
    """
    if _has(bits, root, z):
        return
    n = per_start.shape[1]
    word, bit = z >> 6, np.uint64(1) << np.uint64(z & 63)
    stack = nodes[STACK]
    stack[0] = root
    top = 1
    while top > 0:
        top -= 1
        v = stack[top]
        bits[v, word] |= bit
        if v < n:
            per_start[MISSING, v] -= 1
            if per_start[MISSING, v] == 0:
                per_start[COVER, v] = t
                counters[N_UNCOVERED] -= 1
            continue
        for child in (nodes[LEFT, v], nodes[RIGHT, v]):
            if not _has(bits, child, z):
                stack[top] = child
                top += 1


@njit(cache=True)
def _merge(per_start, per_class, nodes, bits, counters, c, b, track_cover):
    """Class c joins class b (they stand on the same state at the same step)."""
    if track_cover:
        v = counters[N_NODES]
        counters[N_NODES] += 1
        nodes[LEFT, v] = per_class[ROOT, b]
        nodes[RIGHT, v] = per_class[ROOT, c]
        bits[v, :] = bits[per_class[ROOT, b], :] & bits[per_class[ROOT, c], :]
        per_class[ROOT, b] = v
    head = per_class[HEAD, c]
    if head >= 0:
        if per_class[HEAD, b] < 0:
            per_class[HEAD, b] = head
        else:
            per_start[NEXT, per_class[TAIL, b]] = head
        per_class[TAIL, b] = per_class[TAIL, c]


@njit(cache=True)
def _hit(per_start, per_class, counters, c, t):
    """Every start of class c that has not hit the goal hits it now, at step t."""
    s = per_class[HEAD, c]
    while s >= 0:
        per_start[HIT, s] = t
        counters[N_PENDING] -= 1
        s = per_start[NEXT, s]
    per_class[HEAD, c] = -1
    per_class[TAIL, c] = -1


@njit(cache=True)
def certify_chunk(table, goal_mask, actions, t0, state, track_cover):
    """Apply ``actions`` (steps t0+1, t0+2, ...) to every start at once.

    ``state = (per_start, per_class, alive, nodes, bits, owner, counters, profile)`` is
    updated in place. Returns the number of actions consumed (fewer than ``actions.size`` when
    every start has hit the goal and, if tracked, covered X).
    """
    per_start, per_class, alive, nodes, bits, owner, counters, profile = state
    for i in range(actions.size):
        t = t0 + i + 1
        a = actions[i]
        m = 0
        for j in range(alive[0]):
            c = alive[1 + j]
            y = np.int64(table[per_class[STATE, c], a])
            if owner[STAMP, y] == t:
                _merge(per_start, per_class, nodes, bits, counters, c, owner[CLASS, y], track_cover)
            else:
                owner[STAMP, y] = t
                owner[CLASS, y] = c
                per_class[STATE, c] = y
                alive[1 + m] = c
                m += 1
        alive[0] = m
        for j in range(m):
            c = alive[1 + j]
            y = per_class[STATE, c]
            if goal_mask[y] and per_class[HEAD, c] >= 0:
                _hit(per_start, per_class, counters, c, t)
            if track_cover:
                _visit(per_start, nodes, bits, counters, per_class[ROOT, c], y, t)
        counters[STEP] = t
        if t & (t - 1) == 0:
            profile[np.int64(np.log2(t) + 0.5)] = m
        if m == 1 and counters[SYNC_AT] < 0:
            counters[SYNC_AT] = t
        if counters[N_PENDING] == 0 and (not track_cover or counters[N_UNCOVERED] == 0):
            return i + 1
    return actions.size
