"""Theory figures are drawn from real results (files written, non-empty)."""

from __future__ import annotations

import numpy as np

from naive_theory import ArrayPlan, grid_world
from uniplan.analysis import certify, digit_stats, learn_optimal_plan


class _Problem:
    def __init__(self, world, start, goal):
        self.world, self.start_state = world, start
        self.goal_mask = np.zeros(world.n_states, dtype=bool)
        self.goal_mask[goal] = True


def test_learning_figure(tmp_path):
    from uniplan.figures.theory import plot_learning

    world = grid_world("....\n....")
    actions = np.random.default_rng(0).integers(0, 4, 5000).astype(np.uint8)
    result = learn_optimal_plan(_Problem(world, 0, 7), ArrayPlan(actions), 5000)
    assert plot_learning(result, tmp_path / "learn.png").stat().st_size > 1000


def test_certificate_figure(tmp_path):
    from uniplan.figures.theory import plot_certificate
    from uniplan.worlds import GridWorld

    world = GridWorld.from_text("....\n.#..\n....")
    actions = np.random.default_rng(1).integers(0, 4, 3000).astype(np.uint8)
    cert = certify(world, (3, 2), ArrayPlan(actions), 3000)
    assert plot_certificate(cert, world, tmp_path / "cert.png").stat().st_size > 1000


def test_digit_figures(tmp_path):
    from uniplan.figures.theory import compare_digit_stats, plot_digit_stats

    rng = np.random.default_rng(2)
    a = digit_stats(rng.integers(0, 4, 20_000).astype(np.uint8), 4, 3, source="a")
    b = digit_stats(np.arange(20_000, dtype=np.int64).astype(np.uint8) % 4, 4, 3, source="b")
    assert plot_digit_stats(a, tmp_path / "one.png").stat().st_size > 1000
    assert compare_digit_stats([a, b], tmp_path / "two.png").stat().st_size > 1000
