"""Discretization diagnostics in d dimensions: walls in 3-D."""

from __future__ import annotations

from uniplan.continuous import ContinuousWorld
from uniplan.continuous.diagnostics import connectivity_report, sufficient_depth, x_grid


def wall_world(gap: bool):
    boxes = [(0.5, 0.0, 0.0, 0.55, 1.0, 1.0)]
    if gap:  # cut a 0.2 x 0.2 hole out of the wall: four boxes around it
        boxes = [
            (0.5, 0.0, 0.0, 0.55, 0.4, 1.0),
            (0.5, 0.6, 0.0, 0.55, 1.0, 1.0),
            (0.5, 0.4, 0.0, 0.55, 0.6, 0.4),
            (0.5, 0.4, 0.6, 0.55, 0.6, 1.0),
        ]
    return ContinuousWorld((0, 0, 0, 1, 1, 1), boxes=tuple(boxes), start=(0.25, 0.5, 0.5),
                        goal=(0.75, 0.5, 0.5), goal_radius=0.05)  # fmt: skip


def test_a_wall_disconnects_and_a_hole_reconnects_in_three_dimensions():
    closed = wall_world(gap=False).make_problem()
    report = connectivity_report(closed)
    assert not report["reachable"] and report["components"] >= 2
    assert closed.diagnose()["warnings"][0].startswith("the goal ball looks unreachable")
    opened = wall_world(gap=True).make_problem()
    assert connectivity_report(opened)["reachable"]
    assert opened.diagnose()["warnings"] == []


def test_sufficient_depth_in_three_dimensions():
    world = wall_world(gap=True)
    out = sufficient_depth(world, [world.start], world.goal, 0.05, m_max=5)
    grid = x_grid(world, world.start, out["depth"])
    assert grid.connected and grid.meets_goal(world.goal, 0.05)
    coarse = [r for r in out["table"] if r["m"] < out["depth"]]
    assert all(not (r["connected"] and r["meets_goal"]) for r in coarse[-1:])
