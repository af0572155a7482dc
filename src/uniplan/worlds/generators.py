"""World generators: random obstacle fields, empty n-D boxes, and mazes (``mazes.py``).

Generated worlds carry default marks like the paper's Figure 5: the start is the free
cell nearest the top-left corner, the goal the free cell nearest the bottom-right
corner (nearest in Manhattan distance, ties broken by state order).
"""

from __future__ import annotations

import math

import numpy as np

from uniplan.checks import check_int, check_seed
from uniplan.errors import InputError
from uniplan.worlds.grid import GridWorld
from uniplan.worlds.mazes import maze

__all__ = [
    "MAX_CELLS",
    "MAX_DIMENSIONS",
    "PAPER_WORLD_B_SPEC",
    "PAPER_WORLD_SPEC",
    "check_seed",
    "corner_marks",
    "empty_grid",
    "largest_component",
    "maze",
    "random_world",
]

# 100x100 worlds with exactly the free-cell counts of the paper's Figure 5a (7124)
# and 5b (7128); the paper does not give its generator, so these only match in size.
PAPER_WORLD_SPEC = "random:100x100:density=0.28:seed=226"
PAPER_WORLD_B_SPEC = "random:100x100:density=0.28:seed=61"


def _check_extent(value: int, what: str) -> int:
    return check_int(value, what, low=1)


#: Most cells of a generated grid (the maze generator's room limit gives as many cells).
MAX_CELLS = 200_000_000


#: Most axes of a generated grid: 2 x 18 = 36 unit moves, the largest digit base.
MAX_DIMENSIONS = 18


def _check_cells(extents: tuple[int, ...], what: str) -> None:
    if len(extents) > MAX_DIMENSIONS:
        raise InputError(
            f"{what}: expected at most {MAX_DIMENSIONS} axes (2 x {MAX_DIMENSIONS} = "
            f"{2 * MAX_DIMENSIONS} unit moves, the largest digit base), got {len(extents)}"
        )
    if math.prod(extents) > MAX_CELLS:
        size = "x".join(str(e) for e in extents)
        raise InputError(f"{what} {size}: too many cells (limit {MAX_CELLS:,})")


def largest_component(free: np.ndarray) -> np.ndarray:
    """The largest 4-connected (2n-connected) region of ``free`` (ties: lowest label)."""
    from scipy import ndimage

    structure = ndimage.generate_binary_structure(free.ndim, 1)
    labels, count = ndimage.label(free, structure=structure)
    if count == 0:
        return np.zeros_like(free, dtype=bool)
    sizes = np.bincount(labels.ravel())[1:]
    return labels == (int(np.argmax(sizes)) + 1)


def corner_marks(free: np.ndarray) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """Free cells nearest the top-left (start) and bottom-right (goal) corners."""
    coords = np.stack(np.nonzero(free), axis=1)  # array order (row, col, ...)
    near_origin = coords.sum(axis=1)
    far = (np.asarray(free.shape) - 1 - coords).sum(axis=1)
    start = coords[int(np.argmin(near_origin))][::-1]
    goal = coords[int(np.argmin(far))][::-1]
    return tuple(int(c) for c in start), tuple(int(c) for c in goal)


def random_world(
    width: int, height: int, density: float, seed: int = 0, *, name: str | None = None
) -> GridWorld:
    """Random obstacles: each cell blocked with probability ``density``.

    Only the largest 4-connected free region is kept (every other free cell becomes
    blocked), so every start/goal pair of the result is solvable.

    Parameters
    ----------
    width, height : int
    density : float
        Obstacle probability in [0, 1).
    seed : int
        Seed of numpy's PCG64 generator; the same seed gives the same world.
    """
    width, height = _check_extent(width, "width"), _check_extent(height, "height")
    _check_cells((width, height), "random world")
    if not 0.0 <= float(density) < 1.0:
        raise InputError(f"density: expected 0 <= density < 1, got {density!r}")
    rng = np.random.default_rng(check_seed(seed))
    blocked = rng.random((height, width)) < float(density)
    free = largest_component(~blocked)
    if not free.any():
        raise InputError(
            f"random world {width}x{height} density={density} seed={seed}: no free cell"
        )
    start, goal = corner_marks(free)
    spec = name or f"random:{width}x{height}:density={density:g}:seed={int(seed)}"
    return GridWorld(free, name=spec, start_cell=start, goal_cells=[goal])


def empty_grid(*size: int, name: str | None = None) -> GridWorld:
    """An obstacle-free box of extent ``size = (width, height, depth, ...)`` (n-D)."""
    if not size:
        raise InputError("empty grid: expected at least one extent")
    extents = tuple(_check_extent(s, "grid extent") for s in size)
    _check_cells(extents, "empty grid")
    free = np.ones(tuple(reversed(extents)), dtype=bool)
    start, goal = corner_marks(free)
    spec = name or "grid:" + "x".join(str(s) for s in extents)
    return GridWorld(free, name=spec, start_cell=start, goal_cells=[goal])
