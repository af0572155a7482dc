"""Speed of the bridges, as ratios against uniplan's engine measured in the same run.

    python benchmarks/bench_bridges.py [--quick]

1. MiniGrid: steps/s of the universal plan driven through MiniGrid's own ``step``
   (native actions) vs the same digits on the compiled native automaton (uniplan engine);
   the step counts must agree.
2. ``uniplan/Grid-v0``: steps/s of ``UniversalPlanPolicy`` stepping the Gymnasium env vs
   ``uniplan.engine.run`` on the same problem and digits.
3. OMPL: median wall time of RRTConnect / RRT to the goal ball vs uniplan's dynamic plan
   (endpoint collision) on the same planar world.
"""

from __future__ import annotations

import argparse
import time
import warnings


def _timed(func, *args, repeat: int = 3):
    best, out = float("inf"), None
    for _ in range(repeat):
        began = time.perf_counter()
        out = func(*args)
        best = min(best, time.perf_counter() - began)
    return best, out


def bench_minigrid(quick: bool) -> None:
    import numpy as np

    from uniplan.bridges import minigrid as mg
    from uniplan.engine import trials
    from uniplan.plans import RichPlan

    n = 20 if quick else 100
    print(f"MiniGrid (native actions): gym step vs uniplan engine, pi, {n} trials")
    print(f"{'env':30s} {'steps':>11s} {'gym steps/s':>12s} {'engine steps/s':>15s} {'ratio':>8s}")
    for env_id in ("MiniGrid-FourRooms-v0", "MiniGrid-MultiRoom-N6-v0"):
        env = mg.make_env(env_id, seed=0)
        problem, native, _, _ = mg.native_automaton(mg.read_layout(env, env_id))
        trials(problem, "pi", n=2, max_steps=1000)  # compile
        t_engine, result = _timed(trials, problem, "pi", n, 100_000, 10**7)
        steps = np.asarray(result.steps)
        assert (steps >= 0).all()
        gym_steps, t_gym = 0, 0.0
        for i in range(n):  # replay trials through MiniGrid's own step, about 30k steps
            actions = RichPlan("pi", offset=i * 100_000).actions(0, int(steps[i]), len(native))
            began = time.perf_counter()
            assert mg.run_native(env, actions, native, 0) == steps[i]
            t_gym += time.perf_counter() - began
            gym_steps += int(steps[i])
            if gym_steps > 30_000:
                break
        gym_rate, engine_rate = gym_steps / t_gym, steps.sum() / t_engine
        print(
            f"{env_id:30s} {int(steps.sum()):11,d} {gym_rate:12,.0f} {engine_rate:15,.0f} "
            f"{engine_rate / gym_rate:8,.0f}x"
        )


def bench_grid_env(quick: bool) -> None:
    from uniplan.bridges.gym_env import GridEnv
    from uniplan.bridges.policy import UniversalPlanPolicy, run_episode
    from uniplan.engine import run
    from uniplan.loading import load_world
    from uniplan.plans import RichPlan
    from uniplan.problem import Problem

    world = load_world("maze:15x15:seed=3")
    problem = Problem(world)
    env = GridEnv(world)
    budget = 100_000 if quick else 1_000_000
    plan = RichPlan("pi", offset=0)
    run(problem, plan, 10)
    t_engine, result = _timed(run, problem, plan, budget)
    policy = UniversalPlanPolicy.for_env(env, "pi")
    t_gym, episode = _timed(run_episode, env, policy, 0, budget, repeat=1)
    assert episode.steps == (result.steps if result.reached else budget)
    print("\nuniplan/Grid-v0 + UniversalPlanPolicy vs engine.run (maze:15x15:seed=3, pi)")
    print(
        f"steps {episode.steps:,}: gym {episode.steps / t_gym:,.0f} steps/s, engine "
        f"{episode.steps / t_engine:,.0f} steps/s, ratio {t_gym / t_engine:,.0f}x"
    )


def bench_ompl(quick: bool) -> None:
    from uniplan.bridges.ompl import compare, summarise
    from uniplan.continuous import load_continuous_world

    n = 10 if quick else 50
    world = load_continuous_world("discs:n=20:seed=1")
    rows = summarise(compare(world, n=n, collisions=("endpoint",)))
    ref = next(r for r in rows if r.method == "dynamic (endpoint)")
    print(f"\nOMPL vs uniplan on discs:n=20:seed=1, n = {n} runs each (median wall time)")
    for r in rows:
        print(
            f"{r.method:24s} {r.median_wall_ms:8.3f} ms  "
            f"({r.median_wall_ms / ref.median_wall_ms:5.2f}x dynamic)  "
            f"success {r.success_rate:.0%}  median checks {r.median_checks}"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="smaller budgets")
    args = parser.parse_args()
    warnings.filterwarnings("ignore")
    bench_minigrid(args.quick)
    bench_grid_env(args.quick)
    bench_ompl(args.quick)


if __name__ == "__main__":
    main()
