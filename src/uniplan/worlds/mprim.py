"""Motion-primitive sets and the SBPL ``.mprim`` file format.

A motion primitive is a short feasible motion of a car-like robot from a lattice pose
(cell, heading index) to another: it is given by its end offset ``(dx, dy)`` in cells,
its end heading index, a cost multiplier and the intermediate poses swept on the way
(metres and radians relative to the start cell's centre). The SBPL text format is::

    resolution_m: 0.025000
    numberofangles: 16
    totalnumberofprimitives: 80
    primID: 0
    startangle_c: 0
    endpose_c: 1 0 0
    additionalactioncostmult: 1
    intermediateposes: 10
    0.0000 0.0000 0.0000
    ...

Conventions of uniplan (docs/lattice.md): a pose ``(x, y)`` in metres lies in the cell
offset ``floor(x / resolution + 1/2)`` (the start cell's centre is the origin, as in
SBPL); ``(dx, dy)`` add to the map cell ``(x, y) = (column, row)``; heading index ``h``
stands for the angle ``2 pi h / numberofangles`` measured from +x towards +y. Every
format error raises :class:`~uniplan.errors.MapFormatError` naming the file and line.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from uniplan.checks import text_int
from uniplan.errors import MapFormatError

__all__ = [
    "MAX_ANGLES",
    "MAX_POSES",
    "MAX_REACH",
    "Primitive",
    "PrimitiveSet",
    "read_mprim",
    "write_mprim",
]

MAX_ANGLES = 1024  # numberofangles cap (a lattice is |cells| x angles states)
MAX_POSES = 10_000  # intermediate poses per primitive
MAX_PRIMITIVES = 100_000
MAX_REACH = 4096  # cells: end offsets and intermediate poses within this of the start
_ANGLE_TOL = 1e-2  # radians: a first pose's theta must match its start angle this well


@dataclass(frozen=True)
class Primitive:
    """One motion primitive (SBPL meaning of every field).

    Attributes
    ----------
    start_angle : int
        Heading index in ``0..n_angles-1`` it starts from.
    end : tuple of int
        ``(dx, dy, end_angle)``: offset in cells and end heading index.
    cost_mult : float
        ``additionalactioncostmult`` (>= 1 in SBPL files; > 0 accepted).
    poses : numpy.ndarray
        ``(n, 3)`` float64 intermediate poses ``x, y, theta`` (metres, radians),
        relative to the start cell's centre; the first is ``(0, 0, start angle)``.
    prim_id : int
        ``primID`` (an index within its start angle).
    """

    start_angle: int
    end: tuple[int, int, int]
    cost_mult: float
    poses: np.ndarray = field(repr=False)
    prim_id: int = 0

    def cells(self, resolution: float) -> np.ndarray:
        """Distinct cell offsets ``(dx, dy)`` swept by the poses (int64, first-seen order)."""
        offsets = np.floor(self.poses[:, :2] / resolution + 0.5).astype(np.int64)
        _, first = np.unique(offsets, axis=0, return_index=True)
        return offsets[np.sort(first)]

    def length(self, resolution: float) -> float:
        """Path length in cells (sum of pose-to-pose distances; at least the end offset)."""
        steps = np.diff(self.poses[:, :2], axis=0) / resolution
        arc = float(np.hypot(steps[:, 0], steps[:, 1]).sum()) if steps.size else 0.0
        return max(arc, math.hypot(self.end[0], self.end[1]))


@dataclass(frozen=True)
class PrimitiveSet:
    """A motion-primitive set: ``n_angles`` headings, a cell size and the primitives.

    ``by_angle[h]`` lists the primitives starting at heading ``h`` in file order; a
    primitive's action number is its position there (docs/lattice.md, the digit rule).
    """

    resolution: float
    n_angles: int
    primitives: tuple[Primitive, ...]
    name: str = "primitives"

    @property
    def by_angle(self) -> tuple[tuple[Primitive, ...], ...]:
        """Primitives grouped by start heading, in file order."""
        groups: list[list[Primitive]] = [[] for _ in range(self.n_angles)]
        for prim in self.primitives:
            groups[prim.start_angle].append(prim)
        return tuple(tuple(g) for g in groups)

    @property
    def n_actions(self) -> int:
        """The largest number of primitives of one heading (the base k of the plan)."""
        return max(len(g) for g in self.by_angle)

    def __iter__(self) -> Iterator[Primitive]:
        return iter(self.primitives)

    def __len__(self) -> int:
        return len(self.primitives)


class _Lines:
    """Non-empty lines of a file with their 1-based numbers, for error messages."""

    def __init__(self, path: Path, text: str) -> None:
        self.path = path
        self.items = [(i + 1, s.strip()) for i, s in enumerate(text.splitlines()) if s.strip()]
        self.pos = 0
        self.last = len(text.splitlines())

    def error(self, line: int, message: str) -> MapFormatError:
        return MapFormatError(f"{self.path}, line {line}: {message}")

    def next(self, what: str) -> tuple[int, str]:
        if self.pos >= len(self.items):
            raise self.error(self.last + 1, f"expected {what}, got the end of the file")
        item = self.items[self.pos]
        self.pos += 1
        return item

    def keyed(self, key: str, count: int, kind: type) -> tuple[int, list]:
        """The line ``key: v1 v2 ...`` with ``count`` values of ``kind`` (int or float)."""
        line, text = self.next(f"'{key}:'")
        head, sep, rest = text.partition(":")
        if not sep or head.strip().lower() != key.lower():
            raise self.error(line, f"expected '{key}:', got {_clip(text)!r}")
        return line, self.values(line, rest, count, kind, key)

    def values(self, line: int, text: str, count: int, kind: type, what: str) -> list:
        parts = text.split()
        if len(parts) != count:
            raise self.error(line, f"{what}: expected {count} numbers, got {len(parts)}")
        try:
            out = [_parse(p, kind) for p in parts]
        except ValueError:
            noun = "integers" if kind is int else "numbers"
            raise self.error(
                line, f"{what}: expected {noun}, got {_clip(text.strip())!r}"
            ) from None
        return out


def _parse(text: str, kind: type) -> float | int:
    if kind is int:
        return text_int(text)
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(text)
    return value


def _clip(text: str, n: int = 40) -> str:
    return text if len(text) <= n else text[:n] + "..."


def _angle_gap(a: float, b: float) -> float:
    return abs((a - b + math.pi) % (2 * math.pi) - math.pi)


def _read_primitive(lines: _Lines, n_angles: int, resolution: float) -> Primitive:
    _, (prim_id,) = lines.keyed("primID", 1, int)
    line, (start,) = lines.keyed("startangle_c", 1, int)
    if not 0 <= start < n_angles:
        raise lines.error(line, f"startangle_c: expected 0..{n_angles - 1}, got {start}")
    line, (dx, dy, end) = lines.keyed("endpose_c", 3, int)
    if max(abs(dx), abs(dy)) > MAX_REACH:
        raise lines.error(
            line, f"endpose_c: offset ({dx}, {dy}) is more than {MAX_REACH} cells from the start"
        )
    if not -n_angles <= end < 2 * n_angles:  # SBPL writes -1 for n_angles - 1
        raise lines.error(line, f"endpose_c: end angle expected 0..{n_angles - 1}, got {end}")
    line, (mult,) = lines.keyed("additionalactioncostmult", 1, float)
    if mult <= 0:
        raise lines.error(line, f"additionalactioncostmult: expected > 0, got {mult:g}")
    line, (count,) = lines.keyed("intermediateposes", 1, int)
    if not 1 <= count <= MAX_POSES:
        raise lines.error(line, f"intermediateposes: expected 1..{MAX_POSES}, got {count}")
    poses = np.empty((count, 3), dtype=np.float64)
    first_line = 0
    for i in range(count):
        pline, text = lines.next(f"pose {i + 1} of {count} 'x y theta'")
        first_line = first_line or pline
        poses[i] = lines.values(pline, text, 3, float, f"pose {i + 1} of {count}")
        if max(abs(poses[i, 0]), abs(poses[i, 1])) > MAX_REACH * resolution:
            raise lines.error(
                pline, f"pose {i + 1} of {count}: ({poses[i, 0]:g}, {poses[i, 1]:g}) m is more "
                f"than {MAX_REACH} cells of {resolution:g} m from the start",
            )  # fmt: skip
    _check_poses(lines, first_line, poses, start, (dx, dy), n_angles, resolution)
    return Primitive(start, (dx, dy, end % n_angles), mult, poses, prim_id)


def _check_poses(lines, line, poses, start, end_xy, n_angles, resolution) -> None:
    x0, y0, t0 = poses[0]
    if (
        max(abs(x0), abs(y0)) > resolution / 2
        or _angle_gap(t0, 2 * math.pi * start / n_angles) > _ANGLE_TOL
    ):
        raise lines.error(
            line,
            f"first pose ({x0:g}, {y0:g}, {t0:g}) is not the start "
            f"(0, 0, {2 * math.pi * start / n_angles:.4f})",
        )
    last = np.floor(poses[-1, :2] / resolution + 0.5).astype(np.int64)
    if (int(last[0]), int(last[1])) != end_xy:
        raise lines.error(
            line + len(poses) - 1,
            f"last pose lies in cell offset ({last[0]}, {last[1]}), "
            f"expected the endpose_c offset {end_xy}",
        )


def _read_header(lines: _Lines) -> tuple[float, int, int]:
    line, (resolution,) = lines.keyed("resolution_m", 1, float)
    if resolution <= 0:
        raise lines.error(line, f"resolution_m: expected > 0, got {resolution:g}")
    line, (n_angles,) = lines.keyed("numberofangles", 1, int)
    if not 1 <= n_angles <= MAX_ANGLES:
        raise lines.error(line, f"numberofangles: expected 1..{MAX_ANGLES}, got {n_angles}")
    line, (total,) = lines.keyed("totalnumberofprimitives", 1, int)
    if not 1 <= total <= MAX_PRIMITIVES:
        raise lines.error(
            line, f"totalnumberofprimitives: expected 1..{MAX_PRIMITIVES}, got {total}"
        )
    return resolution, n_angles, total


def read_mprim(path: str | Path) -> PrimitiveSet:
    """Read an SBPL ``.mprim`` file.

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    PrimitiveSet

    Raises
    ------
    MapFormatError
        One line naming the file and line: a missing or unreadable file, a wrong key,
        a wrong count (of values, poses or primitives), a non-number, an angle index
        outside ``numberofangles``, a first pose that is not ``(0, 0, start angle)``,
        a last pose outside the ``endpose_c`` cell, an end offset or a pose more than
        :data:`MAX_REACH` cells from the start.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise MapFormatError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise MapFormatError(f"{path}: cannot read ({exc})") from None
    lines = _Lines(path, text)
    resolution, n_angles, total = _read_header(lines)
    prims = tuple(_read_primitive(lines, n_angles, resolution) for _ in range(total))
    if lines.pos < len(lines.items):
        line, text = lines.items[lines.pos]
        raise lines.error(
            line, f"expected {total} primitives (totalnumberofprimitives), found more: "
            f"{_clip(text)!r}",
        )  # fmt: skip
    empty = [h for h in range(n_angles) if not any(p.start_angle == h for p in prims)]
    if empty:
        raise MapFormatError(f"{path}: heading {empty[0]} has no primitive")
    return PrimitiveSet(resolution, n_angles, prims, name=path.name)


def write_mprim(prims: PrimitiveSet | Sequence[Primitive], path: str | Path, **header) -> Path:
    """Write a primitive set in the SBPL ``.mprim`` format (inverse of :func:`read_mprim`)."""
    if not isinstance(prims, PrimitiveSet):
        prims = PrimitiveSet(header["resolution"], header["n_angles"], tuple(prims))
    out = [
        f"resolution_m: {prims.resolution:.6f}",
        f"numberofangles: {prims.n_angles}",
        f"totalnumberofprimitives: {len(prims)}",
    ]
    for prim in prims:
        out += [
            f"primID: {prim.prim_id}",
            f"startangle_c: {prim.start_angle}",
            "endpose_c: {} {} {}".format(*prim.end),
            f"additionalactioncostmult: {prim.cost_mult:g}",
            f"intermediateposes: {len(prim.poses)}",
        ]
        out += [f"{x:.4f} {y:.4f} {t:.4f}" for x, y, t in prim.poses]
    path = Path(path)
    path.write_text("\n".join(out) + "\n", encoding="utf-8")
    return path
