"""Compile a :class:`PlanarWorld` into flat arrays with a uniform-grid broadphase.

The kernels in :mod:`uniplan.planar._kernels` take the tuple built here. The box is cut
into gx x gy cells (about two cells per obstacle, at most 512 per side); each cell lists
the obstacles whose closed bounding box (a disc: the disc itself) meets the closed cell,
grown by a tiny margin so that points on cell borders never miss an obstacle. A cell
that lies entirely inside one obstacle is marked full, so most points inside obstacles
are rejected without a shape test. A step then costs one cell lookup and, typically,
zero to three shape tests, whatever the number of obstacles.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from uniplan.planar.world import PlanarWorld

__all__ = ["CompiledWorld", "compile_world"]

_MAX_CELLS_PER_SIDE = 512


class CompiledWorld(NamedTuple):
    """Flat arrays of a planar world (the numba kernels' view of it)."""

    gp: np.ndarray  # float64[8]: xmin, ymin, xmax, ymax, grid x0, y0, 1/cell w, 1/cell h
    dims: np.ndarray  # int64[2]: gx, gy
    cell_start: np.ndarray  # int64[gx*gy + 1]: CSR ranges into cell_items
    cell_items: np.ndarray  # int64[...]: obstacle ids (discs, then rects, then polygons)
    cell_full: np.ndarray  # uint8[gx*gy]: 1 if the closed cell lies inside one obstacle
    shapes: np.ndarray  # float64[n, 5]: kind (0 disc, 1 rect, 2 polygon) and parameters
    poly_verts: np.ndarray  # float64[nv, 2]: polygon vertices (ranges in shapes)


def _grid_shape(world: PlanarWorld, n_obstacles: int) -> tuple[int, int]:
    target = max(1, 2 * n_obstacles)
    aspect = world.width / world.height
    gx = max(1, min(_MAX_CELLS_PER_SIDE, round(math.sqrt(target * aspect))))
    gy = max(1, min(_MAX_CELLS_PER_SIDE, round(math.sqrt(target / aspect))))
    return gx, gy


def _obstacle_boxes(world: PlanarWorld) -> np.ndarray:
    boxes = [(cx - r, cy - r, cx + r, cy + r) for cx, cy, r in world.discs]
    boxes += list(world.rects)
    for poly in world.polygons:
        xs, ys = zip(*poly, strict=True)
        boxes.append((min(xs), min(ys), max(xs), max(ys)))
    return np.asarray(boxes, dtype=np.float64).reshape(-1, 4)


def _cell_overlaps(world, k, x0, y0, x1, y1, margin) -> tuple[bool, bool]:
    """(overlaps, covers) of obstacle k with the closed cell [x0, x1] x [y0, y1]."""
    nd, nr = len(world.discs), len(world.rects)
    if k < nd:
        cx, cy, r = world.discs[k]
        qx, qy = min(max(cx, x0), x1), min(max(cy, y0), y1)
        overlaps = (qx - cx) ** 2 + (qy - cy) ** 2 <= (r + margin) ** 2
        far = max((x - cx) ** 2 + (y - cy) ** 2 for x in (x0, x1) for y in (y0, y1))
        return overlaps, far < (r - margin) ** 2 if r > margin else False
    if k < nd + nr:
        a0, b0, a1, b1 = world.rects[k - nd]
        covers = a0 + margin < x0 and x1 < a1 - margin and b0 + margin < y0 and y1 < b1 - margin
        return True, covers  # bbox overlap already established: a rect is its bbox
    return True, False


def compile_world(world: PlanarWorld) -> CompiledWorld:
    """Build the kernels' arrays and the broadphase grid of a planar world."""
    n = world.n_obstacles
    gx, gy = _grid_shape(world, n)
    xmin, ymin, _xmax, _ymax = world.bounds
    cw, ch = world.width / gx, world.height / gy
    margin = 1e-9 * max(world.width, world.height)
    boxes = _obstacle_boxes(world)
    lists: list[list[int]] = [[] for _ in range(gx * gy)]
    full = np.zeros(gx * gy, dtype=np.uint8)
    for k in range(n):
        bx0, by0, bx1, by1 = boxes[k]
        c0 = max(0, math.floor((bx0 - margin - xmin) / cw))
        c1 = min(gx - 1, math.floor((bx1 + margin - xmin) / cw))
        r0 = max(0, math.floor((by0 - margin - ymin) / ch))
        r1 = min(gy - 1, math.floor((by1 + margin - ymin) / ch))
        for row in range(r0, r1 + 1):
            for col in range(c0, c1 + 1):
                x0, y0 = xmin + col * cw, ymin + row * ch
                overlaps, covers = _cell_overlaps(world, k, x0, y0, x0 + cw, y0 + ch, margin)
                if overlaps:
                    lists[row * gx + col].append(k)
                if covers:
                    full[row * gx + col] = 1
    cell_start = np.zeros(gx * gy + 1, dtype=np.int64)
    cell_start[1:] = np.cumsum([len(items) for items in lists])
    flat = [k for items in lists for k in items]
    return CompiledWorld(
        gp=np.asarray([*world.bounds, xmin, ymin, 1.0 / cw, 1.0 / ch], dtype=np.float64),
        dims=np.asarray([gx, gy], dtype=np.int64),
        cell_start=cell_start,
        cell_items=np.asarray(flat, dtype=np.int64),
        cell_full=full,
        shapes=_shape_table(world),
        poly_verts=np.asarray([v for p in world.polygons for v in p], dtype=np.float64).reshape(
            -1, 2
        ),
    )


def _shape_table(world: PlanarWorld) -> np.ndarray:
    rows = [(0.0, cx, cy, r, 0.0) for cx, cy, r in world.discs]
    rows += [(1.0, x0, y0, x1, y1) for x0, y0, x1, y1 in world.rects]
    first = 0
    for poly in world.polygons:
        rows.append((2.0, float(first), float(first + len(poly)), 0.0, 0.0))
        first += len(poly)
    return np.asarray(rows, dtype=np.float64).reshape(-1, 5)
