"""Plane geometry on numpy arrays: angles, distances, polygons.

Pure functions, no pymunk: the world uses them for clearance, the planner for
its collision checks, and tests use them as an independent oracle. Points are
arrays whose last axis is (x, y); every function broadcasts over the others.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "distance_to_segments",
    "hypot",
    "libm",
    "is_convex",
    "outline_segments",
    "point_segment_distance",
    "points_in_polygon",
    "rotate",
    "segment_distance",
    "signed_area",
    "triangulate",
    "wrap_deg",
]


def wrap_deg(angle):
    """An angle in degrees wrapped into (−180, 180].

    Examples
    --------
    >>> wrap_deg(190.0), wrap_deg(-180.0), wrap_deg(360.0)
    (-170.0, 180.0, 0.0)
    """
    out = 180.0 - np.mod(180.0 - np.asarray(angle, dtype=float), 360.0)
    return float(out) if out.ndim == 0 else out


def hypot(x, y):
    """√(x² + y²) element-wise, from + ×, and √, each correctly rounded.

    The same bits on every CPU: numpy's own ``np.hypot`` runs SIMD code that numpy
    picks by CPU (SVML on AVX-512), whose last bits differ from one CPU to another.
    (No guard against overflow: distances here are in mm.)

    Examples
    --------
    >>> hypot(3.0, 4.0), hypot([5.0, 8.0], [12.0, 15.0]).tolist()
    (5.0, [13.0, 17.0])
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    out = np.sqrt(x * x + y * y)
    return float(out) if out.ndim == 0 else out


def libm(f, *arrays) -> np.ndarray:
    """``f``, a function of the :mod:`math` module, applied element-wise (broadcast).

    The C library's result for every element, whatever SIMD code numpy would pick
    for its own ufunc on this CPU (use it for numpy's transcendental functions where a
    result feeds a trajectory).

    Examples
    --------
    >>> libm(math.atan2, [1.0, 0.0], [0.0, -1.0]).tolist() == [math.pi / 2, math.pi]
    True
    """
    arrays = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in arrays))
    shape = arrays[0].shape
    return np.array(list(map(f, *(a.ravel().tolist() for a in arrays))),
                    dtype=float).reshape(shape)


def rotate(points, angle_deg: float) -> np.ndarray:
    """Rotate points counter-clockwise about the origin (by one angle, in math).

    Examples
    --------
    >>> rotate([1.0, 0.0], 90).round(12)
    array([0., 1.])
    """
    a = math.radians(float(angle_deg))
    c, s = math.cos(a), math.sin(a)
    p = np.asarray(points, dtype=float)
    return np.stack([c * p[..., 0] - s * p[..., 1], s * p[..., 0] + c * p[..., 1]], axis=-1)


def _cross(u, v):
    return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]


def signed_area(points) -> float:
    """Shoelace area: positive for counter-clockwise vertices.

    Examples
    --------
    >>> signed_area([(0, 0), (2, 0), (2, 1), (0, 1)])
    2.0
    """
    p = np.asarray(points, dtype=float)
    return float(0.5 * _cross(p, np.roll(p, -1, axis=0)).sum())


def is_convex(points) -> bool:
    """True when every corner turns the same way (collinear corners allowed).

    Examples
    --------
    >>> is_convex([(0, 0), (2, 0), (2, 1), (0, 1)])
    True
    >>> is_convex([(0, 0), (2, 0), (1, 0.2), (2, 1), (0, 1)])
    False
    """
    p = np.asarray(points, dtype=float)
    turns = _cross(np.roll(p, -1, axis=0) - p, np.roll(p, -2, axis=0) - np.roll(p, -1, axis=0))
    return bool((turns >= 0).all() or (turns <= 0).all())


def triangulate(points) -> list[np.ndarray]:
    """Split a simple polygon into triangles (ear clipping), each (3, 2), CCW.

    Examples
    --------
    >>> u = [(0, 0), (3, 0), (3, 3), (2, 3), (2, 1), (1, 1), (1, 3), (0, 3)]
    >>> tris = triangulate(u)
    >>> len(tris), round(sum(signed_area(t) for t in tris), 9)
    (6, 7.0)
    """
    p = np.asarray(points, dtype=float)
    if signed_area(p) < 0:
        p = p[::-1]
    idx = list(range(len(p)))
    eps = 1e-12 * np.ptp(p, axis=0).max() ** 2     # a turn this small is a straight corner
    tris = []
    while len(idx) > 3:
        for k in range(len(idx)):
            i, j, m = idx[k - 1], idx[k], idx[(k + 1) % len(idx)]
            a, b, c = p[i], p[j], p[m]
            turn = _cross(b - a, c - b)
            if abs(turn) <= eps:   # collinear corner: drop it, the outline is unchanged
                idx.pop(k)
                break
            if turn < 0:           # reflex corner: not an ear
                continue
            others = p[[v for v in idx if v not in (i, j, m)]]
            if not _inside_triangle(others, a, b, c).any():
                tris.append(np.array([a, b, c]))
                idx.pop(k)
                break
        else:  # no ear found: only possible for a non-simple outline
            raise ValueError("triangulate: the polygon is not simple")
    if len(idx) == 3 and signed_area(p[idx]) > eps:
        tris.append(p[idx].copy())
    return tris


