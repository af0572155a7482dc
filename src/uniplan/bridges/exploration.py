"""Universal plans as the exploration phase of tabular reinforcement learning.

The paper's conclusion calls universal plans "valuable for machine learning, especially
in exploration phases of reinforcement learning". This module measures that claim on
Gymnasium environments with a ``Discrete`` action space whose state is tabular
(toy-text ``FrozenLake``/``CliffWalking``, whose observation is the state index, and
MiniGrid, whose state is read off the env: agent cell, heading, carried object, door
states). Three behaviour policies (*methods*) are compared:

* ``plan``: the universal plan (:class:`uniplan.bridges.policy.UniversalPlanPolicy`) in
  base k = number of actions, trial i reading digits from offset i * spacing; blind, it
  keeps reading the same digit stream across episode resets;
* ``random``: uniform random actions (numpy PCG64 seeded ``[seed, i, 1]``);
* ``epsilon-greedy``: epsilon-greedy on the Q-table being learned, which starts at zero
  for every trial (ties broken uniformly at random; PCG64 seeded ``[seed, i, 2]``).

Trial i is one *stream* of ``total_steps`` environment steps: the env is reset with
seed ``seed + i`` (the same layout for every episode of the trial), an episode ends when
the env terminates or truncates or after ``episode_steps`` steps, then the env is reset
and the stream goes on. Along the stream tabular Q-learning (step size alpha, discount
gamma, zero start) learns from every transition, off-policy for ``plan`` and
``random``. Measured per trial (docs/bridges.md):

* whether the first episode reaches the goal (success within the episode budget) and
  the steps to the first success over the stream (episodes reset in between);
* coverage: distinct states seen after t steps, at geometric checkpoints;
* the exploration phase of Q-learning: after every episode whose updates changed the
  Q-table, the greedy policy (argmax, lowest action on ties) is rolled out on a separate
  copy of the env for at most ``episode_steps`` steps; the total stream steps and
  episodes when it first reaches the goal.

MiniGrid's observation (the agent's rendered partial view) is never read by these
tabular methods, so :func:`explore_task` switches its rendering off
(:func:`skip_observations`: the dynamics are untouched, which the tests check; it makes
MiniGrid's step about 30 times faster).

"Goal" means the episode terminated with a positive reward (FrozenLake, MiniGrid; a
FrozenLake hole or MiniGrid lava terminates with reward 0: a failure); CliffWalking
terminates only at its goal (reward -1), so there termination is success. Gymnasium
and minigrid are imported inside the functions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from uniplan.bridges.minigrid_bench import median_steps
from uniplan.bridges.policy import UniversalPlanPolicy, discrete_action_count
from uniplan.bridges.rl_envs import (
    StateReader,
    goal_rule,
    is_minigrid,
    make_task_env,
    parse_env_spec,
    skip_observations,
)
from uniplan.checks import check_int, check_real, check_seed
from uniplan.errors import InputError
from uniplan.limits import DEFAULT_SPACING

__all__ = [
    "DEFAULT_TASKS",
    "METHODS",
    "ExploreConfig",
    "MethodResult",
    "TaskResult",
    "TrialResult",
    "checkpoints",
    "explore_task",
    "make_task_env",
    "parse_env_spec",
    "run_trial",
    "skip_observations",
    "wilson_interval",
]

DEFAULT_TASKS = (
    "FrozenLake-v1:is_slippery=false",
    "FrozenLake-v1:is_slippery=false:map_name=8x8",
    "CliffWalking-v1",
    "MiniGrid-Empty-8x8-v0",
    "MiniGrid-FourRooms-v0",
    "MiniGrid-DoorKey-5x5-v0",
    "MiniGrid-MultiRoom-N2-S4-v0",
)
METHODS = ("plan", "random", "epsilon-greedy")


@dataclass(frozen=True)
class ExploreConfig:
    """Parameters of :func:`explore_task` (validated on construction)."""

    source: str = "pi"
    trials: int = 10
    episode_steps: int = 500
    total_steps: int = 5000
    spacing: int = DEFAULT_SPACING
    seed: int = 0
    epsilon: float = 0.1
    alpha: float = 0.5
    gamma: float = 0.99
    n_checkpoints: int = 12
    methods: tuple[str, ...] = METHODS

    def __post_init__(self) -> None:
        for name, low in (("trials", 1), ("episode_steps", 1), ("total_steps", 1)):
            check_int(getattr(self, name), name, low=low)
        check_int(self.spacing, "spacing", low=0)
        check_seed(self.seed)
        check_int(self.n_checkpoints, "n_checkpoints", low=1)
        for name, low_open in (("epsilon", False), ("alpha", True), ("gamma", False)):
            check_real(getattr(self, name), name, low=0.0, high=1.0, low_open=low_open)
        unknown = [m for m in self.methods if m not in METHODS]
        if unknown or not self.methods:
            raise InputError(f"methods: expected some of {', '.join(METHODS)}, got {unknown}")
        from uniplan.digits import get_source

        get_source(self.source)  # an unknown source fails now, as one line


class _QTable:
    """Tabular Q-learning with a zero start: Q(s, a) += alpha (target - Q(s, a))."""

    def __init__(self, k: int, alpha: float, gamma: float) -> None:
        self.k, self.alpha, self.gamma = k, alpha, gamma
        self.q: dict[Any, np.ndarray] = {}
        self.changed = False

    def row(self, state: Any) -> np.ndarray:
        row = self.q.get(state)
        if row is None:
            row = self.q[state] = np.zeros(self.k)
        return row

    def update(self, s: Any, a: int, r: float, s2: Any, terminal: bool) -> None:
        target = r if terminal else r + self.gamma * float(self.row(s2).max())
        row = self.row(s)
        delta = self.alpha * (target - row[a])
        if delta != 0.0:
            row[a] += delta
            self.changed = True

    def greedy(self, state: Any) -> int:
        row = self.q.get(state)
        return 0 if row is None else int(np.argmax(row))


class _Behaviour:
    """The method's action choice for trial ``trial`` (see the module docstring)."""

    def __init__(self, method: str, config: ExploreConfig, k: int, trial: int, q: _QTable):
        self.method, self.k, self.q, self.epsilon = method, k, q, config.epsilon
        if method == "plan":
            self.plan = UniversalPlanPolicy(config.source, k, offset=trial * config.spacing)
        tag = 1 if method == "random" else 2
        self.rng = np.random.default_rng([config.seed, trial, tag])
        self._draws = np.empty(0)
        self._next = 0

    def _uniform(self) -> float:
        if self._next >= self._draws.size:
            self._draws, self._next = self.rng.random(4096), 0
        self._next += 1
        return float(self._draws[self._next - 1])

    def act(self, state: Any) -> int:
        if self.method == "plan":
            return self.plan()
        if self.method == "random" or self._uniform() < self.epsilon:
            return min(int(self._uniform() * self.k), self.k - 1)
        row = self.q.row(state)
        best = np.flatnonzero(row == row.max())
        return int(best[min(int(self._uniform() * best.size), best.size - 1)])


