"""Lattice worlds: the compiled table against a naive step, the digit rule, footprints,
files and specs, and the discrete tools (engine, trials, certify, learn) running unchanged."""

from __future__ import annotations

import numpy as np
import pytest

from naive_engine import naive_run
from naive_lattice import naive_lattice_step
from test_worlds_mprim import SMALL
from uniplan.errors import InputError, MapFormatError, SpecError
from uniplan.loading import load_world
from uniplan.problem import Problem
from uniplan.worlds import GridWorld, is_discrete_world
from uniplan.worlds.lattice import LatticeWorld
from uniplan.worlds.mprim import read_mprim
from uniplan.worlds.primitives import builtin_set

ROOM = """\
##########
#........#
#........#
#...##...#
#........#
#.......##
##########
"""


def _random_grid(w, h, density, seed):
    rng = np.random.default_rng(seed)
    free = rng.random((h, w)) >= density
    free[0, 0] = True
    return GridWorld(free)


def _check_against_naive(world):
    free = world.grid.free.tolist()
    by_angle = world.primitives.by_angle
    for s in range(world.n_states):
        pose = world.cell_of(s)
        for a in range(world.n_actions):
            want = naive_lattice_step(free, by_angle, world.primitives.resolution, pose, a)
            assert world.cell_of(world.table[s, a]) == want, (pose, a)


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize(
    ("name", "n"), [("unicycle-reverse", 8), ("ackermann", 16), ("unicycle-noturn", 16)]
)
def test_table_matches_the_naive_step(seed, name, n):
    world = LatticeWorld(_random_grid(9, 7, 0.2, seed), builtin_set(name, n))
    assert world.table.dtype == np.uint32 and world.table.flags.c_contiguous
    assert world.n_states == world.grid.n_states * n
    _check_against_naive(world)


def test_mixed_counts_from_a_file_follow_the_digit_rule(tmp_path):
    path = tmp_path / "small.mprim"
    path.write_text(SMALL)
    world = LatticeWorld(_random_grid(8, 6, 0.15, 4), read_mprim(path))
    assert world.n_actions == 3  # heading 0 has three primitives, the others one
    _check_against_naive(world)
    states = np.arange(world.n_states)
    for h in (1, 2, 3):  # digits past a heading's count stay put
        rows = states[states % 4 == h]
        assert (world.table[rows, 1] == rows).all() and (world.table[rows, 2] == rows).all()


def test_protocol_and_cells():
    world = LatticeWorld(GridWorld.from_text(ROOM), builtin_set("unicycle-reverse", 8))
    assert is_discrete_world(world) and world.ndim == 3
    s = world.state_of((3, 2, 5))
    assert world.cell_of(s) == (3, 2, 5)
    assert world.poses([s, 0]).tolist() == [[3, 2, 5], [1, 1, 0]]
    for bad, message in [((3, 2, 8), "heading expected 0..7"), ((0, 0, 0), "blocked"),
                         ((30, 2, 0), "outside the map"), ("x", "expected a pose")]:  # fmt: skip
        with pytest.raises(InputError, match=message):
            world.state_of(bad, "start")
    assert len(world.goal_poses((8, 4))) == 8 and world.goal_poses((8, 4, 2)) == ((8, 4, 2),)


def test_footprint_narrows_the_moves():
    corridor = GridWorld.from_text("#######\n.......\n#######\n")
    prims = builtin_set("unicycle-reverse", 4)
    thin = LatticeWorld(corridor, prims, footprint=(2.0, 0.6))
    wide = LatticeWorld(corridor, prims, footprint=(2.0, 2.0))
    point = LatticeWorld(corridor, prims)
    s = point.state_of((3, 1, 0))
    assert point.cell_of(point.table[s, 0]) == (4, 1, 0)
    assert thin.cell_of(thin.table[s, 0]) == (4, 1, 0)  # a thin car drives along
    assert wide.table[s, 0] == s  # a wide one does not fit
    # a footprint only ever removes moves
    for big in (thin, wide):
        moved = big.table != np.arange(big.n_states)[:, None]
        assert (point.table[moved] == big.table[moved]).all()
    with pytest.raises(InputError, match="footprint"):
        LatticeWorld(corridor, prims, footprint=(0, 1))


def _files(tmp_path, **keys):
    (tmp_path / "room.txt").write_text(ROOM)
    body = {"map": '"room.txt"', "primitives": '"unicycle-reverse"', "headings": "8",
            "start": "[1, 1, 0]", "goal": "[8, 4]"}  # fmt: skip
    body.update(keys)
    text = "\n".join(f"{k} = {v}" for k, v in body.items() if v is not None)
    path = tmp_path / "car.toml"
    path.write_text(text + "\n")
    return path


