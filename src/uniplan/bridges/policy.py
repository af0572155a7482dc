"""A universal plan as a policy for any environment with a ``Discrete(k)`` action space.

The plan u~ = c(alpha_1) c(alpha_2) ... reads the base-k digits of a digit source from an
offset, k being the number of actions; it ignores observations (the robot of the paper
has no sensors), so it is pure exploration in the sense of the paper's introduction.

Seeding story (what makes a run reproducible):

* the plan is deterministic: ``(source, offset, k)`` fix every action. The ``random``
  source is a seeded PCG64 stream with random access (``source="random:seed=7"`` or
  ``get_source("random", seed=7)``), so it is as reproducible as pi;
* the environment's own randomness (layout, start) comes from ``env.reset(seed=...)``;
* :func:`run_episodes` runs trial i (i = 1..n) at offset ``(i - 1) * spacing``
  (convention 5, docs/conventions.md) and resets the environment with the same ``seed``
  every time, so the trials differ only by the digits, as in the paper. Pass ``seeds``
  to vary both.

Gymnasium is not imported here: any object with ``action_space.n`` (and optionally
``action_space.start``) is accepted, and anything else is refused with the space named.
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from uniplan.checks import check_int, check_seed
from uniplan.errors import InputError
from uniplan.limits import DEFAULT_SPACING

__all__ = [
    "EpisodeOutcome",
    "EpisodeResult",
    "UniversalPlanPolicy",
    "discrete_action_count",
    "run_episode",
    "run_episodes",
]

_CHUNK = 4096


def discrete_action_count(action_space: Any) -> tuple[int, int]:
    """Return ``(k, start)`` of a ``Discrete(k, start=start)`` space, else raise.

    Raises
    ------
    InputError
        If the space is not a ``gymnasium.spaces.Discrete`` (the message names the space),
        or if it has fewer than two actions (a base-k digit needs k >= 2).
    """
    name = type(action_space).__name__
    n = getattr(action_space, "n", None)
    if name != "Discrete" or n is None or getattr(action_space, "shape", ()) not in ((), None):
        raise InputError(
            f"universal plan policy: expected a Discrete(k) action space, got {action_space!r}"
        )
    k = int(n)
    if k < 2:
        raise InputError(f"universal plan policy: expected Discrete(k) with k >= 2, got {k}")
    return k, int(getattr(action_space, "start", 0))


class UniversalPlanPolicy:
    """The rich plan u~ read as a policy: action t is c(alpha_(offset + t)) in base k.

    Parameters
    ----------
    source : str or DigitSource
        Digit source alpha (``"pi"``, ``"e"``, ``"champernowne"``, ``"random:seed=7"``, ...).
    n_actions : int
        k, the number of actions; the plan reads base-k digits. Use
        :meth:`for_env` to take it from an environment's ``Discrete(k)`` space.
    offset : int
        Digit position of the first action (convention 1, docs/conventions.md).
    action_map : ActionMap or sequence of int, optional
        c: digit d -> action ``action_map[d]`` (:class:`uniplan.plans.ActionMap`); by
        default digit d is action d.
    action_start : int
        ``Discrete(k, start=...)``: added to every action.

    Notes
    -----
    The policy ignores the observation. ``position`` counts the actions handed out since
    the last :meth:`reset`; actions are read in chunks, so memory stays bounded.
    """

    def __init__(
        self,
        source: Any,
        n_actions: int,
        offset: int = 0,
        action_map: Any = None,
        action_start: int = 0,
    ) -> None:
        from uniplan.plans import RichPlan

        self.n_actions = check_int(n_actions, "n_actions", low=2)
        self.plan = RichPlan(source, offset=offset, action_map=action_map)
        self.plan.map_for(self.n_actions)  # validates c against k now, not at the first step
        self.action_start = check_int(action_start, "action_start")
        self.position = 0
        self._buffer = np.empty(0, dtype=np.int64)
        self._buffer_start = 0

    @classmethod
    def for_env(
        cls, env: Any, source: Any, offset: int = 0, action_map: Any = None
    ) -> UniversalPlanPolicy:
        """Build the policy for ``env.action_space`` (must be ``Discrete(k)``, k >= 2)."""
        k, start = discrete_action_count(env.action_space)
        return cls(source, k, offset=offset, action_map=action_map, action_start=start)

    @property
    def offset(self) -> int:
        """Digit position of the plan's first action."""
        return self.plan.offset

    @property
    def source(self) -> Any:
        """The digit source alpha the plan reads."""
        return self.plan.source

    @property
    def source_name(self) -> str:
        """The canonical name of the digit source."""
        return self.plan.source_name

    def reset(self, offset: int | None = None) -> None:
        """Start again from the first action (at digit position ``offset`` if given)."""
        if offset is not None and offset != self.plan.offset:
            from uniplan.plans import RichPlan

            self.plan = RichPlan(self.plan.source, offset=offset, action_map=self.plan.action_map)
            self._buffer = np.empty(0, dtype=np.int64)
        self.position = 0

    def actions(self, start: int, count: int) -> np.ndarray:
        """Actions number ``start+1 .. start+count`` (0-based ``start``) as an int64 array."""
        actions = self.plan.actions(int(start), int(count), self.n_actions)
        return actions.astype(np.int64) + self.action_start

    def __call__(self, observation: Any = None) -> int:
        """The next action (the observation is ignored: the plan is blind)."""
        i = self.position - self._buffer_start
        if not 0 <= i < self._buffer.size:
            self._buffer_start = self.position
            self._buffer = self.actions(self.position, _CHUNK)
            i = 0
        self.position += 1
        return int(self._buffer[i])

    act = __call__

    def __repr__(self) -> str:
        return (
            f"UniversalPlanPolicy(source={self.source_name!r}, n_actions={self.n_actions}, "
            f"offset={self.offset})"
        )


