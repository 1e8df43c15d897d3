"""The simulator's quick paths give the same numbers as the straightforward ones.

World.clearance (through World.clearances, many poses at once) computes each distinct
(point, segment) distance once and tests every obstacle for containing the robot's
centre in one array operation; World.sonar calls chipmunk's segment query directly
from one buffer. Both must agree exactly with the plain formulas
(geometry.segment_distance and points_in_polygon over every outline; pymunk's public
Space.segment_query_first), including poses where the robot overlaps an obstacle.
"""

import numpy as np
import pytest

from fdes_theory.apps.cases import ch5_case
from fdes_theory.sim import world as world_module
from fdes_theory.sim.geometry import outline_segments, points_in_polygon, segment_distance
from fdes_theory.sim.robot import body_corners
from fdes_theory.sim.world import World


def plain_clearance(w: World) -> float:
    """D_obs of §5.5 as the definition reads: least outline distance, 0 if one is inside."""
    corners = body_corners(w.robot, w.pose)
    body = outline_segments(corners)
    outlines = w.obstacle_outlines()
    segs = np.concatenate([w.map.static_segments()] + [outline_segments(p)
                                                       for p in outlines[len(w.map.obstacles):]])
    d = segment_distance(body[:, None, 0], body[:, None, 1], segs[None, :, 0],
                         segs[None, :, 1]).min()
    centre = np.array(w.pose[:2])
    if any(points_in_polygon(p, corners).any() or points_in_polygon(centre, p).any()
           for p in outlines):
        return 0.0
    return float(d)


def poses(w: World, k: int, seed: int):
    """Random poses over the map, and poses on and next to every obstacle vertex."""
    rng = np.random.default_rng(seed)
    out = [(rng.uniform(0, w.map.width_mm), rng.uniform(0, w.map.height_mm),
            rng.uniform(-180, 180)) for _ in range(k)]
    for p in w.obstacle_outlines():
        for v in p[:3]:
            out += [(v[0] + dx, v[1] + dy, rng.uniform(-180, 180))
                    for dx, dy in rng.normal(0, 300, (2, 2))]
    return out


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_clearance_is_the_plain_formula(n):
    scenario = ch5_case(n)
    w = World(scenario.world, scenario.start, seed=0)
    seen_zero = False
    for x, y, theta in poses(w, 40, n):
        w._body.position, w._body.angle = (x, y), np.radians(theta)
        got = w.clearance()
        assert got == plain_clearance(w)
        seen_zero |= got == 0.0
    assert seen_zero   # some poses overlap an obstacle


def test_clearance_with_the_moving_obstacle_elsewhere():
    scenario = ch5_case(4)
    w = World(scenario.world, scenario.start, seed=0)
    w.step(100.0, 20.0, 7.0)           # the obstacle has moved on
    assert w.clearance() == plain_clearance(w)


@pytest.mark.parametrize("n", [1, 4])
def test_sonar_direct_queries_are_the_public_query(n, monkeypatch):
    scenario = ch5_case(n)
    fast = World(scenario.world, scenario.start, seed=3)
    plain = World(scenario.world, scenario.start, seed=3)
    for k in range(5):
        fast.step(150.0, 15.0 * k, 0.5)
        plain.step(150.0, 15.0 * k, 0.5)
        a = fast.sonar()
        with monkeypatch.context() as m:
            m.setattr(world_module, "_CP", None)
            b = plain.sonar()
        assert np.array_equal(a, b)
