"""Layout of the block tables of the dynamic step plan.

The lattice points p of the box (x_I + p h strictly inside, p_k in [lo_k, hi_k]) are
grouped into blocks of 2^sh lattice units per axis, sh = M - j: blocks s0 / 2^j wide, so
that a move of depth e <= j (2^(M - e) lattice units) changes the block index by exactly
2^(j - e). The private kernels of ``uniplan.continuous._blocks`` classify the blocks
against the obstacles; this module only lays them out. Digits map to directions as in
convention 9: 0 -> -x, 1 -> +x, 2k -> +e_k, 2k + 1 -> -e_k (in the plane 2 up, 3 down).
"""

from __future__ import annotations

import math

import numpy as np

from uniplan.continuous import _blocks
from uniplan.continuous.geometry import flat_strides

__all__ = [
    "BLOCKS_PER_STEP",
    "MAX_BLOCKS",
    "block_geometry",
    "classification_margin",
    "no_block_table",
    "problem_block_table",
    "step_table",
]

#: Blocks of the largest table (2 bits each: 1 MiB).
MAX_BLOCKS = 1 << 22
#: Blocks per step of budget: short runs get a small table (its classification is
#: paid once per problem and step size).
BLOCKS_PER_STEP = 8


def block_geometry(lb: np.ndarray, depth: int, max_blocks: int) -> np.ndarray | None:
    """The finest layout (j <= M) with at most ``max_blocks`` blocks, or None.

    Parameters
    ----------
    lb : numpy.ndarray
        int64[2d]: lo_1, hi_1, lo_2, hi_2, ... the lattice bounds of the box.
    depth : int
        M, the lattice depth (h = s0 2^-M).
    max_blocks : int

    Returns
    -------
    numpy.ndarray or None
        int64[4, d]: (sh, j, 0, ...), first block per axis, flat strides, blocks per axis.
    """
    lo, hi = lb[0::2], lb[1::2]
    d = lo.shape[0]
    best = None
    for j in range(min(depth, 30) + 1):
        sh = depth - j
        first, last = lo >> sh, hi >> sh
        cells = last - first + 1
        if math.prod(int(c) for c in cells) > max_blocks:
            break
        stride = flat_strides(cells)
        shift = np.array([sh, j] + [0] * (d - 2))
        best = np.stack([shift, first, stride, cells]).astype(np.int64)
    return best


def step_table(geom: np.ndarray, depth: int, d: int) -> np.ndarray:
    """int64[4d (j + 1)]: for depth e <= j and digit a, at 4d e + 2a the change of the
    flat block index and at 4d e + 2a + 1 the lattice step of the move."""
    j = int(geom[0, 1])
    width = 4 * d
    tbl = np.zeros(width * (j + 1), dtype=np.int64)
    for e in range(j + 1):
        for a in range(2 * d):
            sign = -1 if a == 0 else (1 if a == 1 or a % 2 == 0 else -1)
            tbl[width * e + 2 * a] = sign * (1 << (j - e)) * int(geom[2, a >> 1])
            tbl[width * e + 2 * a + 1] = sign * (1 << (depth - e))
    return tbl


def classification_margin(*coordinates) -> float:
    """2^-28 of the largest absolute coordinate given: far above the rounding of any
    point test, far below any block."""
    return math.ldexp(float(max(np.abs(np.asarray(c)).max() for c in coordinates)), -28)


def problem_block_table(problem, fp, fs, *, s0: float, depth: int, max_steps: int,
                        segment: bool) -> tuple:  # fmt: skip
    """The dynamic plan's ``bt`` = (tab, tbl, lb, geom, lines) for (s0, M, budget), built
    once per problem (``problem.kernel_table``) and shared by its runs and trials.

    ``fp``, ``fs``: the walks' x_I, x_G and h, r^2. When no layout fits, every array is
    empty and the walk tests directly. In the ``segment`` model ``lines`` holds the FREE
    and BLOCKED bits of the blocks along every line of the table
    (:func:`uniplan.continuous._blocks.line_bits`; else it is empty).
    """
    geo, d = problem.compiled, problem.d
    most = min(MAX_BLOCKS, max(1 << 12, BLOCKS_PER_STEP * max_steps))

    def build():
        lb = _blocks.lattice_bounds(fp, fs, geo.box)
        geom = block_geometry(lb, depth, most)
        if geom is None:
            return no_block_table(d)
        tab = _blocks.classify_blocks(geo, fp, fs, geom, classification_margin(geo.box, fp[0]))
        return tab, step_table(geom, depth, d), lb, geom

    bt = problem.kernel_table(("blocks", s0, depth, most), build)
    if not segment or not bt[0].size:
        return (*bt[:4], np.zeros(0, dtype=np.uint64))
    return (*bt[:4], problem.kernel_table(("block-lines", s0, depth, most),
                                          lambda: _blocks.line_bits(bt[0], bt[3])))  # fmt: skip


def no_block_table(d: int) -> tuple:
    """The empty ``bt``: the dynamic plan tests every step directly."""
    empty = np.zeros(0, dtype=np.int64)
    return (empty.astype(np.uint64), empty, empty, np.zeros((4, d), np.int64),
            empty.astype(np.uint64))  # fmt: skip
