"""Bounds on the shortest synchronizing word for :mod:`uniplan.analysis.sync_exact`.

Lower: d2(x, y), the length of a shortest word merging the pair {x, y}; any word
synchronizing S merges every pair of S, so |w| >= max over pairs of S of d2 (the pair
bound, :func:`uniplan.analysis._sync_kernels.pair_bounds`). Upper: a synchronizing word
found without search, the shortest of a pair-merging word (merge the closest pair of S
along d2, repeat: it always ends, each round removes a state), a beam search over
images ranked by their pair bound, then their size, and a beam search over preimages
of singletons ranked by their size (after Szykula and Zyzik's ``synchrowords``: the
preimage {q} . v^-1 is X exactly when v synchronizes X to q). On random binary
automata of 300 states the preimage beam of :data:`INVERSE_BEAM` sets finds words of
42-47 letters where the image beam finds 45-51, and its word is often a shortest one
(docs/benchmarks.md): the exact search then only has to show that no shorter word
exists.
"""

from __future__ import annotations

import numpy as np

from uniplan.analysis import _sync_kernels as _kernels
from uniplan.analysis import _sync_store as _store

#: Images kept per depth by the beam search of the upper bound.
BEAM = 2000
#: Preimages kept per depth by the inverse beam search of the upper bound.
INVERSE_BEAM = 20_000


def merging_word(table: np.ndarray, d2: np.ndarray) -> np.ndarray:
    """A synchronizing word: merge the closest pair of S = X . w along d2, repeat
    (``d2`` has no -1: every pair merges)."""
    n = table.shape[0]
    current = np.arange(n, dtype=np.int64)
    word: list[int] = []
    while current.size > 1:
        sub = d2[np.ix_(current, current)].astype(np.float64)
        np.fill_diagonal(sub, np.inf)
        i, j = np.unravel_index(int(np.argmin(sub)), sub.shape)
        x, y = int(current[i]), int(current[j])
        part = []
        while x != y:  # a letter that brings the pair one step closer to merging
            a = int(np.flatnonzero(d2[table[x], table[y]] == d2[x, y] - 1)[0])
            part.append(a)
            x, y = int(table[x, a]), int(table[y, a])
        for a in part:
            current = np.unique(table[current, a])
        word += part
    return np.asarray(word, dtype=np.uint8)


def beam_word(table: np.ndarray, d2: np.ndarray, longest: int) -> np.ndarray | None:
    """A synchronizing word shorter than ``longest`` found by a beam search of width
    :data:`BEAM` (None: none found)."""
    n = table.shape[0]
    level = np.ones((1, max(1, -(-n // 64))), dtype=np.uint64)
    level[:] = _full_row(n)
    parents, actions = [], []
    cap = np.full(1, n * n, dtype=np.int64)
    for _ in range(longest - 1):
        count = level.shape[0]
        images = _kernels.images(table, level)
        images, first = np.unique(images, axis=0, return_index=True)
        if cap.size < images.shape[0]:
            cap = np.full(images.shape[0], n * n, dtype=np.int64)
        bound = _kernels.pair_bounds(images, d2, cap)
        sizes = _kernels.popcounts(images)
        order = np.lexsort((first, sizes, bound))[:BEAM]
        parents.append(first[order] % count)
        actions.append(first[order] // count)
        level = np.ascontiguousarray(images[order])
        if sizes[order[0]] == 1:
            return _trace(parents, actions, 0)
    return None


def inverse_beam_word(
    table: np.ndarray, longest: int, width: int = INVERSE_BEAM
) -> np.ndarray | None:
    """A synchronizing word shorter than ``longest`` found by a beam search of ``width``
    preimages, the largest first (None: none found).

    Level 0 holds the singletons {q}; level d the distinct nonempty preimages
    T . a^-1 of level d - 1, the ``width`` largest (ties by first occurrence). A
    preimage of d letters a_1 .. a_d (a_1 applied first to {q}) equal to X gives the
    word a_d .. a_1 synchronizing X to q.
    """
    n = table.shape[0]
    w = max(1, -(-n // 64))
    level = np.zeros((n, w), dtype=np.uint64)
    for x in range(n):
        level[x, x >> 6] = np.uint64(1) << np.uint64(x & 63)
    parents, actions = [], []
    pool, slots = np.zeros((1, w), dtype=np.uint64), np.full(4, -1, dtype=np.int64)
    for _ in range(longest - 1):
        count = level.shape[0]
        pre = _kernels.preimages(table, level)
        sizes = _kernels.popcounts(pre)
        keep = np.flatnonzero((sizes > 0) & _store.fresh(slots, pool, 0, pre))
        keep = keep[np.argsort(-sizes[keep], kind="stable")[:width]]
        parents.append(keep % count)
        actions.append(keep // count)
        level = np.ascontiguousarray(pre[keep])
        if sizes[keep[0]] == n:
            return _trace(parents, actions, 0)[::-1].copy()
    return None


def _full_row(n: int) -> np.ndarray:
    row = np.zeros(max(1, -(-n // 64)), dtype=np.uint64)
    for x in range(n):
        row[x >> 6] |= np.uint64(1) << np.uint64(x & 63)
    return row


def _trace(parents: list[np.ndarray], actions: list[np.ndarray], index: int) -> np.ndarray:
    out = []
    for d in range(len(parents) - 1, -1, -1):
        out.append(int(actions[d][index]))
        index = int(parents[d][index])
    return np.asarray(out[::-1], dtype=np.uint8)


def upper_word(table: np.ndarray, d2: np.ndarray) -> np.ndarray:
    """The shortest of :func:`merging_word`, :func:`beam_word` and
    :func:`inverse_beam_word` of widths ``INVERSE_BEAM // 10`` and, when that one found
    a shorter word, ``INVERSE_BEAM`` (a synchronizing word; the first of equal
    lengths). The narrow beam costs 0.1-0.3 s; the wide one 1-3 s, and it matters on
    random automata (a 43-letter word where the narrow one finds 46), not on the
    obstacle grids, where the image beam is as good."""
    word = merging_word(table, d2)
    beam = beam_word(table, d2, word.size)
    if beam is not None and beam.size < word.size:
        word = beam
    for width in (INVERSE_BEAM // 10, INVERSE_BEAM):  # the wide one if the narrow helps
        beam = inverse_beam_word(table, word.size, width)  # stops at the best's depth
        if beam is None or beam.size >= word.size:
            break
        word = beam
    return word
