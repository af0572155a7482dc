"""Slow, obviously correct reference for straight segments of any direction.

Balls, boxes and blocked voxels in exact rationals (``fractions.Fraction``: floats are
dyadic rationals, so the reference does not round); polygons with shapely's geometry.
"""

from __future__ import annotations

from fractions import Fraction as F

from naive_spatial import ExactWorld


def _slab(a, b, lo, hi) -> bool:
    t0, t1 = F(0), F(1)
    for ak, bk, lk, hk in zip(a, b, lo, hi, strict=True):
        u = bk - ak
        if u == 0:
            if not lk <= ak <= hk:
                return False
            continue
        s0, s1 = sorted(((lk - ak) / u, (hk - ak) / u))
        t0, t1 = max(t0, s0), min(t1, s1)
        if t0 > t1:
            return False
    return True


def _ball_meets(a, b, c, r) -> bool:
    u = [bk - ak for ak, bk in zip(a, b, strict=True)]
    uu = sum(v * v for v in u)
    t = (
        F(0)
        if uu == 0
        else min(
            max(sum(v * (ck - ak) for v, ck, ak in zip(u, c, a, strict=True)) / uu, F(0)), F(1)
        )
    )
    return sum((ak + t * v - ck) ** 2 for ak, v, ck in zip(a, u, c, strict=True)) <= r * r


def naive_line_free(world, a, b) -> bool:
    """The closed segment a -> b lies in int X (both ends free, no closed obstacle met)."""
    ex = ExactWorld(world)
    fa, fb = [F(v) for v in a], [F(v) for v in b]
    if not (ex.free(fa) and ex.free(fb)):
        return False
    if any(_ball_meets(fa, fb, c, r) for c, r in ex.balls):
        return False
    if any(_slab(fa, fb, lo, hi) for lo, hi in ex.boxes + ex.voxel_boxes):
        return False
    if world.polygons:
        from shapely.geometry import LineString, Point, Polygon

        seg = LineString([tuple(a), tuple(b)]) if tuple(a) != tuple(b) else Point(tuple(a))
        return all(not Polygon(p).intersects(seg) for p in world.polygons)
    return True
