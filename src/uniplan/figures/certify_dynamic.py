"""The figure of a capped dynamic plan's certificate (``uniplan certify --plan
dynamic:depth=M --figure``): the world, x_I, X_G and, when the plan is not universal,
where its trapped states lie and the counterexample with its step size."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg", force=False)

import matplotlib.pyplot as plt

from uniplan.figures.planar import draw_world
from uniplan.figures.spatial import draw_projection

__all__ = ["plot_dynamic_certificate"]


def _draw_base(ax, problem) -> None:
    world = problem.world
    if world.d == 2:
        draw_world(ax, world, problem.goal, problem.goal_radius, problem.start)
    else:  # the shadows of the obstacles on the (x1, x2) plane
        draw_projection(ax, world, (0, 1), problem.start, problem.goal, problem.goal_radius)


def _draw_trap(ax, cert) -> None:
    ce = cert.counterexample
    trapped = cert.trapped_points
    if len(trapped):
        size = 4 if len(trapped) < 500 else 1.5
        label = f"trapped states, projected ({cert.n_trapped:,})"
        ax.plot(trapped[:, 0], trapped[:, 1], ".", color="#ff7f0e", ms=size, label=label)
    x, y = ce["position"][:2]
    step = ce["step"]
    for dx, dy in ((step, 0), (-step, 0), (0, step), (0, -step)):  # the moves it may try
        ax.plot([x, x + dx], [y, y + dy], "--", color="#9467bd", lw=0.8)
    label = f"its moves, step s0 * 2^-{ce['exponent']}"
    ax.plot([], [], "--", color="#9467bd", lw=0.8, label=label)
    ax.plot(x, y, "x", color="#9467bd", ms=8, mew=2, label="counterexample", zorder=6)
    ax.legend(loc="upper right", fontsize=6, framealpha=0.8)


def plot_dynamic_certificate(problem, cert, out=None):
    """Draw the certificate ``cert`` of ``problem`` (d > 2: projection on x1, x2).

    Returns ``out`` when given (the figure is saved and closed), else the figure.
    """
    fig, ax = plt.subplots(figsize=(5.5, 5.5))
    _draw_base(ax, problem)
    if cert.counterexample is not None:
        _draw_trap(ax, cert)
    verdict = "universal" if cert.universal else "not universal"
    if not cert.goal_reachable:
        verdict += ": no word reaches X_G"
    ax.set_title(
        f"dynamic:depth={cert.depth}, {cert.collision} collision: {verdict}\n"
        f"{cert.n_states:,} states (x, e)",
        fontsize=9,
    )
    if out is None:
        return fig
    fig.savefig(Path(out), dpi=150, bbox_inches="tight")
    plt.close(fig)
    return Path(out)