def _inside_triangle(q, a, b, c):
    """Points of q inside or on the CCW triangle abc."""
    q = np.asarray(q, dtype=float).reshape(-1, 2)
    return ((_cross(b - a, q - a) >= 0) & (_cross(c - b, q - b) >= 0)
            & (_cross(a - c, q - c) >= 0))


def point_segment_distance(p, a, b):
    """Distance from points ``p`` to segments ``a``–``b`` (broadcast).

    Examples
    --------
    >>> float(point_segment_distance([0.0, 2.0], [-1.0, 0.0], [1.0, 0.0]))
    2.0
    >>> float(point_segment_distance([3.0, 0.0], [-1.0, 0.0], [1.0, 0.0]))
    2.0
    """
    p, a, b = (np.asarray(v, dtype=float) for v in (p, a, b))
    ab = b - a
    den = (ab * ab).sum(-1)
    t = np.clip(((p - a) * ab).sum(-1) / np.where(den > 0, den, 1.0), 0.0, 1.0)
    return hypot(*np.moveaxis(p - (a + t[..., None] * ab), -1, 0))


def segment_distance(p0, p1, q0, q1):
    """Least distance between segments p0–p1 and q0–q1 (0 when they cross).

    Examples
    --------
    >>> float(segment_distance([0, 0], [2, 0], [1, 1], [1, 3]))
    1.0
    >>> float(segment_distance([0, 0], [2, 2], [0, 2], [2, 0]))
    0.0
    """
    p0, p1, q0, q1 = (np.asarray(v, dtype=float) for v in (p0, p1, q0, q1))
    d = np.minimum.reduce([point_segment_distance(p0, q0, q1), point_segment_distance(p1, q0, q1),
                           point_segment_distance(q0, p0, p1), point_segment_distance(q1, p0, p1)])
    o1, o2 = _cross(p1 - p0, q0 - p0), _cross(p1 - p0, q1 - p0)
    o3, o4 = _cross(q1 - q0, p0 - q0), _cross(q1 - q0, p1 - q0)
    crossing = (o1 * o2 < 0) & (o3 * o4 < 0)   # touching cases already give d == 0
    return np.where(crossing, 0.0, d)


def outline_segments(points) -> np.ndarray:
    """The closed outline through ``points`` (n, 2) as segments (n, 2, 2).

    Examples
    --------
    >>> outline_segments([(0, 0), (1, 0), (0, 1)])[2]
    array([[0., 1.],
           [0., 0.]])
    """
    p = np.asarray(points, dtype=float)
    return np.stack([p, np.roll(p, -1, axis=0)], axis=1)


def distance_to_segments(points, segments) -> np.ndarray:
    """For each point (N, 2), the distance to the nearest of ``segments`` (M, 2, 2).

    Examples
    --------
    >>> walls = np.array([[[0, 0], [10, 0]], [[0, 0], [0, 10]]])
    >>> distance_to_segments([[3, 4], [1, 8]], walls)
    array([3., 1.])
    """
    p = np.asarray(points, dtype=float).reshape(-1, 1, 2)
    s = np.asarray(segments, dtype=float)
    return point_segment_distance(p, s[None, :, 0], s[None, :, 1]).min(axis=1)


def points_in_polygon(points, polygon) -> np.ndarray:
    """Even–odd rule: which of ``points`` (N, 2) lie inside ``polygon`` (n, 2).

    Points exactly on the outline may fall either way.

    Examples
    --------
    >>> points_in_polygon([[1, 1], [3, 1]], [(0, 0), (2, 0), (2, 2), (0, 2)])
    array([ True, False])
    """
    q = np.asarray(points, dtype=float).reshape(-1, 1, 2)
    a = np.asarray(polygon, dtype=float)[None]
    b = np.roll(a, -1, axis=1)
    x, y = q[..., 0], q[..., 1]
    straddles = (a[..., 1] > y) != (b[..., 1] > y)
    dy = np.where(straddles, b[..., 1] - a[..., 1], 1.0)
    x_cross = a[..., 0] + (y - a[..., 1]) * (b[..., 0] - a[..., 0]) / dy
    return (straddles & (x < x_cross)).sum(axis=1) % 2 == 1
