"""PlanarProblem: P = (X, U, f, x_I, X_G) for a planar world (paper Section 4).

X_G = B_r(x_G) ∩ int X, the open goal ball intersected with the free set. The transition
f(x, u) = x + u if the move is allowed, else x, where "allowed" is convention 8:
``collision="endpoint"`` (the paper: only x + u must be free; the robot may jump over a
thin obstacle) or ``collision="segment"`` (the whole segment from x to x + u is free).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from uniplan._repr import FigureRepr
from uniplan.errors import InputError
from uniplan.planar.geometry import CompiledWorld, compile_world
from uniplan.planar.numbers import check_radius
from uniplan.planar.world import PlanarWorld, Point

__all__ = ["COLLISION_MODES", "PlanarProblem"]

COLLISION_MODES = ("endpoint", "segment")


@dataclass(frozen=True)
class PlanarProblem(FigureRepr):
    """A planar planning instance.

    Parameters
    ----------
    world : PlanarWorld
    start : (x, y), optional
        x_I; default the world's start (or its upper-left default).
    goal : (x, y), optional
        x_G; default the world's goal (or its lower-right default).
    goal_radius : float, optional
        r > 0; default the world's goal radius (or min(W, H) / 20).
    collision : {"endpoint", "segment"}
    """

    world: PlanarWorld
    start: Point | None = None
    goal: Point | None = None
    goal_radius: float | None = None
    collision: str = "endpoint"
    family = "continuous"
    runner = "uniplan.planar.runner"
    _compiled: list = field(default_factory=list, init=False, repr=False, compare=False)
    _tables: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.world, PlanarWorld):
            raise InputError(f"world: expected a PlanarWorld, got {type(self.world).__name__}")
        world = self.world
        start = world.require_free(
            self.start if self.start is not None else world.default_start(), "start"
        )
        goal = world.require_free(
            self.goal if self.goal is not None else world.default_goal(), "goal"
        )
        radius = self.goal_radius if self.goal_radius is not None else world.default_goal_radius()
        radius = check_radius(radius)  # D7: r^2 must neither overflow nor underflow
        if self.collision not in COLLISION_MODES:
            raise InputError(
                f"collision: expected one of {', '.join(COLLISION_MODES)}, got {self.collision!r}"
            )
        object.__setattr__(self, "start", start)
        object.__setattr__(self, "goal", goal)
        object.__setattr__(self, "goal_radius", radius)

    @property
    def compiled(self) -> CompiledWorld:
        """The world's kernel arrays (built once, on first use)."""
        if not self._compiled:
            self._compiled.append(compile_world(self.world))
        return self._compiled[0]

    def kernel_table(self, key, build):
        """``build()``, made once per ``key`` for this problem (the engine's lookup
        tables: they depend on the problem and plan parameters, never change results)."""
        if key not in self._tables:
            self._tables[key] = build()
        return self._tables[key]

    def in_goal(self, point: Point) -> bool:
        """True if the point is in X_G = B_r(x_G) ∩ int X."""
        dx, dy = point[0] - self.goal[0], point[1] - self.goal[1]
        return dx * dx + dy * dy < self.goal_radius**2 and self.world.is_free(point)

    def diagnose(self, plan=None) -> dict:
        """Checks before a run: ``{"connectivity": {...}, "warnings": [...]}``.

        A flood fill of a fine X_grid(x_I, m) tells whether the start's component meets
        the goal ball (a passage narrower than the grid spacing can fool it, so this
        warns, never refuses); a fixed step plan explores only the lattice through x_I
        at its step, which is checked too.
        """
        from uniplan.planar.diagnostics import connectivity_report, reachability_checks, x_grid

        def grid_of(x_i, m, s0):
            return x_grid(self.world, x_i, m, s0=s0)

        return reachability_checks(self, plan, connectivity_report(self), grid_of)

    def to_json(self) -> dict:
        """The world's name, x_I, x_G, r and the collision mode as a JSON-ready dict."""
        return {
            "world": self.world.name,
            "start": list(self.start),
            "goal": list(self.goal),
            "goal_radius": self.goal_radius,
            "collision": self.collision,
        }
