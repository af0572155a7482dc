"""Universality certificates: does a finite plan prefix solve a world from every start?

For a world (X, U, f), a goal set X_G and the first N actions u_1 .. u_N of a plan, we
compute exactly, for every start x_I in X,

* the hitting time: the first step t with x_I . u_1..u_t in X_G (0 when x_I is in X_G);
* the cover time: the first step by which every state of X has been visited.

The prefix is *universal* for the world when every start hits X_G within N steps, and
*covering* when every start covers X within N steps.

Algorithm (all starts at once, with merging). Two trajectories that stand on the same
state at the same step coincide forever after. We keep one *class* per distinct current
state (the classes collapse quickly: a plan synchronizes the world after a few thousand
steps on a 100x100 grid), and per class a linked list of the starts that have not yet
hit X_G: when the class steps into X_G, they all get the current step. The cost is one
table load per class and step instead of per start.

Cover times need each start's own visited set, which differ between starts of one
class. The starts are the leaves of a binary *merge tree*: when two classes meet, a new
node joins their roots. Each node stores the bit set of states visited by every start
below it (the intersection). When a class visits state z, we descend from its root only
into subtrees whose bit set lacks z, mark z there, and count it for each leaf reached;
a leaf's count reaching |X| gives its cover time. Every (node, state) pair is marked at
most once, so cover times cost O(|X|^2) bit operations overall (the tree has at most
2|X| nodes; 12 MB of bits for 7000 states), on top of the per-step work.
"""

from __future__ import annotations

import enum
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from uniplan.analysis import _certify_kernels as ck
from uniplan.analysis._inputs import (
    action_chunks,
    cell_of,
    check_count,
    plan_meta,
    table_of,
)
from uniplan.errors import UnreachableGoalError
from uniplan.worlds.problem import goal_mask_of
from uniplan.worlds.search import bfs_distances_to

__all__ = ["MAX_COVER_STATES", "MAX_LENGTH", "Certificate", "CertificateOutcome", "certify"]

#: Largest prefix length accepted.
MAX_LENGTH = 10**11
#: Cover times are tracked up to this many states (2|X|^2 bits of merge-tree memory).
MAX_COVER_STATES = 20_000


class CertificateOutcome(enum.StrEnum):
    """Whether the prefix solves the world from every start."""

    UNIVERSAL = "universal"
    NOT_UNIVERSAL = "not_universal"
    INTERRUPTED = "interrupted"  # stopped before every start was decided


