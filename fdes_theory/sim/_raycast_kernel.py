""":func:`fdes_theory.sim.raycast.first_hits_numpy` as one compiled loop (optional numba).

Imported only when numba is installed (the ``fast`` extra) and ``FDES_NUMBA`` is not
``0``; compiled once per machine (``cache=True``). The same float operations in the same
order as the numpy form, without fast-math (so no fused multiply-adds and no
reordering): the same bits, which the tests check. numba compiles for the host CPU, but
IEEE + − × ÷ and comparisons give the same results on every CPU.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

_DBL_MIN = 2.2250738585072014e-308


@njit(cache=True, nogil=True)
def bounds(data):  # pragma: no cover - compiled
    """Each polygon's vertex bounds (S, 4), x min, y min, x max, y max, widened by 1 mm."""
    out = np.empty((data.shape[0], 4))
    for s in range(data.shape[0]):
        lo_x = hi_x = data[s, 0, 5]
        lo_y = hi_y = data[s, 0, 6]
        for i in range(1, data.shape[1]):
            lo_x, hi_x = min(lo_x, data[s, i, 5]), max(hi_x, data[s, i, 5])
            lo_y, hi_y = min(lo_y, data[s, i, 6]), max(hi_y, data[s, i, 6])
        out[s, 0], out[s, 1], out[s, 2], out[s, 3] = lo_x - 1.0, lo_y - 1.0, hi_x + 1.0, hi_y + 1.0
    return out


@njit(cache=True, nogil=True)
def first_hit(data, box, a_x, a_y, b_x, b_y):  # pragma: no cover - compiled
    """The first hit's alpha of one ray (inf: none), as raycast.first_hits_numpy.

    A polygon whose ``bounds`` the ray's own bounding box misses is skipped: a hit
    lies on the ray (0 ≤ t ≤ 1) and on an edge (the crossing between the edge's ends),
    and a start inside the polygon lies within its vertices' bounds, each up to
    rounding, far less than the 1 mm margin; so the polygon's alpha would be inf, which
    leaves the least alpha as it is. (NaN compares false: nothing is skipped.)"""
    n_shapes, m = data.shape[0], data.shape[1]
    lo_x, hi_x = min(a_x, b_x), max(a_x, b_x)
    lo_y, hi_y = min(a_y, b_y), max(a_y, b_y)
    best = math.inf
    for s in range(n_shapes):
        if box[s, 0] > hi_x or box[s, 2] < lo_x or box[s, 1] > hi_y or box[s, 3] < lo_y:
            continue
        outside = False
        alpha = math.inf
        for i in range(m):
            nx, ny = data[s, i, 0], data[s, i, 1]
            if nx * (a_x - data[s, i, 5]) + ny * (a_y - data[s, i, 6]) > 0.0:
                outside = True
            an = a_x * nx + a_y * ny
            d = an - data[s, i, 2]
            if not d >= 0.0:
                continue
            bn = b_x * nx + b_y * ny
            den = an - bn
            t = d / (den if den > _DBL_MIN else _DBL_MIN)
            if not (t >= 0.0 and t <= 1.0):
                continue
            px = a_x * (1.0 - t) + b_x * t
            py = a_y * (1.0 - t) + b_y * t
            dt = nx * py - ny * px
            if data[s, i, 3] <= dt and dt <= data[s, i, 4]:
                alpha = t
        if not outside:
            alpha = 0.0
        if alpha < best:
            best = alpha
    return best if best < 1.0 else math.inf


@njit(cache=True, nogil=True)
def kernel(data, counts, ax, ay, bx, by, out):  # pragma: no cover - compiled
    box = bounds(data)
    for k in range(ax.shape[0]):
        out[k] = first_hit(data, box, ax[k], ay[k], bx[k], by[k])


@njit(cache=True, nogil=True)
def sonar(data, x, y, c, s, mx, my, ux, uy, back, reach, max_range, out):  # pragma: no cover
    """raycast.sonar_ranges: the same operations in the same order."""
    box = bounds(data)
    for i in range(ux.shape[0]):
        ox = (c * mx[i, 0] - s * my[i, 0]) + x
        oy = (s * mx[i, 0] + c * my[i, 0]) + y
        least = math.inf
        for j in range(ux.shape[1]):
            dx = c * ux[i, j] - s * uy[i, j]
            dy = s * ux[i, j] + c * uy[i, j]
            ax = ox - back * dx
            ay = oy - back * dy
            alpha = first_hit(data, box, ax, ay, ax + reach * dx, ay + reach * dy)
            r = alpha * reach - back
            r = r if r > 0.0 else 0.0         # np.maximum(0.0, r): r is never NaN here
            if r < least:
                least = r
        out[i] = max_range if max_range < least else least


@njit(cache=True, nogil=True)
def sonar_cycle(data, x, y, c, s, mx, my, ux, uy, back, reach, max_range,
                gauss, u, sd, p_spurious, p_dropout, dead,
                ex, ey, ce, se, hx, hy, ranges, points):  # pragma: no cover - compiled
    """One sonar reading of the World: :func:`sonar`, then robot.corrupt_ranges on the
    given draws, then robot._echo_points seen from (ex, ey) heading (ce, se); the same
    operations in the same order as those numpy forms (numpy's clip and maximum written
    out as comparisons). Returns how many echo points it wrote."""
    sonar(data, x, y, c, s, mx, my, ux, uy, back, reach, max_range, ranges)
    k = 0
    for i in range(ranges.shape[0]):
        r = ranges[i]
        out = r + sd * gauss[i] if r < max_range else r
        if u[0, i] < p_spurious:
            out = u[1, i] * (out if out >= 0.0 or out != out else 0.0)   # np.clip(out, 0, None)
        if u[2, i] < p_dropout or dead[i]:
            out = max_range
        out = out if out > 0.0 or out != out else 0.0                   # np.clip(out, 0, R)
        out = out if out < max_range or out != out else max_range
        ranges[i] = out
        if out < max_range:
            points[k, 0] = (ce * mx[i, 0] - se * my[i, 0] + ex) + out * (ce * hx[i] - se * hy[i])
            points[k, 1] = (se * mx[i, 0] + ce * my[i, 0] + ey) + out * (se * hx[i] + ce * hy[i])
            k += 1
    return k
