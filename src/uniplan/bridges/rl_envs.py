"""Gymnasium env specs for tabular exploration: building, checking, reading the state.

An env spec is ``ID[:key=value]...`` (keyword arguments of ``gymnasium.make``), e.g.
``FrozenLake-v1:is_slippery=false:map_name=8x8``. :func:`make_task_env` refuses unknown
ids, bad arguments, non-``Discrete`` action spaces and non-tabular states with one line.
Gymnasium and minigrid are imported inside the functions.
"""

from __future__ import annotations

from typing import Any

from uniplan.bridges.policy import discrete_action_count
from uniplan.errors import InputError

__all__ = [
    "StateReader",
    "goal_rule",
    "is_minigrid",
    "make_task_env",
    "parse_env_spec",
    "skip_observations",
]


def parse_env_spec(spec: str) -> tuple[str, dict[str, Any]]:
    """``"ID[:key=value]..."`` -> (id, keyword arguments of ``gymnasium.make``).

    Values ``true``/``false`` become booleans, integers and decimals numbers, anything
    else stays a string: ``FrozenLake-v1:is_slippery=false:map_name=8x8``.
    """
    if not isinstance(spec, str) or not spec.strip():
        raise InputError(f"env: expected ID[:key=value]..., got {spec!r}")
    env_id, *parts = spec.strip().split(":")
    kwargs: dict[str, Any] = {}
    for part in parts:
        key, eq, text = part.partition("=")
        if not eq or not key.isidentifier() or not text:
            raise InputError(f"env {spec!r}: expected key=value, got {part!r}")
        if key in kwargs:
            raise InputError(f"env {spec!r}: key {key!r} given twice")
        kwargs[key] = _parse_value(text)
    return env_id, kwargs


def _parse_value(text: str) -> Any:
    if text.lower() in ("true", "false"):
        return text.lower() == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def make_task_env(spec: str) -> Any:
    """``gymnasium.make`` of an env spec, refusing unknown ids and non-Discrete actions.

    Raises
    ------
    InputError
        Unknown id, bad keyword arguments, a failing constructor, an action space that
        is not ``Discrete``, or a state that is not tabular (one line each).
    """
    import gymnasium as gym

    env_id, kwargs = parse_env_spec(spec)
    try:
        import minigrid  # noqa: F401  (registers the MiniGrid-* ids)
    except ImportError:
        if env_id.startswith("MiniGrid-"):
            raise InputError(f"env {spec!r}: minigrid is not installed") from None
    if env_id not in gym.registry:
        raise InputError(f"env {spec!r}: {env_id!r} is not a registered Gymnasium id")
    try:
        env = gym.make(env_id, **kwargs)
    except Exception as exc:  # third-party constructors raise anything: one line
        reason = " ".join(str(exc).split()) or type(exc).__name__
        raise InputError(
            f"env {spec!r}: failed to build ({type(exc).__name__}: {reason})"
        ) from None
    try:
        discrete_action_count(env.action_space)
    except InputError as exc:
        raise InputError(f"env {spec!r}: {exc}") from None
    base = env.unwrapped
    if not is_minigrid(base) and type(env.observation_space).__name__ != "Discrete":
        raise InputError(
            f"env {spec!r}: tabular exploration needs a Discrete observation space or a "
            f"MiniGrid env, got {env.observation_space}"
        )
    return env


def is_minigrid(base: Any) -> bool:
    """True for an unwrapped MiniGrid env (it has agent_pos, agent_dir and grid)."""
    return hasattr(base, "agent_pos") and hasattr(base, "grid") and hasattr(base, "agent_dir")


def skip_observations(env: Any) -> None:
    """Make a MiniGrid env return None as its observation (state and rewards unchanged).

    MiniGrid renders the agent's view in ``gen_obs`` after every step and reset; an
    instance attribute shadows it. Other envs are left alone.
    """
    base = env.unwrapped
    if is_minigrid(base):
        base.gen_obs = _no_observation


def _no_observation() -> None:
    return None


class StateReader:
    """Hashable state of the env after a reset or step (MiniGrid: read off the env)."""

    def __init__(self, base: Any) -> None:
        self.base, self.minigrid = base, is_minigrid(base)
        self.doors: list[Any] = []

    def after_reset(self, obs: Any) -> Any:
        """The state after ``reset`` (MiniGrid: also finds the layout's doors)."""
        if self.minigrid:
            grid = self.base.grid
            cells = (grid.get(x, y) for y in range(grid.height) for x in range(grid.width))
            self.doors = [c for c in cells if c is not None and c.type == "door"]
        return self(obs)

    def __call__(self, obs: Any) -> Any:
        """The state after a step: the observation itself, or MiniGrid's
        (x, y, heading, carried (type, colour) or None, (is_open, is_locked) per door)."""
        if not self.minigrid:
            return int(obs)
        b = self.base
        held = None if b.carrying is None else (b.carrying.type, b.carrying.color)
        doors = tuple((d.is_open, d.is_locked) for d in self.doors)
        return (int(b.agent_pos[0]), int(b.agent_pos[1]), int(b.agent_dir), held, doors)


def goal_rule(env_id: str):
    """``rule(terminated, reward)``: did the step reach the goal? CliffWalking terminates
    only at its goal (reward -1); elsewhere the goal is a termination with reward > 0."""
    if env_id.startswith("CliffWalking"):
        return lambda terminated, reward: terminated
    return lambda terminated, reward: terminated and reward > 0