class EpisodeOutcome(enum.Enum):
    """How an episode ended."""

    TERMINATED = "terminated"  # the environment said terminated (goal, or e.g. lava)
    TRUNCATED = "truncated"  # the environment's own time limit
    BUDGET_EXHAUSTED = "budget_exhausted"  # our max_steps


@dataclass(frozen=True)
class EpisodeResult:
    """One episode of a policy in a Gymnasium environment.

    ``steps`` counts actions applied until the episode ended (convention 4, docs/conventions.md);
    ``reached`` is True when it ended by termination with a positive reward (a goal).
    """

    outcome: EpisodeOutcome
    steps: int
    total_reward: float
    offset: int | None
    seed: int | None

    @property
    def reached(self) -> bool:
        """True if the episode terminated with a positive total reward (a goal)."""
        return self.outcome is EpisodeOutcome.TERMINATED and self.total_reward > 0

    def summary(self) -> str:
        """A one-line summary, e.g. ``"terminated after 12 steps at offset 0, reward 1"``."""
        where = f" at offset {self.offset}" if self.offset is not None else ""
        return f"{self.outcome.value} after {self.steps} steps{where}, reward {self.total_reward:g}"

    def to_json(self) -> dict[str, Any]:
        """The result as a JSON-ready dict.

        ``"steps"`` is the step count if the goal was reached, else None; ``"steps_taken"`` is
        always the number of actions applied.
        """
        return {
            "outcome": self.outcome.value,
            "reached": self.reached,
            "steps": self.steps if self.reached else None,
            "steps_taken": self.steps,
            "total_reward": self.total_reward,
            "offset": self.offset,
            "seed": self.seed,
        }


def run_episode(env: Any, policy: Any, seed: int | None = None, max_steps: int = 100_000):
    """Run ``policy`` (a callable obs -> action) in ``env`` for one episode.

    The environment is reset with ``seed``; a :class:`UniversalPlanPolicy` is reset to its
    offset first. Returns an :class:`EpisodeResult`.
    """
    max_steps = check_int(max_steps, "max_steps", low=0)
    if hasattr(policy, "reset"):
        policy.reset()
    obs, _ = env.reset(seed=seed)
    total, outcome, steps = 0.0, EpisodeOutcome.BUDGET_EXHAUSTED, 0
    while steps < max_steps:
        obs, reward, terminated, truncated, _ = env.step(policy(obs))
        steps += 1
        total += float(reward)
        if terminated:
            outcome = EpisodeOutcome.TERMINATED
            break
        if truncated:
            outcome = EpisodeOutcome.TRUNCATED
            break
    return EpisodeResult(outcome, steps, total, getattr(policy, "offset", None), seed)


def run_episodes(
    env: Any,
    source: Any,
    n: int = 10,
    spacing: int = DEFAULT_SPACING,
    seed: int | None = 0,
    max_steps: int = 100_000,
    seeds: Sequence[int] | None = None,
) -> list[EpisodeResult]:
    """Trials i = 1..n of the universal plan at offsets ``(i - 1) * spacing``.

    Every trial resets ``env`` with ``seed`` (same problem, different digits), unless
    ``seeds`` gives one seed per trial.
    """
    n, spacing = check_int(n, "n", low=1), check_int(spacing, "spacing", low=0)
    if seeds is not None and len(seeds) != n:
        raise InputError(f"seeds: expected {n} seeds, got {len(seeds)}")
    policy = UniversalPlanPolicy.for_env(env, source)
    results = []
    for i in range(n):
        policy.reset(offset=i * spacing)
        trial_seed = seed if seeds is None else check_seed(seeds[i], f"seeds[{i}]")
        results.append(run_episode(env, policy, seed=trial_seed, max_steps=max_steps))
    return results
