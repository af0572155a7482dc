"""Universal plans on MiniGrid's own environments.

Two readings of one MiniGrid layout (after ``env.reset(seed=...)``):

* **native actions**: the robot turns left, turns right or moves forward (base-3 digits;
  with closed doors also ``toggle``, base 4). Its state is (cell, heading, open doors),
  still a finite automaton: :func:`native_automaton` compiles exactly MiniGrid's step
  rule for walls, floor, goal, lava (the episode ends there, unrewarded) and unlocked
  doors into a uniplan ``Automaton`` so the fast engine runs it; :func:`run_native`
  drives the real MiniGrid env with the same digits (both give the same step counts,
  which the tests check);
* **absolute moves**: :func:`absolute_gridworld` turns the layout into a ``GridWorld``
  (walls and lava blocked, doors passable) with the paper's moves v_l, v_r, v_u, v_d.

Layouts with objects the automaton does not model (keys, balls, boxes, locked doors) or
without a goal square are refused with :class:`MiniGridSkip`, as are ids that fail to
build (the WFC environments of minigrid 3.2.0 need an extra dependency).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from uniplan.checks import check_int, check_seed
from uniplan.errors import InputError, UniplanError

__all__ = [
    "DEFAULT_ENV_IDS",
    "MiniGridLayout",
    "MiniGridSkip",
    "NativeAutomaton",
    "absolute_gridworld",
    "make_env",
    "native_automaton",
    "random_policy_steps",
    "read_layout",
    "registered_env_ids",
    "run_native",
]

DEFAULT_ENV_IDS = (
    "MiniGrid-Empty-8x8-v0",
    "MiniGrid-Empty-16x16-v0",
    "MiniGrid-FourRooms-v0",
    "MiniGrid-MultiRoom-N2-S4-v0",
    "MiniGrid-MultiRoom-N4-S5-v1",
    "MiniGrid-MultiRoom-N6-v0",
    "MiniGrid-SimpleCrossingS9N1-v0",
    "MiniGrid-SimpleCrossingS9N3-v0",
    "MiniGrid-SimpleCrossingS11N5-v0",
    "MiniGrid-LavaGapS5-v0",
    "MiniGrid-LavaCrossingS9N1-v0",
    "MiniGrid-DoorKey-8x8-v0",
    "MiniGrid-WFC-MazeSimple-v0",
)

# MiniGrid's native action numbers (minigrid.minigrid_env.MiniGridEnv.Actions)
LEFT, RIGHT, FORWARD, TOGGLE = 0, 1, 2, 5
_DIR_TO_VEC = ((1, 0), (0, 1), (-1, 0), (0, -1))  # heading 0 east, 1 south, 2 west, 3 north
_MAX_DOORS = 12
_NO_OPS = (3, 4, 6)  # pickup, drop, done: nothing to pick up or drop in supported layouts
ALL_ACTIONS = (0, 1, 2, 3, 4, 5, 6)


def registered_env_ids() -> list[str]:
    """Every ``MiniGrid-*`` id registered with Gymnasium (after importing minigrid)."""
    import gymnasium as gym

    try:
        import minigrid  # noqa: F401
    except ImportError as exc:
        raise InputError(f"minigrid is not installed (pip install 'uniplan[gym]'): {exc}") from None
    return sorted(k for k in gym.registry if k.startswith("MiniGrid-"))


class MiniGridSkip(UniplanError):
    """A MiniGrid environment that cannot be built or converted (the reason says why)."""


def make_env(env_id: str, seed: int = 0, max_steps: int | None = None) -> Any:
    """``gymnasium.make(env_id)`` reset with ``seed``; failures raise :class:`MiniGridSkip`.

    ``max_steps`` raises MiniGrid's own episode limit (its defaults, e.g. 100 steps in
    FourRooms, would truncate a blind robot long before the goal).
    """
    import gymnasium as gym

    try:
        import minigrid  # noqa: F401  (registers the MiniGrid-* ids)
    except ImportError as exc:
        raise MiniGridSkip(f"{env_id}: minigrid is not installed ({exc})") from None
    if env_id not in gym.registry:
        raise MiniGridSkip(f"{env_id}: not a registered Gymnasium id")
    try:
        env = gym.make(env_id)
        env.reset(seed=seed)
    except Exception as exc:  # any failure of a third-party constructor: skip, keep going
        reason = " ".join(str(exc).split()) or type(exc).__name__
        raise MiniGridSkip(f"{env_id}: failed to build ({type(exc).__name__}: {reason})") from None
    if max_steps is not None:
        env.unwrapped.max_steps = int(max_steps) + 1
    return env


@dataclass(frozen=True)
class MiniGridLayout:
    """A MiniGrid grid reduced to what the automaton needs.

    ``kind[y, x]``: 0 empty/floor, 1 wall, 2 goal, 3 door (unlocked), 4 lava;
    ``doors``: door cells (x, y), in row-major order; ``door_open``: their initial state.
    """

    env_id: str
    kind: np.ndarray
    start: tuple[int, int]
    heading: int
    doors: tuple[tuple[int, int], ...]
    door_open: tuple[bool, ...]

    @property
    def goal_cells(self) -> tuple[tuple[int, int], ...]:
        """The goal squares (``kind == 2``) as cells (x, y), in row-major order."""
        ys, xs = np.nonzero(self.kind == 2)
        return tuple((int(x), int(y)) for x, y in zip(xs, ys, strict=True))

    @property
    def n_native_actions(self) -> int:
        """3 (left, right, forward), or 4 with toggle when the layout has closed doors."""
        return 4 if not all(self.door_open) else 3


def read_layout(env: Any, env_id: str = "") -> MiniGridLayout:
    """Read a reset MiniGrid env's grid; raise :class:`MiniGridSkip` if unsupported."""
    base = env.unwrapped
    env_id = env_id or getattr(getattr(env, "spec", None), "id", "") or type(base).__name__
    width, height = int(base.grid.width), int(base.grid.height)
    kind = np.zeros((height, width), dtype=np.uint8)
    doors, door_open, unsupported = [], [], set()
    for y in range(height):
        for x in range(width):
            obj = base.grid.get(x, y)
            if obj is None or obj.type == "floor":
                continue
            if obj.type == "wall":
                kind[y, x] = 1
            elif obj.type == "goal":
                kind[y, x] = 2
            elif obj.type == "lava":
                kind[y, x] = 4
            elif obj.type == "door" and not obj.is_locked:
                kind[y, x] = 3
                doors.append((x, y))
                door_open.append(bool(obj.is_open))
            else:
                unsupported.add("locked door" if obj.type == "door" else obj.type)
    if unsupported:
        names = ", ".join(sorted(unsupported))
        raise MiniGridSkip(f"{env_id}: contains {names} (not modelled by the automaton)")
    if not (kind == 2).any():
        raise MiniGridSkip(f"{env_id}: no goal square")
    if len(doors) > _MAX_DOORS:
        raise MiniGridSkip(f"{env_id}: {len(doors)} doors (at most {_MAX_DOORS} supported)")
    start = (int(base.agent_pos[0]), int(base.agent_pos[1]))
    return MiniGridLayout(env_id, kind, start, int(base.agent_dir), tuple(doors), tuple(door_open))


