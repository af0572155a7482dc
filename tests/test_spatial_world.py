"""d-dimensional worlds: schema, generator, bad input, geometry against the exact reference."""

from __future__ import annotations

import json

import numpy as np
import pytest

from naive_spatial import ExactWorld
from uniplan.continuous import ContinuousWorld, VoxelGrid, load_continuous_world
from uniplan.continuous.io import read_world_file, write_world_file
from uniplan.errors import InputError, MapFormatError, SpecError


def world3():
    occ = np.zeros((3, 3, 3), dtype=bool)
    occ[1, 1, 1] = True
    return ContinuousWorld(
        (0, 0, 0, 1, 1, 1),
        balls=((0.25, 0.75, 0.5, 0.125),),
        boxes=((0.5, 0.0, 0.0, 0.625, 0.25, 1.0),),
        voxels=VoxelGrid(occ, (0.25, 0.25, 0.25), 0.125),
        start=(0.0625, 0.9375, 0.0625),
        goal=(0.875, 0.125, 0.875),
        goal_radius=0.0625,
        name="w3",
    )


@pytest.mark.parametrize("suffix", [".json", ".toml"])
def test_file_round_trip(tmp_path, suffix):
    world = world3()
    path = tmp_path / f"w{suffix}"
    write_world_file(world, path)
    back = read_world_file(path)
    assert back == world
    np.testing.assert_array_equal(back.voxels.occupancy, world.voxels.occupancy)


def test_two_dimensional_names_and_planar_equivalence(tmp_path):
    data = {"bounds": [0, 0, 2, 1], "discs": [[0.5, 0.5, 0.1]], "rects": [[1, 0.2, 1.1, 0.6]]}
    path = tmp_path / "w.json"
    path.write_text(json.dumps(data))
    world = load_continuous_world(path)
    assert world.balls == ((0.5, 0.5, 0.1),) and world.boxes == ((1.0, 0.2, 1.1, 0.6),)
    assert world == load_continuous_world(path)


def test_generator_spec():
    world = load_continuous_world("balls:d=3:n=50:r=0.05..0.1:seed=1")
    assert world.d == 3 and len(world.balls) == 50 and world.name.startswith("balls:d=3")
    assert world.is_free(world.start) and world.is_free(world.goal)
    assert world.start == (0.05, 0.95, 0.05) and world.goal == (0.9, 0.1, 0.9)
    assert load_continuous_world("balls:d=4:n=5:seed=2").d == 4


def test_point_tests_match_the_exact_reference():
    world = world3()
    exact = ExactWorld(world)
    rng = np.random.default_rng(0)
    grid = np.arange(0, 17) / 16  # dyadic points, many on faces, edges and spheres
    pts = np.stack(np.meshgrid(grid, grid, grid, indexing="ij"), -1).reshape(-1, 3)
    pts = np.vstack([pts, rng.uniform(0, 1, (3000, 3))])
    from fractions import Fraction

    expected = [exact.free([Fraction(v) for v in p]) for p in pts]
    np.testing.assert_array_equal(world.points_free(pts), expected)
    assert [world.is_free(tuple(p)) for p in pts] == expected


@pytest.mark.parametrize(
    ("data", "match"),
    [
        ({"bounds": [0, 0, 0, 1, 1]}, "2d numbers"),
        ({"bounds": [0, 0, 0, 1, 0, 1]}, "lo < hi on axis 1"),
        ({"bounds": [0, 0, 0, 1, 1, 1], "balls": [[0.5, 0.5, 0.1]]}, r"balls\[0\]': expected 4"),
        ({"bounds": [0, 0, 0, 1, 1, 1], "balls": [[0.5, 0.5, 0.5, -0.1]]}, "radius"),
        ({"bounds": [0, 0, 0, 1, 1, 1], "boxes": [[0.5, 0, 0, 0.4, 1, 1]]}, "boxes"),
        ({"bounds": [0, 0, 0, 1, 1, 1], "start": [0.5, 0.5]}, "start': expected 3"),
        ({"bounds": [0, 0, 0, 1, 1, 1], "start": [2, 0.5, 0.5]}, "strictly inside"),
        (
            {"bounds": [0, 0, 0, 1, 1, 1], "balls": [[0.5, 0.5, 0.5, 0.2]], "start": [0.5] * 3},
            r"inside obstacle balls\[0\]",
        ),
        ({"bounds": [0, 0, 0, 1, 1, 1], "discs": []}, "a 2-D name"),
        (
            {"bounds": [0, 0, 0, 1, 1, 1], "polygons": [[[0, 0], [1, 0], [0, 1]]]},
            "needs a 2-D world",
        ),
        (
            {
                "bounds": [0, 0, 0, 1, 1, 1],
                "voxels": {
                    "origin": [0, 0, 0],
                    "size": 0.1,
                    "shape": [2, 2, 2],
                    "blocked": [[0, 2, 0]],
                },
            },
            "outside the shape",
        ),
        ({"bounds": [0, 0, 0, 1, 1, 1], "colour": 1}, "unknown key"),
    ],
)
def test_bad_files_give_one_line_errors(tmp_path, data, match):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    with pytest.raises(InputError, match=match) as info:
        read_world_file(path)
    assert "\n" not in str(info.value) and str(path) in str(info.value)


def test_non_utf8_and_malformed_files(tmp_path):
    path = tmp_path / "bad.json"
    path.write_bytes(b'{"bounds": [0, 0, 1, 1], "x": "\xff"}')
    with pytest.raises(MapFormatError, match="not UTF-8"):
        read_world_file(path)
    path.write_text("{")
    with pytest.raises(MapFormatError, match="malformed json"):
        read_world_file(path)


@pytest.mark.parametrize(
    "spec",
    [
        "balls:n=5",
        "balls:d=3",
        "balls:d=1:n=3",
        "balls:d=3:n=5:seed=-1",
        "balls:d=3:n=x",
        "balls:d=3:n=5:r=-0.1..0.1",
        "balls:d=3:n=5:color=red",
    ],
)
def test_bad_specs(spec):
    with pytest.raises(SpecError) as info:
        load_continuous_world(spec)
    assert "\n" not in str(info.value)


def test_voxel_faces_are_blocked():
    occ = np.zeros((2, 2, 2), dtype=bool)
    occ[0, 0, 0] = True
    world = ContinuousWorld((0, 0, 0, 1, 1, 1), voxels=VoxelGrid(occ, (0, 0, 0), 0.5))
    assert not world.is_free((0.5, 0.25, 0.25))  # on the face of the blocked voxel
    assert world.is_free((0.5 + 1e-12, 0.25, 0.25))
    assert world.obstacle_at((0.25, 0.25, 0.25)) == "voxels[0, 0, 0]"


def test_squared_distance_adds_as_the_kernels_do():
    # plain left-to-right float addition: 1 + 1e-16 + 1e-16 stays 1 (a compensated sum,
    # Python's sum() from 3.12 on, gives 1 + 2^-52 and would disagree with the kernels)
    from uniplan.continuous.world import squared_distance

    assert squared_distance((1.0, 1e-8, 1e-8), (0.0, 0.0, 0.0)) == 1.0
    world = ContinuousWorld((0, 0, 0, 2, 2, 2), balls=((0.0, 0.5, 0.5, 1.0),))
    edge = (1.0, 0.5 + 1e-8, 0.5 + 1e-8)  # on the sphere in the kernels' arithmetic
    assert world.obstacle_at(edge) == "balls[0]"
    assert not world.points_free(np.array([edge]))[0]
