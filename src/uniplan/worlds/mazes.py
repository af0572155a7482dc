"""Mazes: perfect mazes (uniform spanning trees, Wilson's algorithm) and braided mazes.

A maze of ``width`` x ``height`` rooms is a spanning subgraph of the rooms' grid graph
(the *passages*); it is drawn as a grid world with square rooms of ``corridor`` cells,
walls of ``wall`` cells between and around them, and every passage opened through the
wall between its two rooms. The drawn grid is ``width * (corridor + wall) + wall``
cells wide and ``height * (corridor + wall) + wall`` tall.

* ``braid = 0``: a perfect maze, the uniform spanning tree of Wilson's algorithm
  (loop-erased random walks; D. B. Wilson, STOC 1996): exactly one path between any
  two rooms.
* ``braid = b`` in (0, 1]: the dead ends of that tree are taken in random order and the
  first ``round(b * #dead_ends)`` still dead ends get one more passage (to a neighbour
  that is itself a dead end if there is one), which creates loops; ``braid = 1``
  leaves no dead end (except in a maze one room wide).
"""

from __future__ import annotations

import numpy as np

from uniplan.checks import check_int, check_seed
from uniplan.errors import InputError
from uniplan.worlds.grid import GridWorld

__all__ = ["braid_passages", "maze", "maze_passages", "render_passages", "spanning_tree"]


def _streams(seed: int) -> list[np.random.SeedSequence]:
    """Three independent seed sequences: walk setup, walk steps, braiding."""
    return np.random.SeedSequence(check_seed(seed)).spawn(3)


_CHUNK = 1 << 20  # random numbers per kernel call (bounded memory for huge mazes)


def spanning_tree(width: int, height: int, seed: int = 0) -> np.ndarray:
    """Uniform spanning tree of the rooms' grid graph (Wilson's algorithm).

    Returns
    -------
    numpy.ndarray
        ``(width*height - 1, 2)`` int64 passages ``(a, b)``, a < b, rooms numbered
        ``row * width + col``; sorted.
    """
    from uniplan.worlds import _kernels

    n = width * height
    setup_seq, walk_seq, _ = _streams(seed)
    setup = np.random.default_rng(setup_seq)
    root = int(setup.integers(n))
    order = setup.permutation(n).astype(np.int64)
    walk = np.random.default_rng(walk_seq)
    in_tree = np.zeros(n, dtype=np.bool_)
    in_tree[root] = True
    parent = np.full(n, -1, dtype=np.int64)
    state = np.array([0, -1], dtype=np.int64)
    chunk = min(_CHUNK, 16 * n + 64)  # chunk sizes do not change the result
    while state[0] < n:
        _kernels.wilson_tree(width, height, order, in_tree, parent, state, walk.random(chunk))
        chunk = min(2 * chunk, _CHUNK)
    parent[root] = -1
    child = np.flatnonzero(parent >= 0)
    edges = np.stack([np.minimum(child, parent[child]), np.maximum(child, parent[child])], axis=1)
    return edges[np.lexsort((edges[:, 1], edges[:, 0]))]


_POPCOUNT = bytes(bin(i).count("1") for i in range(16))
_LEFT, _RIGHT, _UP, _DOWN = 1, 2, 4, 8


def _link_bits(edges: np.ndarray, width: int, n: int) -> bytearray:
    """Per room, a 4-bit mask of its open sides (left, right, up, down)."""
    bits = np.zeros(n, dtype=np.uint8)
    a, b = edges[:, 0], edges[:, 1]
    horizontal = b == a + 1
    horizontal &= a // width == b // width
    np.bitwise_or.at(bits, a[horizontal], _RIGHT)
    np.bitwise_or.at(bits, b[horizontal], _LEFT)
    np.bitwise_or.at(bits, a[~horizontal], _DOWN)
    np.bitwise_or.at(bits, b[~horizontal], _UP)
    return bytearray(bits.tobytes())


def _closed_sides(u: int, width: int, height: int, links: bytearray) -> list[tuple[int, int, int]]:
    """(neighbour, bit at u, bit at neighbour) of each wall of room u inside the maze."""
    r, c = divmod(u, width)
    sides = []
    if c > 0 and not links[u] & _LEFT:
        sides.append((u - 1, _LEFT, _RIGHT))
    if c < width - 1 and not links[u] & _RIGHT:
        sides.append((u + 1, _RIGHT, _LEFT))
    if r > 0 and not links[u] & _UP:
        sides.append((u - width, _UP, _DOWN))
    if r < height - 1 and not links[u] & _DOWN:
        sides.append((u + width, _DOWN, _UP))
    return sides


