"""Global path planning (§3.2): configuration space, Voronoi roadmap, A*, subgoals.

The robot's centre must stay ``clearance_mm`` away from every static obstacle
and wall: that is the configuration space, the obstacles grown by the
clearance (the robot's half-width, 250 mm, plus any safety margin). The
roadmap's nodes are the Voronoi vertices of points sampled along the obstacle
and wall outlines that lie in free configuration space; its edges are the
Voronoi ridges between them that keep the clearance all along. A* on the
roadmap gives the route, whose vertices are the subgoals; :class:`Subgoals`
discards them as the robot passes (§5.2).

Moving obstacles are not planned around: the reactive behaviours deal with them.

Examples
--------
>>> from fdes_theory.sim.world import Map, box
>>> lab = Map(obstacles=(box(4500, 6000, 6000, 300),))        # a wall across the room
>>> route = plan(lab, (4500, 2000), (4500, 10000), clearance_mm=400)
>>> route[-1].tolist(), bool(static_clearance(lab, route).min() >= 400)
([4500.0, 10000.0], True)
"""

from __future__ import annotations

import math

import networkx as nx
import numpy as np
from scipy.spatial import Voronoi

from ..errors import FDESTypeError, FDESValueError
from . import _checks
from .geometry import distance_to_segments, hypot, segment_distance
from .world import Map

__all__ = ["Subgoals", "plan", "roadmap", "segment_clearance", "shortcut", "static_clearance",
           "thin"]

_LINKS = 6   # start and goal join the roadmap at up to this many nearest visible vertices


def _check_map(map) -> Map:
    if not isinstance(map, Map):
        raise FDESTypeError(f"map: expected a Map, got {type(map).__name__}")
    return map


def static_clearance(map: Map, points) -> np.ndarray:
    """Distance (N,) from each point to the nearest static obstacle or wall; 0 inside one.

    Examples
    --------
    >>> from fdes_theory.sim.world import Map
    >>> static_clearance(Map(), [[1000, 500], [-5, 100]])
    array([500.,   0.])
    """
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    d = distance_to_segments(p, _check_map(map).static_segments())
    return np.where(map.in_obstacle(p), 0.0, d)


def segment_clearance(map: Map, a, b, *, chunk: int = 2048) -> np.ndarray:
    """Least distance from each segment a[i]–b[i] to the static obstacles and walls.

    Examples
    --------
    >>> from fdes_theory.sim.world import Map
    >>> segment_clearance(Map(), [[1000, 500]], [[2000, 300]])
    array([300.])
    """
    a = np.asarray(a, dtype=float).reshape(-1, 2)
    b = np.asarray(b, dtype=float).reshape(-1, 2)
    segs = _check_map(map).static_segments()
    out = np.empty(len(a))
    for i in range(0, len(a), chunk):          # bounded memory: chunk × M distances at a time
        s = slice(i, i + chunk)
        out[s] = segment_distance(a[s, None], b[s, None], segs[None, :, 0],
                                  segs[None, :, 1]).min(axis=1)
    return out


def _boundary_points(segments: np.ndarray, spacing: float) -> np.ndarray:
    pts = []
    for a, b in segments:
        n = max(1, int(np.ceil(hypot(*(b - a)) / spacing)))
        pts.append(a + (np.arange(n) / n)[:, None] * (b - a))
    return np.unique(np.concatenate(pts).round(6), axis=0)