@dataclass(frozen=True)
class Certificate:
    """Exact hitting and cover times of a plan prefix from every start state.

    Attributes
    ----------
    hit : numpy.ndarray
        Hitting time of X_G per start state (int64, -1 when not within the prefix).
    cover : numpy.ndarray or None
        Cover time of X per start (-1 when not within the prefix); None when not tracked.
    length : int
        N, the prefix length.
    steps_simulated : int
        Steps actually simulated (the run stops once every start is decided).
    synchronized_at : int or None
        First step at which all trajectories had merged (the prefix up to there is a
        synchronizing word), if that happened within the simulated steps.
    merge_profile : dict
        Step 2^j -> number of distinct current states of the |X| trajectories.
    """

    hit: np.ndarray = field(repr=False)
    cover: np.ndarray | None = field(repr=False)
    length: int
    steps_simulated: int
    synchronized_at: int | None
    classes_left: int
    world: Any = field(repr=False)
    meta: dict = field(default_factory=dict)
    interrupted: bool = False
    merge_profile: dict = field(default_factory=dict)  # step 2^j -> live classes

    @property
    def universal(self) -> bool:
        """Every start hits X_G within N steps (False for an interrupted, undecided run)."""
        return bool((self.hit >= 0).all())

    @property
    def outcome(self) -> CertificateOutcome:
        """UNIVERSAL, NOT_UNIVERSAL, or INTERRUPTED (undecided)."""
        if self.universal:
            return CertificateOutcome.UNIVERSAL
        if self.interrupted:
            return CertificateOutcome.INTERRUPTED
        return CertificateOutcome.NOT_UNIVERSAL

    @property
    def covering(self) -> bool | None:
        """Every start visits all of X within N steps (None when not tracked)."""
        return None if self.cover is None else bool((self.cover >= 0).all())

    def _worst(self, times: np.ndarray) -> tuple[int, int | None]:
        missing = np.flatnonzero(times < 0)
        if missing.size:
            return int(missing[0]), None
        s = int(np.argmax(times))
        return s, int(times[s])

    def summary(self) -> str:
        """One human line."""
        data = self.to_json()
        text = (
            f"{self.outcome.value}: {data['n_reached']}/{data['n_starts']} starts reach the goal "
            f"within {self.length} steps; worst start {data['worst_start']}"
        )
        if self.universal:
            text += f" ({data['worst_hit']} steps), mean {data['mean_hit']:.1f}"
        if self.cover is not None:
            text += f"; covering: {self.covering}"
        return text

    def to_csv(self, path: str | Path) -> Path:
        """Write one row per start: its cell, hitting time and cover time (-1 = never)."""
        path = Path(path)
        cover = self.cover if self.cover is not None else np.full_like(self.hit, -1)
        with path.open("w", encoding="utf-8") as out:
            out.write("start,hit,cover\n")
            for s in range(self.hit.size):
                cell = cell_of(self.world, s)
                label = ",".join(map(str, cell)) if isinstance(cell, list) else str(cell)
                out.write(f'"{label}",{int(self.hit[s])},{int(cover[s])}\n')
        return path

    def to_json(self) -> dict[str, Any]:
        """JSON keys of ``uniplan certify`` (docs/conventions.md, interfaces)."""
        worst, worst_hit = self._worst(self.hit)
        reached = self.hit[self.hit >= 0]
        out: dict[str, Any] = {
            "universal": self.universal,
            "outcome": self.outcome.value,
            "worst_start": cell_of(self.world, worst),
            "worst_hit": worst_hit,
            "mean_hit": float(reached.mean()) if reached.size else None,
            "median_hit": float(np.median(reached)) if reached.size else None,
            "n_starts": int(self.hit.size),
            "n_reached": int(reached.size),
            "length": self.length,
            "steps_simulated": self.steps_simulated,
            "synchronized_at": self.synchronized_at,
            "classes_left": self.classes_left,
            "interrupted": self.interrupted,
            "classes_at": {str(k): v for k, v in self.merge_profile.items()},
        }
        out.update(self._cover_json())
        out.update(self.meta)
        return out

    def _cover_json(self) -> dict[str, Any]:
        if self.cover is None:
            return {"covering": None, "cover_worst": None, "cover_worst_start": None}
        worst, worst_cover = self._worst(self.cover)
        covered = self.cover[self.cover >= 0]
        return {
            "covering": self.covering,
            "cover_worst": worst_cover,
            "cover_worst_start": cell_of(self.world, worst),
            "cover_mean": float(covered.mean()) if covered.size else None,
            "n_covered": int(covered.size),
        }


