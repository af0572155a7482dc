"""Continuous planar worlds and the scale-free universal plan (paper Sections 4 and 6).

::

    from uniplan.planar import load_planar_world, PlanarProblem, ScaleFreePlan, run_planar
    world = load_planar_world("discs:n=20:r=0.03..0.08:seed=1")
    problem = PlanarProblem(world)                    # start/goal/radius from the world
    result = run_planar(problem, ScaleFreePlan("pi", offset=12_000_000, w=1.0))

Positions are exact lattice points x_I + (i, j) * s0 * 2^-M (see :mod:`.run`).
"""

from __future__ import annotations

from uniplan.planar.diagnostics import (
    connectivity_report,
    grid_connected,
    sufficient_depth,
    x_grid,
)
from uniplan.planar.io import load_planar_world, read_planar_file, write_planar_file
from uniplan.planar.plans import DynamicStepPlan, FixedStepPlan, PlanarPlan, ScaleFreePlan
from uniplan.planar.problem import COLLISION_MODES, PlanarProblem
from uniplan.planar.results import PlanarOutcome, PlanarRunResult
from uniplan.planar.run import DEFAULT_MAX_STEPS, lattice_depth, planar_trials, run_planar
from uniplan.planar.schedules import L_w, beta, eta_w, phi, segment_table
from uniplan.planar.world import PlanarWorld, random_discs

__all__ = [
    "COLLISION_MODES",
    "DEFAULT_MAX_STEPS",
    "DynamicStepPlan",
    "FixedStepPlan",
    "L_w",
    "PlanarOutcome",
    "PlanarPlan",
    "PlanarProblem",
    "PlanarRunResult",
    "PlanarWorld",
    "ScaleFreePlan",
    "beta",
    "connectivity_report",
    "eta_w",
    "grid_connected",
    "lattice_depth",
    "load_planar_world",
    "phi",
    "planar_trials",
    "random_discs",
    "read_planar_file",
    "run_planar",
    "segment_table",
    "sufficient_depth",
    "write_planar_file",
    "x_grid",
]
