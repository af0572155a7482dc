"""Issue 22 crash classes of the continuous worlds: one-line errors or a bounded run."""

from __future__ import annotations

import json

import pytest

from uniplan.continuous import ContinuousWorld, lattice_depth, load_continuous_world
from uniplan.errors import InputError, MapFormatError, SpecError


def test_n1_a_subnormal_unit_step_is_refused_in_one_line():
    world = ContinuousWorld((0, 0, 0, 1, 1, 1))
    for s0 in (1e-310, 5e-324):  # the ratio extent / s0 overflowed to inf before
        with pytest.raises(InputError, match="too small") as info:
            lattice_depth(world, s0)
        assert "\n" not in str(info.value)


def test_n4_ragged_voxel_occupancy_is_a_format_error(tmp_path):
    path = tmp_path / "ragged.json"
    voxels = {"origin": [0, 0, 0], "size": 0.1, "occupancy": [[[0, 1], [1]], [[0, 0], [0, 0]]]}
    path.write_text(json.dumps({"bounds": [0, 0, 0, 1, 1, 1], "voxels": voxels}))
    with pytest.raises(MapFormatError, match=r"voxels\.occupancy"):
        load_continuous_world(str(path))


def test_n5_a_twelve_dimensional_problem_diagnoses_without_a_huge_grid():
    problem = load_continuous_world("balls:d=12:n=5").make_problem()
    report = problem.diagnose()  # the coarsest X_grid has 4^12 points: not built
    assert report["connectivity"]["reachable"] is None and report["warnings"] == []


def test_n6_balls_has_the_same_cap_on_n_as_discs():
    for spec in ("balls:d=3:n=100000000", "discs:n=100000000"):
        with pytest.raises(SpecError, match=r"0\.\.100,000"):
            load_continuous_world(spec)


@pytest.mark.parametrize("spec", ["balls:d=3:n=5:d=4", "discs:n=5:seed=1:seed=2"])
def test_n7_a_repeated_spec_key_is_refused(spec):
    with pytest.raises(SpecError, match="given twice"):
        load_continuous_world(spec)
