"""Regression tests of issue 22's crash classes N2, N3, N7 (action maps, repeated spec
keys), N8, N8b and N10: each failed before its fix."""

from __future__ import annotations

import re

import numpy as np
import pytest
from typer.testing import CliRunner

from uniplan.cli.main import app
from uniplan.errors import UniplanError

LONG = "a" * 300


def _cli(*args: str):
    return CliRunner().invoke(app, list(args))


def _assert_cli_error(result, match: str) -> str:
    assert result.exit_code == 2, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), result.stderr
    assert re.search(match, lines[0]), lines[0]
    return lines[0]


def _one_line(exc: BaseException) -> str:
    text = str(exc)
    assert "\n" not in text and text
    return text


# --- N2: a lattice file naming a map or primitives file of 300 characters


@pytest.mark.parametrize(
    ("body", "match"),
    [
        (f'map = "{LONG}.map"\nprimitives = "unicycle"\n', r"key 'map'.*File name too long"),
        (f'map = "grid:5x5"\nprimitives = "{LONG}.mprim"\n', r"File name too long"),
    ],
)
def test_n2_lattice_file_with_a_long_name(tmp_path, body, match):
    from uniplan.loading import load_world

    path = tmp_path / "lat.toml"
    path.write_text(body + "start = [1, 1, 0]\ngoal = [3, 3]\n")
    with pytest.raises(UniplanError, match=match) as info:
        load_world(path)
    _one_line(info.value)
    _assert_cli_error(_cli("world", "info", str(path)), match)


# --- N3: .mprim poses and end offsets far from the start

MPRIM = """\
resolution_m: 0.500000
numberofangles: 2
totalnumberofprimitives: 2
primID: 0
startangle_c: 0
endpose_c: 1 0 0
additionalactioncostmult: 1
intermediateposes: 3
0.0000 0.0000 0.0000
{x} 0.0000 0.0000
0.5000 0.0000 0.0000
primID: 0
startangle_c: 1
endpose_c: {dx} 0 1
additionalactioncostmult: 1
intermediateposes: 2
0.0000 0.0000 3.1416
{ex} 0.0000 3.1416
"""


@pytest.mark.parametrize("x", ["9223372036854775808", "1e15", "1e5", "1e9", "-2049"])
def test_n3_far_intermediate_pose_is_one_line(tmp_path, x):
    from uniplan.errors import MapFormatError
    from uniplan.worlds.mprim import read_mprim

    path = tmp_path / "far.mprim"
    path.write_text(MPRIM.format(x=x, dx=-1, ex=-0.5))
    with pytest.raises(MapFormatError, match=r"line 10: pose 2 of 3: .* more than 4096 cells"):
        read_mprim(path)
    lat = tmp_path / "lat.toml"
    lat.write_text('map = "grid:5x5"\nprimitives = "far.mprim"\nstart = [1, 1, 0]\n')
    _assert_cli_error(_cli("world", "info", str(lat)), r"far\.mprim, line 10: pose 2 of 3")


def test_n3_far_end_offset_is_one_line(tmp_path):
    from uniplan.errors import MapFormatError
    from uniplan.worlds.mprim import read_mprim

    path = tmp_path / "far.mprim"
    path.write_text(MPRIM.format(x=0.25, dx=-5000, ex=-2500))
    with pytest.raises(MapFormatError, match=r"line 14: endpose_c: offset \(-5000, 0\) is more"):
        read_mprim(path)


def test_n3_a_primitive_longer_than_the_map_never_applies(tmp_path):
    """Within the bound, a sweep beyond the map stays put (no padding by its length)."""
    from naive_lattice import naive_lattice_step
    from uniplan.worlds.grid import GridWorld
    from uniplan.worlds.lattice import LatticeWorld
    from uniplan.worlds.mprim import read_mprim

    path = tmp_path / "long.mprim"
    path.write_text(MPRIM.format(x=2000.0, dx=-1, ex=-0.5))  # 4000 cells out and back
    world = LatticeWorld(GridWorld(np.ones((4, 5), bool)), read_mprim(path))
    free, by_angle = world.grid.free.tolist(), world.primitives.by_angle
    for s in range(world.n_states):
        pose = world.cell_of(s)
        for a in range(world.n_actions):
            want = naive_lattice_step(free, by_angle, 0.5, pose, a)
            assert world.cell_of(world.table[s, a]) == want
    assert all(world.table[s, 0] == s for s in range(0, world.n_states, 2))  # heading 0 stays


