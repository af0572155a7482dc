"""Shortest synchronizing words by a bounded bidirectional search over subsets.

After Kisielewicz, Kowalski and Szykula (J. Comb. Optim. 2015): forward images X . u
(from X), backward preimages {q} . v^-1 = {x : x . v = q} (from every singleton);
X . uv = {q} exactly when the image X . u lies inside the preimage {q} . v^-1. Lengths
L are tested one at a time, upward, each test "is there a word of exactly L letters",
knowing that none is shorter. Why the answer is a shortest word:

1. *Bounds.* d2(x, y) and d3(x, y, z) are the exact lengths of shortest words merging
   a pair or a triple (breadth-first search in the pair and triple automata). A word
   synchronizing a set S merges every pair and triple of S, so
   h(S) = max(d2, d3 over chosen pairs and triples of S) <= |shortest w : |S . w| = 1|.
   Lengths below h(X) need no test; a pair with no merging word means no word at all.
   A synchronizing word U is built first (:mod:`uniplan.analysis._sync_bounds`); only
   lengths below |U| are tested, and U is returned when none has a word (or at once
   when |U| = h(X)).
2. *First depths.* If no word is shorter than L and w has L letters, the image
   X . w[:i] first occurs at depth i (an earlier X . u' gives the shorter u' w[i:]),
   and likewise {q} . (w[i:])^-1 at depth L - i: so breadth-first search never keeps
   a set seen at an earlier depth (an exact hash set, :mod:`._sync_store`). Sets the
   cut or dominance dropped are not remembered: generated again deeper, they are
   tested again, and keeping a set never loses a word.
3. *Forward cut.* If X . u (depth d) is X . w[:d] for a word w of L letters, w[d:]
   synchronizes it, so d + h(X . u) <= L: images with d + h > L are dropped (and stay
   useless at any later depth).
4. *Backward dominance.* A preimage inside a kept preimage of the same or the previous
   depth is dropped. By induction on depth, every preimage of depth j lies inside a
   kept one of depth <= j (the preimage of a kept superset is generated at depth <= j
   and is kept, or seen before, or dominated). For a word w of L letters and no
   shorter one, X . w[:i] lies in a kept preimage of depth exactly L - i (a smaller
   depth would give a shorter word).
5. *Forward dominance.* An image holding another kept image of the same or the
   previous depth is dropped (tested on levels of at most :data:`FORWARD_PRUNE`
   images). A word synchronizing S synchronizes every nonempty S' inside S, so by
   induction every image of depth i lies on no word of L letters (its cut subset says
   so) or holds a kept image of depth <= i (the image of the kept one its parent
   holds is generated at depth <= i, and kept, seen, cut or dominated); with no
   shorter word, X . w[:i] holds a kept image of depth exactly i.
6. *One test per length.* By 2-5, a word of L letters exists exactly when some image of
   the forward level i lies inside some preimage of the backward level L - i, for any
   i; i is chosen by growing the cheaper side. The backward levels do not depend on L
   and serve every length; the forward levels before the first one the cut touched are
   the same for L + 1 (its cut is weaker, so it touches none of them either, and the
   same sets dominate the same sets) and are kept.

Measured (docs/baselines.md): the cut leaves 0.4% of the images at depth 13 on a
202-state obstacle grid when L = 36, and the triple bound cuts far more than the pair
bound alone; forward dominance on the levels of up to 300k images leaves 1.79 M
instead of 2.46 M images in the deepest forward level on a 300-state random binary
automaton (seed 300). Letters repeated beyond the width of a
grid (a^(p+1) = a^p as maps) would prune words, not sets: the search already merges
words with equal images, so they are not used. Subsets are bitset rows (uint64 words,
:mod:`uniplan.analysis._sync_kernels`); the meeting test and both dominance tests are
one subset join each (a prefix tree over the would-be subsets, walked with the rows
that hold each prefix, :mod:`uniplan.analysis._sync_join`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from uniplan.analysis import _sync_bounds as _bounds
from uniplan.analysis import _sync_join as _join
from uniplan.analysis import _sync_kernels as _kernels
from uniplan.analysis import _sync_store as _store
from uniplan.errors import InputError

#: Distinct subsets one side may keep (about 70 bytes each at 300 states): the search
#: stops before building a level that would take a side past it.
MAX_SETS = 10_000_000
#: States beyond which the search is refused at once: a random binary automaton of 300
#: states takes 40-70 s of CPU when its shortest word has 42-44 letters, longer words
#: exceed MAX_SETS (docs/benchmarks.md); every 7 more states add about one letter and
#: x1.7 to the time; the triple table needs 6 n^3 bytes.
MAX_STATES = 320
#: A backward level of b sets costs about b (1 + b / BACKWARD_COST) forward sets to grow
#: (its dominance test is quadratic; measured on obstacle grids of ~200 states).
BACKWARD_COST = 20_000
#: Forward dominance is tested only on new levels of at most this many images: it cuts
#: deeper levels by about as much as it costs (pruning cascades: the images of a dropped
#: set hold the images of its witness).
FORWARD_PRUNE = 300_000
#: The triple table (n^3 entries, 4 s at 300 states) is built only when the pair bound
#: is at least this share of the known word's length: on obstacle grids it is 0.7-0.9
#: and the triple bound cuts deep levels; on random binary automata of 300 states it is
#: about 0.25 (pair bound 11-12, words of 42-47 letters) and the cut never reaches the
#: levels that cost (docs/baselines.md).
TRIPLE_SHARE = 0.5
#: Dominance pruning looks for witnesses in this many previous levels of its side (and
#: in the new level itself): on an 81-state obstacle grid 8.9 s with 1, 14.6 s with all.
PRUNE_LEVELS = 1


class SearchBudgetError(InputError):
    """The subset search needs more sets than allowed."""


@dataclass
class _Bound:
    """A lower bound on the length of a word synchronizing a set: the triple bound of
    :func:`uniplan.analysis._sync_kernels.triple_bounds` (at least the pair bound), or
    the pair bound alone when ``d3`` is None (see :data:`TRIPLE_SHARE`)."""

    d2: np.ndarray
    d3: np.ndarray | None

    def of(self, sets: np.ndarray, cap: int) -> np.ndarray:
        """min(cap, the bound) per row (all below cap, unread, when cap exceeds every
        d2 and d3)."""
        if cap > self.top:
            return np.zeros(sets.shape[0], dtype=np.int64)
        caps = np.full(sets.shape[0], cap, dtype=np.int64)
        if self.d3 is None:
            return _kernels.pair_bounds(sets, self.d2, caps)
        return _kernels.triple_bounds(sets, self.d2, self.d3, caps)

    def __post_init__(self) -> None:
        self.top = int(self.d2.max()) if self.d3 is None else max(int(self.d2.max()), int(self.d3.max()))


@dataclass
class _Side:
    """One direction's BFS: levels of subsets (bitset rows) with parent links and actions.

    Every kept row is in ``pool`` (rows ``bounds[d]:bounds[d + 1]`` form depth d) and in
    the exact hash table ``slots`` (:mod:`uniplan.analysis._sync_store`), so a set seen
    at any depth is never kept again.
    """

    prune: bool  # drop dominated sets: see superset
    superset: bool  # forward: keep only minimal images; backward: only maximal preimages
    w: int  # uint64 words per row
    pool: np.ndarray = field(default=None)  # type: ignore[assignment]
    slots: np.ndarray = field(default=None)  # type: ignore[assignment]
    bounds: list[int] = field(default_factory=lambda: [0])
    parents: list[np.ndarray] = field(default_factory=list)
    actions: list[np.ndarray] = field(default_factory=list)
    cut_at: int | None = None  # the first depth where the bound dropped a set
    exhausted: bool = False
    settled: bool = True  # backward: the last level was tested for dominance
    used: int = 0  # filled slots, stale ones included

    def __post_init__(self) -> None:
        if self.pool is None:
            self.pool = np.zeros((1024, self.w), dtype=np.uint64)
            self.slots = np.full(4096, -1, dtype=np.int64)

    @property
    def total(self) -> int:
        return self.bounds[-1]

    def add(
        self,
        sets: np.ndarray,
        parents: np.ndarray,
        actions: np.ndarray,
        bound: _Bound | None = None,
        cap: int | None = None,
    ) -> bool:
        """Append the sets not seen before (and not dominated, and with a triple bound
        below ``cap`` when given) as the next level; False (and exhausted) when none is
        left: this side has no deeper level, ever."""
        idx = np.flatnonzero(_store.fresh(self.slots, self.pool, self.total, sets))
        if cap is not None and idx.size:
            count = idx.size
            idx = idx[bound.of(np.ascontiguousarray(sets[idx]), cap) < cap]
            if idx.size < count and self.cut_at is None:
                self.cut_at = len(self.bounds) - 1
        if idx.size and self.prune and self.superset and idx.size <= FORWARD_PRUNE:
            idx = idx[~_dominated(np.ascontiguousarray(sets[idx]), self._kept(), True)]
        if idx.size == 0:
            self.exhausted = True
            return False
        if self.total + idx.size > MAX_SETS:
            _over_budget(self.total + idx.size)
        self._store(np.ascontiguousarray(sets[idx]))
        self.parents.append(parents[idx])
        self.actions.append(actions[idx])
        self.settled = not (self.prune and not self.superset)
        return True

    def settle(self) -> None:
        """Backward dominance, tested only before the last level is grown (a level that
        is only met, never grown, needs none): drop its preimages inside another of
        them or of the previous ``PRUNE_LEVELS`` levels; exhausted (and the level
        gone) when none is left."""
        if self.settled:
            return
        self.settled = True
        a, b = self.bounds[-2], self.bounds[-1]
        kept = self.pool[self.bounds[max(0, len(self.bounds) - 2 - PRUNE_LEVELS)] : a]
        keep = ~_dominated(np.ascontiguousarray(self.pool[a:b]), kept, False)
        if keep.all():
            return
        count = int(keep.sum())
        self.pool[a : a + count] = self.pool[a:b][keep]
        self.bounds[-1] = a + count
        self.parents[-1], self.actions[-1] = self.parents[-1][keep], self.actions[-1][keep]
        self.slots = _store.table_of(self.pool, self.total, self.slots.shape[0])
        self.used = self.total
        if count == 0:
            self.bounds.pop(), self.parents.pop(), self.actions.pop()
            self.exhausted = True

    def affords_next(self) -> None:
        """Raise before growing a level that would, at the growth of the last one, take
        this side past :data:`MAX_SETS` (so the search never builds a level it cannot
        keep)."""
        sizes = np.diff(self.bounds)
        if sizes.size >= 2:
            growth = max(1.0, sizes[-1] / max(1, sizes[-2]))
            if self.total + sizes[-1] * growth > MAX_SETS:
                _over_budget(int(self.total + sizes[-1] * growth))

    def _store(self, rows: np.ndarray) -> None:
        count, need = self.total, self.total + rows.shape[0]
        if need > self.pool.shape[0]:
            pool = np.zeros((max(need, 2 * self.pool.shape[0]), self.w), dtype=np.uint64)
            pool[:count] = self.pool[:count]
            self.pool = pool
        if 2 * (self.used + rows.shape[0]) >= self.slots.shape[0]:
            size = self.slots.shape[0]
            while 2 * need >= size:
                size *= 2
            self.slots = _store.table_of(self.pool, count, size)
            self.used = count
        _store.insert(self.slots, self.pool, count, rows)
        self.used += rows.shape[0]
        self.bounds.append(need)

    def level(self, d: int) -> np.ndarray:
        """The sets of depth d (-1: the last level)."""
        d = d % (len(self.bounds) - 1)
        return self.pool[self.bounds[d] : self.bounds[d + 1]]

    def _kept(self) -> np.ndarray:
        """The witnesses of dominance: the last ``PRUNE_LEVELS`` levels (any kept sets
        are valid witnesses; older levels cost more than they prune)."""
        return self.pool[self.bounds[max(0, len(self.bounds) - 1 - PRUNE_LEVELS)] : self.total]

    def uncut(self) -> _Side:
        """The levels before the first one the bound cut: the same for any longer
        length, whose bound cuts no more (this side is not used again)."""
        keep = len(self.bounds) - 1 if self.cut_at is None else self.cut_at
        side = _Side(self.prune, self.superset, self.w, self.pool, self.slots)
        side.bounds, side.parents = self.bounds[: keep + 1], self.parents[:keep]
        side.actions, side.used = self.actions[:keep], self.used  # stale entries stay
        return side

    @property
    def depth(self) -> int:
        return len(self.bounds) - 2

    def trace(self, index: int) -> list[int]:
        """Actions from the root to set ``index`` of the last level, root first."""
        out = []
        for d in range(self.depth, 0, -1):
            out.append(int(self.actions[d][index]))
            index = int(self.parents[d][index])
        return out[::-1]


def _over_budget(count: int) -> None:
    raise SearchBudgetError(
        f"exact subset search: one side would hold about {count:,} subsets, more than "
        f"{MAX_SETS:,}; use --method greedy or chase"
    )


def _dominated(new: np.ndarray, kept: np.ndarray, superset: bool) -> np.ndarray:
    """Rows of ``new`` (distinct, none among ``kept``) holding (``superset``) or inside
    another row of ``new`` or a row of ``kept``: one subset join, the new rows first."""
    both = np.concatenate([new, kept]) if kept.shape[0] else new
    n = 64 * new.shape[1]
    if superset:
        return _join.join(both, new, n, 2, True, _join.DEBRUIJN_TABLE).astype(bool)
    return _join.join(new, both, n, 1, True, _join.DEBRUIJN_TABLE).astype(bool)


def pack(rows: np.ndarray) -> np.ndarray:
    """bool (count, n) -> uint64 (count, ceil(n / 64)) bitset rows (state x = bit x)."""
    count, n = rows.shape
    w = max(1, -(-n // 64))
    padded = np.zeros((count, w * 64), dtype=bool)
    padded[:, :n] = rows
    packed = np.packbits(padded, axis=1, bitorder="little")
    return np.ascontiguousarray(packed).view("<u8").astype(np.uint64).reshape(count, w)


def _expand(table: np.ndarray, sets: np.ndarray, forward: bool) -> tuple[np.ndarray, ...]:
    count = sets.shape[0]
    k = table.shape[1]
    out = (_kernels.images if forward else _kernels.preimages)(table, sets)
    parents = np.tile(np.arange(count), k)
    actions = np.repeat(np.arange(k), count)
    if not forward:  # an empty preimage contains no image
        keep = out.any(axis=1)
        out, parents, actions = out[keep], parents[keep], actions[keep]
    return out, parents, actions


def shortest_sync_word(table: np.ndarray, prune: bool = True) -> np.ndarray | None:
    """A shortest synchronizing word of ``table`` (uint8), None when there is none.

    Parameters
    ----------
    table : numpy.ndarray
        The (n, k) transition table f.
    prune : bool
        Search only for words shorter than a known one, cutting images by the pair and
        triple bounds, and keep only maximal preimages (same length either way; off
        only to measure and test it: then every length from 1 up is tested).

    Raises
    ------
    SearchBudgetError
        At once with more than ``MAX_STATES`` states; when one side would hold more
        than ``MAX_SETS`` distinct subsets, before building the level that would.
    """
    n = table.shape[0]
    if n > MAX_STATES:
        raise SearchBudgetError(
            f"exact subset search: {n} states, more than {MAX_STATES}; use --method greedy or chase"
        )
    table = np.ascontiguousarray(table, dtype=np.int64)
    if n == 1:
        return np.empty(0, dtype=np.uint8)
    d2 = _kernels.pair_distances(table)
    if (d2 < 0).any():  # a pair that never merges: no word synchronizes X
        return None
    if not prune:
        return _search(table, None, None, False)
    upper = _bounds.upper_word(table, d2)
    if upper.size == int(d2.max()):
        return upper  # it meets the pair bound
    if d2.max() < TRIPLE_SHARE * upper.size:
        return _search(table, _Bound(d2, None), upper, True)
    d3 = _kernels.triple_distances(table)
    if upper.size == int(d3.max()):
        return upper  # it meets the triple bound
    return _search(table, _Bound(d2, d3), upper, True)


def _search(table, bound, upper, prune):
    """The shortest word, one length at a time: the first length with a word (``upper``
    when none is shorter). Lengths below the pair bound need no test."""
    n = table.shape[0]
    w = max(1, -(-n // 64))
    bwd = _Side(prune, False, w)  # shared by all lengths: it has no bound
    zeros = np.zeros(n, dtype=np.int64)
    bwd.add(pack(np.eye(n, dtype=bool)), zeros, zeros)
    first = 1 if bound is None else max(1, bound.top)
    last = 2 * MAX_STATES**3 if upper is None else upper.size  # beyond any shortest word
    fwd = _Side(prune, True, w)
    none = np.zeros(1, dtype=np.int64)
    fwd.add(pack(np.ones((1, n), dtype=bool)), none, none)
    for length in range(first, last):
        word = _word_of_length(table, bound, fwd, bwd, length, length == last - 1)
        if word is not None:
            return word
        fwd = fwd.uncut()
    return upper


def _word_of_length(table, bound, fwd, bwd, length, final=False):
    """A word of exactly ``length`` letters, knowing that none is shorter (else None):
    forward images X . u with |u| + pair bound <= length, to the depth that meets the
    backward side's last level; the cheaper side grows meanwhile. ``final``: no longer
    length is tested after this one (its levels are never grown: the smaller side
    grows, without dominance)."""
    while fwd.depth < length - bwd.depth:
        f, b = fwd.level(-1).shape[0], bwd.level(-1).shape[0]
        if not bwd.exhausted and (f > b if final else f > b * (1 + b / BACKWARD_COST)):
            if not final:
                bwd.settle()
                if bwd.exhausted:
                    continue
            bwd.affords_next()
            bwd.add(*_expand(table, bwd.level(-1), False))
        else:
            fwd.affords_next()
            sets, parents, actions = _expand(table, fwd.level(-1), True)
            cap = None if bound is None else length - fwd.depth
            if not fwd.add(sets, parents, actions, bound, cap):
                return None  # every image of this depth is too far from a singleton
    small, big = fwd.level(-1), bwd.level(-1)
    i, j = _join.join(small, big, 64 * small.shape[1], 0, False, _join.DEBRUIJN_TABLE)
    if i < 0:
        return None
    return np.asarray(fwd.trace(i) + bwd.trace(j)[::-1], dtype=np.uint8)
