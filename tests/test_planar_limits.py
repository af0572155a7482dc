"""Issue 14, D4 and D7: numbers the lattice cannot hold are refused with one line."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from uniplan.cli.main import app
from uniplan.continuous import ContinuousProblem, ContinuousWorld, load_continuous_world
from uniplan.errors import InputError, UniplanError


def one_line(exc: Exception) -> str:
    text = str(exc)
    assert "\n" not in text
    return text


@pytest.mark.parametrize("extent", [1e-160, 1e-200, 5e-324])
def test_tiny_planar_extents_are_refused(extent):
    # D4: before the fix such a world loaded and its goal was never reached (r^2 = 0)
    with pytest.raises(InputError, match="too small for the lattice") as info:
        ContinuousWorld((0, 0, extent, extent))
    one_line(info.value)


def test_a_small_but_representable_world_still_reaches_its_goal():
    from uniplan.continuous import ScaleFreePlan, run_continuous

    scale = 2.0**-400
    world = ContinuousWorld((0, 0, scale, scale), start=(0.1 * scale, 0.9 * scale))
    result = run_continuous(ContinuousProblem(world), ScaleFreePlan("pi"), 10**6)
    unit = run_continuous(
        ContinuousProblem(ContinuousWorld((0, 0, 1, 1), start=(0.1, 0.9))),
        ScaleFreePlan("pi"),
        10**6,
    )
    assert result.reached and result.steps == unit.steps


@pytest.mark.parametrize(
    "kwargs",
    [
        {"bounds": (0, 0, 10**400, 1)},
        {"bounds": (0, 0, 1, 1), "balls": ((1e308, 0.5, 0.1),), "start": (0.5, 0.5)},
        {"bounds": (-1e300, -1e300, 1e300, 1e300)},
        {"bounds": (0, 0, 1, 1), "goal_radius": 1e308},
        {"bounds": (0, 0, 1, 1), "balls": ((0.5, 0.5, 1e-300),)},
    ],
)
def test_huge_planar_numbers_are_refused(kwargs):
    # D7: before the fix these raised OverflowError (or were accepted and overflowed later)
    with pytest.raises(InputError, match="for the lattice") as info:
        ContinuousWorld(**kwargs)
    one_line(info.value)


def test_huge_goal_radius_of_a_problem_is_refused():
    with pytest.raises(InputError, match=r"goal_radius.*too large"):
        ContinuousProblem(ContinuousWorld((0, 0, 1, 1)), goal_radius=1e308)


def test_400_digit_integer_in_a_file(tmp_path):
    path = tmp_path / "big.json"
    path.write_text('{"bounds": [0, 0, 1, 1], "discs": [[' + "9" * 400 + ", 0.5, 0.1]]}")
    with pytest.raises(UniplanError, match="400-digit integer is too large") as info:
        load_continuous_world(path)
    one_line(info.value)


@pytest.mark.parametrize(
    "args",
    [
        ["--goal-radius", "1e308"],
        ["--goal", "1e308,0.5"],
    ],
)
def test_cli_refuses_huge_numbers_with_exit_2(args):
    result = CliRunner().invoke(
        app, ["run", "--world", "discs:n=5:seed=1", *args, "--max-steps", "100"]
    )
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output


def test_cli_refuses_a_huge_file(tmp_path):
    path = tmp_path / "huge.json"
    path.write_text(json.dumps({"bounds": [-1e300, -1e300, 1e300, 1e300]}))
    result = CliRunner().invoke(app, ["run", "--world", str(path), "--max-steps", "100"])
    assert result.exit_code == 2, result.output


def test_spatial_worlds_apply_the_same_limits():
    with pytest.raises(InputError, match="too small for the lattice"):
        ContinuousWorld((0, 0, 0, 1e-160, 1e-160, 1e-160))
    with pytest.raises(InputError, match="too large for the lattice"):
        ContinuousWorld((0, 0, 0, 1, 1, 1), balls=((10**400, 0.5, 0.5, 0.1),))
    with pytest.raises(InputError, match="too large for the lattice"):
        ContinuousWorld((0, 0, 0, 1, 1, 1), goal_radius=1e308)
