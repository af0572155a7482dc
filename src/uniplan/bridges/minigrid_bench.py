"""MiniGrid benchmark: the universal plan vs random policies vs absolute moves.

For one MiniGrid id (layout fixed by ``env.reset(seed)``): the universal plan on the
compiled native-action automaton (uniplan engine), the same trials replayed through
MiniGrid's own ``step`` (they must agree), uniform random policies over the native
actions and over MiniGrid's seven actions, and the universal plan with absolute moves on
the converted ``GridWorld``. See :mod:`uniplan.bridges.minigrid`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from uniplan.bridges.minigrid import (
    MiniGridSkip,
    absolute_gridworld,
    make_env,
    native_automaton,
    read_layout,
    run_native,
)
from uniplan.errors import UniplanError
from uniplan.limits import DEFAULT_SPACING

__all__ = ["MiniGridReport", "bench_env", "median_steps"]


def median_steps(steps: Any) -> float | None:
    """Median of step counts, a run that did not reach the goal counting as inf."""
    values = [np.inf if s is None else float(s) for s in steps]
    return float(np.median(values)) if values else None


@dataclass(frozen=True)
class MiniGridReport:
    """Steps to the goal on one MiniGrid env (one list entry per trial; None: not reached).

    ``plan_native_engine``: the universal plan on the compiled native automaton;
    ``plan_native``: the same trials replayed through MiniGrid's own step (those short
    enough, see ``gym_max_steps``; the others repeat the engine's count), which must agree;
    ``random_native`` / ``random_full``: seeded uniform random actions over the same
    native actions / over MiniGrid's whole ``Discrete(7)``; ``plan_absolute``: the
    universal plan on the ``GridWorld`` with absolute moves.
    """

    env_id: str
    status: str  # "ok" or "skipped"
    reason: str = ""
    n_actions: int = 0
    n_states: int = 0
    optimal_native: int | None = None
    optimal_absolute: int | None = None
    plan_native: tuple = ()
    plan_native_engine: tuple = ()
    random_native: tuple = ()
    random_full: tuple = ()
    plan_absolute: tuple = ()
    died: tuple = (0, 0, 0)  # trials ended on lava: plan, random (k), random (7)
    gym_steps_per_s: float | None = None
    engine_steps_per_s: float | None = None

    @property
    def agree(self) -> bool:
        """Whether the MiniGrid replay gave the same step counts as the engine."""
        return self.plan_native == self.plan_native_engine

    def to_json(self) -> dict[str, Any]:
        """Every field as a JSON-ready dict (tuples as lists) plus ``agree`` (None if skipped)."""
        out = dict(self.__dict__)
        out.update({k: list(v) for k, v in out.items() if isinstance(v, tuple)})
        out["agree"] = self.agree if self.status == "ok" else None
        return out


def _engine_steps(problem: Any, source: Any, offsets: list[int], max_steps: int, deadly=None):
    """Engine trials; steps per offset (None: over budget, or died on lava) and deaths."""
    import time

    from uniplan.engine import trials

    began = time.perf_counter()
    result = trials(problem, source, n=len(offsets), max_steps=max_steps, offsets=offsets)
    wall = time.perf_counter() - began
    steps = [None if s < 0 else int(s) for s in np.asarray(result.steps)]
    taken = sum(max_steps if s is None else s for s in steps)
    died = 0
    if deadly is not None and deadly.any():
        for i, (offset, count) in enumerate(zip(offsets, steps, strict=True)):
            if count is not None and deadly[_final_state(problem, source, offset, count)]:
                steps[i], died = None, died + 1
    return tuple(steps), died, taken, wall


def _final_state(problem: Any, source: Any, offset: int, steps: int) -> int:
    from uniplan.engine import run
    from uniplan.plans import RichPlan

    result = run(problem, RichPlan(source, offset=offset), max(steps, 1), record_trajectory=True)
    return int(result.trajectory[-1])


def bench_env(
    env_id: str,
    source: Any = "pi",
    n_offsets: int = 3,
    spacing: int = DEFAULT_SPACING,
    seed: int = 0,
    max_steps: int = 200_000,
    gym_max_steps: int = 50_000,
) -> MiniGridReport:
    """All measurements of :class:`MiniGridReport` on one MiniGrid id.

    Trials whose plan needs at most ``gym_max_steps`` steps are re-run through MiniGrid's
    own ``step`` (slow: it renders an observation per step) and must agree.
    """
    try:
        env = make_env(env_id, seed=seed, max_steps=max_steps)
        layout = read_layout(env, env_id)
        auto = native_automaton(layout)
        full = native_automaton(layout, full=True)
    except (MiniGridSkip, UniplanError) as exc:
        return MiniGridReport(env_id, "skipped", str(exc))
    offsets = [i * int(spacing) for i in range(int(n_offsets))]
    engine, died, taken, wall = _engine_steps(auto.problem, source, offsets, max_steps, auto.deadly)
    gym_steps, gym_rate = _gym_replay(
        env, source, offsets, engine, auto.actions, seed, gym_max_steps
    )
    absolute_problem = absolute_gridworld(layout)
    absolute = _engine_steps(absolute_problem, source, offsets, max_steps)[0]
    random_native, random_native_died = _random_runs(auto, seed, len(offsets), max_steps)
    random_full, random_full_died = _random_runs(full, seed, len(offsets), max_steps)
    return MiniGridReport(
        env_id,
        "ok",
        n_actions=len(auto.actions),
        n_states=int(auto.problem.world.n_states),
        optimal_native=auto.safe.distance,
        optimal_absolute=absolute_problem.distance,
        plan_native=tuple(gym_steps),
        plan_native_engine=engine,
        random_native=random_native,
        random_full=random_full,
        plan_absolute=absolute,
        died=(died, random_native_died, random_full_died),
        gym_steps_per_s=gym_rate,
        engine_steps_per_s=taken / wall if wall > 0 else None,
    )


def _gym_replay(env, source, offsets, engine, native, seed, gym_max_steps):
    """Re-run the plan's trials in the real env (those within ``gym_max_steps``)."""
    import time

    from uniplan.plans import RichPlan

    steps, taken, wall = [], 0, 0.0
    for offset, expected in zip(offsets, engine, strict=True):
        length = max_steps_of(expected, gym_max_steps)
        if length is None:
            steps.append(expected)  # too long to replay: the engine's count stands
            continue
        actions = RichPlan(source, offset=offset).actions(0, length, len(native))
        began = time.perf_counter()
        steps.append(run_native(env, actions, native, seed))
        wall += time.perf_counter() - began
        taken += length
    return steps, (taken / wall if wall > 0 else None)


def max_steps_of(expected: int | None, budget: int) -> int | None:
    """Actions to replay for a trial the engine counted ``expected`` (None: over budget)."""
    if expected is None or expected > budget:
        return None
    return expected


def _random_runs(auto: Any, seed: int, n: int, max_steps: int) -> tuple[tuple, int]:
    """Uniform random policies: trial i draws iid actions from PCG64 seeded seed + i.

    Run on the automaton that reproduces MiniGrid's step exactly (see the tests), which is
    the same distribution as MiniGrid's random agent, at engine speed.
    """
    out, died = [], 0
    for i in range(n):
        steps, dead, _, _ = _engine_steps(
            auto.problem, f"random:seed={seed + i}", [0], max_steps, auto.deadly
        )
        out.append(steps[0])
        died += dead
    return tuple(out), died