@dataclass(frozen=True)
class TrialResult:
    """One trial's stream (steps count environment steps, convention 4)."""

    first_episode_success: bool
    first_success: int | None  # stream steps to the first goal (None: never)
    solved_steps: int | None  # stream steps when the greedy policy first reached the goal
    solved_episodes: int | None
    coverage: tuple[int, ...]  # distinct states after each checkpoint's steps


def checkpoints(total_steps: int, n: int) -> tuple[int, ...]:
    """About n geometric step counts from 10 (or 1) to ``total_steps``, distinct."""
    low = min(10, total_steps)
    points = np.geomspace(low, total_steps, n) if n > 1 else np.array([total_steps])
    return tuple(sorted({round(float(p)) for p in points} | {total_steps}))


def run_trial(env: Any, eval_env: Any, spec: str, method: str, config: ExploreConfig, trial: int):
    """Trial ``trial`` (0-based) of ``method`` on ``env``: a :class:`TrialResult`."""
    base, eval_base = env.unwrapped, eval_env.unwrapped
    k, start = discrete_action_count(env.action_space)
    if is_minigrid(base):
        base.max_steps = eval_base.max_steps = config.episode_steps + 1
    goal = goal_rule(parse_env_spec(spec)[0])
    q = _QTable(k, config.alpha, config.gamma)
    behaviour = _Behaviour(method, config, k, trial, q)
    reader, env_seed = StateReader(base), config.seed + trial
    marks, coverage = checkpoints(config.total_steps, config.n_checkpoints), []
    state = reader.after_reset(base.reset(seed=env_seed)[0])
    seen, first_episode, first_success, solved = {state}, None, None, (None, None)
    episode, episode_t = 1, 0
    for t in range(1, config.total_steps + 1):
        action = behaviour.act(state)
        obs, reward, terminated, truncated, _ = base.step(action + start)
        episode_t += 1
        nxt = reader(obs)
        success = goal(terminated, reward)
        q.update(state, action, float(reward), nxt, terminated)
        seen.add(nxt)
        if t == marks[len(coverage)]:
            coverage.append(len(seen))
        if success and first_success is None:
            first_success = t
        if not (terminated or truncated or episode_t >= config.episode_steps):
            state = nxt
            continue
        if first_episode is None:
            first_episode = success
        if solved[0] is None and q.changed:
            q.changed = False
            if _greedy_solves(eval_env, q, goal, env_seed, config.episode_steps, start):
                solved = (t, episode)
        episode, episode_t = episode + 1, 0
        state = reader.after_reset(base.reset(seed=env_seed)[0])
    return TrialResult(bool(first_episode), first_success, solved[0], solved[1], tuple(coverage))