def test_lattice_file_and_spec_load_through_load_world(tmp_path):
    world = load_world(str(_files(tmp_path)))
    assert isinstance(world, LatticeWorld) and world.n_headings == 8
    assert world.start_cell == (1, 1, 0) and len(world.goal_cells) == 8
    problem = Problem(world)  # the file's start and goal are the defaults
    assert problem.start_cell == (1, 1, 0) and problem.reachable
    spec = (
        f"lattice:map={tmp_path / 'room.txt'}:primitives=unicycle-reverse:headings=8"
        ":start=1,1,0:goal=8,4,2"
    )
    same = load_world(spec)
    assert np.array_equal(same.table, world.table) and same.goal_cells == ((8, 4, 2),)
    gen = load_world("lattice:map=maze:5x5:seed=1:primitives=ackermann:headings=8")
    assert gen.grid.name == "maze:5x5:seed=1"
    (tmp_path / "car.json").write_text(
        '{"map": "room.txt", "primitives": "small.mprim", "start": [1, 1, 0], "goal": [8, 4]}'
    )
    (tmp_path / "small.mprim").write_text(SMALL)
    assert load_world(str(tmp_path / "car.json")).n_headings == 4


@pytest.mark.parametrize(
    ("keys", "message"),
    [
        ({"start": "[1, 1, 9]"}, r"car.toml: start \(1,1,9\): heading expected 0..7"),
        ({"start": "[1, 1]"}, "key 'start' expected 3 integers"),
        ({"goal": "[0, 0]"}, r"goal \(0,0\) is blocked"),
        ({"goal": '"x"'}, "key 'goal' expected 2 or 3 integers"),
        ({"primitives": '"bicycle"'}, "key 'primitives' expected a .mprim file or one of"),
        ({"primitives": '"none.mprim"'}, r"none.mprim: no such file"),
        ({"map": '"none.txt"'}, "none.txt"),
        ({"headings": "2"}, "headings: expected an integer in 4..64"),
        ({"headings": "true"}, "key 'headings' expected a positive integer"),
        ({"colour": "1"}, "unknown key 'colour'"),
        (
            {"resolution": "0.5"},
            "map resolution 0.5 m does not match the primitives' resolution_m 1",
        ),
        ({"footprint": "[1]"}, "footprint"),
    ],
)
def test_bad_lattice_files_give_one_line(tmp_path, keys, message):
    with pytest.raises(MapFormatError, match=message) as info:
        load_world(str(_files(tmp_path, **keys)))
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("lattice:primitives=unicycle", "expected lattice:map=PATH:primitives=NAME"),
        ("lattice:map=maze:5x5:primitives=unicycle:start=a", "key 'start' expected integers"),
        ("lattice:map=maze:5x5:primitives=unicycle:headings=x", "key 'headings' expected a number"),
        ("lattice:map=maze:5x5:primitives=unicycle:primitives=ackermann", "given twice"),
        ("lattice:map=maze:5x5:primitives=unicycle:foo", "got 'unicycle:foo'"),
    ],
)
def test_bad_lattice_specs(spec, message):
    with pytest.raises(SpecError, match=message):
        load_world(spec)


def test_engine_trials_certify_and_learn_run_unchanged():
    from uniplan.analysis import certify, learn_optimal_plan
    from uniplan.digits import get_source
    from uniplan.engine import run, trials
    from uniplan.plans.rich import RichPlan

    world = LatticeWorld(
        GridWorld.from_text(ROOM), builtin_set("unicycle-reverse", 8), start=(1, 1, 0), goal=(8, 4)
    )
    problem = Problem(world)
    k = world.n_actions
    digits = get_source("pi").digits(0, 200_000, k)
    result = run(problem, RichPlan("pi"), max_steps=100_000)
    steps, visited, _, _ = naive_run(world.table, problem.start_state, problem.goal_states,
                                     digits, 0, 100_000)  # fmt: skip
    assert result.steps == steps and result.visited == visited
    offsets = [0, 1, 7, 100, 1000]
    merged = trials(problem, "pi", offsets=offsets, max_steps=50_000, coalesce="merge")
    alone = trials(problem, "pi", offsets=offsets, max_steps=50_000, coalesce="off")
    for a, b, o in zip(merged.steps, alone.steps, offsets, strict=True):
        want = naive_run(world.table, problem.start_state, problem.goal_states, digits, o, 50_000)
        assert a == b == (-1 if want[0] is None else want[0])
    cert = certify(world, problem.goal_mask, RichPlan("pi"), 20_000)
    assert cert.universal in (True, False)
    learned = learn_optimal_plan(problem, RichPlan("pi"), 20_000)
    assert learned.optimal_length == problem.distance
