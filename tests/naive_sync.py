"""Slow, obviously correct references for the exact synchronizing-word search.

Subsets are Python frozensets; the search is plain breadth-first search over the images
X . u, one word length at a time, with no pruning and no meeting in the middle.
"""

from __future__ import annotations

import numpy as np


def to_sets(rows: np.ndarray, n: int) -> list[frozenset]:
    """uint64 bitset rows -> frozensets of states (state x = bit x & 63 of word x >> 6)."""
    return [frozenset(x for x in range(n) if (int(r[x // 64]) >> (x % 64)) & 1) for r in rows]


def images(table, sets: list[frozenset]) -> list[frozenset]:
    """Row a * count + i: {f(x, a) : x in S_i}."""
    k = table.shape[1]
    return [frozenset(int(table[x, a]) for x in s) for a in range(k) for s in sets]


def preimages(table, sets: list[frozenset]) -> list[frozenset]:
    """Row a * count + i: {x : f(x, a) in S_i}."""
    n, k = table.shape
    return [frozenset(x for x in range(n) if int(table[x, a]) in s) for a in range(k) for s in sets]


def contained_pairs(small: list[frozenset], big: list[frozenset]) -> set[tuple[int, int]]:
    """All (i, j) with small[i] <= big[j]."""
    return {(i, j) for i, f in enumerate(small) for j, b in enumerate(big) if f <= b}


def shortest_sync_length(table, max_sets: int = 200_000) -> int | None:
    """Length of a shortest synchronizing word by BFS over distinct images of X."""
    n, k = table.shape
    level = {frozenset(range(n))}
    seen = set(level)
    length = 0
    while level:
        if any(len(s) == 1 for s in level):
            return length
        nxt = set()
        for s in level:
            for a in range(k):
                im = frozenset(int(table[x, a]) for x in s)
                if im not in seen:
                    seen.add(im)
                    nxt.add(im)
        if len(seen) > max_sets:
            raise RuntimeError("reference search too large")
        level = nxt
        length += 1
    return None


# --- the previous exact search (boolean matrices, float32 containment, no pruning), kept
# --- verbatim as the reference for worlds too large for the plain BFS above

from dataclasses import dataclass, field  # noqa: E402

MAX_SETS = 2_000_000
MAX_STATES = 256
MAX_WORK = 2 * 10**12
_BLOCK = 1 << 24


@dataclass
class _Side:
    """One direction's BFS: levels of subsets with parent links and actions."""

    levels: list[np.ndarray] = field(default_factory=list)  # bool (count, n) per depth
    parents: list[np.ndarray] = field(default_factory=list)
    actions: list[np.ndarray] = field(default_factory=list)
    seen: set[bytes] = field(default_factory=set)
    total: int = 0
    exhausted: bool = False

    def add(self, sets: np.ndarray, parents: np.ndarray, actions: np.ndarray) -> bool:
        """Append the sets not seen before as the next level; False (and exhausted)
        when none is new: this side has no deeper level, ever."""
        keys = np.packbits(sets, axis=1)
        keep = []
        for i, key in enumerate(keys):
            kb = key.tobytes()
            if kb not in self.seen:
                self.seen.add(kb)
                keep.append(i)
        idx = np.asarray(keep, dtype=np.int64)
        if idx.size == 0:
            self.exhausted = True
            return False
        self.total += idx.size
        if self.total > MAX_SETS:
            raise RuntimeError(
                f"exact subset search: more than {MAX_SETS} subsets on one side; "
                "use --method greedy or chase"
            )
        self.levels.append(sets[idx])
        self.parents.append(parents[idx])
        self.actions.append(actions[idx])
        return True

    @property
    def depth(self) -> int:
        return len(self.levels) - 1

    def trace(self, index: int) -> list[int]:
        """Actions from the root to set ``index`` of the last level, root first."""
        out = []
        for d in range(self.depth, 0, -1):
            out.append(int(self.actions[d][index]))
            index = int(self.parents[d][index])
        return out[::-1]


def _images(table: np.ndarray, sets: np.ndarray) -> tuple[np.ndarray, ...]:
    count, n = sets.shape
    k = table.shape[1]
    rows, cols = np.nonzero(sets)
    out = np.zeros((count * k, n), dtype=bool)
    for a in range(k):
        out[a * count + rows, table[cols, a]] = True
    parents = np.tile(np.arange(count), k)
    return out, parents, np.repeat(np.arange(k), count)


def _preimages(table: np.ndarray, sets: np.ndarray) -> tuple[np.ndarray, ...]:
    count = sets.shape[0]
    k = table.shape[1]
    out = np.concatenate([sets[:, table[:, a]] for a in range(k)])
    parents = np.tile(np.arange(count), k)
    actions = np.repeat(np.arange(k), count)
    keep = out.any(axis=1)  # an empty preimage contains no image
    return out[keep], parents[keep], actions[keep]


def _contained(small: np.ndarray, big: np.ndarray) -> tuple[int, int] | None:
    """Some (i, j) with small[i] <= big[j], or None."""
    if small.shape[0] == 0 or big.shape[0] == 0:
        return None
    sizes = small.sum(axis=1)
    bigf = big.astype(np.float32)
    step = max(1, _BLOCK // max(1, big.shape[0]))
    for s in range(0, small.shape[0], step):
        block = small[s : s + step].astype(np.float32) @ bigf.T
        hit = np.argwhere(block >= sizes[s : s + step, None] - 0.5)
        if hit.size:
            return s + int(hit[0, 0]), int(hit[0, 1])
    return None


def old_shortest_sync_word(table: np.ndarray) -> np.ndarray | None:
    """A shortest synchronizing word of ``table`` (uint8), None when there is none.

    Raises
    ------
    RuntimeError
        With more than ``MAX_STATES`` states, when one side would hold more than
        ``MAX_SETS`` distinct subsets, or after ``MAX_WORK`` containment tests.
    """
    n = table.shape[0]
    if n > MAX_STATES:
        raise RuntimeError(
            f"exact subset search: {n} states, more than {MAX_STATES}; use --method greedy or chase"
        )
    table = np.ascontiguousarray(table, dtype=np.int64)
    fwd, bwd = _Side(), _Side()
    work = 0
    none = np.zeros(1, dtype=np.int64)
    fwd.add(np.ones((1, n), dtype=bool), none, none)
    bwd.add(np.eye(n, dtype=bool), np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64))
    if n == 1:
        return np.empty(0, dtype=np.uint8)
    while not (fwd.exhausted and bwd.exhausted):
        # cost of a forward level ~ its members, of a backward level ~ its rows x n
        grow_fwd = fwd.levels[-1].sum() <= bwd.levels[-1].shape[0] * n
        if fwd.exhausted or (bwd.exhausted is False and not grow_fwd):
            side, expand = bwd, _preimages
        else:
            side, expand = fwd, _images
        if not side.add(*expand(table, side.levels[-1])):
            continue  # that side is complete; the other goes on (pairs stay exhaustive)
        work += fwd.levels[-1].shape[0] * bwd.levels[-1].shape[0] * n
        if work > MAX_WORK:
            raise RuntimeError(
                f"exact subset search: more than {MAX_WORK:.0e} containment tests; "
                "use --method greedy or chase"
            )
        match = _contained(fwd.levels[-1], bwd.levels[-1])
        if match is not None:
            i, j = match
            word = fwd.trace(i) + bwd.trace(j)[::-1]
            return np.asarray(word, dtype=np.uint8)
    return None


# --- the lower bound of the pruned search


def pair_distances(table) -> dict[tuple[int, int], int]:
    """(x, y) -> length of a shortest word merging x and y, by BFS from each pair."""
    n, k = table.shape
    out = {}
    for x in range(n):
        for y in range(n):
            seen, level, d = {(x, y)}, [(x, y)], 0
            while level and not any(p == q for p, q in level):
                nxt = []
                for p, q in level:
                    for a in range(k):
                        pq = (int(table[p, a]), int(table[q, a]))
                        if pq not in seen:
                            seen.add(pq)
                            nxt.append(pq)
                level, d = nxt, d + 1
            if level:
                out[(x, y)] = d
    return out


def pair_bound(s: frozenset, dist: dict, cap: int) -> int:
    """min(cap, max over pairs of s of the merging distance; a never-merging pair: cap)."""
    pairs = [(x, y) for x in s for y in s if x < y]
    return min(cap, max([dist.get(p, cap) for p in pairs], default=0))


def triple_distance(table, triple) -> int | None:
    """Length of a shortest word merging the states of ``triple``, by BFS over images."""
    k = table.shape[1]
    start = frozenset(int(x) for x in triple)
    seen, level, d = {start}, [start], 0
    while level:
        if any(len(s) == 1 for s in level):
            return d
        nxt = []
        for s in level:
            for a in range(k):
                im = frozenset(int(table[x, a]) for x in s)
                if im not in seen:
                    seen.add(im)
                    nxt.append(im)
        level, d = nxt, d + 1
    return None


def triple_bound(s: frozenset, d2: dict, d3, cap: int) -> int:
    """min(cap, max(d2 of the first pair with the largest d2 (pairs in increasing
    order), max over z of s of d3 of that pair and z))."""
    members = sorted(s)
    if len(members) < 2:
        return 0
    pairs = [(x, y) for i, x in enumerate(members) for y in members[i + 1 :]]
    worst = max(pairs, key=lambda p: (d2[p], -pairs.index(p)))
    return min(cap, max([d2[worst]] + [d3(worst[0], worst[1], z) for z in members]))
