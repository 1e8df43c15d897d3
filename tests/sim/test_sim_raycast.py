"""The vectorised ray cast against chipmunk's own segment queries, on random scenes."""

import math
import os

import numpy as np
import pymunk
import pytest

from fdes_theory.sim import raycast
from fdes_theory.sim.raycast import Planes, first_hits, first_hits_numpy
from fdes_theory.sim.world import Map, MovingObstacle, World, box, u_shape


def random_map(rng) -> Map:
    obstacles = []
    for _ in range(rng.integers(1, 6)):
        cx, cy = rng.uniform(1500, 7500), rng.uniform(1500, 10500)
        if rng.random() < 0.3:
            obstacles.append(u_shape(cx, cy, 1400, 1000, 150, rng.uniform(-180, 180)))
        else:
            obstacles.append(box(cx, cy, *rng.uniform(200, 1500, 2), rng.uniform(-180, 180)))
    moving = (MovingObstacle(box(0, 0, 400, 300), ((800, 800), (800, 11000)), 250.0,
                             "pingpong"),)
    return Map(obstacles=tuple(obstacles), moving=moving)


def random_rays(rng, n):
    a = rng.uniform([-300, -300], [9300, 12300], (n, 2)).T        # some start in a wall
    b = a + rng.uniform(-7000, 7000, (2, n))
    return a, b


@pytest.mark.parametrize("seed", range(6))
def test_same_hits_as_chipmunk_to_the_last_bit(seed):
    """Walls, boxes, U-shapes (triangulated by the world), a moving obstacle somewhere
    along its path: the same hit or miss and the same alpha, bit for bit (the static and
    translated planes are chipmunk's numbers, the query the same operations)."""
    rng = np.random.default_rng(seed)
    w = World(random_map(rng), (8500, 300, 0), seed=0)
    w.step(0.0, 0.0, rng.uniform(0.1, 20.0))          # the moving obstacle moves on
    a, b = random_rays(rng, 4000)
    a, b = a.reshape(2, 40, 100), b.reshape(2, 40, 100)
    ours = w._first_hits(a, b)
    ref = w._first_hits_chipmunk(a, b)
    assert np.isfinite(ref).any() and np.isinf(ref).any() and (ref == 0).any()
    assert np.array_equal(np.isinf(ours), np.isinf(ref))
    assert np.array_equal(ours, ref)


def test_a_rotated_body_within_a_tolerance_and_the_robots_group_is_ignored():
    """A box on a dynamic body turned by an arbitrary angle (as Chapter 6's box): its world
    vertices come from the body's transform as chipmunk computes it, but chipmunk caches
    them at the last step, so alphas may differ in the last bits; reach 5020 mm × 1e-12."""
    rng = np.random.default_rng(7)
    w = World(Map(), (1000, 1000, 0), seed=0)
    body = pymunk.Body(5.0, pymunk.moment_for_box(5.0, (600, 400)))
    body.position, body.angle = (4500, 6000), 0.7123
    shape = pymunk.Poly.create_box(body, (600, 400))
    w.space.add(body, shape)
    w.space.step(0.01)
    a, b = random_rays(rng, 3000)
    ours, ref = w._first_hits(a, b), w._first_hits_chipmunk(a, b)
    assert np.array_equal(np.isinf(ours), np.isinf(ref))
    hit = np.isfinite(ref)
    assert np.abs(ours[hit] - ref[hit]).max() <= 1e-12
    shape.filter = pymunk.ShapeFilter(group=w._query_filter.group)   # joins the robot
    ours, ref = w._first_hits(a, b), w._first_hits_chipmunk(a, b)
    assert np.array_equal(ours, ref)


def test_numpy_and_compiled_forms_give_the_same_bits():
    pytest.importorskip("numba")
    if os.environ.get("FDES_NUMBA") == "0":
        pytest.skip("FDES_NUMBA=0: the compiled form is switched off")
    rng = np.random.default_rng(3)
    w = World(random_map(rng), (8500, 300, 0), seed=0)
    planes = w._scene_planes()
    a, b = random_rays(rng, 5000)
    compiled = first_hits(planes, a[0], a[1], b[0], b[1])
    assert raycast._KERNEL[0] is not None
    assert np.array_equal(compiled, first_hits_numpy(planes, a[0], a[1], b[0], b[1]))
    saved = list(raycast._KERNEL), list(raycast._SONAR)
    try:
        x, y, th = 4000.0, 3000.0, 0.3
        args = (planes, x, y, math.cos(th), math.sin(th), w._rays, 20.0, 5000.0)
        fast = raycast.sonar_ranges(*args)
        raycast._KERNEL[:] = [None]
        assert np.array_equal(fast, raycast.sonar_ranges(*args))
    finally:
        raycast._KERNEL[:], raycast._SONAR[:] = saved


