"""Exact coalescing of trials that share digits (a sweep in absolute digit time).

Trial t stands, after reading the digits up to position p, on some state x_t(p). Two
trials with x_s(p) = x_t(p) read the same digits from p on, so they have the same
future: the same goal position P, hence steps P - o_s and P - o_t. The sweep moves
along the digit positions p, carrying one *walker* per distinct state; a trial starting
at o_t joins the walker standing on x_I at o_t (or creates one), and walkers that meet
merge. Each digit is applied once per walker instead of once per trial.

Visited states stay exact: a walker's history is cut into *nodes* whenever its set of
trials changes; a trial's visited set is the union of the nodes on its path through
the merge forest (from the node where it joined to the node where it ended).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from uniplan.engine import _kernels
from uniplan.engine._common import CHUNK
from uniplan.engine._compile import CompiledProblem
from uniplan.engine._independent import EXHAUSTED, REACHED, RUNNING
from uniplan.errors import DigitSourceError

CHECK_EVERY = 1024
"""Walkers are compared every this many digits (a merge is seen at most this late)."""


class Sweep:
    """State of one coalesced study; call :meth:`run`."""

    def __init__(self, cp: CompiledProblem, read: Callable, offsets: np.ndarray, max_steps: int):
        n = offsets.size
        self.cp, self.read, self.n = cp, read, n
        self.off = offsets.astype(np.int64)
        self.end = self.off + max_steps
        self.order = np.argsort(self.off, kind="stable")
        self.rows = np.zeros(n, dtype=np.int64)
        self.hit = np.full(n, -1, dtype=np.int64)
        self.seen = np.zeros(n * cp.stride, dtype=np.uint8)
        self.stamp = np.zeros(cp.stride, dtype=np.int64)
        self.free = list(range(n - 1, -1, -1))
        self.active: list[int] = []
        self.members: dict[int, list[int]] = {}
        self.node_of: dict[int, int] = {}
        self.parent: list[int] = []
        self.node_states: list[np.ndarray] = []
        self.slot_of = np.full(n, -1, dtype=np.int64)
        self.leaf = np.full(n, -1, dtype=np.int64)
        self.last = np.full(n, -1, dtype=np.int64)
        self.status = np.zeros(n, dtype=np.int8)
        self.final_pos = self.off.copy()
        self.executed = 0
        self.next_start = 0  # index into order
        self.next_end = 0  # index into order (ends are sorted like offsets)
        self.w0, self.digits = 0, np.zeros(0, dtype=np.uint8)

    # -- nodes -------------------------------------------------------------------------
    def _row_view(self, slot: int) -> np.ndarray:
        stride = self.cp.stride
        return self.seen[slot * stride : (slot + 1) * stride]

    def _open_node(self, slot: int) -> int:
        self.parent.append(-1)
        self.node_states.append(np.zeros(0, dtype=np.int64))
        nid = len(self.parent) - 1
        self.node_of[slot] = nid
        self._row_view(slot)[self.rows[slot] >> self.cp.sh] = 1
        return nid

    def _close_node(self, slot: int) -> int:
        view = self._row_view(slot)
        nid = self.node_of.pop(slot)
        self.node_states[nid] = np.flatnonzero(view[1:]) + 1
        view[:] = 0
        return nid

    def _continue_node(self, slot: int) -> tuple[int, int]:
        old = self._close_node(slot)
        new = self._open_node(slot)
        self.parent[old] = new
        return old, new

    def _release(self, slot: int) -> None:
        self.active.remove(slot)
        self.members.pop(slot)
        self.hit[slot] = -1
        self.free.append(slot)

    # -- events ------------------------------------------------------------------------
    def _finish(self, slot: int, trials: list[int], status: int, pos: int, node: int) -> None:
        for t in trials:
            self.status[t] = status
            self.final_pos[t] = pos
            self.last[t] = node

    def _hits(self) -> None:
        for slot in [s for s in self.active if self.hit[s] >= 0]:
            pos = self.w0 + int(self.hit[slot])
            self._finish(slot, self.members[slot], REACHED, pos, self._close_node(slot))
            self._release(slot)

    def _budget_ends(self, p: int) -> None:
        while self.next_end < self.n and self.end[self.order[self.next_end]] <= p:
            t = int(self.order[self.next_end])
            self.next_end += 1
            if self.status[t] != RUNNING or self.leaf[t] < 0:
                continue
            slot = int(self.slot_of[t])
            if len(self.members[slot]) == 1:
                self._finish(slot, [t], EXHAUSTED, p, self._close_node(slot))
                self._release(slot)
            else:
                old, _ = self._continue_node(slot)
                self._finish(slot, [t], EXHAUSTED, p, old)
                self.members[slot].remove(t)

    def _starts(self, p: int) -> None:
        starting = []
        while self.next_start < self.n and self.off[self.order[self.next_start]] == p:
            starting.append(int(self.order[self.next_start]))
            self.next_start += 1
        if not starting:
            return
        slot = next((s for s in self.active if self.rows[s] == self.cp.start_row), None)
        if slot is None:
            slot = self.free.pop()
            self.rows[slot] = self.cp.start_row
            self.active.append(slot)
            self.members[slot] = []
            node = self._open_node(slot)
        else:
            _, node = self._continue_node(slot)
        self.members[slot].extend(starting)
        self.slot_of[starting] = slot
        self.leaf[starting] = node

    def _merge(self) -> None:
        by_row: dict[int, list[int]] = {}
        for slot in self.active:
            by_row.setdefault(int(self.rows[slot]), []).append(slot)
        for group in (g for g in by_row.values() if len(g) > 1):
            keep = group[0]
            olds = [self._close_node(s) for s in group]
            new = self._open_node(keep)
            for old in olds:
                self.parent[old] = new
            for s in group[1:]:
                moved = self.members[s]
                self.members[keep].extend(moved)
                self.slot_of[moved] = keep
                self._release(s)

    # -- the sweep ---------------------------------------------------------------------
    def _next_stop(self, p: int) -> int:
        q = p + CHUNK
        if self.next_start < self.n:
            q = min(q, int(self.off[self.order[self.next_start]]))
        i = self.next_end
        while i < self.n and self.status[self.order[i]] != RUNNING:
            i += 1
        self.next_end = i
        if i < self.n:
            q = min(q, int(self.end[self.order[i]]))
        end_w = self.w0 + self.digits.size
        if not self.w0 <= p < end_w or (q > end_w and end_w - p < CHUNK // 4):
            self.w0, self.digits = p, self.read(p, CHUNK)
            if self.digits.size == 0:
                raise DigitSourceError(f"digit source: no digits at position {p}")
        return min(q, self.w0 + self.digits.size)

    def _sweep(self, p: int, q: int) -> int:
        slots = np.array(self.active, dtype=np.int64)
        q0 = p - self.w0
        stop = _kernels.coalesced_sweep(
            self.cp.table,
            self.cp.sh,
            self.cp.goal_row,
            self.digits,
            q0,
            q - self.w0,
            self.rows,
            self.seen,
            self.cp.stride,
            slots,
            self.hit,
            self.stamp,
            CHECK_EVERY,
        )
        hits = self.hit[slots]
        self.executed += int(np.where(hits >= 0, hits, stop).sum() - q0 * slots.size)
        return self.w0 + int(stop)

    def run(self, on_step: Callable[[np.ndarray], None] | None = None) -> None:
        """Sweep until every trial has reached X_G or spent its budget."""
        if self.cp.start_in_goal:
            self.status[:] = REACHED
            self.leaf[:] = self.last[:] = 0
            self.parent.append(-1)
            self.node_states.append(np.array([self.cp.start_row >> self.cp.sh]))
            return
        p = int(self.off[self.order[0]]) if self.n else 0
        while (self.status == RUNNING).any():
            self._starts(p)
            self._merge()
            if not self.active:
                p = int(self.off[self.order[self.next_start]])
                continue
            p = self._sweep(p, self._next_stop(p))
            self._hits()
            self._budget_ends(p)
            if on_step is not None:
                on_step(self.status)

    def visited(self) -> np.ndarray:
        """Distinct states per finished trial (0 for unfinished ones)."""
        sizes = np.array([a.size for a in self.node_states], dtype=np.int64)
        ptr = np.concatenate(([0], np.cumsum(sizes)))
        flat = np.concatenate(self.node_states) if self.node_states else np.zeros(0, np.int64)
        done = self.status != RUNNING
        out = np.zeros(self.n, dtype=np.int64)
        if done.any():
            out[done] = _kernels.path_union_sizes(
                ptr,
                flat.astype(np.int64),
                np.array(self.parent, dtype=np.int64),
                self.leaf[done],
                self.last[done],
                self.cp.stride,
            )
        return out
