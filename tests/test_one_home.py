"""One home each: every seed check in uniplan.checks, every default budget in uniplan.limits."""

from __future__ import annotations

import inspect

import numpy as np
import pytest

from uniplan import limits
from uniplan.analysis import hitting_dist
from uniplan.bridges.movingai import run_bench
from uniplan.continuous import random_balls
from uniplan.digits.synthetic import RandomSource
from uniplan.errors import UniplanError
from uniplan.worlds.generators import random_world
from uniplan.worlds.mazes import maze
from uniplan.worlds.voxels import random_voxels, voxel_maze

SEEDED = {
    "maze": lambda seed: maze(5, 5, seed=seed),
    "random_world": lambda seed: random_world(8, 8, 0.2, seed=seed),
    "random_voxels": lambda seed: random_voxels((4, 4, 4), 0.2, seed=seed),
    "voxel_maze": lambda seed: voxel_maze((3, 3, 3), seed=seed),
    "random_balls": lambda seed: random_balls(2, 3, seed=seed),
    "RandomSource": lambda seed: RandomSource(seed),
}


@pytest.mark.parametrize("name", sorted(SEEDED))
@pytest.mark.parametrize("bad", [3.0, True, -1, "3"])
def test_every_seed_check_refuses_the_same_values(name, bad):
    with pytest.raises(UniplanError, match=r"seed: expected an integer >= 0"):
        SEEDED[name](bad)


@pytest.mark.parametrize("name", sorted(SEEDED))
def test_every_seed_check_takes_numpy_integers(name):
    SEEDED[name](np.int64(3))


def test_default_budgets_come_from_limits():
    assert hitting_dist.DEFAULT_MAX_STEPS is limits.DEFAULT_MAX_STEPS
    default = inspect.signature(run_bench).parameters["max_steps"].default
    assert default is limits.DEFAULT_MAX_STEPS
