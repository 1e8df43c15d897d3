"""The first hit of many rays against convex polygons at once: chipmunk's segment query,
vectorised.

:class:`~fdes_theory.sim.world.World` casts 80 sonar rays a decision cycle. One call of
chipmunk's ``cpSpaceSegmentQueryFirst`` per ray costs more than the physics; this module
answers all the rays of a cycle in one call instead, with the same algorithm as
chipmunk's polygon query (``cpPolyShapeSegmentQuery`` after ``cpShapeSegmentQuery``'s
point test, query radius 0):

- a ray that starts inside (or on) a polygon hits it at ``alpha = 0``;
- otherwise, for each edge *i* with outward normal ``n`` and end vertex ``v0``, the ray
  a → b crosses its line at ``t = d / max(a·n − b·n, DBL_MIN)``, ``d = a·n − v0·n``,
  when ``d ≥ 0`` and ``0 ≤ t ≤ 1``; it hits the edge when the crossing point
  ``a(1 − t) + b t`` lies between the edge's ends (``n × v_prev ≤ n × p ≤ n × v0``); the
  last such edge in the polygon's order gives the polygon's ``alpha``, as in chipmunk;
- the ray's first hit is the least ``alpha`` below 1 over the polygons (none: ``inf``).

The planes are computed from the vertices as chipmunk computes them
(``cpvnormalize(cpvrperp(b − a))``). Every step is one of + − × ÷, √, max or a
comparison, each correctly rounded in IEEE double precision, so the answer does not
depend on the CPU or on which SIMD code numpy picks. On the static scenes of the tests the
alphas equal chipmunk's own to the last bit (the same operations in the same order; the
C library is compiled for generic x86-64, without fused multiply-adds); for a rotated
body the world vertices can differ from chipmunk's cached ones in the last bit, and
with them the alpha (the tests allow 1e-9 mm).

With numba installed (the ``fast`` extra, ``FDES_NUMBA`` not ``0``) the cast runs as a
compiled loop (:mod:`fdes_theory.sim._raycast_kernel`) with the same operations in the
same order (no fast-math: no fused multiply-adds, no reordering): the same bits as the
numpy form, which the tests check.

Examples
--------
>>> square = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])
>>> planes = Planes.of([square])
>>> first_hits(planes, np.array([-10.0, 5.0]), np.array([5.0, 20.0]),
...            np.array([30.0, 5.0]), np.array([5.0, 30.0])).tolist()
[0.25, inf]
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass

import numpy as np

from .._compiled import compiled_module

__all__ = ["Planes", "first_hits", "sonar_ranges", "transformed"]

DBL_MIN = sys.float_info.min      # chipmunk's CPFLOAT_MIN
_FIELDS = 7                       # nx, ny, v0·n, n × v_prev, n × v0, v0x, v0y


@dataclass(frozen=True, eq=False)
class Planes:
    """The edges of S convex polygons, padded to M edges each: ``data`` (S, M, 7) holds
    per edge nx, ny, v0·n, n × v_prev, n × v0, v0x, v0y; ``counts`` (S,) the real
    edges of each polygon (the padding repeats the last real edge, which changes
    neither the polygon's answer nor its inside test)."""

    data: np.ndarray
    counts: np.ndarray

    @staticmethod
    def of(polygons) -> Planes:
        """The planes of convex polygons, each (n, 2) in chipmunk's vertex order."""
        polys = [np.asarray(p, dtype=float) for p in polygons]
        m = max((len(p) for p in polys), default=1)
        data = np.zeros((len(polys), m, _FIELDS))
        for k, v in enumerate(polys):
            rows = [_plane(v[i - 1], v[i]) for i in range(len(v))]
            rows += [rows[-1]] * (m - len(v))
            data[k] = rows
        return Planes(data, np.array([len(p) for p in polys], dtype=np.int64))

    @staticmethod
    def join(*parts: Planes) -> Planes:
        """Several sets of planes as one (padded to the largest M)."""
        parts = [p for p in parts if len(p.counts)]
        if not parts:
            return Planes(np.zeros((0, 1, _FIELDS)), np.zeros(0, dtype=np.int64))
        m = max(p.data.shape[1] for p in parts)
        data = [p.data if p.data.shape[1] == m else
                np.concatenate([p.data, np.repeat(p.data[:, -1:], m - p.data.shape[1], 1)], 1)
                for p in parts]
        return Planes(np.concatenate(data), np.concatenate([p.counts for p in parts]))


def _plane(a, b):
    """Edge a → b as chipmunk stores it: n = normalize(rperp(b − a)), v0 = b."""
    dx, dy = float(b[0]) - float(a[0]), float(b[1]) - float(a[1])
    rx, ry = dy, -dx                                   # cpvrperp
    inv = 1.0 / (math.sqrt(rx * rx + ry * ry) + DBL_MIN)   # cpvnormalize: 1/(|v| + DBL_MIN)
    nx, ny = rx * inv, ry * inv
    ax, ay, bx, by = float(a[0]), float(a[1]), float(b[0]), float(b[1])
    return (nx, ny, bx * nx + by * ny, nx * ay - ny * ax, nx * by - ny * bx, bx, by)


def transformed(local: Planes, rot_x: float, rot_y: float, tx: float, ty: float) -> Planes:
    """``local`` planes of a body's polygons moved as chipmunk moves them: vertices
    ``(rx·x + (−ry)·y) + tx``, ``(ry·x + rx·y) + ty``, normals rotated alike (the body's
    transform with rotation (rx, ry) and translation (tx, ty)); the v0·n and cross
    products follow from those. In Python floats, edge by edge (a body has a few
    polygons of a few edges: numpy's calls would cost more than the arithmetic), the
    same + − × in the same order as on arrays."""
    m = local.data.shape[1]
    rows = []
    for poly, count in zip(local.data.tolist(), local.counts.tolist(), strict=True):
        edges = poly[:count]
        vs = [(rot_x * e[5] + (-rot_y) * e[6] + tx, rot_y * e[5] + rot_x * e[6] + ty)
              for e in edges]
        for i, e in enumerate(edges):
            nx, ny = rot_x * e[0] + (-rot_y) * e[1], rot_y * e[0] + rot_x * e[1]
            (vx, vy), (px, py) = vs[i], vs[i - 1]       # v_prev of edge 0: the last vertex
            rows.append((nx, ny, vx * nx + vy * ny, nx * py - ny * px, nx * vy - ny * vx,
                         vx, vy))
        rows.extend([rows[-1]] * (m - count))         # the padding repeats the last edge
    return Planes(np.array(rows).reshape(local.data.shape), local.counts)


def first_hits(planes: Planes, ax, ay, bx, by) -> np.ndarray:
    """``alpha`` of the first hit of each ray a → b (arrays of one shape), ``inf`` where
    a ray hits nothing; the numpy form, or the compiled one where numba is present."""
    kernel = _KERNEL[0] if _KERNEL else _load_kernel()
    shape = np.shape(ax)
    if kernel is not None:
        out = np.empty(int(np.prod(shape, dtype=np.int64)))
        kernel(planes.data, planes.counts, *(np.ascontiguousarray(v, dtype=float).ravel()
                                             for v in (ax, ay, bx, by)), out)
        return out.reshape(shape)
    return first_hits_numpy(planes, ax, ay, bx, by)


def first_hits_numpy(planes: Planes, ax, ay, bx, by) -> np.ndarray:
    """:func:`first_hits` in numpy calls: rays (K,) × edges at once.

    Only the edges that face some ray's start take part: an edge whose line has every
    start behind it by more than 1 mm (``v0·n − c·n > radius + 1`` for the starts' bounding
    circle, centre c) can neither be crossed from its front (``d ≥ 0``) nor show a start
    outside its polygon, so dropping it changes no answer, and the edges left keep their
    order (the last valid edge of a polygon is the same edge). A polygon left without edges
    has every start inside it: every ray hits it at 0.
    """
    shape = np.shape(ax)
    ax, ay, bx, by = (np.asarray(v, dtype=float).reshape(-1) for v in (ax, ay, bx, by))
    d = planes.data
    if d.shape[0] == 0 or ax.size == 0:
        return np.full(shape, np.inf)
    cols, owner, starts = _flat(planes)              # (7, S·M) columns, each edge's polygon
    cx, cy = (ax.min() + ax.max()) / 2, (ay.min() + ay.max()) / 2
    ex, ey = ax - cx, ay - cy
    radius = float(np.sqrt((ex * ex + ey * ey).max()))
    keep = cols[0] * cx + cols[1] * cy - cols[2] >= -(radius + 1.0)
    if not np.logical_or.reduceat(keep, starts).all():
        return np.zeros(shape)                    # every start inside some polygon
    owner = owner[keep]
    first = np.flatnonzero(owner != np.concatenate(([-1], owner[:-1])))  # polygons' first
    nx, ny, v0n, dmin, dmax, vx, vy = cols[:, keep]
    ax, ay, bx, by = (v[:, None] for v in (ax, ay, bx, by))
    with np.errstate(all="ignore"):   # t overflows (and p is NaN) on edges it never uses
        an = ax * nx + ay * ny
        dd = an - v0n
        bn = bx * nx + by * ny
        t = dd / np.maximum(an - bn, DBL_MIN)
        px = ax * (1.0 - t) + bx * t
        py = ay * (1.0 - t) + by * t
        dt = nx * py - ny * px
    valid = (dd >= 0.0) & (t >= 0.0) & (t <= 1.0) & (dmin <= dt) & (dt <= dmax)
    # the polygon's alpha: its last valid edge (chipmunk overwrites the answer per edge)
    last = np.maximum.reduceat(np.where(valid, np.arange(len(owner)), -1), first, axis=1)
    t_last = t[np.arange(len(t))[:, None], np.maximum(last, 0)]
    alpha = np.where(last >= 0, t_last, np.inf)                       # (K, polygons)
    outside = np.logical_or.reduceat(nx * (ax - vx) + ny * (ay - vy) > 0.0, first, axis=1)
    best = np.where(outside, alpha, 0.0).min(axis=1)                  # cpPolyShapePointQuery
    return np.where(best < 1.0, best, np.inf).reshape(shape)


def _flat(planes: Planes):
    """The planes as columns (7, S·M), each edge's polygon and each polygon's first edge
    (worked out once per Planes)."""
    cached = planes.__dict__.get("_flat")
    if cached is None:
        s, m = planes.data.shape[:2]
        cached = (np.ascontiguousarray(planes.data.reshape(-1, _FIELDS).T),
                  np.repeat(np.arange(s), m), np.arange(s) * m)
        object.__setattr__(planes, "_flat", cached)
    return cached


def sonar_ranges(planes: Planes, x, y, c, s, rays, back, max_range) -> np.ndarray:
    """Noise-free sonar readings (S,) of a robot at (x, y) heading (c, s) = (cos θ, sin θ).

    ``rays`` is the robot-frame layout of
    :func:`~fdes_theory.sim.robot._sonar_rays_local`: mounts mx, my (S, 1), unit ray
    directions ux, uy (S, R). Ray (i, j) has direction d = (c·ux − s·uy, s·ux + c·uy),
    starts ``back`` behind its mount's position (c·mx − s·my + x, s·mx + c·my + y) and is
    ``max_range + back`` long; sonar i reads min(max_range, min_j max(0, α·reach − back))
    (α = inf where a ray hits nothing). Compiled where numba is present, else numpy: the
    same operations in the same order, the same bits.
    """
    mx, my, ux, uy = rays[:4]
    reach = max_range + back
    kernel = _KERNEL[0] if _KERNEL else _load_kernel()
    if kernel is not None:
        out = np.empty(len(mx))
        _SONAR[0](planes.data, x, y, c, s, mx, my, ux, uy, back, reach, max_range, out)
        return out
    dx, dy = c * ux - s * uy, s * ux + c * uy
    ox, oy = (c * mx - s * my) + x, (s * mx + c * my) + y
    ax, ay = ox - back * dx, oy - back * dy
    alpha = first_hits_numpy(planes, ax, ay, ax + reach * dx, ay + reach * dy)
    return np.minimum(max_range, np.maximum(0.0, alpha * reach - back).min(axis=1))


_KERNEL = []  # [the compiled kernel, or None] once looked up
_SONAR = []   # [the compiled sonar_ranges, and a whole World sonar reading] with it


def sonar_cycle_kernel():
    """The compiled whole sonar reading (cast, noise, echo points) or None: see
    :meth:`fdes_theory.sim.world.World._sonar`."""
    if not _KERNEL:
        _load_kernel()
    return _SONAR[1] if _KERNEL[0] is not None else None


def _load_kernel():
    """The compiled cast, or None without numba (or with ``FDES_NUMBA=0``)."""
    m = compiled_module("sim._raycast_kernel")
    _KERNEL[:] = [None if m is None else m.kernel]
    _SONAR[:] = [None, None] if m is None else [m.sonar, m.sonar_cycle]
    return _KERNEL[0]
