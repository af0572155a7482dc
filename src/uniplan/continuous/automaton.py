"""The capped dynamic plan on a world as a finite automaton (convention 14).

With the step size bounded below, ``dynamic:depth=M`` on a problem is a finite
automaton: state (x, e), x on the lattice x_I + p * s0 * 2^-M and e in 0..M the step
exponent (size s0 * 2^-e), letter (direction digit, size digit: 2d - 1 halves,
min(e + 1, M); any other doubles, max(e - 1, 0)). :func:`explore_capped_dynamic` finds
every state reachable from (x_I, 0) by paths that avoid X_G, testing each move once with
the engine's own collision and goal tests (endpoint or segment model, on the engine's
fine lattice), so the automaton is the walk :func:`uniplan.engine.run` executes, bit for
bit. :func:`uniplan.analysis.certify_dynamic` decides universality on it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from uniplan.checks import check_int
from uniplan.continuous import _certify, _kernels
from uniplan.continuous.geometry import flat_strides
from uniplan.continuous.plans import DynamicStepPlan
from uniplan.continuous.problem import ContinuousProblem
from uniplan.continuous.run import check_problem, lattice_depth
from uniplan.errors import InputError

__all__ = ["ENTERS_GOAL", "REACHED", "CappedDynamicAutomaton", "explore_capped_dynamic",
           "state_space_size"]  # fmt: skip

#: Bits of :attr:`CappedDynamicAutomaton.mark`: reached from (x_I, 0) avoiding X_G;
#: some letter enters X_G. Bits 4 and up are free for the analyses.
REACHED, ENTERS_GOAL = _certify.REACHED, _certify.ENTERS_GOAL
_POPS = 1 << 20  # states expanded per kernel call (progress and Ctrl-C between calls)


@dataclass(frozen=True)
class CappedDynamicAutomaton:
    """The states of ``dynamic:depth=M`` reachable from (x_I, 0) while avoiding X_G.

    A state's index is ``flat(p) * (M + 1) + e``, with flat(p) = sum_k (p_k - pmin_k)
    strides_k over the dense box of coarse lattice points (``sizes`` per axis); the
    point is x_I + (p << shift) * h, h the engine's lattice unit. ``mark`` uint8[n]: bit
    :data:`REACHED`, bit :data:`ENTERS_GOAL`. ``moved`` uint8[n, ceil(2d / 8)]: bit a
    set when the move of digit a is made and stays out of X_G. ``order``: the reached
    states in breadth-first order, (x_I, 0) first. ``signs`` int64[2d]: the sign of
    digit a's direction on axis a // 2 (convention 9).
    """

    depth: int
    s0: float
    shift: int
    h: float
    start: np.ndarray
    pmin: np.ndarray
    sizes: np.ndarray
    strides: np.ndarray
    mark: np.ndarray
    moved: np.ndarray
    order: np.ndarray
    signs: np.ndarray

    @property
    def lattice_shape(self) -> tuple[int, ...]:
        """Coarse lattice points of the dense box per axis."""
        return tuple(int(v) for v in self.sizes)


def state_space_size(problem: ContinuousProblem, plan: DynamicStepPlan) -> int:
    """The dense state count (lattice points of the box) x (M + 1) the search allocates."""
    cap = _capped(problem, plan)
    return _dense_states(_layout(problem, plan.unit_step(problem.world), cap)[1], cap)


def explore_capped_dynamic(
    problem: ContinuousProblem,
    plan: DynamicStepPlan,
    *,
    max_states: int,
    progress: Callable[[int, int], None] | None = None,
) -> CappedDynamicAutomaton:
    """Breadth-first search of the states of ``dynamic:depth=M`` from (x_I, 0).

    Raises :class:`~uniplan.errors.InputError` without a cap, with a cap finer than the
    lattice, or (before any search) when the dense state space exceeds ``max_states``.
    ``progress(done, total)`` is called between kernel calls. With x_I in X_G nothing
    is explored (``order`` and ``mark`` are empty).
    """
    cap = _capped(problem, plan)
    max_states = check_int(max_states, "max_states", low=1)
    s0 = plan.unit_step(problem.world)
    pmin, sizes = _layout(problem, s0, cap)
    n_states = _dense_states(sizes, cap)
    if n_states > max_states:
        raise InputError(
            f"depth={cap}: {n_states:,} states ({' x '.join(map(str, sizes))} lattice "
            f"points x {cap + 1} exponents) exceed the limit {max_states:,}; use a smaller "
            "depth or a larger s0, or raise the limit (--max-states)"
        )
    strides = flat_strides(sizes)
    finest = lattice_depth(problem.world, s0)
    r = problem.goal_radius
    args = (
        problem.compiled,
        np.array([problem.start, problem.goal], dtype=np.float64),
        np.array([math.ldexp(s0, -finest), r * r], dtype=np.float64),
        np.array([0 if problem.collision == "endpoint" else 1, finest - cap, cap, finest],
                 dtype=np.int64),
        pmin, strides,
    )  # fmt: skip
    n_states = 0 if problem.in_goal(problem.start) else n_states  # nothing to explore
    mark = np.zeros(n_states, dtype=np.uint8)
    moved = np.zeros((n_states, (2 * problem.d + 7) // 8), dtype=np.uint8)
    order = np.zeros(0, dtype=np.int64)
    if n_states:
        order = _search(args, mark, moved, int(np.dot(-pmin, strides)) * (cap + 1), progress)
    signs = np.array([_kernels._sign(a) for a in range(2 * problem.d)], dtype=np.int64)
    return CappedDynamicAutomaton(
        cap, s0, finest - cap, float(args[2][0]), args[1][0], pmin, sizes, strides, mark,
        moved, order, signs,
    )  # fmt: skip


def _layout(problem: ContinuousProblem, s0: float, cap: int) -> tuple[np.ndarray, np.ndarray]:
    """(pmin, sizes): the dense box of coarse lattice points x_I + p * s0 * 2^-M."""
    coarse = math.ldexp(s0, -cap)
    pmin, sizes = [], []
    for x0, lo, hi in zip(problem.start, problem.world.lo, problem.world.hi, strict=True):
        first = math.floor((lo - x0) / coarse) - 1  # margins: every free point is inside
        pmin.append(first)
        sizes.append(math.ceil((hi - x0) / coarse) + 1 - first + 1)
    return np.array(pmin, dtype=np.int64), np.array(sizes, dtype=np.int64)


def _dense_states(sizes: np.ndarray, cap: int) -> int:
    return math.prod(int(v) for v in sizes) * (cap + 1)


def _capped(problem, plan) -> int:
    if not isinstance(plan, DynamicStepPlan):
        raise InputError(f"plan: expected dynamic:depth=M, got {getattr(plan, 'kind', plan)!r}")
    if plan.depth is None:
        raise InputError(
            "plan: certification needs a capped dynamic plan, dynamic:depth=M (the "
            "uncapped plan's state space is infinite)"
        )
    return check_problem(problem, plan)


def _search(args, mark, moved, start: int, progress) -> np.ndarray:
    """The reached states in breadth-first order (marking ``mark`` and ``moved``)."""
    d = args[4].shape[0]
    queue = np.empty(1 << 16, dtype=np.int64)
    queue[0] = start
    mark[start] |= REACHED
    head, tail = 0, 1
    while head < tail:
        if tail + 4 * d > queue.shape[0]:
            bigger = np.empty(max(2 * queue.shape[0], tail + 4 * d), dtype=queue.dtype)
            bigger[: queue.shape[0]] = queue
            queue = bigger
        head, tail = _certify.forward(*args, mark, moved, queue, head, tail, _POPS)
        if progress is not None:
            progress(head, tail)
    return queue[:tail]
