"""Is the capped dynamic plan universal on a world? An exact answer (convention 14).

With the step size bounded below, ``dynamic:depth=M`` on a problem is a finite
automaton: state (x, e), x on the lattice x_I + p * s0 * 2^-M and e in 0..M the step
exponent (size s0 * 2^-e), letter (direction digit, size digit). A rich sequence
contains every word at an even position (w x w with |x| = 1 puts w at both parities),
so, as in Section 3, the plan reaches X_G for every rich sequence if and only if every
state reachable from (x_I, 0) by paths that avoid X_G can reach X_G.
:func:`certify_dynamic` decides this by a breadth-first search of the reachable states
and a backward search from the states with a letter into X_G, with the engine's own
collision and goal tests (endpoint or segment model), so its verdict is about the very
walk :func:`uniplan.engine.run` executes.

The capped automaton is reversible (docs/universality.md, "Why a trap needs an
unreachable goal"): from every state, a word of size changes with paired moves returns to
the same point at any other exponent (stalling at 0 and at M), and every move is undone
by the opposite move at the same size. So the reached states form one strongly connected
class: the plan is universal exactly when some word reaches X_G from (x_I, 0), a trapped
state exists only when X_G is unreachable (then every reached state is trapped, x_I
first), and universality at depth M implies it at every depth above. The backward
search checks this on every instance rather than assuming it.

It says nothing by itself about the paper's uncapped plan (Fig. 5f), whose exponent is
unbounded; see docs/universality.md.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from uniplan.checks import check_int
from uniplan.continuous import _certify
from uniplan.continuous.plans import DynamicStepPlan
from uniplan.continuous.problem import ContinuousProblem
from uniplan.continuous.run import check_depth_cap, lattice_depth
from uniplan.errors import InputError

__all__ = ["MAX_CERTIFY_STATES", "DynamicCertificate", "certify_dynamic", "state_space_size"]

#: Dense state arrays up to this many (lattice points x (M + 1)) states: one byte each,
#: plus 8 bytes per reached state for the search queues.
MAX_CERTIFY_STATES = 1 << 31
_POPS = 1 << 20  # states expanded per kernel call (progress and Ctrl-C between calls)
_TRAPPED_SHOWN = 20_000


@dataclass(frozen=True)
class DynamicCertificate:
    """The exact verdict of ``dynamic:depth=M`` on one problem.

    ``universal``: every rich sequence reaches X_G. ``n_states``: the states
    (x, e) reachable from (x_I, 0) without entering X_G, start included, plus 1 for X_G
    when some path reaches it. ``n_trapped``: how many of those cannot reach X_G.
    ``counterexample`` (when not universal): the first trapped state in breadth-first
    order, ``{"lattice": p, "position": x, "exponent": e, "step": s0 * 2^-e}`` (by the
    reversibility of the automaton, x_I itself with e = 0). ``trapped_points``: where
    the trapped states lie (a subsample), for the figure.
    """

    universal: bool
    n_states: int
    n_trapped: int
    goal_reachable: bool
    depth: int
    collision: str
    s0: float
    lattice_shape: tuple[int, ...]
    counterexample: dict | None
    trapped_points: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)), repr=False,
                                       compare=False)  # fmt: skip
    """Positions of about 20,000 trapped states at most (every k-th in breadth-first order)."""

    def summary(self) -> str:
        """One line: the verdict, the state count and, if any, the trap."""
        head = f"dynamic:depth={self.depth} ({self.collision} collision): "
        if self.universal:
            return head + f"universal ({self.n_states:,} states, every one reaches X_G)"
        if not self.goal_reachable:
            return head + f"not universal: no word reaches X_G ({self.n_states:,} states)"
        ce = self.counterexample
        where = ", ".join(f"{v:.6g}" for v in ce["position"])
        return head + (
            f"not universal: {self.n_trapped:,} of {self.n_states - 1:,} reachable states "
            f"are trapped, e.g. x = ({where}) with step s0 * 2^-{ce['exponent']}"
        )

    def to_json(self) -> dict:
        """JSON-ready fields (``universal``, ``n_states``, ``counterexample``, ...)."""
        return {
            "plan": f"dynamic:depth={self.depth}",
            "universal": self.universal,
            "n_states": self.n_states,
            "n_trapped": self.n_trapped,
            "goal_reachable": self.goal_reachable,
            "depth": self.depth,
            "collision": self.collision,
            "s0": self.s0,
            "lattice_shape": list(self.lattice_shape),
            "counterexample": self.counterexample,
        }


@dataclass(frozen=True)
class _Lattice:
    """The dense index of the coarse lattice x_I + p * H (H = s0 * 2^-M) over the box."""

    pmin: np.ndarray
    sizes: np.ndarray
    strides: np.ndarray
    ip: np.ndarray
    fp: np.ndarray
    fs: np.ndarray
    geo: object

    @property
    def n_states(self) -> int:
        return int(np.prod(self.sizes, dtype=object)) * (int(self.ip[2]) + 1)


def _lattice(problem: ContinuousProblem, s0: float, cap: int) -> _Lattice:
    world = problem.world
    finest = lattice_depth(world, s0)
    coarse = math.ldexp(s0, -cap)
    pmin, sizes = [], []
    for x0, lo, hi in zip(problem.start, world.lo, world.hi, strict=True):
        first = math.floor((lo - x0) / coarse) - 1  # margins: every free point is inside
        pmin.append(first)
        sizes.append(math.ceil((hi - x0) / coarse) + 1 - first + 1)
    sizes_a = np.array(sizes, dtype=np.int64)
    strides = np.ones(len(sizes), dtype=np.int64)
    for k in range(len(sizes) - 2, -1, -1):
        strides[k] = strides[k + 1] * sizes_a[k + 1]
    r = problem.goal_radius
    return _Lattice(
        pmin=np.array(pmin, dtype=np.int64),
        sizes=sizes_a,
        strides=strides,
        ip=np.array([0 if problem.collision == "endpoint" else 1, finest - cap, cap, finest],
                    dtype=np.int64),
        fp=np.array([problem.start, problem.goal], dtype=np.float64),
        fs=np.array([math.ldexp(s0, -finest), r * r], dtype=np.float64),
        geo=problem.compiled,
    )  # fmt: skip


def state_space_size(problem: ContinuousProblem, plan: DynamicStepPlan) -> int:
    """The dense state count (lattice points of the box) x (M + 1) the search allocates."""
    cap = _capped(problem, plan)
    return _lattice(problem, plan.unit_step(problem.world), cap).n_states


def _capped(problem, plan) -> int:
    if not isinstance(problem, ContinuousProblem):
        raise InputError(f"problem: expected a ContinuousProblem, got {type(problem).__name__}")
    if not isinstance(plan, DynamicStepPlan):
        raise InputError(f"plan: expected dynamic:depth=M, got {getattr(plan, 'kind', plan)!r}")
    if plan.depth is None:
        raise InputError(
            "plan: certification needs a capped dynamic plan, dynamic:depth=M (the "
            "uncapped plan's state space is infinite)"
        )
    return check_depth_cap(problem.world, plan)


def certify_dynamic(
    problem: ContinuousProblem,
    plan: DynamicStepPlan,
    *,
    max_states: int = MAX_CERTIFY_STATES,
    progress: Callable[[int, int], None] | None = None,
) -> DynamicCertificate:
    """Decide whether ``dynamic:depth=M`` reaches X_G for every rich sequence.

    Parameters
    ----------
    problem : ContinuousProblem
        x_I, X_G and the collision model (endpoint or segment).
    plan : DynamicStepPlan
        With ``depth`` = M (the digit source and offset play no part in the verdict).
    max_states : int
        Refuse (before any search) when the dense state space, lattice points of the
        box times M + 1, is larger.
    progress : callable, optional
        ``progress(done, total)`` between kernel calls (states expanded, states known).

    Raises
    ------
    InputError
        Without a cap, with a cap finer than the lattice, or over ``max_states``.
    """
    cap = _capped(problem, plan)
    max_states = check_int(max_states, "max_states", low=1)
    s0 = plan.unit_step(problem.world)
    lat = _lattice(problem, s0, cap)
    shape = tuple(int(v) for v in lat.sizes)
    if lat.n_states > max_states:
        raise InputError(
            f"depth={cap}: {lat.n_states:,} states ({' x '.join(map(str, shape))} lattice "
            f"points x {cap + 1} exponents) exceed the limit {max_states:,}; use a smaller "
            "depth or a larger s0, or raise the limit (--max-states)"
        )
    if problem.in_goal(problem.start):
        return DynamicCertificate(True, 1, 0, True, cap, problem.collision, s0, shape, None)
    mark = np.zeros(lat.n_states, dtype=np.uint8)
    moved = _moved_bits(lat)
    queue, reached = _search_forward(lat, mark, moved, progress)
    good = _search_backward(lat, mark, moved, queue, reached, progress)
    del moved
    goal_reachable = good > 0
    trapped = reached - good
    counterexample, points = None, np.zeros((0, problem.d))
    if trapped:  # in breadth-first order, so the first is the counterexample
        states = queue[:reached][(mark[queue[:reached]] & _certify.GOOD) == 0]
        counterexample = _counterexample(lat, int(states[0]), s0)
        points = _positions(lat, s0, states[:: max(1, len(states) // _TRAPPED_SHOWN)])
    n_states = reached + int(goal_reachable)
    return DynamicCertificate(
        trapped == 0, n_states, trapped, goal_reachable, cap, problem.collision, s0, shape,
        counterexample, points,
    )  # fmt: skip


def _start_state(lat: _Lattice) -> int:
    flat = int(np.dot(-lat.pmin, lat.strides))
    return flat * (int(lat.ip[2]) + 1)


def _args(lat: _Lattice) -> tuple:
    return (lat.geo, lat.fp, lat.fs, lat.ip, lat.pmin, lat.sizes, lat.strides)


def _grown(queue: np.ndarray, needed: int) -> np.ndarray:
    bigger = np.empty(max(2 * queue.shape[0], needed), dtype=queue.dtype)
    bigger[: queue.shape[0]] = queue
    return bigger


def _moved_bits(lat: _Lattice) -> np.ndarray:
    return np.zeros((lat.n_states, (2 * lat.pmin.shape[0] + 7) // 8), dtype=np.uint8)


def _search_forward(lat: _Lattice, mark, moved, progress):
    """(queue, reached count): every state reachable from (x_I, 0) avoiding X_G, in
    breadth-first order."""
    d = lat.pmin.shape[0]
    queue = np.empty(1 << 16, dtype=np.int64)
    start = _start_state(lat)
    queue[0] = start
    mark[start] |= _certify.REACHED
    head, tail = 0, 1
    while head < tail:
        if tail + 4 * d > queue.shape[0]:
            queue = _grown(queue, tail + 4 * d)
        head, tail = _certify.forward(*_args(lat), mark, moved, queue, head, tail, _POPS)
        if progress is not None:
            progress(head, tail)
    return queue, tail


def _search_backward(lat: _Lattice, mark, moved, queue, reached: int, progress) -> int:
    """Mark every reached state (``queue[:reached]``) from which some word enters X_G,
    starting from those with a letter into X_G; returns their count."""
    reached_states = queue[:reached]
    seeds = reached_states[(mark[reached_states] & _certify.ENTERS_GOAL) != 0]
    mark[seeds] |= _certify.GOOD
    queue = np.empty(max(reached, 1), dtype=np.int64)
    queue[: seeds.size] = seeds
    head, tail = 0, int(seeds.size)
    args = (lat.ip, lat.pmin, lat.sizes, lat.strides, mark, moved)
    while head < tail:
        head, tail = _certify.backward(*args, queue, head, tail, _POPS)
        if progress is not None:
            progress(reached + head, 2 * reached)
    return tail


def _lattice_points(lat: _Lattice, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(p, e): the coarse lattice points (n, d) and exponents of states (the kernels'
    ``flat(p) * (M + 1) + e``)."""
    m1 = int(lat.ip[2]) + 1
    flat = states // m1
    p = np.empty((states.shape[0], lat.pmin.shape[0]), dtype=np.int64)
    for k in range(lat.pmin.shape[0] - 1, -1, -1):
        p[:, k] = flat % lat.sizes[k] + lat.pmin[k]
        flat = flat // lat.sizes[k]
    return p, states % m1


def _positions(lat: _Lattice, s0: float, states: np.ndarray) -> np.ndarray:
    """Points x_I + (p << shift) * h of states (the engine's formula, coordinate-wise)."""
    p, _ = _lattice_points(lat, states)
    fine = (p * (1 << int(lat.ip[1]))).astype(np.float64)
    return lat.fp[0][None, :] + fine * lat.fs[0]


def _counterexample(lat: _Lattice, state: int, s0: float) -> dict:
    """A trapped state: its lattice point p, position x, exponent e and step s0 * 2^-e."""
    states = np.array([state], dtype=np.int64)
    p, exponent = _lattice_points(lat, states)
    return {
        "lattice": [int(v) for v in p[0]],
        "position": _positions(lat, s0, states)[0].tolist(),
        "exponent": int(exponent[0]),
        "step": math.ldexp(s0, -int(exponent[0])),
    }
