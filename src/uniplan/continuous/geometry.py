"""Compile a :class:`ContinuousWorld` into flat arrays with a uniform-grid broadphase.

The box is cut into n_1 x ... x n_d cells (about 16 cells per ball, box or polygon, at
most 2^20 cells and 1024 per side); each cell lists the obstacles whose closed bounding box
(a ball: the ball itself) meets the closed cell grown by a tiny margin, so that points
on cell borders never miss an obstacle. A cell inside one obstacle is marked full.
Voxels need no broadphase: a point's voxel is found by one division per axis. A point
test thus costs one cell lookup and, typically, zero to three shape tests, whatever the
number of obstacles.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from uniplan.continuous.world import ContinuousWorld

__all__ = ["CompiledSpace", "compile_world", "flat_strides", "free_mask"]

_MAX_CELLS = 1 << 20
_MAX_PER_SIDE = 1024
_CELLS_PER_OBSTACLE = 16


class CompiledSpace(NamedTuple):
    """Flat arrays of a d-dimensional world (the numba kernels' view of it)."""

    box: np.ndarray  # float64[2, d]: lo, hi of the bounding box
    grid: np.ndarray  # float64[2, d]: grid origin, 1 / cell side
    dims: np.ndarray  # int64[2, d]: cells per axis, flat-index strides
    cell_start: np.ndarray  # int64[cells + 1]: CSR ranges into cell_items
    cell_items: np.ndarray  # int64[...]: obstacle ids (balls, then boxes, then polygons)
    cell_full: np.ndarray  # uint8[cells]: 1 if the closed cell lies inside one obstacle
    balls: np.ndarray  # float64[nb, d + 1]: centre, radius
    boxes: np.ndarray  # float64[nx, 2d]: lo, hi
    vox: np.ndarray  # uint8[nv]: flat occupancy (C order), empty without voxels
    vgeo: np.ndarray  # float64[2, d]: voxel origin, voxel size
    vdims: np.ndarray  # int64[2, d]: voxels per axis, flat-index strides
    polys: np.ndarray  # int64[np, 2]: first and end vertex of each polygon (d = 2)
    pverts: np.ndarray  # float64[nv, 2]: the polygons' vertices


def _grid_shape(world: ContinuousWorld) -> list[int]:
    n = len(world.balls) + len(world.boxes) + len(world.polygons)
    ext = np.asarray(world.extents)
    target = min(_MAX_CELLS, max(1, _CELLS_PER_OBSTACLE * n))
    side = (target / np.prod(ext / ext.max())) ** (1.0 / world.d)  # cells along the longest
    shape = [max(1, min(_MAX_PER_SIDE, round(side * e / ext.max()))) for e in ext]
    while math.prod(shape) > _MAX_CELLS:
        shape = [max(1, s // 2) for s in shape]
    return shape


def flat_strides(shape) -> np.ndarray:
    """int64 strides of the flat (C order) index of an array of this shape."""
    strides = np.ones(len(shape), dtype=np.int64)
    for k in range(len(shape) - 2, -1, -1):
        strides[k] = strides[k + 1] * shape[k + 1]
    return strides


def _cells_of(lo_b, hi_b, lo, cell, shape, margin):
    """Index ranges and corner coordinates of the cells meeting [lo_b, hi_b] (+margin)."""
    first = np.maximum(0, np.floor((lo_b - margin - lo) / cell)).astype(np.int64)
    last = np.minimum(np.asarray(shape) - 1, np.floor((hi_b + margin - lo) / cell)).astype(np.int64)
    if (last < first).any():
        return None
    idx = np.stack(
        np.meshgrid(
            *[np.arange(a, b + 1) for a, b in zip(first, last, strict=True)], indexing="ij"
        ),
        axis=-1,
    ).reshape(-1, len(shape))
    c0 = lo + idx * cell
    return idx, c0, c0 + cell


def _ball_cells(ball, cells, margin):
    idx, c0, c1 = cells
    centre, r = np.asarray(ball[:-1]), ball[-1]
    near = np.clip(centre, c0, c1)
    overlaps = ((near - centre) ** 2).sum(axis=1) <= (r + margin) ** 2
    far = np.maximum(np.abs(c0 - centre), np.abs(c1 - centre))
    covers = ((far**2).sum(axis=1) < (r - margin) ** 2) if r > margin else np.zeros_like(overlaps)
    return idx, overlaps, covers


def _box_cells(box, d, cells, margin):
    idx, c0, c1 = cells
    a, b = np.asarray(box[:d]), np.asarray(box[d:])
    covers = ((a + margin < c0) & (c1 < b - margin)).all(axis=1)
    return idx, np.ones(len(idx), dtype=bool), covers


def compile_world(world: ContinuousWorld) -> CompiledSpace:
    """Build the kernels' arrays and the broadphase grid of a d-dimensional world."""
    d = world.d
    shape = _grid_shape(world)
    lo, ext = np.asarray(world.lo), np.asarray(world.extents)
    cell = ext / np.asarray(shape)
    strides = flat_strides(shape)
    margin = 1e-9 * float(ext.max())
    lists: list[list[int]] = [[] for _ in range(math.prod(shape))]
    full = np.zeros(math.prod(shape), dtype=np.uint8)
    obstacles = [("ball", b) for b in world.balls] + [("box", b) for b in world.boxes]
    obstacles += [("polygon", p) for p in world.polygons]
    for k, (kind, shape_k) in enumerate(obstacles):
        if kind == "ball":
            c, r = np.asarray(shape_k[:-1]), shape_k[-1]
            lo_k, hi_k = c - r, c + r
        elif kind == "box":
            lo_k, hi_k = np.asarray(shape_k[:d]), np.asarray(shape_k[d:])
        else:
            lo_k, hi_k = np.min(shape_k, axis=0), np.max(shape_k, axis=0)
        cells = _cells_of(lo_k, hi_k, lo, cell, shape, margin)
        if cells is None:
            continue
        if kind == "ball":
            idx, overlaps, covers = _ball_cells(shape_k, cells, margin)
        elif kind == "box":
            idx, overlaps, covers = _box_cells(shape_k, d, cells, margin)
        else:  # a polygon: every cell of its bounding box lists it, none is full
            idx, overlaps, covers = cells[0], np.ones(len(cells[0]), bool), np.zeros(0, int)
        flat = idx @ strides
        for c in flat[overlaps]:
            lists[c].append(k)
        full[flat[covers]] = 1
    cell_start = np.zeros(len(lists) + 1, dtype=np.int64)
    cell_start[1:] = np.cumsum([len(items) for items in lists])
    return CompiledSpace(
        box=np.asarray([world.lo, world.hi], dtype=np.float64),
        grid=np.asarray([lo, 1.0 / cell], dtype=np.float64),
        dims=np.asarray([shape, strides], dtype=np.int64),
        cell_start=cell_start,
        cell_items=np.asarray([k for items in lists for k in items], dtype=np.int64),
        cell_full=full,
        balls=np.asarray(world.balls, dtype=np.float64).reshape(-1, d + 1),
        boxes=np.asarray(world.boxes, dtype=np.float64).reshape(-1, 2 * d),
        **_voxel_arrays(world),
        **_polygon_arrays(world),
    )


def _polygon_arrays(world: ContinuousWorld) -> dict:
    ends = np.cumsum([0] + [len(p) for p in world.polygons])
    return {
        "polys": np.stack([ends[:-1], ends[1:]], axis=1).astype(np.int64).reshape(-1, 2),
        "pverts": np.asarray([v for p in world.polygons for v in p], dtype=np.float64).reshape(
            -1, 2
        ),
    }


def _voxel_arrays(world: ContinuousWorld) -> dict:
    grid = world.voxels
    d = world.d
    if grid is None:
        return {
            "vox": np.zeros(0, dtype=np.uint8),
            "vgeo": np.ones((2, d), dtype=np.float64),
            "vdims": np.zeros((2, d), dtype=np.int64),
        }
    occ = grid.occupancy
    return {
        "vox": occ.astype(np.uint8).ravel(),
        "vgeo": np.asarray([grid.origin, grid.size], dtype=np.float64),
        "vdims": np.asarray([occ.shape, flat_strides(occ.shape)], dtype=np.int64),
    }


def free_mask(geo: CompiledSpace, points: np.ndarray) -> np.ndarray:
    """Vectorised point-in-int-X test over the rows of an (n, d) float array (bool)."""
    from uniplan.continuous._kernels import free_points

    points = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, geo.box.shape[1])
    return free_points(geo, points).astype(bool)
