"""Private numba kernels: lazily filled lattice tables of the d-dimensional engine.

Endpoint collision model, schedule plans (scale-free, fixed). Within a segment of level
e the robot moves on the coset lattice r + S Z^d through its position (S = 2^(M - e)
lattice units, r = p mod S). The table of level e covers that coset over the box with
two cells of padding on each side (padding cells lie outside the box: never free, so
the robot never leaves the table). Its cells start unknown (0); the first visit fills a
cell with exactly the direct path's point test on exactly the same floats
(x_k = x_I,k + p_k h); later visits are lookups. A table's content depends only on
(e, r) and the world, so each level keeps its table across segments and digit chunks
and wipes it only when its coset has changed (a finer move happened in between).
Results are those of the direct path, bit for bit; only the speed differs. Unlike a
table filled up front, it pays only for the cells visited, so every segment uses it.

``lt`` = (tab uint8[cells of all levels], geom int64[levels, 3, d], lev int64[levels,
d + 2]): ``geom[e]`` = first cell index, cells and flat stride per axis of level e;
``lev[e]`` = residue r of the coset held, 1 if any cell is filled, offset of the level
in ``tab``. Cell flags: known, free, in the goal, seen (counted among visited).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from uniplan.continuous._kernels import ENTRY, _in_goal, _insert, _point_free, _record, _sign
from uniplan.continuous.geometry import flat_strides

KNOWN, FREE, GOAL, SEEN = 1, 2, 4, 8


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def attach(lt, pos, depth_max, e):
    """Make level e's table hold the coset through pos; the robot's flat cell index."""
    tab, geom, lev = lt
    d = pos.shape[0]
    shift = depth_max - e
    mask = (np.int64(1) << shift) - 1
    same = True
    for k in range(d):
        same = same and (pos[k] & mask) == lev[e, k]
    off = lev[e, d + 1]
    if not same:
        if lev[e, d]:
            cells = np.int64(1)
            for k in range(d):
                cells *= geom[e, 1, k]
            for c in range(off, off + cells):
                tab[c] = 0
            lev[e, d] = 0
        for k in range(d):
            lev[e, k] = pos[k] & mask
    idx = np.int64(0)
    for k in range(d):
        idx += (((pos[k] - lev[e, k]) >> shift) - geom[e, 0, k]) * geom[e, 2, k]
    return idx


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def cell_point(lt, e, cell, step, p):
    """The lattice point p of flat cell ``cell`` (offset excluded) of level e's table."""
    _tab, geom, lev = lt
    r = cell
    for k in range(p.shape[0]):
        p[k] = lev[e, k] + ((r // geom[e, 2, k]) + geom[e, 0, k]) * step
        r = r % geom[e, 2, k]


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _fill(geo, fp, fs, lt, e, cell, off, step, p, x, isc):
    """Fill a cell with the direct point test of its lattice point."""
    tab, _geom, lev = lt
    d = p.shape[0]
    cell_point(lt, e, cell - off, step, p)
    for k in range(d):
        x[k] = fp[0, k] + p[k] * fs[0]
    v = np.uint8(KNOWN)
    if _point_free(geo, x, isc):
        v |= np.uint8(FREE | (GOAL if _in_goal(fp, fs, x) else 0))
    tab[cell] = v
    lev[e, d] = 1
    return v


@njit(**ENTRY, _nrt=False)
def lazy_span(geo, fp, fs, ip, digits, t0, t1, pos, step, e, keys, count, traj, work, lt, delta):
    """Stages t0..t1-1 of a segment of level e through its table (``pos`` moved along);
    stops early when ``keys`` must grow (called again, it goes on). ``delta`` is
    int64[2d] scratch: the flat index change of each digit. Returns (t, reached, count).
    """
    tab, geom, lev = lt
    x, isc, p = work[0], work[4], work[5]
    d = p.shape[0]
    record, count_visited = ip[3], ip[4]
    for a in range(2 * d):
        delta[a] = _sign(a) * geom[e, 2, a >> 1]
    off = lev[e, d + 1]
    idx = attach(lt, pos, ip[0], e) + off
    limit = keys.shape[0] // 2 - 1
    reached = False
    t = t0
    while t < t1 and count < limit:
        nxt = idx + delta[digits[t]]
        v = tab[nxt]
        if v == 0:
            v = _fill(geo, fp, fs, lt, e, nxt, off, step, p, x, isc)
        if v & FREE:
            idx = nxt
            if count_visited and not v & SEEN:
                tab[idx] = v | np.uint8(SEEN)
                cell_point(lt, e, idx - off, step, p)
                count = _insert(keys, count, p)
            reached = (v & GOAL) != 0
        if record:
            cell_point(lt, e, idx - off, step, p)
            _record(traj, t, p, e)
        t += 1
        if reached:
            break
    cell_point(lt, e, idx - off, step, pos)
    return t, reached, count


def table_levels(box, start, s0: float, depth: int, max_points: int) -> np.ndarray:
    """``geom`` of levels 0..L (L <= depth): every level whose table has <= max_points."""
    lo, hi = np.asarray(box[0], dtype=float), np.asarray(box[1], dtype=float)
    x0 = np.asarray(start, dtype=float)
    d = lo.shape[0]
    levels = []
    while len(levels) <= depth:
        size = math.ldexp(s0, -len(levels))
        first = np.floor((lo - x0) / size).astype(np.int64) - 2
        cells = np.ceil((hi - x0) / size).astype(np.int64) + 2 - first + 1
        if math.prod(int(c) for c in cells) > max_points:
            break
        levels.append((first, cells, flat_strides(cells)))
    return np.array(levels, dtype=np.int64).reshape(len(levels), 3, d)


def new_table(geom: np.ndarray) -> tuple:
    """An empty ``lt`` tuple over the levels ``geom`` (no level: tables unused)."""
    n, d = geom.shape[0], geom.shape[2]
    cells = [math.prod(int(c) for c in geom[e, 1]) for e in range(n)]
    lev = np.zeros((n, d + 2), dtype=np.int64)
    lev[:, :d] = -1  # no coset held yet
    lev[:, d + 1] = np.cumsum([0, *cells[:-1]]) if n else 0
    return np.zeros(max(1, sum(cells)), dtype=np.uint8), geom, lev