def braid_passages(
    edges: np.ndarray, width: int, height: int, braid: float, seed: int = 0
) -> np.ndarray:
    """Add passages at dead ends: the first ``round(braid * #dead ends)`` in random order."""
    rng = np.random.default_rng(_streams(seed)[2])
    n = width * height
    edges = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    links = _link_bits(edges, width, n)
    degree = np.frombuffer(_POPCOUNT, dtype=np.uint8)[np.frombuffer(bytes(links), dtype=np.uint8)]
    dead = np.flatnonzero(degree == 1)
    order = dead[rng.permutation(dead.size)][: round(braid * dead.size)].tolist()
    extra = []
    for u in order:
        if _POPCOUNT[links[u]] != 1:
            continue  # already opened by an earlier dead end
        sides = _closed_sides(u, width, height, links)
        if not sides:
            continue  # a 1-room-wide maze: no wall to open
        pool = [side for side in sides if _POPCOUNT[links[side[0]]] == 1] or sides
        v, bit_u, bit_v = pool[int(rng.integers(len(pool)))]
        links[u] |= bit_u
        links[v] |= bit_v
        extra.append((min(u, v), max(u, v)))
    if not extra:
        return edges
    both = np.concatenate([edges, np.asarray(extra, dtype=np.int64)])
    return both[np.lexsort((both[:, 1], both[:, 0]))]


def maze_passages(width: int, height: int, seed: int = 0, braid: float = 0.0) -> np.ndarray:
    """Passages of the maze (a spanning tree, plus braid passages when braid > 0)."""
    edges = spanning_tree(width, height, seed)
    return braid_passages(edges, width, height, braid, seed) if braid > 0 else edges


def render_passages(
    edges: np.ndarray, width: int, height: int, corridor: int = 1, wall: int = 1
) -> np.ndarray:
    """Draw rooms and passages as a boolean ``free[row, col]`` array."""
    pitch = corridor + wall

    def in_room(rooms: int) -> np.ndarray:
        line = np.arange(rooms * pitch + wall) - wall
        return (line >= 0) & (line < rooms * pitch) & (line % pitch < corridor)

    free = in_room(height)[:, None] & in_room(width)[None, :]
    edges = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    r, c = np.divmod(edges[:, 0], width)
    right = edges[:, 1] // width == r  # passage to the right neighbour, else downward
    top, left = wall + r * pitch, wall + c * pitch
    _open(free, top[right], left[right] + corridor, corridor, wall)
    _open(free, top[~right] + corridor, left[~right], wall, corridor)
    return free


def _open(free: np.ndarray, top: np.ndarray, left: np.ndarray, h: int, w: int) -> None:
    """Set the h x w blocks with top-left corners (top, left) to free."""
    rows = top[:, None, None] + np.arange(h)[None, :, None]
    cols = left[:, None, None] + np.arange(w)[None, None, :]
    free[rows, cols] = True


def _positive(value: int, what: str) -> int:
    return check_int(value, f"maze {what}", low=1)


def maze(
    width: int,
    height: int,
    seed: int = 0,
    braid: float = 0.0,
    corridor: int = 1,
    wall: int = 1,
    name: str | None = None,
) -> GridWorld:
    """A maze of ``width`` x ``height`` rooms as a :class:`GridWorld`.

    Parameters
    ----------
    width, height : int
        Rooms per row / column.
    seed : int
        Same seed, same maze (numpy PCG64 streams derived from it).
    braid : float
        Fraction of dead ends given an extra passage, in [0, 1]; 0 = perfect maze.
    corridor, wall : int
        Widths in cells of rooms/passages and of walls.

    Notes
    -----
    The start mark is the top-left cell of the top-left room, the goal mark the
    bottom-right cell of the bottom-right room.
    """
    width, height = _positive(width, "width"), _positive(height, "height")
    corridor, wall = _positive(corridor, "corridor"), _positive(wall, "wall")
    if not 0.0 <= float(braid) <= 1.0:
        raise InputError(f"maze braid: expected 0 <= braid <= 1, got {braid!r}")
    if width * height > 50_000_000:
        raise InputError(f"maze {width}x{height}: too many rooms (limit 5e7)")
    edges = maze_passages(width, height, seed, float(braid))
    free = render_passages(edges, width, height, corridor, wall)
    start = (wall, wall)
    goal = (free.shape[1] - 1 - wall, free.shape[0] - 1 - wall)
    spec = name or (
        f"maze:{width}x{height}:seed={int(seed)}"
        + (f":braid={braid:g}" if braid else "")
        + (f":corridor={corridor}" if corridor != 1 else "")
        + (f":wall={wall}" if wall != 1 else "")
    )
    return GridWorld(free, name=spec, start_cell=start, goal_cells=[goal])
