"""The runner of continuous problems (``ContinuousProblem.runner``), any dimension d >= 2.

The scale-free, dynamic step, fixed step and ``bump-halve`` plans on the exact lattice,
digits read in base 2d (see :mod:`uniplan.engine.discrete` for the runner protocol;
:func:`uniplan.engine.run` and :func:`uniplan.engine.trials` call it). Each plan class
names its kernel family (``plan.walk``), which :data:`uniplan.continuous.run.WALKS` maps
to its walker.
"""

from __future__ import annotations

from uniplan.continuous.run import run_continuous as run
from uniplan.continuous.run import trials_at as trials

__all__ = ["COALESCE", "DEFAULT_PLAN", "PLAN_KINDS", "run", "trials"]

PLAN_KINDS = ("scale-free", "dynamic", "fixed", "bump-halve")
DEFAULT_PLAN = "scale-free"
COALESCE = False