def _greedy_solves(eval_env: Any, q: _QTable, goal, seed: int, budget: int, start: int) -> bool:
    """Roll the greedy policy out on the evaluation env: does it reach the goal?"""
    base = eval_env.unwrapped
    reader = StateReader(base)
    state = reader.after_reset(base.reset(seed=seed)[0])
    for _ in range(budget):
        obs, reward, terminated, truncated, _ = base.step(q.greedy(state) + start)
        if terminated or truncated:
            return bool(goal(terminated, reward))
        state = reader(obs)
    return False


def wilson_interval(successes: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """95% Wilson score interval of a binomial share."""
    if n == 0:
        return (math.nan, math.nan)
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (max(0.0, centre - half), min(1.0, centre + half))


@dataclass(frozen=True)
class MethodResult:
    """All trials of one method on one task, with the summaries of docs/bridges.md."""

    method: str
    trials: tuple[TrialResult, ...] = field(repr=False)

    @property
    def success_share(self) -> float:
        """Share of trials whose first episode reached the goal."""
        return sum(t.first_episode_success for t in self.trials) / len(self.trials)

    @property
    def success_ci(self) -> tuple[float, float]:
        """95% Wilson interval of :attr:`success_share`."""
        return wilson_interval(sum(t.first_episode_success for t in self.trials), len(self.trials))

    def median(self, attribute: str) -> float | None:
        """Median of a per-trial count, trials without one counting as inf."""
        return median_steps([getattr(t, attribute) for t in self.trials])

    def found(self, attribute: str) -> int:
        """Number of trials where ``attribute`` (e.g. ``first_success``) is not None."""
        return sum(getattr(t, attribute) is not None for t in self.trials)

    @property
    def mean_coverage(self) -> tuple[float, ...]:
        """Mean distinct states at each checkpoint, over the trials."""
        return tuple(np.mean([t.coverage for t in self.trials], axis=0).tolist())

    def to_json(self) -> dict[str, Any]:
        """Summaries and per-trial values."""
        return {
            "method": self.method,
            "n": len(self.trials),
            "success_share": self.success_share,
            "success_ci": list(self.success_ci),
            "first_success_found": self.found("first_success"),
            "median_first_success": self.median("first_success"),
            "solved_found": self.found("solved_steps"),
            "median_solved_steps": self.median("solved_steps"),
            "median_solved_episodes": self.median("solved_episodes"),
            "mean_coverage": list(self.mean_coverage),
            "trials": [t.__dict__ | {"coverage": list(t.coverage)} for t in self.trials],
        }


@dataclass(frozen=True)
class TaskResult:
    """One env spec: its action count, tabular state count (None for MiniGrid), methods."""

    spec: str
    n_actions: int
    n_states: int | None
    checkpoints: tuple[int, ...]
    methods: tuple[MethodResult, ...]

    def to_json(self) -> dict[str, Any]:
        """Plain-dict form for ``--json``."""
        return {
            "env": self.spec,
            "n_actions": self.n_actions,
            "n_states": self.n_states,
            "checkpoints": list(self.checkpoints),
            "methods": [m.to_json() for m in self.methods],
        }


def explore_task(spec: str, config: ExploreConfig, progress=None) -> TaskResult:
    """Every method of ``config`` on the env ``spec``; ``progress(done, total)`` per trial."""
    env, eval_env = make_task_env(spec), make_task_env(spec)
    skip_observations(env)
    skip_observations(eval_env)
    try:
        k, _ = discrete_action_count(env.action_space)
        space = env.observation_space
        n_states = int(space.n) if type(space).__name__ == "Discrete" else None
        results, total = [], len(config.methods) * config.trials
        for m, method in enumerate(config.methods):
            trials = []
            for i in range(config.trials):
                trials.append(run_trial(env, eval_env, spec, method, config, i))
                if progress is not None:
                    progress(m * config.trials + i + 1, total)
            results.append(MethodResult(method, tuple(trials)))
    finally:
        env.close()
        eval_env.close()
    marks = checkpoints(config.total_steps, config.n_checkpoints)
    return TaskResult(spec, k, n_states, marks, tuple(results))
