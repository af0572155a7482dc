"""Bridges to the ecosystem: Gymnasium, MiniGrid, Moving AI benchmarks and OMPL.

Each bridge lives in its own module and imports its optional package (``gymnasium``,
``minigrid``, ``ompl``) inside functions, or at the top of a module that only exists for
that package (``gym_env``), so importing :mod:`uniplan` never pulls them in:

* :mod:`uniplan.bridges.policy`: :class:`UniversalPlanPolicy`, the rich plan u~ read as
  a policy for any environment with a ``Discrete(k)`` action space (base-k digits);
* :mod:`uniplan.bridges.gym_env`: ``uniplan/Grid-v0`` and ``uniplan/Planar-v0``;
* :mod:`uniplan.bridges.minigrid`: MiniGrid's own environments through native actions
  (a finite automaton on cell and heading) and through absolute moves (a ``GridWorld``);
* :mod:`uniplan.bridges.movingai`: the Moving AI ``.map``/``.scen`` benchmark, and
  :func:`scenario_problem` (here too): one scenario of a ``.scen`` file as a problem;
* :mod:`uniplan.bridges.ompl`: blind universal plans side by side with OMPL's RRTs.
"""

from __future__ import annotations

__all__ = ["load_scenario", "scenario_problem"]


def __getattr__(name: str):
    """``scenario_problem`` and ``load_scenario``, imported on first use."""
    if name in __all__:
        from uniplan.bridges import movingai_scenario

        return getattr(movingai_scenario, name)
    raise AttributeError(f"module 'uniplan.bridges' has no attribute {name!r}")
