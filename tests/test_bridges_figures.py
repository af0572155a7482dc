"""Figures of the bridges drawn from hand-made results (no optional package needed)."""

from __future__ import annotations

import pytest

pytest.importorskip("matplotlib")

from uniplan.bridges.minigrid_bench import MiniGridReport
from uniplan.figures.bridges import minigrid_figure


def _report(env_id, plan, random_native, random_full, absolute):
    return MiniGridReport(
        env_id,
        "ok",
        n_actions=3,
        plan_native=plan,
        plan_native_engine=plan,
        random_native=random_native,
        random_full=random_full,
        plan_absolute=absolute,
    )


def test_minigrid_figure_draws_every_series_and_failures(tmp_path):
    reports = [
        _report("MiniGrid-Empty-8x8-v0", (204, 150, 300), (188, 90, 400), (856, 700), (137, 99)),
        _report("MiniGrid-LavaGapS5-v0", (None, None, 40), (None,), (None, 12), (36, 30)),
        MiniGridReport("MiniGrid-DoorKey-8x8-v0", "skipped", "key"),
    ]
    out = tmp_path / "minigrid.png"
    fig = minigrid_figure(reports, out)
    assert out.stat().st_size > 1000
    ax = fig.axes[0]
    assert [t.get_text() for t in ax.get_yticklabels()] == ["Empty-8x8-v0", "LavaGapS5-v0"]
    assert ax.get_xscale() == "log" and "1 env(s) skipped" in ax.get_title()
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert labels == [
        "universal plan, native actions",
        "random policy, native actions",
        "MiniGrid random policy (7 actions)",
        "universal plan, absolute moves",
    ]
    crosses = [c for c in ax.collections if len(c.get_offsets()) and c.get_offsets()[0][0] > 856]
    # failures: plan 2, random (native) 1, random (7) 1: one cross per series, right of
    # every finite count, with the number of failed trials beside it
    assert len(crosses) == 3
    assert sorted(t.get_text() for t in ax.texts if t.get_text().isdigit()) == ["1", "1", "2"]


def test_minigrid_figure_without_any_run():
    fig = minigrid_figure([MiniGridReport("MiniGrid-X-v0", "skipped", "no goal")])
    assert "1 env(s) skipped" in fig.axes[0].get_title()
