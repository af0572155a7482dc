"""Slow, obviously correct pure-Python references for the planar engine.

Each function follows the paper's definitions literally: the schedules by brute force,
the plans stage by stage, collision by testing the point (``ContinuousWorld.is_free``) or, in
the segment model, with shapely's geometry. Positions are exact integers (i, j) on the
lattice x_I + (i, j) * h; the float point is x_I + i * h, as in the engine.
"""

from __future__ import annotations

import math


def naive_L(n: int, w: float) -> int:
    from fractions import Fraction

    lengths = [1]
    while len(lengths) < n:
        lengths.append(math.ceil(Fraction(w) * sum(lengths)))
    return lengths[n - 1]


def naive_beta(n: int) -> int:
    return max(k for k in range(0, n + 2) if k * (k + 1) // 2 <= n)


def naive_phi(n: int) -> int:
    b = naive_beta(n)
    return n - b * (b + 1) // 2


def naive_eta(n: int, w: float) -> int:
    """max{k : L_w(1) + ... + L_w(k) <= n} (the partial sums increase with k)."""
    k, total = 0, 0
    while total + naive_L(k + 1, w) <= n:
        k += 1
        total += naive_L(k, w)
    return k


def naive_segment_free(world, p, q) -> bool:
    """The closed segment pq avoids every closed obstacle and q is inside the box."""
    from shapely.geometry import LineString, Point, Polygon, box

    if not world.inside_box(q) or not world.is_free(q):
        return False
    seg = LineString([p, q]) if p != q else Point(p)
    for cx, cy, r in world.discs:
        if Point(cx, cy).distance(seg) <= r:
            return False
    for x0, y0, x1, y1 in world.rects:
        if box(x0, y0, x1, y1).intersects(seg):
            return False
    return all(not Polygon(poly).intersects(seg) for poly in world.polygons)


DIRECTIONS = ((-1, 0), (1, 0), (0, 1), (0, -1))


def naive_run(problem, kind, digits, s0, depth, max_steps, w=1.0):
    """Return (trajectory [(i, j, e)], reached, visited) of a plan, stage by stage.

    kind: "scale-free" (stage n uses digit n and exponent phi(eta_w(n))), "fixed"
    (exponent 0) or "dynamic" (two digits per step, DESIGN conv. 7).
    """
    world = problem.world
    (x_i, y_i), (x_g, y_g), r = problem.start, problem.goal, problem.goal_radius
    h = math.ldexp(s0, -depth)

    def point(i, j):
        return (x_i + i * h, y_i + j * h)

    def in_goal(p):
        return (p[0] - x_g) ** 2 + (p[1] - y_g) ** 2 < r * r

    i = j = 0
    d = 0
    seen = {(0, 0)}
    traj = []
    if in_goal(point(0, 0)):
        return traj, True, 1
    eta_cache = {}
    for n in range(1, max_steps + 1):
        if kind == "dynamic":
            a, size_digit = digits[2 * (n - 1)], digits[2 * (n - 1) + 1]
            e = d
        else:
            a = digits[n - 1]
            if kind == "fixed":
                e = 0
            else:
                if n not in eta_cache:
                    eta_cache[n] = naive_eta(n, w)
                e = naive_phi(eta_cache[n])
        step = 2 ** (depth - e)
        ni, nj = i + DIRECTIONS[a][0] * step, j + DIRECTIONS[a][1] * step
        p, q = point(i, j), point(ni, nj)
        if problem.collision == "endpoint":
            ok = world.is_free(q)
        else:
            ok = naive_segment_free(world, p, q)
        if ok:
            i, j = ni, nj
            seen.add((i, j))
        traj.append((i, j, e))
        if ok and in_goal(q):
            return traj, True, len(seen)
        if kind == "dynamic":
            d = d + 1 if size_digit == 3 else max(d - 1, 0)
    return traj, False, len(seen)
