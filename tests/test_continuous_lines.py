"""Straight segments of any direction (uniplan.continuous.collision.line_free / lines_free)
against the exact reference of tests/naive_lines.py."""

from __future__ import annotations

import numpy as np
import pytest

from naive_lines import naive_line_free
from uniplan.continuous import ContinuousWorld, VoxelGrid
from uniplan.continuous.collision import line_free, lines_free
from uniplan.continuous.geometry import compile_world
from uniplan.errors import InputError


def _worlds():
    rng = np.random.default_rng(7)
    discs = [(*rng.uniform(0.1, 0.9, 2), rng.uniform(0.02, 0.1)) for _ in range(12)]
    rects = []
    for _ in range(8):
        x, y = rng.uniform(0.05, 0.85, 2)
        rects.append((x, y, x + rng.uniform(0.01, 0.15), y + rng.uniform(0.01, 0.15)))
    polys = [
        [(0.2, 0.2), (0.45, 0.25), (0.3, 0.5)],
        [(0.6, 0.6), (0.9, 0.62), (0.7, 0.68), (0.75, 0.9)],
    ]
    occ = rng.random((6, 5, 4)) < 0.25
    balls3 = [(*rng.uniform(0.1, 0.9, 3), rng.uniform(0.05, 0.15)) for _ in range(6)]
    boxes3 = [(0.3, 0.3, 0.3, 0.45, 0.5, 0.4), (0.6, 0.1, 0.5, 0.7, 0.3, 0.9)]
    return {
        "discs": ContinuousWorld((0, 0, 1, 1), balls=discs),
        "rects": ContinuousWorld((0, 0, 1, 1), boxes=rects),
        "polygons": ContinuousWorld((0, 0, 1, 1), polygons=polys, balls=discs[:3]),
        "balls-boxes-3d": ContinuousWorld((0, 0, 0, 1, 1, 1), balls=balls3, boxes=boxes3),
        "voxels-3d": ContinuousWorld(
            (0, 0, 0, 1, 1, 1), voxels=VoxelGrid(occ, (0.1, 0.1, 0.1), (0.13, 0.15, 0.2))
        ),
    }


WORLDS = _worlds()


def _free_points(world, n, rng):
    pts = rng.uniform(world.lo, world.hi, (4 * n, world.d))
    return pts[world.points_free(pts)][:n]


@pytest.mark.parametrize("name", sorted(WORLDS))
def test_lines_free_matches_the_exact_reference(name):
    world = WORLDS[name]
    rng = np.random.default_rng(11)
    a, b = _free_points(world, 150, rng), _free_points(world, 150, rng)
    n = min(len(a), len(b))
    a, b = a[:n], b[:n]
    # short segments too (the shortcuts of learn_path are short)
    b[: n // 2] = a[: n // 2] + rng.normal(0, 0.05, (n // 2, world.d))
    b = np.clip(b, np.asarray(world.lo) + 1e-3, np.asarray(world.hi) - 1e-3)
    got = lines_free(compile_world(world), a, b)
    want = [naive_line_free(world, tuple(p), tuple(q)) for p, q in zip(a, b, strict=True)]
    assert got.tolist() == want
    assert 0 < sum(want) < n  # both answers occur


def test_touching_a_closed_obstacle_blocks():
    world = ContinuousWorld(
        (0, 0, 1, 1), balls=[(0.5, 0.5, 0.25)], boxes=[(0.75, 0.75, 0.875, 0.875)]
    )
    geo = compile_world(world)
    assert not line_free(geo, (0.125, 0.25), (0.875, 0.25))  # tangent to the disc
    assert line_free(geo, (0.125, 0.1875), (0.875, 0.1875))
    assert not line_free(geo, (0.625, 0.875), (0.875, 0.625))  # through the box's corner
    assert line_free(geo, (0.625, 0.8125), (0.8125, 0.625))
    assert not line_free(geo, (0.5, 0.5), (0.9, 0.1))  # starts inside an obstacle


def test_lines_free_refuses_bad_shapes():
    geo = compile_world(WORLDS["discs"])
    with pytest.raises(InputError, match="targets"):
        lines_free(geo, [[0.1, 0.1]], [[0.2, 0.2], [0.3, 0.3]])
    with pytest.raises(InputError, match="sources"):
        lines_free(geo, [[0.1, 0.1, 0.1]], [[0.2, 0.2, 0.2]])
