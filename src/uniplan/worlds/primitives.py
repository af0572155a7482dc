"""Built-in motion-primitive sets, generated in code (no files needed).

Geometry (docs/lattice.md): heading index ``h`` of ``n`` is the angle
``theta_h = 2 pi h / n`` from +x towards +y. Its *lattice direction* ``d_h`` is the
shortest integer vector within a quarter heading step of ``theta_h``, e.g. for 16
headings ``(1,0), (2,1), (1,1), (1,2), (0,1), ...``. Primitives of heading ``h``, in
action order:

* ``straight x L`` for each ``L`` in ``lengths``: ``L * d_h``, heading kept;
* ``arc left`` / ``arc right``: a smooth curve (cubic Hermite, its heading the curve's
  tangent) to ``m * (d_h + d_{h+-1})`` ending at heading ``h +- 1``; ``m`` is the
  smallest multiple whose turning radius (arc length / heading change) is at least
  ``radius`` cells;
* with ``reverse``: ``straight back`` (``-d_h``; for Ackermann also ``reverse arc
  left/right``, the arcs driven backwards);
* with ``turn_in_place``: ``turn left`` / ``turn right`` (``h +- 1`` in the same cell).

Cost multipliers (SBPL's ``additionalactioncostmult``): straight 1, arcs 2, reverse 5,
turning in place 5. Poses are sampled ``samples`` per primitive, in metres for the
given ``resolution`` (metres per cell).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from uniplan.checks import check_int, check_positive_real, check_real
from uniplan.errors import InputError
from uniplan.worlds.mprim import Primitive, PrimitiveSet

__all__ = ["BUILTIN_SETS", "ackermann", "builtin_set", "lattice_direction", "unicycle"]

_COST = {"straight": 1.0, "arc": 2.0, "reverse": 5.0, "turn": 5.0}


def lattice_direction(h: int, n: int) -> tuple[int, int]:
    """The shortest integer vector within a quarter heading step of ``2 pi h / n``."""
    theta = 2 * math.pi * h / n
    tol = math.pi / n / 2 + 1e-9
    for m in range(1, 64):
        v = (round(m * math.cos(theta)), round(m * math.sin(theta)))
        if v != (0, 0) and abs(_wrap(math.atan2(v[1], v[0]) - theta)) <= tol:
            return int(v[0]), int(v[1])
    return round(8 * math.cos(theta)), round(8 * math.sin(theta))  # pragma: no cover


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def _check(n_headings: int, resolution: float, samples: int, radius: float) -> None:
    check_int(n_headings, "headings", low=4, high=64)
    check_positive_real(resolution, "resolution")
    check_int(samples, "samples", low=2, high=1000)
    check_real(radius, "radius", low=0.0, high=1000.0)


def _line(h, n, offset, samples, res, heading_of=None) -> np.ndarray:
    t = np.linspace(0.0, 1.0, samples)
    theta = 2 * math.pi * h / n if heading_of is None else heading_of
    xy = np.outer(t, offset) * res
    return np.column_stack([xy, np.full(samples, theta)])


def _hermite(h, h_end, n, end, samples, res, backwards) -> np.ndarray:
    """A cubic Hermite curve from (0, 0, theta_h) to (end, theta_h_end), tangents |end|."""
    t = np.linspace(0.0, 1.0, samples)[:, None]
    a0, a1 = 2 * math.pi * h / n, 2 * math.pi * h_end / n
    sign = -1.0 if backwards else 1.0
    scale = math.hypot(*end)
    m0 = sign * scale * np.array([math.cos(a0), math.sin(a0)])
    m1 = sign * scale * np.array([math.cos(a1), math.sin(a1)])
    p1 = np.asarray(end, dtype=float)
    h10, h01, h11 = t**3 - 2 * t**2 + t, -2 * t**3 + 3 * t**2, t**3 - t**2
    xy = h10 * m0 + h01 * p1 + h11 * m1
    vel = (3 * t**2 - 4 * t + 1) * m0 + (-6 * t**2 + 6 * t) * p1 + (3 * t**2 - 2 * t) * m1
    theta = np.arctan2(sign * vel[:, 1], sign * vel[:, 0])
    theta = a0 + np.concatenate([[0.0], np.cumsum(_wrap_arr(np.diff(theta)))])
    theta[-1] = a0 + _wrap(a1 - a0)
    return np.column_stack([xy * res, theta])


def _wrap_arr(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2 * np.pi) - np.pi


def _arc_end(h: int, turn: int, n: int, radius: float) -> tuple[int, int]:
    d0 = lattice_direction(h, n)
    d1 = lattice_direction((h + turn) % n, n)
    base = (d0[0] + d1[0], d0[1] + d1[1])
    need = radius * (2 * math.pi / n)  # arc length of a turn of one heading step
    m = max(1, math.ceil(need / math.hypot(*base) - 1e-9))
    return base[0] * m, base[1] * m


def _prims_of(h, n, res, samples, lengths, radius, reverse, reverse_arcs, in_place):
    out: list[tuple[tuple[int, int, int], float, np.ndarray]] = []
    d = lattice_direction(h, n)
    for length in lengths:
        off = (d[0] * length, d[1] * length)
        out.append(((*off, h), _COST["straight"], _line(h, n, off, samples, res)))
    for turn in (1, -1):
        end = _arc_end(h, turn, n, radius)
        poses = _hermite(h, (h + turn) % n, n, end, samples, res, False)
        out.append(((*end, (h + turn) % n), _COST["arc"], poses))
    if reverse:
        off = (-d[0], -d[1])
        out.append(((*off, h), _COST["reverse"], _line(h, n, off, samples, res)))
    if reverse_arcs:
        for turn in (1, -1):
            fwd = _arc_end(h, turn, n, radius)  # the forward arc h+turn -> h, reversed
            end = (-fwd[0], -fwd[1])
            poses = _hermite(h, (h + turn) % n, n, end, samples, res, True)
            out.append(((*end, (h + turn) % n), _COST["reverse"], poses))
    if in_place:
        for turn in (1, -1):
            a0 = 2 * math.pi * h / n
            poses = np.column_stack(
                [np.zeros((samples, 2)), a0 + np.linspace(0, turn * 2 * math.pi / n, samples)]
            )
            out.append(((0, 0, (h + turn) % n), _COST["turn"], poses))
    return out


def _build(name, n, res, samples, lengths, radius, reverse, reverse_arcs, in_place) -> PrimitiveSet:
    prims = []
    for h in range(n):
        for i, (end, mult, poses) in enumerate(
            _prims_of(h, n, res, samples, lengths, radius, reverse, reverse_arcs, in_place)
        ):
            prims.append(Primitive(h, end, mult, poses, i))
    return PrimitiveSet(float(res), n, tuple(prims), name=name)


def _lengths(lengths: Sequence[int]) -> tuple[int, ...]:
    out = tuple(check_int(v, "lengths", low=1, high=64) for v in lengths)
    if not out:
        raise InputError(f"lengths: expected integers in 1..64, got {lengths!r}")
    return out


def unicycle(
    n_headings: int = 16,
    *,
    reverse: bool = True,
    turn_in_place: bool = True,
    lengths: Sequence[int] = (1,),
    radius: float = 0.0,
    resolution: float = 1.0,
    samples: int = 10,
) -> PrimitiveSet:
    """A unicycle set: straights, one-step arcs, optionally reverse and turning in place.

    Parameters
    ----------
    n_headings : int
        Number of headings (4..64; 16 as in SBPL).
    reverse : bool
        Add ``straight back`` (one lattice step backwards, cost x5).
    turn_in_place : bool
        Add ``turn left`` / ``turn right`` by one heading in the same cell (cost x5).
    lengths : sequence of int
        Straight primitives of ``L`` lattice steps each (default one).
    radius : float
        Smallest turning radius of the arcs in cells (0: the shortest arc).
    resolution : float
        Metres per cell (only scales the poses written to a ``.mprim`` file).
    samples : int
        Intermediate poses per primitive.

    Returns
    -------
    PrimitiveSet
        Per heading ``len(lengths) + 2 (+1 reverse) (+2 turn in place)`` primitives.
    """
    _check(n_headings, resolution, samples, radius)
    name = "unicycle" + ("-reverse" if reverse else "") + ("" if turn_in_place else "-noturn")
    return _build(
        name, n_headings, resolution, samples, _lengths(lengths), radius, reverse, False,
        turn_in_place,
    )  # fmt: skip


def ackermann(
    n_headings: int = 16,
    *,
    reverse: bool = True,
    radius: float = 2.0,
    lengths: Sequence[int] = (1,),
    resolution: float = 1.0,
    samples: int = 10,
) -> PrimitiveSet:
    """An Ackermann-like (car) set: straights and arcs of radius >= ``radius``, no spot turns.

    With ``reverse`` also ``straight back`` and the two arcs driven backwards (6
    primitives per heading with one length); without, 3 (a forward-only car).
    Parameters as in :func:`unicycle`.
    """
    _check(n_headings, resolution, samples, radius)
    name = "ackermann" if reverse else "ackermann-forward"
    return _build(
        name, n_headings, resolution, samples, _lengths(lengths), radius, reverse, reverse,
        False,
    )  # fmt: skip


BUILTIN_SETS: dict[str, Callable[..., PrimitiveSet]] = {
    "unicycle": lambda n=16, **kw: unicycle(n, reverse=False, turn_in_place=True, **kw),
    "unicycle-reverse": lambda n=16, **kw: unicycle(n, reverse=True, turn_in_place=True, **kw),
    "unicycle-noturn": lambda n=16, **kw: unicycle(n, reverse=False, turn_in_place=False, **kw),
    "unicycle-reverse-noturn": lambda n=16, **kw: unicycle(
        n, reverse=True, turn_in_place=False, **kw
    ),
    "ackermann": lambda n=16, **kw: ackermann(n, reverse=True, **kw),
    "ackermann-forward": lambda n=16, **kw: ackermann(n, reverse=False, **kw),
}


def builtin_set(name: str, n_headings: int = 16, **params) -> PrimitiveSet:
    """A built-in set by name (``unicycle``, ``unicycle-reverse``, ``unicycle-noturn``,
    ``unicycle-reverse-noturn``, ``ackermann``, ``ackermann-forward``)."""
    if name not in BUILTIN_SETS:
        raise InputError(
            f"primitives {name!r}: expected a .mprim file or one of {', '.join(BUILTIN_SETS)}"
        )
    return BUILTIN_SETS[name](n_headings, **params)
