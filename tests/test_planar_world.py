"""Planar worlds: validation, files (JSON/TOML round trip, malformed input), specs."""

from __future__ import annotations

import json
import math

import pytest

from uniplan.continuous import ContinuousWorld, load_continuous_world, random_balls
from uniplan.errors import InputError, MapFormatError, SpecError


def sample_world():
    return ContinuousWorld(
        (0.0, 0.0, 2.0, 1.0),
        balls=((0.5, 0.5, 0.1), (0.1 + 0.2, 0.7, 1 / 3 * 0.1)),
        boxes=((1.0, 0.2, 1.2, 0.8),),
        polygons=(((1.4, 0.1), (1.8, 0.1), (1.6, 0.4)),),
        start=(0.05, 0.95),
        goal=(1.9, 0.9),
        goal_radius=0.05,
    )


@pytest.mark.parametrize("suffix", [".json", ".toml"])
def test_round_trip(tmp_path, suffix):
    world = sample_world()
    path = tmp_path / f"w{suffix}"
    world.to_file(path)
    back = ContinuousWorld.from_file(path)
    assert back == world  # floats round-trip exactly
    assert load_continuous_world(str(path)) == world


def test_point_tests():
    world = sample_world()
    assert world.is_free((0.05, 0.05))
    assert not world.is_free((0.5, 0.5))  # disc
    assert not world.is_free((0.6, 0.5))  # closed disc boundary
    assert not world.is_free((1.1, 0.5))  # rect
    assert not world.is_free((1.6, 0.2))  # polygon
    assert not world.is_free((1.6, 0.1))  # polygon edge
    assert not world.is_free((0.0, 0.5))  # box border is not in int X
    assert world.obstacle_at((1.1, 0.5)) == "rects[0]"


@pytest.mark.parametrize(
    ("data", "key"),
    [
        ({}, "bounds"),
        ({"bounds": [0, 0, 1]}, "bounds"),
        ({"bounds": [0, 0, 1, 1], "discs": [[0.5, 0.5]]}, "discs[0]"),
        ({"bounds": [0, 0, 1, 1], "discs": "x"}, "discs"),
        ({"bounds": [0, 0, 1, 1], "polygons": [[[0, 0], [1]]]}, "polygons[0][1]"),
        ({"bounds": [0, 0, 1, 1], "start": [0.5, "a"]}, "start"),
        ({"bounds": [0, 0, 1, 1], "goal_radius": "big"}, "goal_radius"),
        ({"bounds": [0, 0, 1, 1], "obstacles": []}, "obstacles"),
    ],
)
def test_malformed_file_names_key(tmp_path, data, key):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    with pytest.raises(MapFormatError, match=key.replace("[", r"\[").replace("]", r"\]")):
        load_continuous_world(path)


def test_not_json(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text("{bounds: ")
    with pytest.raises(MapFormatError, match="malformed json"):
        load_continuous_world(path)
    path = tmp_path / "bad.toml"
    path.write_text("bounds = [0, 0,")
    with pytest.raises(MapFormatError, match="malformed toml"):
        load_continuous_world(path)


@pytest.mark.parametrize(
    ("data", "match"),
    [
        ({"bounds": [0, 0, 1, 1], "discs": [[0.5, 0.5, -0.1]]}, "radius"),
        ({"bounds": [1, 0, 0, 1]}, "lo < hi"),
        ({"bounds": [0, 0, 1, 1], "start": [2, 0.5]}, "start"),
        ({"bounds": [0, 0, 1, 1], "discs": [[0.5, 0.5, 0.2]], "start": [0.5, 0.5]}, "discs"),
        ({"bounds": [0, 0, 1, 1], "goal_radius": 0}, "goal_radius"),
    ],
)
def test_bad_values(tmp_path, data, match):
    path = tmp_path / "w.json"
    path.write_text(json.dumps(data))
    with pytest.raises(InputError, match=match) as info:
        load_continuous_world(path)
    assert "\n" not in str(info.value) and str(path) in str(info.value)


def test_overlapping_and_degenerate_shapes_accepted():
    world = ContinuousWorld(
        (0, 0, 1, 1),
        balls=((0.5, 0.5, 0.2), (0.55, 0.5, 0.2), (0.1, 0.1, 0.0)),
        boxes=((0.2, 0.2, 0.2, 0.6),),
    )
    assert not world.is_free((0.2, 0.4))  # zero-width rect still blocks its segment


def test_spec_defaults():
    world = load_continuous_world("discs:n=20:r=0.03..0.08:seed=1")
    assert world.bounds == (0.0, 0.0, 1.0, 1.0)
    assert len(world.discs) == 20
    assert world.start == (0.05, 0.95) and world.goal == (0.9, 0.1)
    assert world.goal_radius == 0.05
    for cx, cy, r in world.discs:
        assert 0.03 <= r <= 0.08
        assert math.dist((cx, cy), world.goal) > r + world.goal_radius
    assert load_continuous_world("discs:n=20:r=0.03..0.08:seed=1") == world  # seeded


def test_spec_options():
    world = load_continuous_world(
        "discs:n=5:size=4x2:seed=3:start=0.5,0.5:goal=3,1:goal_radius=0.2"
    )
    assert world.bounds == (0.0, 0.0, 4.0, 2.0)
    assert world.start == (0.5, 0.5) and world.goal == (3.0, 1.0) and world.goal_radius == 0.2


@pytest.mark.parametrize(
    "spec", ["discs:seed=1", "discs:n=x", "discs:n=3:colour=red", "discs:n=3:r", "discs:n=-1"]
)
def test_spec_errors(spec):
    with pytest.raises(InputError):
        load_continuous_world(spec)


def test_unknown_suffix():
    with pytest.raises(SpecError):
        load_continuous_world("world.yaml")


def test_random_discs_keep_start_free():
    world = random_balls(2, 200, (0.02, 0.05), seed=4)
    assert world.is_free(world.start) and world.is_free(world.goal)


def test_load_world_delegates():
    from uniplan.loading import load_world

    world = load_world("discs:n=4:seed=2")
    assert isinstance(world, ContinuousWorld) and len(world.discs) == 4
