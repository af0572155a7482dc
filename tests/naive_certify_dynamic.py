"""A slow, obviously correct decision of ``dynamic:depth=M`` universality (tests only).

States (p, e) as dict keys, successors by the public collision test
(:func:`uniplan.continuous.collision.move_allowed`) and goal test
(:meth:`ContinuousProblem.in_goal`); the reverse graph built explicitly.
"""

from __future__ import annotations

import math
from collections import deque

from uniplan.continuous.collision import move_allowed
from uniplan.continuous.run import lattice_depth


def _sign(a: int) -> int:
    if a < 2:
        return -1 if a == 0 else 1
    return 1 if a % 2 == 0 else -1


def naive_automaton(problem, s0: float, cap: int):
    """(start, successors) of the capped plan: successors[(p, e)] lists, for every letter
    (a, b), the next state or "G"."""
    finest = lattice_depth(problem.world, s0)
    h = math.ldexp(s0, -finest)
    shift = finest - cap
    d = problem.d

    def point(p):
        return tuple(x0 + (pk * 2**shift) * h for x0, pk in zip(problem.start, p, strict=True))

    def successors(p, e):
        out = []
        for a in range(2 * d):
            q = list(p)
            q[a // 2] += _sign(a) * 2 ** (cap - e)
            q = tuple(q)
            if move_allowed(problem, point(p), point(q), problem.collision):
                if problem.in_goal(point(q)):
                    out += ["G", "G"]
                    continue
            else:
                q = p
            out += [(q, max(e - 1, 0)), (q, min(e + 1, cap))]
        return out

    return ((0,) * d, 0), successors, point


def naive_certify(problem, s0: float, cap: int) -> dict:
    """``{"universal", "n_states", "n_trapped", "trapped": set of states}``."""
    start, successors, _ = naive_automaton(problem, s0, cap)
    if problem.in_goal(problem.start):
        return {"universal": True, "n_states": 1, "n_trapped": 0, "trapped": set()}
    seen, order, reverse, into_goal = {start}, deque([start]), {}, set()
    while order:
        state = order.popleft()
        for nxt in successors(*state):
            if nxt == "G":
                into_goal.add(state)
                continue
            reverse.setdefault(nxt, set()).add(state)
            if nxt not in seen:
                seen.add(nxt)
                order.append(nxt)
    good, order = set(into_goal), deque(into_goal)
    while order:
        for prev in reverse.get(order.popleft(), ()):
            if prev not in good:
                good.add(prev)
                order.append(prev)
    trapped = seen - good
    return {
        "universal": not trapped,
        "n_states": len(seen) + (1 if into_goal else 0),
        "n_trapped": len(trapped),
        "trapped": trapped,
    }


def follow(problem, s0: float, cap: int, word) -> tuple:
    """The state the capped plan is in after reading ``word`` (pairs of digits)."""
    start, successors, _ = naive_automaton(problem, s0, cap)
    halve = 2 * problem.d - 1
    state = start
    for i in range(0, len(word), 2):
        nxt = successors(*state)[2 * word[i] + (1 if word[i + 1] == halve else 0)]
        assert nxt != "G", "the word enters X_G"
        state = nxt
    return state
