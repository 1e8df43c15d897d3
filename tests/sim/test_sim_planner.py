"""Global planning (§3.2): the Voronoi roadmap, A* routes, subgoal tracking.

Routes are checked against pymunk's own point queries on the map's shapes,
an oracle independent of the planner's numpy geometry.
"""

import networkx as nx
import numpy as np
import pymunk
import pytest

from fdes_theory.errors import FDESTypeError, FDESValueError
from fdes_theory.sim.planner import Subgoals, plan, roadmap, shortcut, static_clearance
from fdes_theory.sim.world import Map, World, box, u_shape

CLEAR = 350.0   # half-width 250 mm + 100 mm margin
ROOM = Map(obstacles=(box(4500, 6000, 6000, 300),))     # a wall with 1.5 m gaps at both ends


def pymunk_clearance(map, points):
    """Distance from each point to the map's shapes as pymunk measures it (< 0 inside)."""
    w = World(map, (map.width_mm - 400, 400, 0), seed=0)   # any free pose: we only need its space
    filt = pymunk.ShapeFilter(group=1)
    out = []
    for p in points:
        hit = w.space.point_query_nearest(tuple(p), 10 * CLEAR, filt)
        out.append(np.inf if hit is None else hit.distance)
    return np.array(out)


def densify(polyline, step=10.0):
    pts = [polyline[:1]]
    for a, b in zip(polyline[:-1], polyline[1:]):
        n = max(1, int(np.ceil(np.hypot(*(b - a)) / step)))
        pts.append(a + (np.arange(1, n + 1) / n)[:, None] * (b - a))
    return np.concatenate(pts)


def test_route_around_a_wall_keeps_the_clearance():
    start, goal = np.array([4500.0, 2000.0]), np.array([4500.0, 10000.0])
    route = plan(ROOM, start, goal, CLEAR)
    assert route[-1].tolist() == goal.tolist()
    d = pymunk_clearance(ROOM, densify(np.vstack([start, route])))
    assert d.min() >= CLEAR - 1e-6
    length = np.hypot(*np.diff(np.vstack([start, route]), axis=0).T).sum()
    # around a wall end (1500 mm gap): the shortest such path is ≈ 9.3 m; the medial
    # axis is longer, but not absurdly so
    detour = 2 * np.hypot(3000 + CLEAR, 4000)
    assert detour <= length < 1.4 * detour


def test_shortcut_keeps_the_clearance_with_few_subgoals():
    u = u_shape(4500, 4000, width=2000, depth=1600, thickness=150, opening_deg=-90)
    lab = Map(obstacles=(u, box(4500, 8000, 1000, 1000), box(2000, 9000, 1500, 300, 30)))
    start = np.array([4500.0, 4300.0])
    route = plan(lab, start, (4500, 11000), CLEAR)
    short = shortcut(lab, start, route, CLEAR)
    assert 1 < len(short) < len(route) / 10 and short[-1].tolist() == [4500, 11000]
    assert all(any(np.array_equal(p, q) for q in route) for p in short)   # a subset, in order
    assert pymunk_clearance(lab, densify(np.vstack([start, short]))).min() >= CLEAR - 1e-6


def test_roadmap_nodes_and_edges_are_in_free_space():
    g = roadmap(ROOM, CLEAR)
    pos = np.array([g.nodes[n]["pos"] for n in g.nodes])
    assert len(pos) > 20 and nx.number_connected_components(g) >= 1
    assert pymunk_clearance(ROOM, pos).min() >= CLEAR - 1e-6
    edge_pts = np.concatenate([densify(np.array([g.nodes[a]["pos"], g.nodes[b]["pos"]]), 50)
                               for a, b in g.edges])
    assert static_clearance(ROOM, edge_pts).min() >= CLEAR - 1e-6
    for a, b, wgt in g.edges(data="weight"):
        assert wgt == pytest.approx(np.hypot(*np.subtract(g.nodes[a]["pos"], g.nodes[b]["pos"])))