def test_no_polygon_no_hit():
    empty = Planes.join()
    assert first_hits_numpy(empty, np.zeros(3), np.zeros(3), np.ones(3), np.ones(3)).tolist() \
        == [math.inf] * 3


def test_rays_that_graze_a_polygons_bounds():
    """The compiled cast skips a polygon whose bounds (widened by 1 mm) the ray's box
    misses: rays ending at, just short of and just past the vertices and edges of boxes
    (square and turned), and running along their edges, give the numpy form's answers
    and chipmunk's. (Rays 10⁻⁶ mm long at a corner are compared with the numpy form
    only: both forms, with or without the skipping, see a hit there where chipmunk
    does not.)"""
    rng = np.random.default_rng(12)
    lab = Map(obstacles=(box(3000, 4000, 1000, 600), box(6000, 8000, 800, 800, 30.0)))
    w = World(lab, (8500, 300, 0), seed=0)
    corners = np.concatenate([np.asarray(o.points) for o in lab.obstacles])
    ends = np.repeat(corners, 40, axis=0)
    ends = ends + rng.choice([0.0, 1e-9, -1e-9, 0.5, -0.5, 1.0, -1.0, 1.5, -1.5, 3.0],
                             ends.shape) * (rng.random(ends.shape) < 0.7)
    toward = rng.integers(0, 4, len(ends))              # along an axis, or anywhere
    length = rng.uniform(10, 3000, len(ends))
    starts = ends.copy()
    starts[toward == 0, 0] -= length[toward == 0]
    starts[toward == 1, 1] -= length[toward == 1]
    starts[toward == 2] += rng.uniform(-2000, 2000, (int((toward == 2).sum()), 2))
    starts[toward == 3] = ends[toward == 3] + rng.choice([-1.0, 1.0], (int((toward == 3).sum()),
                                                                       2)) * 1e-6
    planes, tiny = w._scene_planes(), toward == 3
    for a, b in ((starts, ends), (ends, starts)):
        a, b = a.T.reshape(2, 1, -1), b.T.reshape(2, 1, -1)
        ours, ref = w._first_hits(a, b)[0], w._first_hits_chipmunk(a, b)[0]
        assert np.isfinite(ref).any() and np.isinf(ref).any()
        assert np.array_equal(ours[~tiny], ref[~tiny])
        assert np.array_equal(ours, first_hits_numpy(planes, a[0, 0], a[1, 0], b[0, 0], b[1, 0]))


def _transformed_numpy(local, rot_x, rot_y, tx, ty):
    """raycast.transformed on arrays (its form before it went edge by edge)."""
    d = local.data
    nx0, ny0, vx0, vy0 = d[..., 0], d[..., 1], d[..., 5], d[..., 6]
    nx, ny = rot_x * nx0 + (-rot_y) * ny0, rot_y * nx0 + rot_x * ny0
    vx, vy = rot_x * vx0 + (-rot_y) * vy0 + tx, rot_y * vx0 + rot_x * vy0 + ty
    prev = np.empty_like(vx), np.empty_like(vy)
    for arr, v in zip(prev, (vx, vy), strict=True):
        arr[:, 1:] = v[:, :-1]
        arr[np.arange(len(v)), 0] = v[np.arange(len(v)), local.counts - 1]
    px, py = prev
    out = np.stack([nx, ny, vx * nx + vy * ny, nx * py - ny * px, nx * vy - ny * vx, vx, vy],
                   axis=-1)
    for k, c in enumerate(local.counts.tolist()):
        out[k, c:] = out[k, c - 1]
    return out


def test_transformed_planes_are_the_array_form():
    rng = np.random.default_rng(4)
    for _ in range(200):
        polys = []
        for _ in range(int(rng.integers(1, 4))):                 # unequal edge counts: padding
            ang = np.sort(rng.uniform(0, 2 * np.pi, int(rng.integers(3, 7))))
            r = rng.uniform(50, 500)
            polys.append(np.column_stack([r * np.cos(ang) + rng.uniform(-300, 300),
                                          r * np.sin(ang)]))
        local, a = Planes.of(polys), float(rng.uniform(-np.pi, np.pi))
        args = (math.cos(a), math.sin(a), float(rng.uniform(0, 9000)), float(rng.uniform(0, 9000)))
        moved = raycast.transformed(local, *args)
        assert np.array_equal(moved.counts, local.counts)
        assert np.array_equal(moved.data, _transformed_numpy(local, *args))