def roadmap(map: Map, clearance_mm: float, *, spacing_mm: float = 100.0) -> nx.Graph:
    """The Voronoi roadmap of the free configuration space.

    Parameters
    ----------
    map
        The lab; only its static obstacles and walls count.
    clearance_mm
        Least distance from the robot's centre to any obstacle or wall: the
        amount the obstacles are grown by. The thesis grows them by the
        robot's width (§3.2), i.e. a clearance of half-width + a margin.
    spacing_mm
        Distance between the points sampled along the outlines. Keep it well
        below ``clearance_mm``: the Voronoi vertices between neighbouring
        samples lie about ``spacing_mm / 2`` from the outline.

    Returns
    -------
    networkx.Graph
        Nodes are Voronoi vertex indices with attribute ``pos`` (x, y); edges
        have ``weight`` = length. Isolated vertices are dropped.

    Examples
    --------
    >>> from fdes_theory.sim.world import Map
    >>> g = roadmap(Map(width_mm=3000, height_mm=3000), 600)
    >>> g.number_of_nodes() > 0, nx.is_connected(g)
    (True, True)
    """
    map = _check_map(map)
    clearance = _checks.real(clearance_mm, "clearance_mm", low=0, strict_low=True)
    spacing = _checks.real(spacing_mm, "spacing_mm", low=0, strict_low=True)
    vor = Voronoi(_boundary_points(map.static_segments(), spacing))
    v = vor.vertices
    free = ~map.in_obstacle(v) & (distance_to_segments(v, map.static_segments()) >= clearance)
    ridges = np.array([r for r in vor.ridge_vertices if len(r) == 2 and min(r) >= 0]).reshape(-1, 2)
    ridges = ridges[free[ridges[:, 0]] & free[ridges[:, 1]]]
    ridges = ridges[segment_clearance(map, v[ridges[:, 0]], v[ridges[:, 1]]) >= clearance]
    g = nx.Graph(clearance_mm=clearance, spacing_mm=spacing)
    for i, j in ridges.tolist():
        g.add_node(i, pos=(float(v[i, 0]), float(v[i, 1])))
        g.add_node(j, pos=(float(v[j, 0]), float(v[j, 1])))
        g.add_edge(i, j, weight=float(hypot(*(v[i] - v[j]))))
    return g


def plan(map: Map, start_xy, goal_xy, clearance_mm: float, *, spacing_mm: float = 100.0,
         graph: nx.Graph | None = None, direct: bool = True) -> np.ndarray:
    """Subgoals (K, 2) to ``goal_xy``: the route's Voronoi vertices, then the goal.

    Start and goal join the roadmap at their nearest visible vertices (up to
    six; a link is visible if it keeps the clearance, or, for an endpoint
    already closer than that to an obstacle, that endpoint's own clearance);
    if they see each other the direct link is added too. A* with the
    Euclidean heuristic picks the shortest route.

    The vertices come from a Voronoi diagram of *sampled* outlines, so a route
    holds one every ``spacing_mm`` or so along each corridor; :func:`shortcut`
    keeps only those needed to stay clear.

    Parameters
    ----------
    map, clearance_mm, spacing_mm
        As for :func:`roadmap`.
    start_xy, goal_xy
        Points in free space, mm.
    graph
        A roadmap already built for this map and clearance (it is not modified).
    direct
        Whether start and goal may be joined directly when they see each other
        (False: the route runs on the Voronoi roadmap all the way, so its subgoals
        are Voronoi vertices, as §3.2 has them).

    Raises
    ------
    FDESValueError
        Naming ``start_xy`` or ``goal_xy`` when the point is inside an
        obstacle, or when no route keeps the clearance.
    """
    map = _check_map(map)
    clearance = _checks.real(clearance_mm, "clearance_mm", low=0, strict_low=True)
    ends = {"start_xy": np.array(_checks.point(start_xy, "start_xy")),
            "goal_xy": np.array(_checks.point(goal_xy, "goal_xy"))}
    own = {}
    for name, p in ends.items():
        own[name] = float(static_clearance(map, p)[0])
        if own[name] <= 0:
            raise FDESValueError(f"{name}: {tuple(p.tolist())} is inside an obstacle or outside "
                                 "the walls")
    g = (roadmap(map, clearance, spacing_mm=spacing_mm) if graph is None else graph).copy()
    if not isinstance(g, nx.Graph):
        raise FDESTypeError(f"graph: expected a networkx Graph, got {type(g).__name__}")
    ids = list(g.nodes)
    pos = np.array([g.nodes[n]["pos"] for n in ids], dtype=float).reshape(-1, 2)
    linked = {}
    for name, p in ends.items():
        need = min(clearance, own[name]) - 1e-9
        dist = hypot(*(pos - p).T)
        visible = segment_clearance(map, np.broadcast_to(p, pos.shape), pos) >= need
        chosen = [k for k in np.argsort(dist, kind="stable") if visible[k]][:_LINKS]
        g.add_node(name, pos=tuple(p.tolist()))
        for k in chosen:
            g.add_edge(name, ids[k], weight=float(dist[k]))
        linked[name] = bool(chosen)
    s, t = ends["start_xy"], ends["goal_xy"]
    if direct and segment_clearance(map, s, t)[0] >= min(clearance, own["start_xy"],
                                                          own["goal_xy"]) - 1e-9:
        g.add_edge("start_xy", "goal_xy", weight=float(hypot(*(t - s))))

    def euclid(u, w):
        return float(hypot(*np.subtract(g.nodes[u]["pos"], g.nodes[w]["pos"])))

    try:
        path = nx.astar_path(g, "start_xy", "goal_xy", heuristic=euclid, weight="weight")
    except nx.NetworkXNoPath:
        for name in ("start_xy", "goal_xy"):
            if not linked[name] and g.degree(name) == 0:
                raise FDESValueError(f"{name}: no roadmap vertex is in sight of "
                                     f"{tuple(ends[name].tolist())} with clearance "
                                     f"{clearance:g} mm") from None
        raise FDESValueError(f"goal_xy: no route from start_xy={tuple(s.tolist())} to "
                             f"{tuple(t.tolist())} keeps clearance {clearance:g} mm") from None
    return np.array([g.nodes[n]["pos"] for n in path[1:-1]] + [tuple(t.tolist())], dtype=float)


