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


def naive_wilson(width, height, root, order, randoms):
    """Wilson's algorithm, written plainly; same use of ``randoms`` as the kernel.

    Neighbours are listed left, right, up, down; a walk step from a room with d
    neighbours takes neighbour floor(r * d). Returns (parent list, numbers used) or
    (None, -1) if the random numbers ran out.
    """
    in_tree = {root}
    nxt = {}
    used = 0
    for s in order:
        u = s
        while u not in in_tree:
            if used >= len(randoms):
                return None, -1
            r, c = divmod(u, width)
            nbrs = []
            if c > 0:
                nbrs.append(u - 1)
            if c < width - 1:
                nbrs.append(u + 1)
            if r > 0:
                nbrs.append(u - width)
            if r < height - 1:
                nbrs.append(u + width)
            nxt[u] = nbrs[min(int(randoms[used] * len(nbrs)), len(nbrs) - 1)]
            used += 1
            u = nxt[u]
        u = s
        while u not in in_tree:  # keep the loop-erased path: the last exits taken
            in_tree.add(u)
            u = nxt[u]
    parent = [-1] * (width * height)
    for u in range(width * height):
        if u != root:
            parent[u] = nxt[u]
    return parent, used
