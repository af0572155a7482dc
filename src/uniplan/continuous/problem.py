"""ContinuousProblem: P = (X, U, f, x_I, X_G) for a continuous world of dimension d.

X_G = B_r(x_G) ∩ int X (the open goal ball and the free set). The transition is
f(x, u) = x + u if the move is allowed (convention 8: ``collision="endpoint"`` tests
x + u only, the paper's model, where the robot may jump over a thin obstacle;
``"segment"`` the whole segment), else x.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from uniplan._repr import FigureRepr
from uniplan.checks import check_choice
from uniplan.continuous.numbers import check_radius
from uniplan.continuous.world import ContinuousWorld, squared_distance
from uniplan.errors import InputError

__all__ = ["COLLISION_MODES", "ContinuousProblem"]

COLLISION_MODES = ("endpoint", "segment")


@dataclass(frozen=True)
class ContinuousProblem(FigureRepr):
    """A planning instance on a :class:`~uniplan.continuous.ContinuousWorld`.

    Parameters
    ----------
    world : ContinuousWorld
    start, goal : d coordinates, optional
        x_I and x_G; default the world's (or its corner defaults).
    goal_radius : float, optional
        r > 0; default the world's (or the smallest extent / 20).
    collision : {"endpoint", "segment"}
    """

    world: ContinuousWorld
    start: tuple[float, ...] | None = None
    goal: tuple[float, ...] | None = None
    goal_radius: float | None = None
    collision: str = "endpoint"
    _cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    family = "continuous"
    runner = "uniplan.continuous.runner"

    def __post_init__(self) -> None:
        if not isinstance(self.world, ContinuousWorld):
            raise InputError(f"world: expected a ContinuousWorld, got {type(self.world).__name__}")
        world = self.world
        start = world.require_free(
            world.default_start() if self.start is None else self.start, "start"
        )
        goal = world.require_free(world.default_goal() if self.goal is None else self.goal, "goal")
        radius = check_radius(
            world.default_goal_radius() if self.goal_radius is None else self.goal_radius
        )
        check_choice(self.collision, "collision", COLLISION_MODES)
        object.__setattr__(self, "start", start)
        object.__setattr__(self, "goal", goal)
        object.__setattr__(self, "goal_radius", radius)

    @property
    def d(self) -> int:
        """Dimension of the world."""
        return self.world.d

    @property
    def compiled(self):
        """The world's kernel arrays (built once, on first use)."""
        if "geo" not in self._cache:
            from uniplan.continuous.geometry import compile_world

            self._cache["geo"] = compile_world(self.world)
        return self._cache["geo"]

    def kernel_table(self, key, build):
        """``build()``, made once per ``key`` for this problem (the engine's lookup
        tables: they depend on the problem and plan parameters, never change results)."""
        if key not in self._cache:
            self._cache[key] = build()
        return self._cache[key]

    def in_goal(self, point) -> bool:
        """True if the point is in X_G = B_r(x_G) ∩ int X."""
        inside = squared_distance(point, self.goal) < self.goal_radius * self.goal_radius
        return inside and self.world.is_free(point)

    def diagnose(self, plan=None) -> dict:
        """Checks before a run: ``{"connectivity": {...}, "warnings": [...]}``.

        As in the plane: a flood fill of a fine X_grid(x_I, m) tells whether the start's
        component meets the goal ball (it warns, never refuses); a fixed step plan's
        lattice through x_I is checked too.
        """
        from uniplan.continuous.diagnostics import diagnose

        return diagnose(self, plan)

    def to_json(self) -> dict:
        """The world's name, dimension, x_I, x_G, r and the collision mode (JSON-ready)."""
        return {
            "world": self.world.name,
            "dimension": self.d,
            "start": list(self.start),
            "goal": list(self.goal),
            "goal_radius": self.goal_radius,
            "collision": self.collision,
        }
