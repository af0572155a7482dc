"""Slow, obviously correct references for the discrete engine (tests only)."""

from __future__ import annotations

import numpy as np

SMALL_GRID = """\
S..#....
.#.#.##.
.#...#..
.####.#.
......#G
"""
"""An 8x5 text map with walls, S and G: the engine tests' small world."""


class ArraySource:
    """A digit source backed by one in-memory array of base-b digits (tests only)."""

    def __init__(self, digits, base: int, name: str = "array"):
        self._digits = np.asarray(digits, dtype=np.uint8)
        self._base = base
        self.name = name

    def digits(self, offset: int, count: int, base: int = 4) -> np.ndarray:
        assert base == self._base, f"ArraySource holds base {self._base}, asked {base}"
        # like a finite digit file: a read past the end returns fewer digits
        return self._digits[offset : offset + count].copy()


def naive_run(table, start, goal_states, digits, offset, max_steps, lut=None):
    """Apply c(alpha_offset), c(alpha_offset+1), ... until the goal (DESIGN conv. 4).

    Returns (steps or None, visited, trajectory list, visit-count dict).
    """
    goal = set(int(g) for g in goal_states)
    x = int(start)
    traj = [x]
    n = 0
    while x not in goal and n < max_steps:
        d = int(digits[offset + n])
        u = d if lut is None else int(lut[d])
        x = int(table[x][u])
        traj.append(x)
        n += 1
    counts: dict[int, int] = {}
    for s in traj:
        counts[s] = counts.get(s, 0) + 1
    steps = n if x in goal else None
    return steps, len(set(traj)), traj, counts


def naive_trials(table, start, goal_states, digits, offsets, max_steps, lut=None):
    """(steps or None, visited) per offset, each trial run on its own."""
    out = []
    for o in offsets:
        steps, visited, _, _ = naive_run(table, start, goal_states, digits, o, max_steps, lut)
        out.append((steps, visited))
    return out


class PackedArraySource(ArraySource):
    """An :class:`ArraySource` that also serves its base-2^k digits as packed bits.

    The bits are built one digit at a time as a Python bit string, after ``pad_bits``
    leading filler bits (default: 3 digits' worth), so ``packed()`` returns data whose
    ``bit_offset`` is not 0, and with a ``pad_bits`` that is not a multiple of k, not on
    a k-bit boundary either (the engine's generic unpacking).
    """

    native_packed = True

    def __init__(self, digits, base: int, pad_bits: int | None = None, name: str = "packed-array"):
        super().__init__(digits, base, name)
        self._k = base.bit_length() - 1
        assert base == 1 << self._k
        self._pad = 3 * self._k if pad_bits is None else pad_bits
        text = "1" * self._pad + "".join(format(int(d), f"0{self._k}b") for d in self._digits)
        text += "0" * (-len(text) % 8)
        self._data = np.array([int(text[i : i + 8], 2) for i in range(0, len(text), 8)], np.uint8)

    def packed(self, offset: int, count: int, base: int = 4):
        from uniplan.digits import PackedDigits

        assert base == self._base
        count = max(0, min(count, self._digits.size - offset))  # short read at the end
        bit = self._pad + offset * self._k
        return PackedDigits(self._data[bit // 8 :], bit % 8, self._k, count)