def test_route_out_of_a_u_shape():
    # thesis Case II: the robot starts inside a U whose mouth faces away from the goal
    u = u_shape(4500, 4000, width=2000, depth=1600, thickness=150, opening_deg=-90)
    lab = Map(obstacles=(u, box(4500, 8000, 1000, 1000)))
    start, goal = np.array([4500.0, 4300.0]), np.array([4500.0, 11000.0])
    route = plan(lab, start, goal, CLEAR)
    path = densify(np.vstack([start, route]))
    assert pymunk_clearance(lab, path).min() >= CLEAR - 1e-6
    assert path[:, 1].min() < 4000 - 800          # it leaves through the mouth, below the U


def test_direct_route_when_the_goal_is_in_sight():
    route = plan(Map(), (1000, 1000), (3000, 3000), CLEAR)
    assert route.tolist() == [[3000.0, 3000.0]]


def test_reuses_a_given_roadmap():
    g = roadmap(ROOM, CLEAR)
    n = g.number_of_nodes()
    a = plan(ROOM, (4500, 2000), (4500, 10000), CLEAR, graph=g)
    np.testing.assert_array_equal(a, plan(ROOM, (4500, 2000), (4500, 10000), CLEAR))
    assert g.number_of_nodes() == n


@pytest.mark.parametrize("start, goal, match", [
    ((4500, 2000), (4500, 10000), "goal_xy: no route"),        # a wall right across the room
    ((4500, 6000), (4500, 10000), "start_xy: .* inside an obstacle"),
    ((4500, 2000), (9500, 10000), "goal_xy: .* outside the walls"),
])
def test_no_route_raises_naming_the_point(start, goal, match):
    lab = Map(obstacles=(box(4500, 6000, 9000, 300),))
    with pytest.raises(FDESValueError, match=match):
        plan(lab, start, goal, CLEAR)


def test_start_that_sees_no_vertex_is_named():
    lab = Map(obstacles=(box(4500, 6000, 9000, 300),))
    # a closet 600 mm deep: the start cannot see out with any clearance, the goal can
    closet = Map(width_mm=3000, height_mm=3000,
                 obstacles=(box(1500, 2550, 2700, 100), box(2900, 2800, 200, 400)))
    with pytest.raises(FDESValueError, match="start_xy: no roadmap vertex"):
        plan(closet, (1500, 2800), (1500, 1000), 600)
    with pytest.raises(FDESValueError, match="clearance_mm"):
        plan(lab, (1, 1), (2, 2), 0)
    with pytest.raises(FDESTypeError, match="map"):
        roadmap("lab", CLEAR)


# ----------------------------------------------------------------------------- subgoals

def test_subgoals_discard_reached_and_earlier_ones():
    sg = Subgoals([[0, 1000], [1000, 1000], [1000, 2000], [2000, 2000]], radius_mm=200)
    n, s = sg.update((0, 0))
    assert n.tolist() == [0, 1000] and s.tolist() == [1000, 1000] and not sg.done
    n, s = sg.update((0, 850))                       # within 200 of the first
    assert n.tolist() == [1000, 1000] and len(sg.remaining) == 3
    n, s = sg.update((1000, 1900))                   # skips straight to the third
    assert n.tolist() == [2000, 2000] and s.tolist() == [2000, 2000]   # the goal repeats
    sg.radius_mm = 50                                # the radius may change on the way
    sg.update((1900, 2000))
    assert not sg.done
    n, s = sg.update((1960, 2000))
    assert sg.done and n.tolist() == s.tolist() == [2000, 2000] and len(sg.remaining) == 0


def test_subgoals_validate():
    with pytest.raises(FDESValueError, match="radius_mm"):
        Subgoals([[0, 0]], radius_mm=0)
    with pytest.raises(FDESValueError, match="route"):
        Subgoals(np.zeros((0, 2)), radius_mm=10)
    with pytest.raises(FDESValueError, match="position"):
        Subgoals([[0, 0]], radius_mm=10).update((1, 2, 3))
