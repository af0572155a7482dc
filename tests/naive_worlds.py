"""Slow, obviously correct references for the discrete-world code (pure Python)."""

from __future__ import annotations

from collections import deque


def naive_step(free_rows, cell, action):
    """f(x, u) on a 2-D list-of-lists map: 0 left, 1 right, 2 up, 3 down; stay if blocked."""
    x, y = cell
    dx, dy = [(-1, 0), (1, 0), (0, -1), (0, 1)][action]
    nx, ny = x + dx, y + dy
    if 0 <= ny < len(free_rows) and 0 <= nx < len(free_rows[0]) and free_rows[ny][nx]:
        return (nx, ny)
    return (x, y)


def naive_step_nd(free, cell, action):
    """f(x, u) on an n-D numpy bool array; cell = (c_0, ..., c_{n-1}), c_0 = last axis."""
    k, sign = divmod(action, 2)
    moved = list(cell)
    moved[k] += 1 if sign else -1
    index = tuple(reversed(moved))
    if all(0 <= i < s for i, s in zip(index, free.shape, strict=True)) and free[index]:
        return tuple(moved)
    return tuple(cell)


def naive_free_cells(free):
    """Free cells of an n-D array in row-major order, as (c_0, ..., c_{n-1}) tuples."""
    import itertools

    out = []
    for index in itertools.product(*(range(s) for s in free.shape)):
        if free[index]:
            out.append(tuple(reversed(index)))
    return out


def naive_bfs(table, sources):
    """Distances from the sources over next[state][action] (-1 unreachable)."""
    n = len(table)
    dist = [-1] * n
    queue = deque()
    for s in sources:
        if dist[s] < 0:
            dist[s] = 0
            queue.append(s)
    while queue:
        x = queue.popleft()
        for y in table[x]:
            if dist[y] < 0:
                dist[y] = dist[x] + 1
                queue.append(y)
    return dist


def naive_distance_to(table, targets):
    """Distance from every state into the target set, by one forward BFS per state."""
    targets = set(targets)
    out = []
    for s in range(len(table)):
        dist = naive_bfs(table, [s])
        hits = [dist[t] for t in targets if dist[t] >= 0]
        out.append(min(hits) if hits else -1)
    return out


def naive_components(free_rows):
    """Number of 4-connected components of a 2-D list-of-lists free map (flood fill)."""
    h, w = len(free_rows), len(free_rows[0])
    seen = set()
    count = 0
    for y in range(h):
        for x in range(w):
            if free_rows[y][x] and (x, y) not in seen:
                count += 1
                stack = [(x, y)]
                seen.add((x, y))
                while stack:
                    cx, cy = stack.pop()
                    for nx, ny in ((cx - 1, cy), (cx + 1, cy), (cx, cy - 1), (cx, cy + 1)):
                        if (
                            0 <= nx < w
                            and 0 <= ny < h
                            and free_rows[ny][nx]
                            and (nx, ny) not in seen
                        ):
                            seen.add((nx, ny))
                            stack.append((nx, ny))
    return count
