"""Slow, obviously correct references for the cover-time tools (tests only)."""

from __future__ import annotations

import itertools

import numpy as np


def cover_time(table, start: int, actions) -> int:
    """Steps until every state reachable from ``start`` is visited (-1: not within)."""
    table = [list(map(int, row)) for row in np.asarray(table)]
    reach, todo = {start}, [start]
    while todo:
        x = todo.pop()
        for y in table[x]:
            if y not in reach:
                reach.add(y)
                todo.append(y)
    seen, x = {start}, start
    if seen == reach:
        return 0
    for t, a in enumerate(actions, start=1):
        x = table[x][int(a)]
        seen.add(x)
        if seen == reach:
            return t
    return -1


def exact_cover_time(table, start: int) -> float:
    """E[cover time] of the uniform i.i.d.-action walk, by a linear system over
    (state, visited set): feasible for a dozen states (tests only)."""
    table = np.asarray(table)
    n, k = table.shape
    full = (1 << n) - 1
    index = {}
    for mask in range(1 << n):
        for x in range(n):
            if mask >> x & 1 and mask != full:
                index[(x, mask)] = len(index)
    a = np.eye(len(index))
    b = np.ones(len(index))
    for (x, mask), i in index.items():
        for act in range(k):
            y = int(table[x, act])
            m2 = mask | (1 << y)
            if m2 != full:
                a[i, index[(y, m2)]] -= 1.0 / k
    h = np.linalg.solve(a, b)
    return float(h[index[(start, 1 << start)]])


def pairwise_hitting(table) -> np.ndarray:
    """E_x[tau_y] for every pair by one linear solve per target y (dense, small n)."""
    table = np.asarray(table)
    n, k = table.shape
    p = np.zeros((n, n))
    for x, act in itertools.product(range(n), range(k)):
        p[x, table[x, act]] += 1.0 / k
    out = np.zeros((n, n))
    for y in range(n):
        keep = [x for x in range(n) if x != y]
        q = p[np.ix_(keep, keep)]
        out[keep, y] = np.linalg.solve(np.eye(n - 1) - q, np.ones(n - 1))
    return out
