""":meth:`fdes_theory.sim.world.World.clearances` of a static scene as one compiled loop
(optional numba).

Imported only when numba is installed (the ``fast`` extra) and ``FDES_NUMBA`` is not
``0``; compiled once per machine (``cache=True``). The same float operations in the same
order as the numpy form (``world._clearances``: ``_least_distances_near``,
``_point_distances``, ``_inside``), pose by pose, without fast-math (no fused
multiply-adds, no reordering); cos and sin are the C library's, as ``geometry.libm``
calls them. numpy's maximum and minimum are written out as comparisons; the least of
several distances (numbers ≥ 0, never NaN) is the same number in any order. The same
bits, which the tests check.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


def _point_distance(px, py, ax, ay, abx, aby, den):
    """``world._point_distances`` of one point to one segment."""
    t = ((px - ax) * abx + (py - ay) * aby) / den
    t = t if (t >= 0.0 or t != t) else 0.0               # np.maximum(t, 0.0)
    t = t if (t <= 1.0 or t != t) else 1.0               # np.minimum(t, 1.0)
    dx, dy = px - (ax + t * abx), py - (ay + t * aby)
    return math.sqrt(dx * dx + dy * dy)


def _inside(qx, qy, ax, ay, first, count):
    """``world._inside``: whether (qx, qy) lies in the polygon of vertices ``first`` …
    ``first + count − 1`` of (ax, ay) (even-odd rule)."""
    crossings = 0
    for i in range(first, first + count):
        k = i + 1 if i + 1 < first + count else first     # np.roll(a, −1)
        ya, yb = ay[i], ay[k]
        if (ya > qy) != (yb > qy):
            x_cross = ax[i] + (qy - ya) * (ax[k] - ax[i]) / (yb - ya)
            if qx < x_cross:
                crossings += 1
    return crossings % 2 == 1


def clearances(poses, lx, ly, segs, vertices, outlines, starts, radius, out):
    """``world._clearances`` of poses (P, 3) in a static scene, into ``out`` (P,).

    ``lx``, ``ly`` (4,) are the body's local corners; ``segs`` (7, K) the static
    segments (``_outline`` rows: ax, ay, bx, by, abx, aby, den); ``vertices`` (2, V) the
    obstacles' vertices; ``outlines`` (2, W) the obstacles' outlines one after another,
    outline i from ``starts[i]`` to ``starts[i + 1]``; ``radius`` the body's."""
    n_segs = segs.shape[1]
    cx, cy = np.empty(4), np.empty(4)
    bx, by, ux, uy, uden = np.empty(4), np.empty(4), np.empty(4), np.empty(4), np.empty(4)
    near = np.empty(n_segs)
    for p in range(poses.shape[0]):
        x, y = poses[p, 0], poses[p, 1]
        a = math.radians(poses[p, 2])
        c, s = math.cos(a), math.sin(a)
        for i in range(4):                                # body_corners: rotate, then shift
            cx[i] = c * lx[i] - s * ly[i] + x
            cy[i] = s * lx[i] + c * ly[i] + y
        for i in range(4):                                # _outline of the body
            k = i + 1 if i < 3 else 0
            bx[i], by[i] = cx[k], cy[k]
            ux[i], uy[i] = bx[i] - cx[i], by[i] - cy[i]
            den = ux[i] * ux[i] + uy[i] * uy[i]
            uden[i] = den if den > 0 else 1.0
        # _least_distances_near: the segments near enough to hold the least distance
        least = math.inf
        for k in range(n_segs):
            near[k] = _point_distance(x, y, segs[0, k], segs[1, k], segs[4, k], segs[5, k],
                                      segs[6, k])
            if near[k] < least:
                least = near[k]
        limit = least + (2 * radius + 1.0)
        d = math.inf
        for k in range(n_segs):
            if not near[k] <= limit:
                continue
            qax, qay, qbx, qby = segs[0, k], segs[1, k], segs[2, k], segs[3, k]
            qvx, qvy, qden = segs[4, k], segs[5, k], segs[6, k]
            crossing = False
            d1 = d2 = math.inf
            for i in range(4):                            # _least_distances of the pair
                p0x, p0y, p1x, p1y = cx[i], cy[i], bx[i], by[i]
                o1 = ux[i] * (qay - p0y) - uy[i] * (qax - p0x)
                o2 = ux[i] * (qby - p0y) - uy[i] * (qbx - p0x)
                o3 = qvx * (p0y - qay) - qvy * (p0x - qax)
                o4 = qvx * (p1y - qay) - qvy * (p1x - qax)
                if o1 * o2 < 0 and o3 * o4 < 0:
                    crossing = True
                d1 = min(d1, _point_distance(p0x, p0y, qax, qay, qvx, qvy, qden))
                d2 = min(d2, _point_distance(qax, qay, p0x, p0y, ux[i], uy[i], uden[i]))
            pair = 0.0 if crossing else min(d1, d2)
            d = min(d, pair)
        inside = False
        for v in range(vertices.shape[1]):                # an obstacle vertex in the body
            if _inside(vertices[0, v], vertices[1, v], cx, cy, 0, 4):
                inside = True
        for i in range(starts.shape[0] - 1):              # the centre in an obstacle
            if _inside(x, y, outlines[0], outlines[1], starts[i], starts[i + 1] - starts[i]):
                inside = True
        out[p] = 0.0 if inside else d


_point_distance = njit(inline="always")(_point_distance)
_inside = njit(inline="always")(_inside)
kernel = njit(cache=True, nogil=True)(clearances)