def _native_step(layout: MiniGridLayout, door_index: dict, state: tuple, action: int) -> tuple:
    """MiniGrid's step rule on (x, y, heading, open-door mask), for one native action."""
    x, y, heading, mask = state
    if action in _NO_OPS or layout.kind[y, x] == 4:
        return state  # no-ops; on lava the episode has ended: absorbing
    if action == LEFT:
        return (x, y, (heading - 1) % 4, mask)
    if action == RIGHT:
        return (x, y, (heading + 1) % 4, mask)
    dx, dy = _DIR_TO_VEC[heading]
    fx, fy = x + dx, y + dy
    height, width = layout.kind.shape
    if not (0 <= fx < width and 0 <= fy < height):
        return state
    kind = int(layout.kind[fy, fx])
    if action == TOGGLE:
        if kind == 3:
            return (x, y, heading, mask ^ (1 << door_index[(fx, fy)]))
        return state
    passable = kind in (0, 2, 4) or (kind == 3 and mask >> door_index[(fx, fy)] & 1)
    return (fx, fy, heading, mask) if passable else state


class NativeAutomaton(NamedTuple):
    """MiniGrid's native-action dynamics as a uniplan problem.

    ``problem``: an ``Automaton`` on the states (cell, heading, open doors) reachable from
    the start (state 0), whose action u is MiniGrid action ``actions[u]``; its goal set is
    every *terminal* state: on a goal square, or on lava (where MiniGrid ends the episode
    without reward; such states are absorbing). ``deadly[x]``: x is on lava.
    ``safe``: the same automaton with the goal squares only as X_G (its BFS distance
    is the optimum that avoids lava).
    """

    problem: Any
    actions: tuple[int, ...]
    deadly: np.ndarray
    safe: Any


