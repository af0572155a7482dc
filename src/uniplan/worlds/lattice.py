"""State lattices: a grid map and motion primitives compiled to one transition table.

The state is ``(x, y, h)``: a free map cell ``(x, y) = (column, row)`` and a heading
index ``h`` of the primitive set. Action ``a`` at heading ``h`` is the ``a``-th
primitive starting at ``h`` (file order). The transition (docs/lattice.md, convention
"lattice digits"):

* f(s, a) = the primitive's end pose if every cell its intermediate poses sweep (the
  robot's footprint at each pose, a point by default) lies inside the map and is free;
* f(s, a) = s otherwise, and also when heading ``h`` has fewer than ``a + 1``
  primitives (digits past a heading's count stay put, like a blocked grid move).

States are numbered ``cell_state * n_headings + h`` where ``cell_state`` is the map's
own state of the cell (row-major free cells), so a lattice is a discrete world like
any other: the engine, trials, coalescing, certify and learn run on it unchanged.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from uniplan.checks import is_int
from uniplan.errors import InputError
from uniplan.worlds.base import DiscreteWorldBase, parse_cell_text
from uniplan.worlds.grid import GridWorld
from uniplan.worlds.mprim import Primitive, PrimitiveSet

__all__ = ["LatticeWorld", "compile_table", "primitive_sweeps"]

MAX_STATES = 2**31  # uint32 table entries; a 512x512 map at 64 headings is 2**24


def _footprint_points(length: float, width: float) -> np.ndarray:
    """Sample points (half-cell spacing) of a length x width rectangle centred at 0."""
    xs = np.linspace(-length / 2, length / 2, max(2, math.ceil(length * 2) + 1))
    ys = np.linspace(-width / 2, width / 2, max(2, math.ceil(width * 2) + 1))
    gx, gy = np.meshgrid(xs, ys)
    return np.column_stack([gx.ravel(), gy.ravel()])


def primitive_sweeps(prim: Primitive, resolution: float, footprint=None) -> np.ndarray:
    """Cell offsets ``(dx, dy)`` a primitive sweeps (int64 ``(m, 2)``, distinct).

    With ``footprint = (length, width)`` in cells, the rectangle (length along the
    heading) is sampled at half-cell spacing at every pose and each sample point's cell
    is swept; a point footprint sweeps the poses' own cells.
    """
    if footprint is None:
        return prim.cells(resolution)
    pts = _footprint_points(*footprint)
    xy = prim.poses[:, :2] / resolution
    cos, sin = np.cos(prim.poses[:, 2]), np.sin(prim.poses[:, 2])
    px = xy[:, 0, None] + cos[:, None] * pts[None, :, 0] - sin[:, None] * pts[None, :, 1]
    py = xy[:, 1, None] + sin[:, None] * pts[None, :, 0] + cos[:, None] * pts[None, :, 1]
    cells = np.floor(np.column_stack([px.ravel(), py.ravel()]) + 0.5).astype(np.int64)
    return np.unique(np.vstack([prim.cells(resolution), cells]), axis=0)


def _inside(cells: np.ndarray, height: int, width: int) -> bool:
    """Whether every swept offset ``(dx, dy)`` is smaller than the map (|dx| < width...)."""
    return cells.size == 0 or bool(
        (np.abs(cells[:, 0]) < width).all() and (np.abs(cells[:, 1]) < height).all()
    )


def compile_table(
    free: np.ndarray, sweeps: Sequence[Sequence[tuple[np.ndarray, tuple[int, int, int]]]]
) -> np.ndarray:
    """The lattice transition table (vectorised over cells).

    Parameters
    ----------
    free : numpy.ndarray
        ``free[row, col]`` bool map.
    sweeps : sequence
        ``sweeps[h]`` lists, per action of heading ``h``, ``(cells, (dx, dy, h_end))``
        with ``cells`` the swept offsets (the end offset among them).

    Returns
    -------
    numpy.ndarray
        uint32 ``(n_free * n_headings, max actions)``; see the module docstring.
    """
    n_h = len(sweeps)
    k = max(len(s) for s in sweeps)
    rows, cols = np.nonzero(free)
    n_cells = rows.size
    if n_cells * n_h > MAX_STATES:
        raise InputError(f"lattice: {n_cells * n_h:,} states, more than {MAX_STATES:,}")
    height, width = free.shape
    # an action sweeping an offset of >= the map's size leaves the map from every cell:
    # it never applies (it keeps the robot in place), and the padding ignores it
    sweeps = [[(c, e) if _inside(c, height, width) else None for c, e in s] for s in sweeps]
    pad = max([int(np.abs(a[0]).max()) for s in sweeps for a in s if a is not None] + [0])
    padded = np.zeros((height + 2 * pad, width + 2 * pad), dtype=bool)
    padded[pad : pad + height, pad : pad + width] = free
    index = np.full(padded.shape, -1, dtype=np.int64)
    index[pad : pad + height, pad : pad + width][free] = np.arange(n_cells)
    table = np.empty((n_cells, n_h, k), dtype=np.uint32)  # row cell * n_h + h
    width_p = width + 2 * pad
    at = (rows + pad) * width_p + (cols + pad)  # each free cell in the padded, flat map
    flat_index = index.ravel()
    ok = np.empty((height, width), dtype=bool)
    block = np.empty((n_cells, k), dtype=np.uint32)  # one heading's rows, then one copy
    for h, actions in enumerate(sweeps):
        own = (np.arange(n_cells, dtype=np.int64) * n_h + h).astype(np.uint32)
        for a in range(k):
            block[:, a] = own
            if a >= len(actions) or actions[a] is None:
                continue
            cells, (dx, dy, h_end) = actions[a]
            ok[...] = free
            for cx, cy in cells:
                ok &= padded[pad + cy : pad + cy + height, pad + cx : pad + cx + width]
            app = np.flatnonzero(ok.ravel()[rows * width + cols])
            end = flat_index[at[app] + dy * width_p + dx]
            block[app, a] = (end * n_h + h_end).astype(np.uint32)
        table[:, h, :] = block
    table = table.reshape(n_cells * n_h, k)
    return table


class LatticeWorld(DiscreteWorldBase):
    """A motion-primitive lattice over a grid map (a discrete world).

    Parameters
    ----------
    grid : GridWorld
        The 2-D map; one map cell is one lattice cell (the primitives' resolution).
    primitives : PrimitiveSet
    footprint : (float, float), optional
        Rectangle ``(length, width)`` in cells; a point when omitted.
    start : (x, y, h), optional
        The start pose (the world file's ``start``), used when a problem gives none.
    goal : (x, y) or (x, y, h), optional
        The goal: a cell at any heading, or one pose.
    name : str, optional

    Attributes
    ----------
    n_states, n_actions, table, name
        The discrete-world protocol (docs/architecture.md).
    ndim : int
        3: a cell of this world is ``(x, y, h)``.
    """

    ndim = 3

    def __init__(
        self,
        grid: GridWorld,
        primitives: PrimitiveSet,
        *,
        footprint: tuple[float, float] | None = None,
        start: Sequence[int] | None = None,
        goal: Sequence[int] | None = None,
        name: str | None = None,
    ) -> None:
        if not isinstance(grid, GridWorld) or grid.ndim != 2:
            raise InputError(f"lattice map: expected a 2-D grid world, got {grid!r}")
        if not isinstance(primitives, PrimitiveSet):
            raise InputError(f"lattice primitives: expected a PrimitiveSet, got {primitives!r}")
        self.footprint = None if footprint is None else _check_footprint(footprint)
        self.grid, self.primitives = grid, primitives
        self.n_headings = primitives.n_angles
        self.sweeps = tuple(
            tuple(
                (primitive_sweeps(p, primitives.resolution, self.footprint), p.end) for p in group
            )
            for group in primitives.by_angle
        )
        self.table = compile_table(grid.free, self.sweeps)
        self.table.setflags(write=False)
        self.n_states, self.n_actions = (int(v) for v in self.table.shape)
        self.name = name or f"lattice:{grid.name}:{primitives.name}"
        self.start_cell = None if start is None else self.cell_of(self.state_of(start, "start"))
        self.goal_cells = None if goal is None else self.goal_poses(goal)

    # -- cells -----------------------------------------------------------------
    def state_of(self, cell: Any, what: str = "pose") -> int:
        """State of a pose ``(x, y, h)``; raises InputError naming the pose."""
        try:
            x, y, h = (int(c) for c in cell)
            exact = all(int(c) == c for c in cell)
        except (TypeError, ValueError):
            raise InputError(f"{what} {cell!r}: expected a pose x,y,heading") from None
        if not exact:
            raise InputError(f"{what} {cell!r}: expected integers x,y,heading")
        if not 0 <= h < self.n_headings:
            raise InputError(f"{what} ({x},{y},{h}): heading expected 0..{self.n_headings - 1}")
        return int(self.grid.state_of((x, y), what)) * self.n_headings + h

    def cell_of(self, state: int) -> tuple[int, int, int]:
        """The pose ``(x, y, h)`` of a state."""
        s = int(state)
        if not 0 <= s < self.n_states:
            raise InputError(f"state {state}: expected 0 <= state < {self.n_states}")
        x, y = self.grid.cell_of(s // self.n_headings)
        return (int(x), int(y), s % self.n_headings)

    def goal_poses(self, goal: Sequence[int], what: str = "goal") -> tuple[tuple[int, ...], ...]:
        """Goal poses: ``(x, y)`` means every heading there, ``(x, y, h)`` that pose."""
        goal = tuple(goal)
        if len(goal) == 2:
            return tuple(
                self.cell_of(self.state_of((*goal, h), what)) for h in range(self.n_headings)
            )
        return (self.cell_of(self.state_of(goal, what)),)

    def poses(self, states: Iterable[int]) -> np.ndarray:
        """Poses ``(x, y, h)`` of many states (int64 ``(m, 3)``), vectorised."""
        s = np.asarray(list(states) if not isinstance(states, np.ndarray) else states, np.int64)
        cells = self.grid.cells()[s // self.n_headings]
        return np.column_stack([cells, s % self.n_headings])

    def parse_place(self, text: str, what: str = "pose") -> tuple[int, ...]:
        """A pose from text ``"x,y,h"``; a goal may also be ``"x,y"`` (any heading)."""
        parts = parse_cell_text(text, what, "x,y,heading")
        if len(parts) == 3 or (len(parts) == 2 and "goal" in what):
            return parts
        want = "'x,y,heading' or 'x,y' (any heading)" if "goal" in what else "'x,y,heading'"
        raise InputError(f"{what} {text!r}: expected {want}, got {len(parts)} numbers")

    def make_problem(self, start: Any = None, goal: Any = None, **options: Any):
        """The problem on this lattice; a goal ``(x, y)`` is that cell at every heading."""
        if goal is not None and not isinstance(goal, str) and len(goal) == 2:
            if all(is_int(v) for v in goal):
                goal = list(self.goal_poses(tuple(goal)))
        return super().make_problem(start, goal, **options)

    # -- costs -----------------------------------------------------------------
    def action_costs(self) -> np.ndarray:
        """Cost of action ``a`` at heading ``h`` (float64 ``(n_headings, n_actions)``, inf
        past a heading's count): ``additionalactioncostmult x max(length, |turn|)`` with
        the length in cells and the total heading change in radians (docs/lattice.md)."""
        out = np.full((self.n_headings, self.n_actions), np.inf)
        for h, group in enumerate(self.primitives.by_angle):
            for a, p in enumerate(group):
                turn = float(np.abs(np.diff(p.poses[:, 2])).sum())
                out[h, a] = p.cost_mult * max(p.length(self.primitives.resolution), turn)
        return out

    def info(self) -> dict[str, Any]:
        """A JSON-ready description."""
        counts = [len(g) for g in self.primitives.by_angle]
        return {
            "name": self.name,
            "kind": "lattice",
            "map": self.grid.name,
            "width": self.grid.width,
            "height": self.grid.height,
            "free": self.grid.n_states,
            "primitives": self.primitives.name,
            "n_primitives": len(self.primitives),
            "headings": self.n_headings,
            "primitives_per_heading": [min(counts), max(counts)],
            "footprint": None if self.footprint is None else list(self.footprint),
            "n_states": self.n_states,
            "n_actions": self.n_actions,
            "start": None if self.start_cell is None else list(self.start_cell),
            "goal": None if self.goal_cells is None else [list(g) for g in self.goal_cells],
        }

    def __repr__(self) -> str:
        return f"LatticeWorld({self.name!r}, n_states={self.n_states}, n_actions={self.n_actions})"


def _check_footprint(footprint: Any) -> tuple[float, float]:
    try:
        length, width = (float(v) for v in footprint)
    except (TypeError, ValueError):
        raise InputError(f"footprint {footprint!r}: expected [length, width] in cells") from None
    if not all(math.isfinite(v) and 0 < v <= 256 for v in (length, width)):
        raise InputError(f"footprint {footprint!r}: expected lengths in (0, 256] cells")
    return length, width
