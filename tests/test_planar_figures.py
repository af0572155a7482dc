"""Planar figures: run path coloured by step size, plan histograms."""

from __future__ import annotations

import numpy as np
import pytest

from uniplan.continuous import (
    ContinuousProblem,
    ContinuousWorld,
    DynamicStepPlan,
    ScaleFreePlan,
    run_continuous,
)
from uniplan.engine import trials


class Digits:
    name = "hand"

    def __init__(self, seed):
        self.values = np.random.default_rng(seed).integers(0, 4, size=400_000, dtype=np.uint8)

    def digits(self, offset, count, base=4):
        return self.values[offset : offset + count]


def problem():
    world = ContinuousWorld(
        (0, 0, 1, 1),
        balls=((0.5, 0.5, 0.15),),
        boxes=((0.1, 0.1, 0.2, 0.3),),
        polygons=(((0.7, 0.7), (0.9, 0.7), (0.8, 0.9)),),
    )
    return ContinuousProblem(world)


def test_plot_run(tmp_path):
    import uniplan.figures.planar as figures

    result = run_continuous(problem(), ScaleFreePlan(Digits(1)), 50_000, record_trajectory=True)
    out = tmp_path / "run.png"
    fig = figures.plot_planar_run(problem(), result, title="t", out=out)
    assert out.stat().st_size > 0 and fig is not None
    with pytest.raises(ValueError, match="record_trajectory"):
        figures.plot_planar_run(problem(), run_continuous(problem(), ScaleFreePlan(Digits(1)), 10))


def test_plot_histogram(tmp_path):
    import uniplan.figures.planar as figures

    sets = {
        "scale-free": trials(
            problem(), ScaleFreePlan(Digits(2)), n=8, spacing=1000, max_steps=50_000
        ),
        "dynamic": trials(problem(), DynamicStepPlan(Digits(2)), n=8, spacing=1000, max_steps=3),
    }
    out = tmp_path / "hist.png"
    figures.plot_trial_histogram(sets, out=out)
    assert out.stat().st_size > 0
