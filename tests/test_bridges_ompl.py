"""OMPL side by side: seeded, counted RRT/RRTConnect runs and the uniplan plans."""

from __future__ import annotations

import pytest

pytest.importorskip("ompl")

from uniplan.bridges.ompl import compare, compare_worlds, run_ompl, run_uniplan, summarise
from uniplan.continuous import ContinuousProblem, load_continuous_world
from uniplan.errors import InputError

WORLD = "discs:n=4:seed=1"


@pytest.mark.parametrize("planner", ["RRT", "RRTConnect"])
def test_ompl_runs_are_seeded_and_counted(planner):
    world = load_continuous_world(WORLD)
    problem = ContinuousProblem(world)
    start = world.default_start()
    a = run_ompl(problem, planner, seed=3)
    b = run_ompl(problem, planner, seed=3)
    assert a.solved and a.checks == b.checks and a.path_length == b.path_length
    straight = ((start[0] - problem.goal[0]) ** 2 + (start[1] - problem.goal[1]) ** 2) ** 0.5
    assert a.path_length >= straight - problem.goal_radius - 1e-9
    assert a.checks > 2


def test_uniplan_run_and_summary():
    world = load_continuous_world(WORLD)
    problem = ContinuousProblem(world, collision="segment")
    run = run_uniplan(problem, "dynamic", "pi", offset=0, max_steps=100_000)
    assert run.solved and run.checks >= 1 and run.path_length > 0
    assert run.method == "dynamic (segment)"
    rows = summarise([run, run])
    assert rows[0].n == 2 and rows[0].success_rate == 1.0 and rows[0].median_checks == run.checks


def test_compare_all_methods():
    world = load_continuous_world(WORLD)
    runs = compare(world, n=2, collisions=("endpoint",))
    methods = {r.method for r in runs}
    assert methods == {"RRT", "RRTConnect", "scale-free (endpoint)", "dynamic (endpoint)"}
    table = compare_worlds([world], n=1, max_steps=50_000)
    assert table["worlds"][0]["rows"] and table["n"] == 1


def test_bad_input():
    problem = ContinuousProblem(load_continuous_world(WORLD), start=(0.05, 0.95))
    with pytest.raises(InputError, match="planner"):
        run_ompl(problem, "PRM")
    with pytest.raises(InputError, match="seed"):
        run_ompl(problem, seed=0)
    with pytest.raises(InputError, match="plan"):
        run_uniplan(ContinuousProblem(load_continuous_world(WORLD)), "spiral")


def test_markdown_table():
    from uniplan.bridges.ompl import markdown_table

    table = compare_worlds([load_continuous_world(WORLD)], n=1, max_steps=50_000)
    text = markdown_table(table)
    assert "| RRTConnect | 100% |" in text and text.count("\n|") >= 8


def test_ompl_log_level_is_restored():
    from ompl import util as ou

    before = ou.getLogLevel()
    run_ompl(ContinuousProblem(load_continuous_world(WORLD), start=(0.05, 0.95)), seed=2)
    assert ou.getLogLevel() == before