def native_automaton(layout: MiniGridLayout, full: bool = False) -> NativeAutomaton:
    """Compile MiniGrid's step rule on the layout into a :class:`NativeAutomaton`.

    ``full=True`` uses all seven MiniGrid actions (pickup, drop and done change nothing in
    supported layouts), the action set of MiniGrid's usual random agent.
    """
    from uniplan.worlds import Automaton
    from uniplan.worlds.problem import Problem

    native = ALL_ACTIONS if full else (LEFT, RIGHT, FORWARD, TOGGLE)[: layout.n_native_actions]
    door_index = {cell: i for i, cell in enumerate(layout.doors)}
    mask0 = sum(1 << i for i, is_open in enumerate(layout.door_open) if is_open)
    first = (*layout.start, layout.heading, mask0)
    index, rows, queue = {first: 0}, [], deque([first])
    states = [first]
    while queue:
        state = queue.popleft()
        row = []
        for action in native:
            nxt = _native_step(layout, door_index, state, action)
            if nxt not in index:
                index[nxt] = len(states)
                states.append(nxt)
                queue.append(nxt)
            row.append(index[nxt])
        rows.append(row)
    kinds = np.array([layout.kind[y, x] for x, y, _, _ in states])
    goals = [(i,) for i in np.flatnonzero(kinds == 2).tolist()]
    if not goals:
        raise UniplanError(f"{layout.env_id}: the goal is not reachable with native actions")
    terminal = [(i,) for i in np.flatnonzero((kinds == 2) | (kinds == 4)).tolist()]
    world = Automaton(np.asarray(rows, dtype=np.int64), name=f"minigrid-native:{layout.env_id}")
    safe = Problem(world, 0, goals)
    if safe.distance is None:
        raise UniplanError(f"{layout.env_id}: the goal cannot be reached without crossing lava")
    return NativeAutomaton(Problem(world, 0, terminal), native, kinds == 4, safe)


def absolute_gridworld(layout: MiniGridLayout):
    """The layout as a ``GridWorld`` with absolute moves; returns a ``Problem``.

    Walls are blocked; doors are passable (a robot with absolute moves has no toggle);
    lava is blocked (a ``GridWorld`` has no deadly cells: this robot is told where lava is).
    """
    from uniplan.worlds import GridWorld
    from uniplan.worlds.problem import Problem

    world = GridWorld(
        (layout.kind != 1) & (layout.kind != 4), name=f"minigrid-absolute:{layout.env_id}"
    )
    return Problem(world, layout.start, layout.goal_cells)


def run_native(env: Any, actions: np.ndarray, native: tuple[int, ...], seed: int) -> int | None:
    """Drive the real MiniGrid env with plan actions; steps to the goal, or None.

    ``actions[t]`` (0..k-1) is applied as MiniGrid action ``native[actions[t]]``; the env
    is reset with ``seed`` first. None when the actions run out or the episode ends
    without reaching the goal.
    """
    base = env.unwrapped
    env.reset(seed=seed)
    base.max_steps = max(int(base.max_steps), actions.size + 1)
    table = np.asarray(native, dtype=np.int64)[np.asarray(actions, dtype=np.int64)]
    return _steps_to_goal(base, table.tolist())


def random_policy_steps(
    env: Any,
    seed: int,
    max_steps: int,
    native: tuple[int, ...] | None = None,
    action_seed: int | None = None,
) -> int | None:
    """Steps to the goal of a seeded uniform random policy in the real env, or None.

    The env is reset with ``seed`` (the layout); actions are drawn with ``action_seed``
    (default ``seed``): ``native=None`` samples MiniGrid's full ``action_space`` (its
    usual random agent), otherwise uniform over the given native actions.
    """
    max_steps = check_int(max_steps, "max_steps", low=1)
    base = env.unwrapped
    env.reset(seed=seed)
    base.max_steps = max_steps + 1
    action_seed = seed if action_seed is None else check_seed(action_seed, "action_seed")
    if native is None:
        env.action_space.seed(action_seed)
        draw = (int(env.action_space.sample()) for _ in range(max_steps))
    else:
        rng = np.random.default_rng(action_seed)
        draw = iter(np.asarray(native)[rng.integers(0, len(native), max_steps)].tolist())
    return _steps_to_goal(base, draw)


def _steps_to_goal(base: Any, actions: Any) -> int | None:
    """Apply MiniGrid actions until the episode ends: steps if it ended on the goal."""
    for t, action in enumerate(actions, start=1):
        _, reward, terminated, truncated, _ = base.step(action)
        if terminated:
            return t if reward > 0 else None
        if truncated:
            return None
    return None