def shortcut(map: Map, start_xy, route, clearance_mm: float) -> np.ndarray:
    """The route with every subgoal dropped that a straight, clear line can skip.

    From the start, the next subgoal kept is the last one of the route that
    can be reached in a straight line keeping ``clearance_mm`` (or, from a
    start closer than that to an obstacle, the start's own clearance); the
    goal is always kept.

    Examples
    --------
    >>> from fdes_theory.sim.world import Map, box
    >>> lab = Map(obstacles=(box(4500, 6000, 6000, 300),))
    >>> route = plan(lab, (4500, 2000), (4500, 10000), clearance_mm=400)
    >>> short = shortcut(lab, (4500, 2000), route, 400)
    >>> len(short) < len(route) // 4, short[-1].tolist()
    (True, [4500.0, 10000.0])
    """
    clearance = _checks.real(clearance_mm, "clearance_mm", low=0, strict_low=True)
    here = np.array(_checks.point(start_xy, "start_xy"))
    r = _checks.array(route, "route", (None, 2))
    need = min(clearance, float(static_clearance(map, here)[0])) - 1e-9
    kept, i = [], -1
    while i < len(r) - 1:
        later = r[i + 1:]
        ok = np.flatnonzero(segment_clearance(map, np.broadcast_to(here, later.shape), later)
                            >= need)
        i = i + 1 + (int(ok[-1]) if len(ok) else 0)   # no clear line at all: keep the next one
        here = r[i]
        kept.append(here)
        need = clearance - 1e-9
    return np.array(kept).reshape(-1, 2)