def certify(
    world: Any,
    goal: Any,
    plan: Any,
    length: int,
    *,
    cover: bool | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> Certificate:
    """Hitting and cover times of the prefix u_1..u_N of ``plan`` from every start.

    Parameters
    ----------
    world : DiscreteWorld
    goal : cell, iterable of cells, or boolean mask
        X_G.
    plan : object with ``actions(start, count, n_actions)``
        E.g. :class:`uniplan.plans.RichPlan`.
    length : int
        N, 1 <= N <= ``MAX_LENGTH``.
    cover : bool, optional
        Track cover times (default: when |X| <= ``MAX_COVER_STATES``).
    progress : callable, optional
        ``progress(steps_done, length)`` after each chunk of actions.

    Raises
    ------
    UnreachableGoalError
        When some start cannot reach X_G at all (no prefix can be universal).
    """
    table = table_of(world)
    n = table.shape[0]
    length = check_count(length, "length", 1, MAX_LENGTH)
    mask = goal_mask_of(world, goal)
    _require_reachable(world, table, mask)
    track_cover = (n <= MAX_COVER_STATES) if cover is None else bool(cover)
    state = _initial_state(n, mask, track_cover)
    interrupted = _simulate(table, mask, plan, length, state, track_cover, progress)
    per_start, per_class, alive, counters = state[0], state[1], state[2], state[6]
    if track_cover and counters[ck.SYNC_AT] >= 0:
        ck.resolve_cover(per_start, state[4], state[8], per_class[ck.ROOT, alive[1]])
    sync_at = 0 if n == 1 else int(counters[ck.SYNC_AT])
    return Certificate(
        hit=per_start[ck.HIT].copy(),
        cover=per_start[ck.COVER].copy() if track_cover else None,
        length=length,
        steps_simulated=int(counters[ck.STEP]),
        synchronized_at=sync_at if sync_at >= 0 else None,
        classes_left=int(alive[0]),
        world=world,
        meta={**plan_meta(plan), "world": str(getattr(world, "name", ""))},
        interrupted=interrupted,
        merge_profile=_profile(state[7], n),
    )


def _profile(profile: np.ndarray, n: int) -> dict[int, int]:
    """Live classes (distinct current states of the |X| trajectories) at steps 2^j."""
    out = {0: n}
    out.update({1 << j: int(c) for j, c in enumerate(profile) if c >= 0})
    return out


def _simulate(table, mask, plan, length, state, track_cover, progress) -> bool:
    """Feed the prefix chunk by chunk; returns True when interrupted (Ctrl-C).

    On interruption the state stays consistent (a chunk is applied whole by the kernel,
    which records the last step it simulated), so the partial certificate is exact for
    the steps simulated.
    """
    counters = state[6]
    if counters[ck.N_PENDING] == 0 and (not track_cover or counters[ck.N_UNCOVERED] == 0):
        return False
    try:
        for t0, actions in action_chunks(plan, length, table.shape[1]):
            used = ck.certify_chunk(table, mask, actions, t0, state, track_cover)
            if progress is not None:
                progress(t0 + used, length)
            if used < actions.size:
                break
    except KeyboardInterrupt:
        return True
    return False


def _require_reachable(world: Any, table: np.ndarray, mask: np.ndarray) -> None:
    ok = bfs_distances_to(table, mask) >= 0
    if not ok.all():
        bad = np.flatnonzero(~ok)
        raise UnreachableGoalError(
            f"goal is unreachable from {bad.size} of {ok.size} states, e.g. "
            f"{cell_of(world, int(bad[0]))}: no prefix can be universal"
        )


def _initial_state(n: int, mask: np.ndarray, track_cover: bool) -> tuple:
    """Step 0: every start is its own class, standing on itself."""
    starts = np.arange(n, dtype=np.int64)
    per_start = np.full((4, n), -1, dtype=np.int64)
    per_start[ck.HIT, mask] = 0
    per_start[ck.MISSING] = n - 1
    if n == 1:
        per_start[ck.COVER] = 0
    per_class = np.empty((4, n), dtype=np.int64)
    per_class[ck.STATE] = starts
    per_class[ck.ROOT] = starts
    pending = np.where(mask, -1, starts)
    per_class[ck.HEAD] = pending
    per_class[ck.TAIL] = pending
    alive = np.concatenate([[n], starts]).astype(np.int64)
    n_nodes = 2 * n if track_cover else 1
    nodes = np.full((3, n_nodes), -1, dtype=np.int64)
    words = (n + 63) // 64 if track_cover else 1
    bits = np.zeros((n_nodes, words), dtype=np.uint64)
    if track_cover:
        bits[starts, starts >> 6] = np.left_shift(np.uint64(1), (starts & 63).astype(np.uint64))
    owner = np.full((2, n), -1, dtype=np.int64)
    counters = np.array([n, int((~mask).sum()), n if n > 1 else 0, -1, 0, 0], dtype=np.int64)
    profile = np.full(64, -1, dtype=np.int64)
    first = np.full(n, -1, dtype=np.int64)
    return (per_start, per_class, alive, nodes, bits, owner, counters, profile, first)