# --- N8: scaling with repeated sizes; N8b: passage widths below float resolution


def test_n8_scaling_with_repeated_sizes():
    from uniplan.study.scaling import fit_power_law, scaling_study

    with pytest.raises(UniplanError, match=r"at least 3 distinct sizes"):
        scaling_study("box2", [4, 4, 4])
    with pytest.raises(UniplanError, match=r"same number of states"):
        fit_power_law([9, 9, 9], [1.0, 2.0, 3.0])
    _assert_cli_error(_cli("scaling", "--sizes", "4,4,4", "--json"), r"3 distinct sizes")


def test_n8b_passage_with_subnormal_widths():
    from uniplan.study.passage import first_fine_stage

    _assert_cli_error(
        _cli("passage", "--eps", "1e-320,1e-310,1e-300", "--json"), r"eps: expected widths in"
    )
    assert first_fine_stage("scale-free:w=1", 1e-300) is None  # beyond 10^18 stages


# --- N10: passage means and counts at censored and skipped widths


def test_n10_passage_json_is_consistent_at_censored_and_skipped_widths():
    import json

    args = ["passage", "--eps", "0.1,0.2,0.3", "--plans", "bump-halve", "--trials", "4",
            "--max-steps", "10", "--no-progress", "--json"]  # fmt: skip
    result = _cli(*args)
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    # the widest width ran and nothing reached: no mean, a lower bound at the budget
    assert data["run"]["bump-halve"] == [4, 0, 0]
    assert data["reached"]["bump-halve"] == [0, None, None]
    assert data["mean_steps"]["bump-halve"] == [None, None, None]
    assert data["mean_steps_at_least"]["bump-halve"] == [10.0, None, None]
    cells = data["by_source"]["bump-halve"]["pi"]
    assert cells[0]["mean"] is None and cells[0]["mean_at_least"] == 10.0
    assert cells[1] == {"run": 0, "reached": None, "mean": None, "mean_at_least": None,
                        "median": None, "walks": None}  # fmt: skip


# --- N7: an action_map error reported under its own key; repeated keys in world specs


def test_n7_action_map_error_names_the_action_map_key(tmp_path):
    from uniplan.errors import SpecError
    from uniplan.study import parse_spec

    text = ('name = "s"\nsources = ["pi"]\n[[worlds]]\nspec = "grid:3x3"\n[[plans]]\n'
            'kind = "rich"\naction_map = [0, 1, 2, 9223372036854775808]\n')  # fmt: skip
    with pytest.raises(SpecError, match=r"line 7: key 'plans\[0\]\.action_map': action map") as i:
        parse_spec(text, base_dir=tmp_path)
    _one_line(i.value)


@pytest.mark.parametrize(
    "spec",
    ["random:10x10:seed=1:seed=2", "maze:5x5:seed=1:braid=0.5:seed=2", "discs:n=3:n=4",
     "lattice:map=grid:5x5:primitives=unicycle:primitives=ackermann"],
)  # fmt: skip
def test_n7_repeated_key_in_a_world_spec(spec):
    from uniplan.loading import load_world

    with pytest.raises(UniplanError, match=r"key '\w+' given twice") as info:
        load_world(spec)
    _one_line(info.value)
    _assert_cli_error(_cli("world", "info", spec), r"given twice")


def test_n7_repeated_key_in_an_env_spec():
    from uniplan.bridges.rl_envs import parse_env_spec

    with pytest.raises(UniplanError, match=r"key 'map_name' given twice"):
        parse_env_spec("FrozenLake-v1:map_name=4x4:map_name=8x8")
