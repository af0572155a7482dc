"""Discretization diagnostics: X_grid(x_I, m), connectivity, sufficient depth."""

from __future__ import annotations

import pytest

from uniplan.continuous import (
    ContinuousProblem,
    ContinuousWorld,
    connectivity_report,
    grid_connected,
    sufficient_depth,
    x_grid,
)
from uniplan.errors import InputError


def slit_world():
    """A thick wall x in [0.3, 0.7] with a slit y in (0.5, 0.56), 0.06 wide."""
    return ContinuousWorld(
        (0, 0, 1, 1),
        boxes=((0.3, 0.0, 0.7, 0.5), (0.3, 0.56, 0.7, 1.0)),
        start=(0.1, 0.2),
        goal=(0.8, 0.53),
        goal_radius=0.02,
    )


def test_empty_box_grid_counts():
    world = ContinuousWorld((0, 0, 1, 1))
    g = x_grid(world, (0.5, 0.5), 2)  # spacing 0.5 / 4 = 0.125: 7 x 7 interior points
    assert g.spacing == 0.125
    assert int(g.free.sum()) == 49 and g.connected
    assert g.free[g.start_index]


def test_slit_needs_fine_grid():
    world = slit_world()
    coarse = x_grid(world, world.start, 1)  # spacing 0.25: rows 0.2, 0.45, 0.7 miss the slit
    assert not coarse.start_reaches_goal(world.goal, 0.3)
    assert not coarse.connected
    fine = x_grid(world, world.start, 5)  # spacing 1/64 < 0.06: the slit has grid points
    assert fine.start_reaches_goal(world.goal, world.goal_radius)
    assert fine.connected


def test_two_rooms_never_connected():
    world = ContinuousWorld((0, 0, 1, 1), boxes=((0.45, 0.0, 0.55, 1.0),), start=(0.2, 0.5))
    assert not grid_connected(world, world.start, 6)
    problem = ContinuousProblem(world, goal=(0.8, 0.5), goal_radius=0.05)
    report = connectivity_report(problem)
    assert report["reachable"] is False and report["components"] == 2


def test_sufficient_depth():
    world = slit_world()
    result = sufficient_depth(world, [world.start, (0.9, 0.9)], world.goal, 0.02, m_max=7)
    assert result["depth"] is not None
    m = result["depth"]
    rows = [r for r in result["table"] if r["m"] >= m]
    assert all(r["connected"] and r["meets_goal"] for r in rows)
    assert m >= 3  # coarser grids miss the slit or the goal ball


def test_bad_m():
    with pytest.raises(InputError):
        x_grid(ContinuousWorld((0, 0, 1, 1)), (0.5, 0.5), -1)
    with pytest.raises(InputError, match="2\\^24"):
        x_grid(ContinuousWorld((0, 0, 1, 1)), (0.5, 0.5), 14)
