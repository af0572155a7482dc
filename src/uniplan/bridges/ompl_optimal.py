"""OMPL's asymptotically optimal planners (RRT*, Informed RRT*) at a budget of collision checks.

The comparison partner of :func:`uniplan.analysis.learn_continuous.learn_path`: both sides count
collision checks in the same unit, one call of an exact test. OMPL's state validity
checker is the world's point test (:func:`uniplan.continuous.collision.point_free`) and
its motion validator the exact straight-segment test
(:func:`uniplan.continuous.collision.line_free`), one check per call, instead of OMPL's
default discretised motion check. A planner runs until it has made ``checks`` calls (a
termination condition), and its best path length at that point is recorded; each budget
is a fresh run with the same seed (``ompl.util.RNG.setSeed``), so a curve over budgets
is reproducible. The objective is OMPL's path length; the goal is x_G with threshold r.
``ompl`` is imported inside the functions.

PRM* is not offered: its roadmap grows in a second thread that calls the Python
validity checker, and the bindings hold the interpreter lock during ``solve``, so it
builds no roadmap at all (measured: 0 states, 3 checks in 0.5 s). Informed RRT*, the
single-threaded RRT* that samples only where a shorter path can lie, takes its place.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from uniplan.errors import InputError

__all__ = ["OPTIMAL_PLANNERS", "cost_at_checks", "cost_curve"]

OPTIMAL_PLANNERS = ("RRTstar", "InformedRRTstar")


def _setup(ob, problem: Any, counter: list[int]):
    from uniplan.bridges.ompl import _space
    from uniplan.continuous.collision import line_free, point_free

    d = problem.d
    space = _space(ob, problem.world.bounds)
    si = ob.SpaceInformation(space)
    geo = problem.compiled

    def coords(state) -> list[float]:
        return [state[k] for k in range(d)]

    def valid(state) -> bool:
        counter[0] += 1
        return point_free(geo, coords(state))

    class Segments(ob.MotionValidator):
        """One exact segment test per motion (the end state included)."""

        def checkMotion(self, s1, s2, *rest) -> bool:
            counter[0] += 1
            return line_free(geo, coords(s1), coords(s2))

    si.setStateValidityChecker(valid)
    validator = Segments(si)
    si.setMotionValidator(validator)
    si.setup()
    return space, si, validator


def cost_at_checks(problem: Any, planner: str, checks: int, seed: int = 1) -> float | None:
    """Best path length of ``planner`` after ``checks`` collision checks (None: no path).

    Parameters
    ----------
    problem : ContinuousProblem
        Any dimension d (``RealVectorStateSpace(d)``).
    planner : {"RRTstar", "InformedRRTstar"}
    checks : int
        The budget of calls of the validity checker and the motion validator together.
    seed : int
        >= 1, for ``RNG.setSeed``.
    """
    from uniplan.bridges.ompl import _require_ompl

    if planner not in OPTIMAL_PLANNERS:
        raise InputError(f"planner: expected one of {', '.join(OPTIMAL_PLANNERS)}, got {planner!r}")
    if int(seed) < 1:
        raise InputError(f"seed: OMPL seeds must be >= 1, got {seed}")
    ob, og, ou = _require_ompl()
    previous = ou.getLogLevel()
    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    try:
        ou.RNG.setSeed(int(seed))
        counter = [0]
        space, si, _validator = _setup(ob, problem, counter)
        pdef = ob.ProblemDefinition(si)
        start, goal = space.allocState(), space.allocState()
        for k in range(problem.d):
            start[k], goal[k] = problem.start[k], problem.goal[k]
        pdef.setStartAndGoalStates(start, goal, problem.goal_radius)
        pdef.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
        algo = getattr(og, planner)(si)
        algo.setProblemDefinition(pdef)
        algo.setup()
        budget = int(checks)
        algo.solve(ob.PlannerTerminationCondition(lambda: counter[0] >= budget))
        if not pdef.hasExactSolution():
            return None
        return float(pdef.getSolutionPath().length())
    finally:
        ou.setLogLevel(previous)


def cost_curve(
    problem: Any,
    planner: str,
    budgets: Sequence[int],
    seeds: Sequence[int] = (1,),
    progress: Callable[[int, int], None] | None = None,
) -> list[dict[str, Any]]:
    """``[{"checks", "best_length", "solved"}]``: the median length over ``seeds`` at each
    budget (over the seeds that found a path; ``solved`` counts them)."""
    out = []
    total = len(budgets) * len(seeds)
    for i, budget in enumerate(budgets):
        lengths = []
        for j, seed in enumerate(seeds):
            length = cost_at_checks(problem, planner, int(budget), int(seed))
            if length is not None:
                lengths.append(length)
            if progress is not None:
                progress(i * len(seeds) + j + 1, total)
        out.append(
            {
                "checks": int(budget),
                "best_length": float(np.median(lengths)) if lengths else None,
                "solved": len(lengths),
                "runs": len(seeds),
            }
        )
    return out
