"""Slow, obviously correct references for the d-dimensional engine, in exact rationals.

Every number of the world is converted to ``fractions.Fraction`` (exact: floats are
dyadic rationals); points are x_I + p * h with integer p, tests follow the definitions
literally: strictly inside the box, outside every closed ball, box and voxel, the goal
the open ball. Plans follow conventions 6 and 9 stage by stage.
"""

from __future__ import annotations

import itertools
import math
from fractions import Fraction as F

from naive_planar import naive_eta, naive_phi


def direction(a: int, d: int) -> tuple[int, ...]:
    axis = a // 2
    sign = -1 if a == 0 else (1 if a == 1 else (1 if a % 2 == 0 else -1))
    return tuple(sign if k == axis else 0 for k in range(d))


class ExactWorld:
    """A ContinuousWorld's obstacles as exact closed sets."""

    def __init__(self, world) -> None:
        self.d = d = world.d
        self.lo = [F(v) for v in world.lo]
        self.hi = [F(v) for v in world.hi]
        self.balls = [([F(v) for v in b[:d]], F(b[d])) for b in world.balls]
        self.boxes = [([F(v) for v in b[:d]], [F(v) for v in b[d:]]) for b in world.boxes]
        self.voxel_boxes = []
        if world.voxels is not None:
            g = world.voxels
            for index in itertools.product(*(range(n) for n in g.occupancy.shape)):
                if g.occupancy[index]:
                    axes = list(zip(g.origin, index, g.size, strict=True))
                    lo = [F(o) + v * F(s) for o, v, s in axes]
                    hi = [F(o) + (v + 1) * F(s) for o, v, s in axes]
                    self.voxel_boxes.append((lo, hi))

    def box_meets(self, lo, hi) -> bool:
        """True if the closed box [lo, hi] meets a closed obstacle."""
        for c, r in self.balls:
            near = [min(max(ck, a), b) for ck, a, b in zip(c, lo, hi, strict=True)]
            if sum((q - ck) ** 2 for q, ck in zip(near, c, strict=True)) <= r * r:
                return True
        for a, b in self.boxes + self.voxel_boxes:
            if all(lo[k] <= b[k] and hi[k] >= a[k] for k in range(self.d)):
                return True
        return False

    def free(self, x) -> bool:
        inside = all(lo < v < hi for lo, v, hi in zip(self.lo, x, self.hi, strict=True))
        return inside and not self.box_meets(x, x)

    def segment_free(self, x0, x1) -> bool:
        lo = [min(a, b) for a, b in zip(x0, x1, strict=True)]
        hi = [max(a, b) for a, b in zip(x0, x1, strict=True)]
        return self.free(x1) and not self.box_meets(lo, hi)


def naive_run(problem, kind, digits, s0, depth, max_steps, w=1.0):
    """(trajectory [(*p, e)], reached, visited) of a plan, stage by stage, exactly."""
    ex = ExactWorld(problem.world)
    d = ex.d
    x_i = [F(v) for v in problem.start]
    x_g = [F(v) for v in problem.goal]
    r2 = F(problem.goal_radius) ** 2
    h = F(math.ldexp(s0, -depth))

    def point(p):
        return [a + b * h for a, b in zip(x_i, p, strict=True)]

    def in_goal(x):
        return sum((a - b) ** 2 for a, b in zip(x, x_g, strict=True)) < r2

    p = (0,) * d
    seen = {p}
    traj = []
    if in_goal(point(p)):
        return traj, True, 1
    dep = 0
    for n in range(1, max_steps + 1):
        if kind == "dynamic":
            a, size_digit = digits[2 * (n - 1)], digits[2 * (n - 1) + 1]
            e = dep
            if e > depth:
                return traj, False, len(seen)
        else:
            a = digits[n - 1]
            e = 0 if kind == "fixed" else naive_phi(naive_eta(n, w))
        step = 2 ** (depth - e)
        q = tuple(v + u * step for v, u in zip(p, direction(a, d), strict=True))
        x0, x1 = point(p), point(q)
        ok = ex.free(x1) if problem.collision == "endpoint" else ex.segment_free(x0, x1)
        if ok:
            p = q
            seen.add(p)
        traj.append((*p, e))
        if ok and in_goal(x1):
            return traj, True, len(seen)
        if kind == "dynamic":
            dep = dep + 1 if size_digit == 2 * d - 1 else max(dep - 1, 0)
    return traj, False, len(seen)
