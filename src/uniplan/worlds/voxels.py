"""3-D voxel worlds: Moving AI ``.3dmap`` files and generated random and maze voxels.

A ``.3dmap`` file (the Moving AI 3-D benchmark, Brewer and Sturtevant 2018) is a header
line ``voxel W H D`` and then one ``x y z`` line per *blocked* voxel, with
0 <= x < W, 0 <= y < H, 0 <= z < D. It loads as a 6-connected 3-D
:class:`~uniplan.worlds.grid.GridWorld` (cells ``(x, y, z)``, the n-D grid's unit moves
-x, +x, -y, +y, -z, +z).

Generators (specs ``random:WxHxD`` and ``maze:WxHxD``, docs/worlds.md): each voxel
blocked with a probability (the largest 6-connected region kept), and a perfect maze of
W x H x D rooms (a uniform random spanning tree drawn by Kruskal's algorithm on
shuffled walls), rooms at odd coordinates as in the 2-D maze.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from uniplan.checks import check_int, check_seed, text_int
from uniplan.errors import InputError, MapFormatError
from uniplan.worlds.generators import MAX_CELLS, corner_marks, largest_component
from uniplan.worlds.grid import GridWorld

__all__ = ["from_spec", "load_3dmap", "random_voxels", "voxel_maze"]


def _read_lines(path: Path) -> list[str]:
    try:
        return path.read_text(encoding="utf-8").splitlines()
    except FileNotFoundError:
        raise MapFormatError(f"{path}: no such file") from None
    except UnicodeDecodeError as exc:
        raise MapFormatError(f"{path}: not a text file ({exc.reason})") from None
    except OSError as exc:
        raise MapFormatError(f"{path}: cannot read ({exc.strerror})") from None


def _header(path: Path, lines: list[str]) -> tuple[int, int, int]:
    parts = lines[0].split() if lines else []
    if len(parts) != 4 or parts[0].lower() != "voxel":
        got = lines[0] if lines else "an empty file"
        raise MapFormatError(f"{path}, line 1: expected 'voxel W H D', got {got!r}")
    try:
        size = tuple(text_int(p) for p in parts[1:])
    except ValueError:
        raise MapFormatError(f"{path}, line 1: expected integers W H D, got {lines[0]!r}") from None
    if min(size) < 1:
        raise MapFormatError(f"{path}, line 1: expected extents >= 1, got {lines[0]!r}")
    if size[0] * size[1] * size[2] > MAX_CELLS:
        raise MapFormatError(
            f"{path}, line 1: {size[0]}x{size[1]}x{size[2]} voxels, more than the "
            f"world-size limit of {MAX_CELLS:,} cells"
        )
    return size  # type: ignore[return-value]


def load_3dmap(path: str | Path) -> GridWorld:
    """Read a Moving AI ``.3dmap`` voxel file as a 6-connected 3-D grid.

    Raises
    ------
    MapFormatError
        A bad header, a line that is not three integers, or a voxel outside the declared
        size, naming the file and line; or no free voxel.
    """
    path = Path(path)
    lines = _read_lines(path)
    width, height, depth = _header(path, lines)
    free = np.ones((depth, height, width), dtype=bool)  # array order (z, y, x)
    for number, text in enumerate(lines[1:], start=2):
        parts = text.split()
        if not parts:
            continue
        if len(parts) != 3:
            raise MapFormatError(f"{path}, line {number}: expected 'x y z', got {text!r}")
        try:
            x, y, z = (text_int(p) for p in parts)
        except ValueError:
            raise MapFormatError(
                f"{path}, line {number}: expected integers 'x y z', got {text!r}"
            ) from None
        if not (0 <= x < width and 0 <= y < height and 0 <= z < depth):
            raise MapFormatError(
                f"{path}, line {number}: voxel ({x}, {y}, {z}) lies outside the declared "
                f"size {width}x{height}x{depth}"
            )
        free[z, y, x] = False
    if not free.any():
        raise MapFormatError(f"{path}: every voxel is blocked")
    return GridWorld(free, name=path.name)


def _check_size(size: tuple[int, ...], what: str) -> tuple[int, int, int]:
    if len(size) != 3:
        raise InputError(f"{what}: expected three extents >= 1 (WxHxD), got {size!r}")
    size = tuple(check_int(s, f"{what} extent", low=1) for s in size)
    if int(np.prod(size, dtype=object)) > MAX_CELLS:
        raise InputError(f"{what} {'x'.join(map(str, size))}: too many cells (limit {MAX_CELLS:,})")
    return size  # type: ignore[return-value]


def random_voxels(
    size: tuple[int, int, int], density: float, seed: int = 0, *, name: str | None = None
) -> GridWorld:
    """Random voxels: each blocked with probability ``density``; largest region kept.

    Start and goal marks are the free voxels nearest the (0, 0, 0) and far corners.
    """
    width, height, depth = _check_size(size, "random voxels")
    if not 0.0 <= float(density) < 1.0:
        raise InputError(f"density: expected 0 <= density < 1, got {density!r}")
    rng = np.random.default_rng(check_seed(seed))
    blocked = rng.random((depth, height, width)) < float(density)
    free = largest_component(~blocked)
    if not free.any():
        raise InputError(f"random voxels {width}x{height}x{depth}: no free voxel")
    start, goal = corner_marks(free)
    spec = name or f"random:{width}x{height}x{depth}:density={density:g}:seed={int(seed)}"
    return GridWorld(free, name=spec, start_cell=start, goal_cells=[goal])


def voxel_maze(size: tuple[int, int, int], seed: int = 0, *, name: str | None = None) -> GridWorld:
    """A perfect 3-D maze of W x H x D rooms (2W+1 x 2H+1 x 2D+1 voxels).

    Rooms sit at odd coordinates; the walls between them are opened along a uniform
    random spanning tree (Kruskal's algorithm on a shuffled wall list), so every pair
    of rooms is joined by exactly one path. Start: room (0, 0, 0); goal: the last room.
    """
    width, height, depth = _check_size(size, "maze")
    _check_size((2 * width + 1, 2 * height + 1, 2 * depth + 1), "maze")
    rng = np.random.default_rng(check_seed(seed))
    rooms = np.arange(width * height * depth).reshape(depth, height, width)
    walls = [
        (a, b)
        for axis in range(3)
        for a, b in zip(
            np.delete(rooms, -1, axis=2 - axis).ravel(),
            np.delete(rooms, 0, axis=2 - axis).ravel(),
            strict=True,
        )
    ]
    order = rng.permutation(len(walls))
    parent = list(range(rooms.size))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    free = np.zeros((2 * depth + 1, 2 * height + 1, 2 * width + 1), dtype=bool)
    free[1::2, 1::2, 1::2] = True
    for k in order:
        a, b = (int(v) for v in walls[k])
        ra, rb = root(a), root(b)
        if ra == rb:
            continue
        parent[ra] = rb
        za, ya, xa = np.unravel_index(a, rooms.shape)
        zb, yb, xb = np.unravel_index(b, rooms.shape)
        free[za + zb + 1, ya + yb + 1, xa + xb + 1] = True  # the voxel between the rooms
    start = (1, 1, 1)
    goal = (2 * width - 1, 2 * height - 1, 2 * depth - 1)
    spec = name or f"maze:{width}x{height}x{depth}:seed={int(seed)}"
    return GridWorld(free, name=spec, start_cell=start, goal_cells=[goal])


def from_spec(spec: str, kind: str, size: tuple[int, ...], params: dict) -> GridWorld:
    """The world of a 3-extent ``random:`` or ``maze:`` spec (already parsed).

    Raises
    ------
    SpecError
        Naming the spec, for a maze key other than the seed or any generator error.
    """
    from uniplan.errors import SpecError

    try:
        if kind == "random":
            return random_voxels(size, params["density"], params["seed"], name=spec)
        extra = {k: v for k, v in params.items() if k != "seed" and v != _MAZE_DEFAULTS[k]}
        if extra:
            key = next(iter(extra))
            raise SpecError(
                f"world spec {spec!r}: key {key!r} applies to 2-D mazes only "
                "(3-D voxel mazes take the seed)"
            )
        return voxel_maze(size, params["seed"], name=spec)
    except SpecError:
        raise
    except InputError as exc:
        raise SpecError(f"world spec {spec!r}: {exc}") from None


_MAZE_DEFAULTS = {"braid": 0.0, "corridor": 1, "wall": 1}
