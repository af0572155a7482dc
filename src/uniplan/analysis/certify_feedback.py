"""Universality certificates of feedback plans: exact hitting times from every start.

A feedback plan is not one fixed action sequence: the actions it applies depend on the
bumps, hence on the start. So every start state is simulated on its own (no merging of
trajectories, unlike :func:`uniplan.analysis.certify.certify`) for at most N applied
actions, and the plan is *universal within N* when every start reaches X_G.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from uniplan.analysis._inputs import cell_of, check_count, table_of
from uniplan.analysis.certify import MAX_LENGTH, Certificate, _require_reachable
from uniplan.engine.feedback import hitting_times
from uniplan.errors import InputError
from uniplan.plans.feedback import FeedbackPlan
from uniplan.worlds.problem import goal_mask_of

__all__ = ["certify_feedback"]


def certify_feedback(
    world: Any, goal: Any, plan: FeedbackPlan, length: int, threads: int | None = None
) -> Certificate:
    """Hitting time of X_G from every start state under a feedback plan.

    Parameters
    ----------
    world : DiscreteWorld
    goal : cell, iterable of cells, or boolean mask
        X_G.
    plan : FeedbackPlan
        Read from ``plan.offset``.
    length : int
        N: at most N actions (blocked attempts included) per start.
    threads : int, optional
        Numba threads; the certificate does not depend on it.

    Returns
    -------
    Certificate
        ``hit[x]`` = steps from start x (-1: not within N); no cover times. ``meta``
        holds the plan and ``digits_read_max`` (digits consumed by the slowest start).

    Raises
    ------
    UnreachableGoalError
        When some start cannot reach X_G at all.
    """
    if not isinstance(plan, FeedbackPlan):
        raise InputError(f"plan: expected a FeedbackPlan, got {type(plan).__name__}")
    table = table_of(world)
    length = check_count(length, "length", 1, MAX_LENGTH)
    mask = goal_mask_of(world, goal)
    _require_reachable(world, table, mask)
    hit, digits = hitting_times(table, mask, plan, length, threads)
    return Certificate(
        hit=hit,
        cover=None,
        length=length,
        steps_simulated=int(np.where(hit >= 0, hit, length).sum()),
        synchronized_at=None,
        classes_left=int((hit < 0).sum()),
        world=world,
        meta={
            **plan.to_json(),
            "world": str(getattr(world, "name", "")),
            "digits_read_max": int(digits.max()),
        },
    )


def digit_automaton(table: Any, goal_mask: Any, kind: str) -> np.ndarray:
    """The automaton M that one digit drives under a feedback plan (docs/feedback.md).

    Row x, column u: where the plan stands when it next reads a digit, after reading the
    digit of action u at x; ``n`` (= number of states) for "X_G was entered on the
    way", ``n + 1`` for "runs forever without reading another digit" (bump-run on a
    cycle of unblocked moves). ``bump-skip``: f itself (it skips only repeated bumps,
    which do not move). ``bump-reflect``: f(x, u) if that moves, else f(x, opp(u)).
    ``bump-run``: follow u until it is blocked.
    """
    from uniplan.plans.feedback import FEEDBACK_KINDS, opposite_actions

    if kind not in FEEDBACK_KINDS:
        raise InputError(f"plan: expected one of {', '.join(FEEDBACK_KINDS)}, got {kind!r}")
    f = np.asarray(table, dtype=np.int64)
    goal = np.asarray(goal_mask, dtype=bool)
    n, k = f.shape
    own = np.arange(n)[:, None]
    if kind == "bump-skip":
        out = f.copy()
    elif kind == "bump-reflect":
        out = np.where(f != own, f, f[:, opposite_actions(k)])
    else:
        out = np.empty_like(f)
        for u in range(k):
            out[:, u] = _run_until_blocked(f[:, u], goal)
    out = np.where(goal[np.minimum(out, n - 1)] & (out < n), n, out)
    return out


def _run_until_blocked(step: np.ndarray, goal: np.ndarray) -> np.ndarray:
    """End of the ray x, step[x], step[step[x]], ... (n: X_G entered, n + 1: a cycle)."""
    n = step.size
    end = np.full(n, -1, dtype=np.int64)
    for x in range(n):
        y, t = x, 0
        while True:
            z = int(step[y])
            if z == y:
                end[x] = y
                break
            if goal[z]:
                end[x] = n
                break
            y, t = z, t + 1
            if t > n:
                end[x] = n + 1
                break
    return end


def rich_universality(world: Any, goal: Any, start: Any, kind: str) -> dict[str, Any]:
    """Decide whether the feedback plan ``kind`` reaches X_G from ``start`` for EVERY rich
    digit sequence (every finite word occurs in it), and for SOME rich sequence.

    The plan is the blind plan on :func:`digit_automaton` M; a rich blind plan reaches
    the goal for every rich sequence iff X_G can be reached in M from every state that
    M reaches from the start, and for some rich sequence iff X_G is M-reachable from the
    start at all. ``start=None`` asks the same for every start state at once. Returns
    ``{"every_rich": bool, "some_rich": bool, "trap": cell, "livelock" or None}`` (a
    reachable state from which X_G cannot be reached; "livelock": the plan can run on
    forever without reading a digit).
    """
    table = table_of(world)
    mask = goal_mask_of(world, goal)
    m = digit_automaton(table, mask, kind)
    n = table.shape[0]
    good = _backward(m, n)
    if start is None:
        reach = np.ones(n + 2, dtype=bool)
        reach[n + 1] = bool((m == n + 1).any())
        some = bool((good[:n] | mask).all())
    else:
        x0 = _state_of(world, start)
        if mask[x0]:
            return {"every_rich": True, "some_rich": True, "trap": None}
        reach = _forward(m, x0, n)
        some = bool(good[x0])
    bad = [int(x) for x in np.flatnonzero(reach[:n] & ~good[:n] & ~mask)]
    trap = cell_of(world, bad[0]) if bad else ("livelock" if reach[n + 1] else None)
    return {"every_rich": trap is None, "some_rich": some, "trap": trap}


def _forward(m: np.ndarray, x0: int, n: int) -> np.ndarray:
    seen = np.zeros(n + 2, dtype=bool)
    seen[x0] = True
    todo = [x0]
    while todo:
        x = todo.pop()
        for y in m[x]:
            if not seen[y]:
                seen[y] = True
                if y < n:
                    todo.append(int(y))
    return seen


def _backward(m: np.ndarray, n: int) -> np.ndarray:
    """States of M (and the goal n) from which the goal n can be reached."""
    preds: list[list[int]] = [[] for _ in range(n + 2)]
    for x in range(n):
        for y in set(m[x].tolist()):
            preds[y].append(x)
    good = np.zeros(n + 2, dtype=bool)
    good[n] = True
    todo = [n]
    while todo:
        y = todo.pop()
        for x in preds[y]:
            if not good[x]:
                good[x] = True
                todo.append(x)
    return good


def _state_of(world: Any, cell: Any) -> int:
    """``world.state_of(cell)``, naming the start in the error where the world allows it."""
    try:
        return int(world.state_of(cell, "start"))
    except TypeError:
        return int(world.state_of(cell))