class Subgoals:
    """Progress along a route: the current subgoal and the one after it (§3.2, §5.2).

    Parameters
    ----------
    route
        (K, 2) subgoals, the last one the goal (as :func:`plan` returns).
    radius_mm
        A subgoal is reached, and discarded with every earlier one, once the
        robot comes within this distance. It may be changed between updates
        (the radius of uncertainty of §5.8 grows with the distance travelled).
    pick
        Which remaining subgoals :meth:`update` returns. ``"nearest"``: the
        geometrically nearest and second nearest to the robot's position, as
        §3.2 and §5.2 define them ("a unit vector directed to the nearest
        subgoal ... with respect to the current robot's position"; "the
        available closest Voronoi vertex is redefined as the next subgoal").
        ``"route"``: the next two in route order, whatever their distances
        (the reading the navigation code used before; box pulling still does).

    Examples
    --------
    >>> sg = Subgoals([[0, 1000], [1000, 1000], [1000, 2000]], radius_mm=100)
    >>> [p.tolist() for p in sg.update((0, 0))]
    [[0.0, 1000.0], [1000.0, 1000.0]]
    >>> [p.tolist() for p in sg.update((950, 1020))]       # skipped the first, reached the second
    [[1000.0, 2000.0], [1000.0, 2000.0]]
    >>> sg.done
    False
    >>> _ = sg.update((1000, 1950))
    >>> sg.done
    True

    With ``pick="nearest"`` the order of the two returned is by distance:

    >>> sg = Subgoals([[0, 1000], [0, 300], [0, 2000]], radius_mm=100, pick="nearest")
    >>> [p.tolist() for p in sg.update((0, 0))]
    [[0.0, 300.0], [0.0, 1000.0]]
    """

    PICKS = ("nearest", "route")

    def __init__(self, route, radius_mm: float, *, pick: str = "route"):
        self._route = _checks.array(route, "route", (None, 2))
        if len(self._route) == 0:
            raise FDESValueError("route: expected at least one subgoal (the goal)")
        self.radius_mm = _checks.real(radius_mm, "radius_mm", low=0, strict_low=True)
        if pick not in self.PICKS:
            raise FDESValueError(f"pick: expected one of {', '.join(self.PICKS)}, got {pick!r}")
        self.pick = pick
        self._points = self._route.tolist()     # the same numbers, as Python floats
        self._next = 0

    @property
    def done(self) -> bool:
        """Whether the goal (the last subgoal) has been reached."""
        return self._next >= len(self._route)

    @property
    def remaining(self) -> np.ndarray:
        """The subgoals not reached yet, (k, 2)."""
        return self._route[self._next:].copy()

    @property
    def goal(self) -> np.ndarray:
        """The last subgoal."""
        return self._route[-1].copy()

    def current(self) -> tuple[np.ndarray, np.ndarray]:
        """(nearest, second nearest): the current subgoal and the next one.

        The goal stands in for a missing one: when only the goal is left, and
        after it has been reached.
        """
        k = min(self._next, len(self._route) - 1)
        return self._route[k].copy(), self._route[min(k + 1, len(self._route) - 1)].copy()

    def _distances(self, x, y, k):
        """√(dx² + dy²) from (x, y) to each subgoal from index ``k`` on, in Python floats
        (the same IEEE operations as :func:`~fdes_theory.sim.geometry.hypot` on arrays:
        a route has a few subgoals, for which numpy's calls cost more than the arithmetic)."""
        sqrt = math.sqrt
        return [sqrt((px - x) * (px - x) + (py - y) * (py - y)) for px, py in self._points[k:]]

    def _nearest_two(self, p, k, dist=None):
        """The nearest and second nearest of the subgoals from index ``k`` on, seen from
        ``p`` (§3.2, §5.2), ``dist`` their distances if known; the first on a tie (a stable
        sort's first two). The goal stands in for a missing second one."""
        if dist is None:
            dist = self._distances(float(p[0]), float(p[1]), k)
        if len(dist) == 1:
            return self._route[k].copy(), self._route[k].copy()
        first, second = sorted(range(len(dist)), key=dist.__getitem__)[:2]   # stable
        return self._route[k + first].copy(), self._route[k + second].copy()

    def update(self, position) -> tuple[np.ndarray, np.ndarray]:
        """Discard the subgoals reached from ``position``; return :meth:`current`."""
        if (type(position) is tuple and len(position) == 2      # World.odometry()[:2]
                and type(position[0]) is float and type(position[1]) is float
                and math.isfinite(position[0]) and math.isfinite(position[1])):
            x, y = position
        else:
            x, y = _checks.point(position, "position")
        k, radius = self._next, self.radius_mm
        dist = self._distances(x, y, k)
        reached = [i for i, d in enumerate(dist) if d <= radius]
        if reached:
            k = self._next = k + reached[-1] + 1
            dist = dist[reached[-1] + 1:]
        last = len(self._points) - 1        # current(), without its checks
        if k > last:                        # the goal reached: it stands in for both
            return self._route[last].copy(), self._route[last].copy()
        if self.pick == "nearest":
            return self._nearest_two(None, k, dist)
        return self._route[k].copy(), self._route[min(k + 1, last)].copy()


def thin(route, spacing_mm: float) -> np.ndarray:
    """Keep the route's vertices at least ``spacing_mm`` apart along the route, and the goal.

    The Voronoi vertices of a finely sampled map lie a few centimetres apart;
    the thesis's subgoals are the vertices of a coarse map (20 mm pixels with
    the obstacles' outlines), spaced roughly a robot length or more. Thinning
    keeps vertices of the route (so every subgoal is still a Voronoi vertex)
    while giving D₂ − D₁ of §5.3 a useful range.

    Examples
    --------
    >>> thin([[0, 0], [100, 0], [600, 0], [1200, 0], [1300, 0]], 500).tolist()
    [[600.0, 0.0], [1200.0, 0.0], [1300.0, 0.0]]
    """
    r = _checks.array(route, "route", (None, 2))
    spacing = _checks.real(spacing_mm, "spacing_mm", low=0, strict_low=True)
    along = np.concatenate([[0.0], np.cumsum(hypot(*np.diff(r, axis=0).T))])
    kept, last = [], 0.0
    for k in range(len(r) - 1):
        if along[k] - last >= spacing:
            kept.append(k)
            last = along[k]
    if len(r) - 1 not in kept:
        kept.append(len(r) - 1)
    return r[kept]
