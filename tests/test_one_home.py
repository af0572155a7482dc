"""One home each: every seed check in uniplan.checks, every default budget in uniplan.limits."""

from __future__ import annotations

import dataclasses
import inspect
import pathlib
import re

import numpy as np
import pytest

from uniplan import checks, limits
from uniplan.analysis import hitting_dist
from uniplan.bridges.exploration import ExploreConfig
from uniplan.bridges.movingai import run_bench
from uniplan.continuous import random_balls
from uniplan.digits import get_source
from uniplan.digits.rich import BiasedSource
from uniplan.digits.synthetic import RandomSource
from uniplan.errors import UniplanError
from uniplan.loading import load_world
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
    "BiasedSource": lambda seed: BiasedSource("0.4", seed),
    "ExploreConfig": lambda seed: ExploreConfig(seed=seed),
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


@pytest.mark.parametrize("text", ["3.0", "1_000", "x", "-1"])
def test_seeds_in_names_and_specs_read_as_integers_only(text):
    with pytest.raises(UniplanError, match="seed"):
        get_source(f"biased:p=0.4:seed={text}")
    with pytest.raises(UniplanError, match="seed"):
        load_world(f"maze:5x5:seed={text}")


def test_integer_text_has_one_rule():
    assert checks.text_int(" 12 ") == 12 and checks.int_param("7", "k") == 7
    for bad in ("3.0", "1_000", "", "+", "\u0663"):
        with pytest.raises(ValueError):
            checks.text_int(bad)


def test_no_hand_written_integer_checks_outside_checks():
    """Integer and seed checks live in uniplan.checks: no module tests ``isinstance(x, int)``
    against bool by hand (the drift of issue 21: ``seed=3.0`` taken here, refused there)."""
    pattern = re.compile(r"isinstance\([^)]*\bbool\b[^)]*\)\s*or\s*(not\s+isinstance|int\()")
    src = pathlib.Path(checks.__file__).parent
    offenders = [
        str(path.relative_to(src))
        for path in src.rglob("*.py")
        if path.name != "checks.py" and pattern.search(path.read_text(encoding="utf-8"))
    ]
    assert not offenders, offenders


def test_default_budgets_are_the_limits_numbers():
    from uniplan.analysis.cover import cover_times
    from uniplan.study.spec import StudySpec

    fields = {f.name: f.default for f in dataclasses.fields(StudySpec)}
    assert fields["max_steps"] is limits.DEFAULT_MAX_STEPS
    assert fields["trials"] is limits.DEFAULT_TRIALS and fields["spacing"] is limits.DEFAULT_SPACING
    cover = inspect.signature(cover_times).parameters["max_steps"].default
    assert cover is limits.DEFAULT_COVER_MAX_STEPS


@pytest.mark.parametrize(
    "call",
    [
        lambda: checks.check_real(10**400, "x"),
        lambda: checks.check_real("9" * 400, "x"),
        lambda: random_balls(2, 1, bounds=(0, 0, 10**400, 1)),
        lambda: random_balls(2, 1, r_range=(0.1, "9" * 400)),
    ],
)
def test_huge_values_are_named_in_one_short_line(call):
    with pytest.raises(UniplanError) as info:
        call()
    text = str(info.value)
    assert "\n" not in text and len(text) < 200, text
    assert "characters)" in text or "too large" in text, text
