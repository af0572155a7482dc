"""Slow, obviously correct references for the theory tools (and tiny test worlds).

Nothing here is fast or clever: every start is simulated separately, every word up to a
length is tried, every digit word is counted with a dict.
"""

from __future__ import annotations

import itertools
from collections import Counter, deque

import numpy as np

MOVES = ((-1, 0), (1, 0), (0, -1), (0, 1))  # left, right, up (row-1), down (row+1)


class TableWorld:
    """A discrete world given by a table (the DiscreteWorld protocol, for tests)."""

    def __init__(self, table, cells=None, name="table"):
        self.table = np.ascontiguousarray(table, dtype=np.uint32)
        self.n_states, self.n_actions = self.table.shape
        self.cells = cells
        self.name = name

    def state_of(self, cell):
        if self.cells is None:
            return int(cell)
        return self.cells.index(tuple(cell))

    def cell_of(self, state):
        return int(state) if self.cells is None else self.cells[int(state)]


def grid_world(text: str) -> TableWorld:
    """A grid world from rows of '.' (free) and '#' (blocked), built the naive way."""
    rows = [r for r in text.strip().splitlines()]
    cells = [(x, y) for y, r in enumerate(rows) for x, ch in enumerate(r) if ch != "#"]
    index = {c: i for i, c in enumerate(cells)}
    table = np.zeros((len(cells), 4), dtype=np.uint32)
    for i, (x, y) in enumerate(cells):
        for a, (dx, dy) in enumerate(MOVES):
            table[i, a] = index.get((x + dx, y + dy), i)
    return TableWorld(table, cells, name="naive-grid")


def random_grid(width: int, height: int, density: float, seed: int) -> TableWorld:
    """Random obstacles, keeping the largest 4-connected region (naive flood fill)."""
    rng = np.random.default_rng(seed)
    free = rng.random((height, width)) >= density
    best: list = []
    seen = np.zeros_like(free)
    for y0, x0 in zip(*np.nonzero(free), strict=True):
        if seen[y0, x0]:
            continue
        comp, queue = [], deque([(x0, y0)])
        seen[y0, x0] = True
        while queue:
            x, y = queue.popleft()
            comp.append((x, y))
            for dx, dy in MOVES:
                u, v = x + dx, y + dy
                if 0 <= u < width and 0 <= v < height and free[v, u] and not seen[v, u]:
                    seen[v, u] = True
                    queue.append((u, v))
        if len(comp) > len(best):
            best = comp
    keep = set(best)
    text = "\n".join(
        "".join("." if (x, y) in keep else "#" for x in range(width)) for y in range(height)
    )
    return grid_world(text)


class ArrayPlan:
    """A plan given by an explicit array of actions (u_1 = actions[0])."""

    def __init__(self, actions, source="array", offset=0):
        self.values = np.asarray(actions, dtype=np.uint8)
        self.source = source
        self.offset = offset

    def actions(self, start, count, n_actions):
        out = self.values[start : start + count]
        assert out.size == count, "plan too short for the test"
        return out


def run(table, state, word):
    for a in word:
        state = int(table[state, a])
    return state


def is_synchronizing(table, word) -> bool:
    return len({run(table, s, word) for s in range(len(table))}) == 1


def shortest_sync_length(table, max_length: int) -> int | None:
    """Try every word of length 0, 1, ..., max_length."""
    k = table.shape[1]
    for length in range(max_length + 1):
        for word in itertools.product(range(k), repeat=length):
            if is_synchronizing(table, word):
                return length
    return None


def hit_and_cover(table, goal_mask, actions):
    """Hitting and cover time of every start, each simulated on its own (-1 = never)."""
    n = len(table)
    hits, covers = [], []
    for s in range(n):
        x, hit, seen = s, (0 if goal_mask[s] else -1), {s}
        cover = 0 if n == 1 else -1
        for t, a in enumerate(actions, start=1):
            x = int(table[x, a])
            seen.add(x)
            if hit < 0 and goal_mask[x]:
                hit = t
            if cover < 0 and len(seen) == n:
                cover = t
        hits.append(hit)
        covers.append(cover)
    return np.array(hits), np.array(covers)


def learn(table, init, goal_mask, actions):
    """The Section 5 robot, step by step: history of (step, length) improvements."""
    history, best, record_from = [], None, 0
    x = init
    for t, a in enumerate(actions, start=1):
        x = int(table[x, a])
        if x == init:
            record_from = t
        elif goal_mask[x] and record_from is not None:
            length = t - record_from
            record_from = None
            if best is None or length < best:
                best = length
                history.append((t, length))
    return history


def bfs_distance(table, source, goal_mask) -> int | None:
    dist = {source: 0}
    queue = deque([source])
    while queue:
        x = queue.popleft()
        if goal_mask[x]:
            return dist[x]
        for y in table[x]:
            y = int(y)
            if y not in dist:
                dist[y] = dist[x] + 1
                queue.append(y)
    return None


def word_counts(digits, base, k) -> Counter:
    return Counter(tuple(digits[i : i + k]) for i in range(len(digits) - k + 1))


def complete_at(digits, base, k) -> int | None:
    seen = set()
    for i in range(len(digits) - k + 1):
        seen.add(tuple(digits[i : i + k]))
        if len(seen) == base**k:
            return i + k
    return None


def run_lengths(digits) -> list[int]:
    return [len(list(g)) for _, g in itertools.groupby(digits)]
