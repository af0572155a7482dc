"""Voxel obstacles: a d-dimensional occupancy array with an origin and a voxel size.

Voxel v = (v_1, ..., v_d) is the closed box [o_k + v_k s_k, o_k + (v_k + 1) s_k] on every
axis k (the bounds computed in float64 exactly so), blocked when ``occupancy[v]`` is
true. A point on the face between a blocked and a free voxel is blocked (closed
obstacles, as everywhere in the continuous worlds).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from uniplan.checks import check_int, is_int, is_real
from uniplan.continuous.numbers import check_coordinate, check_length, check_vector
from uniplan.errors import InputError

__all__ = ["MAX_VOXELS", "VoxelGrid"]

MAX_VOXELS = 1 << 26


@dataclass(frozen=True, eq=False)
class VoxelGrid:
    """Blocked voxels of a d-dimensional grid.

    Parameters
    ----------
    occupancy : array-like of bool, shape (n_1, ..., n_d)
        ``occupancy[v_1, ..., v_d]`` is true for a blocked voxel (axis k = coordinate k).
    origin : d floats
        The lower corner of voxel (0, ..., 0).
    size : float or d floats
        The voxel's side length(s) > 0.
    """

    occupancy: np.ndarray
    origin: tuple[float, ...]
    size: tuple[float, ...]

    def __post_init__(self) -> None:
        occ = np.asarray(self.occupancy)
        if occ.ndim < 2:
            raise InputError(f"voxels: expected an occupancy array of d >= 2 axes, got {occ.ndim}")
        if occ.size > MAX_VOXELS:
            raise InputError(f"voxels: {occ.size:,} voxels exceed the limit {MAX_VOXELS:,}")
        occ = np.ascontiguousarray(occ.astype(bool))
        occ.setflags(write=False)
        d = occ.ndim
        origin = check_vector(self.origin, d, "voxels.origin")
        size = self.size
        if is_real(size):
            size = (size,) * d
        size = check_vector(size, d, "voxels.size")
        size = tuple(check_length(s, "voxels.size") for s in size)
        for k in range(d):
            check_coordinate(origin[k] + occ.shape[k] * size[k], "voxels (upper corner)")
        object.__setattr__(self, "occupancy", occ)
        object.__setattr__(self, "origin", origin)
        object.__setattr__(self, "size", size)

    @classmethod
    def from_blocked(cls, shape, blocked, origin, size) -> VoxelGrid:
        """A grid of the given shape with the listed voxel indices blocked."""
        shape = tuple(check_int(n, "voxels.shape", low=1) for n in shape)
        if math.prod(shape) > MAX_VOXELS:
            raise InputError(f"voxels.shape: {list(shape)} exceeds {MAX_VOXELS:,} voxels")
        occ = np.zeros(shape, dtype=bool)
        for t, index in enumerate(blocked):
            index = tuple(index)
            if len(index) != len(shape) or not all(
                is_int(v) and 0 <= v < n for v, n in zip(index, shape, strict=True)
            ):
                raise InputError(
                    f"voxels.blocked[{t}]: {list(index)} lies outside the shape {list(shape)}"
                )
            occ[index] = True
        return cls(occ, origin, size)

    def __eq__(self, other) -> bool:
        return (
            isinstance(other, VoxelGrid)
            and self.origin == other.origin
            and self.size == other.size
            and np.array_equal(self.occupancy, other.occupancy)
        )

    __hash__ = None  # type: ignore[assignment]  # holds an array

    @property
    def d(self) -> int:
        """Dimension of the grid."""
        return self.occupancy.ndim

    @property
    def n_blocked(self) -> int:
        """Number of blocked voxels."""
        return int(self.occupancy.sum())

    def voxel_box(self, index) -> tuple[float, ...]:
        """The closed box (lo_1..lo_d, hi_1..hi_d) of voxel ``index``."""
        lo = tuple(o + v * s for o, v, s in zip(self.origin, index, self.size, strict=True))
        hi = tuple(o + (v + 1) * s for o, v, s in zip(self.origin, index, self.size, strict=True))
        return lo + hi

    def boxes(self) -> list[tuple[float, ...]]:
        """The closed boxes of all blocked voxels (in index order)."""
        return [self.voxel_box(tuple(int(v) for v in ix)) for ix in np.argwhere(self.occupancy)]

    def _candidates(self, k: int, a: float, b: float) -> list[int]:
        """Voxel indices v on axis k whose closed interval meets [a, b]."""
        o, s, n = self.origin[k], self.size[k], self.occupancy.shape[k]
        v0 = math.floor((a - o) / s) - 1
        v1 = math.floor((b - o) / s) + 1
        return [
            v
            for v in range(max(v0, 0), min(v1, n - 1) + 1)
            if o + v * s <= b and a <= o + (v + 1) * s
        ]

    def voxel_at(self, point) -> tuple[int, ...] | None:
        """Index of a blocked voxel whose closed box contains the point, else None."""
        ranges = [self._candidates(k, x, x) for k, x in enumerate(point)]
        for index in itertools.product(*ranges):
            if self.occupancy[index]:
                return index
        return None

    def to_dict(self) -> dict:
        """The file form: origin, size, shape and the list of blocked indices."""
        return {
            "origin": list(self.origin),
            "size": list(self.size),
            "shape": list(self.occupancy.shape),
            "blocked": [[int(v) for v in ix] for ix in np.argwhere(self.occupancy)],
        }
