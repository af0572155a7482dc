"""Private numba kernel of :mod:`uniplan.analysis.cover` (no validation).

The walk x_t = f(x_(t-1), u_t) is followed through one chunk of actions at a time,
marking visited states; its slow reference is ``tests/naive_cover.py``.
"""

from __future__ import annotations

from numba import njit


@njit(cache=True)
def cover_chunk(table, actions, cur, seen, left):
    """Apply ``actions`` from state ``cur[0]``, marking ``seen``; stop when ``left[0]`` is 0.

    ``cur`` (int64[1], the current state), ``seen`` (uint8 per state, 1 = visited) and
    ``left`` (int64[1], states still to visit) are updated in place. Returns the
    1-based index in ``actions`` of the step that visited the last state, or -1 when
    ``left[0]`` is still positive after the chunk (0 when it was 0 on entry).
    """
    if left[0] == 0:
        return 0
    x = cur[0]
    remaining = left[0]
    for i in range(actions.size):
        x = table[x, actions[i]]
        if seen[x] == 0:
            seen[x] = 1
            remaining -= 1
            if remaining == 0:
                cur[0] = x
                left[0] = 0
                return i + 1
    cur[0] = x
    left[0] = remaining
    return -1
