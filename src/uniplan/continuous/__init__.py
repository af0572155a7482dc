"""Continuous worlds of any dimension d >= 2 and the universal plans in them (paper
Sections 4 and 6; the plane is the case d = 2).

::

    from uniplan.continuous import load_continuous_world, ScaleFreePlan, run_continuous
    world = load_continuous_world("discs:n=20:r=0.03..0.08:seed=1")   # or balls:d=3:...
    problem = world.make_problem()                 # start/goal/radius from the world
    result = run_continuous(problem, ScaleFreePlan("pi", offset=12_000_000, w=1.0))

Digits are read in base 2d; digit 0 -> -x, 1 -> +x, 2k -> +e_k, 2k+1 -> -e_k
(convention 9; in the plane 0 left, 1 right, 2 up, 3 down). Positions are exact lattice
points x_I + p * s0 * 2^-M (see :mod:`.run`).
"""

from __future__ import annotations

from uniplan.continuous.diagnostics import (
    connectivity_report,
    grid_connected,
    sufficient_depth,
    x_grid,
)
from uniplan.continuous.io import (
    load_continuous_world,
    random_balls,
    read_world_file,
    write_world_file,
)
from uniplan.continuous.plans import (
    BumpHalvePlan,
    ContinuousPlan,
    DynamicStepPlan,
    FixedStepPlan,
    ScaleFreePlan,
)
from uniplan.continuous.problem import COLLISION_MODES, ContinuousProblem
from uniplan.continuous.results import ContinuousRunResult
from uniplan.continuous.run import lattice_depth, run_continuous
from uniplan.continuous.schedules import L_w, beta, eta_w, phi, segment_table
from uniplan.continuous.voxels import VoxelGrid
from uniplan.continuous.world import ContinuousWorld

__all__ = [
    "COLLISION_MODES",
    "BumpHalvePlan",
    "ContinuousPlan",
    "ContinuousProblem",
    "ContinuousRunResult",
    "ContinuousWorld",
    "DynamicStepPlan",
    "FixedStepPlan",
    "L_w",
    "ScaleFreePlan",
    "VoxelGrid",
    "beta",
    "connectivity_report",
    "eta_w",
    "grid_connected",
    "lattice_depth",
    "load_continuous_world",
    "phi",
    "random_balls",
    "read_world_file",
    "run_continuous",
    "segment_table",
    "sufficient_depth",
    "write_world_file",
    "x_grid",
]
