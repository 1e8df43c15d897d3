"""Plane geometry under the simulator: triangulation, distances, point in polygon."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from fdes_theory.sim.geometry import (
    points_in_polygon,
    segment_distance,
    signed_area,
    triangulate,
    wrap_deg,
)
from fdes_theory.sim.world import Polygon, box, u_shape


@st.composite
def star_polygons(draw):
    """Simple polygons: radii drawn at increasing angles round the origin (star-shaped)."""
    n = draw(st.integers(3, 12))
    radii = draw(st.lists(st.floats(0.2, 1.0), min_size=n, max_size=n))
    angles = np.sort(draw(st.lists(st.floats(0, 2 * np.pi), min_size=n, max_size=n,
                                   unique=True)))
    if np.diff(np.r_[angles, angles[0] + 2 * np.pi]).max() >= np.pi * 0.95:
        angles = np.linspace(0, 2 * np.pi, n, endpoint=False)  # keep the origin inside
    return np.c_[np.cos(angles), np.sin(angles)] * np.array(radii)[:, None] * 1000


@given(star_polygons(), st.booleans())
def test_triangles_tile_the_polygon(poly, clockwise):
    poly = poly[::-1] if clockwise else poly
    tris = triangulate(poly)
    assert sum(signed_area(t) for t in tris) == pytest.approx(abs(signed_area(poly)), rel=1e-9)
    assert all(signed_area(t) > 0 for t in tris)
    q = np.random.default_rng(0).uniform(-1000, 1000, size=(300, 2))
    in_some = np.zeros(len(q), bool)
    for t in tris:
        in_some |= points_in_polygon(q, t)
    np.testing.assert_array_equal(in_some, points_in_polygon(q, poly))


def test_u_shape_is_one_nonconvex_polygon_tiled_by_triangles():
    u = u_shape(1000, 1000, width=1200, depth=900, thickness=100, opening_deg=30)
    pieces = u.convex_pieces()
    assert len(pieces) == 6
    assert sum(signed_area(p) for p in pieces) == pytest.approx(u.area)
    assert len(box(0, 0, 10, 10, 45).convex_pieces()) == 1


@given(st.lists(st.floats(-100, 100), min_size=8, max_size=8))
def test_segment_distance_matches_dense_sampling(c):
    p0, p1, q0, q1 = np.array(c).reshape(4, 2)
    t = np.linspace(0, 1, 401)[:, None]
    a, b = p0 + t * (p1 - p0), q0 + t * (q1 - q0)
    brute = np.hypot(*(a[:, None] - b[None]).transpose(2, 0, 1)).min()
    d = float(segment_distance(p0, p1, q0, q1))
    assert d <= brute + 1e-9
    assert brute - d <= 0.5 * (np.hypot(*(p1 - p0)) + np.hypot(*(q1 - q0))) / 400 + 1e-9


def test_polygon_accepts_lists_and_arrays():
    pts = [[0, 0], [10, 0], [10, 10]]
    assert Polygon(pts) == Polygon(np.array(pts)) == Polygon(tuple(map(tuple, pts)))
    assert Polygon(pts).translated(1, 2).points[0] == (1.0, 2.0)


def test_wrap_deg():
    np.testing.assert_array_equal(wrap_deg(np.array([-540.0, -181.0, 179.0, 181.0, 720.0])),
                                  [180.0, 179.0, 179.0, -179.0, 0.0])
