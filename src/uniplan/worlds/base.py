"""The discrete-world protocol: X, U and f compiled to one transition table.

Every discrete world (a :class:`~uniplan.worlds.grid.GridWorld`, an
:class:`~uniplan.worlds.automaton.Automaton`) exposes the same five members, so the
engine, the theory tools and the figures never need to know which kind they hold.
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

import numpy as np

from uniplan._repr import FigureRepr
from uniplan.checks import text_int
from uniplan.limits import MAX_POSITION

__all__ = ["DiscreteWorld", "DiscreteWorldBase", "is_discrete_world", "parse_cell_text"]


@runtime_checkable
class DiscreteWorld(Protocol):
    """A finite deterministic world (X, U, f).

    Attributes
    ----------
    n_states : int
        |X|, the number of states.
    n_actions : int
        |U| = k; a rich plan reads base-k digits.
    table : numpy.ndarray
        ``table[x, u] = f(x, u)``, shape ``(n_states, n_actions)``, C-contiguous,
        dtype ``uint32``.
    name : str
        A short name (file name or generator spec).
    """

    n_states: int
    n_actions: int
    table: np.ndarray
    name: str

    def state_of(self, cell: Any) -> int:
        """State index of a cell; raises InputError naming the cell."""
        ...

    def cell_of(self, state: int) -> tuple:
        """The cell of a state index (inverse of :meth:`state_of`)."""
        ...


def is_discrete_world(obj: object) -> bool:
    """True when ``obj`` implements the :class:`DiscreteWorld` protocol."""
    return isinstance(obj, DiscreteWorld)


def parse_cell_text(text: str, what: str, form: str) -> tuple[int, ...]:
    """The integers of a place written ``"x,y[,...]"`` (cells and poses of discrete worlds
    are 64-bit integers), else one InputError naming ``what`` and the expected ``form``."""
    from uniplan.errors import InputError

    try:
        parts = tuple(text_int(p) for p in str(text).split(","))
    except ValueError:
        raise InputError(f"{what} {text!r}: expected integers '{form}'") from None
    if any(abs(p) > MAX_POSITION for p in parts):
        raise InputError(f"{what} {text!r}: expected 64-bit cell coordinates")
    return parts


class DiscreteWorldBase(FigureRepr):
    """What every uniplan discrete world shares: its family and its problem builder.

    A discrete world class (GridWorld, Automaton, a lattice world) subclasses this and
    implements the :class:`DiscreteWorld` protocol; :func:`uniplan.problem.make_problem`
    then builds its :class:`~uniplan.worlds.problem.Problem`.
    """

    family = "discrete"

    def parse_place(self, text: str, what: str = "cell") -> tuple[int, ...]:
        """A cell from text ``"x,y"`` (one integer per axis of the world)."""
        from uniplan.errors import InputError

        parts = parse_cell_text(text, what, "x,y")
        ndim = getattr(self, "ndim", None)
        if ndim is not None and len(parts) != ndim:
            axes = ",".join("xyzw"[i] if i < 4 else f"x{i}" for i in range(ndim))
            raise InputError(
                f"{what} {text!r}: expected {ndim} coordinate{'s' if ndim > 1 else ''} "
                f"'{axes}' ({ndim}-D world), got {len(parts)}"
            )
        return parts

    def make_problem(
        self, start: Any = None, goal: Any = None, *, goal_radius: Any = None, collision: Any = None
    ):
        """P = (X, U, f, x_I, X_G) on this world (goal_radius/collision are refused)."""
        from uniplan.worlds.problem import discrete_problem

        return discrete_problem(self, start, goal, goal_radius=goal_radius, collision=collision)
