"""The lab and the experimental cases of Chapters 3 and 5, built from the thesis's descriptions.

The lab map of Fig. 3.2 is lost; :func:`lab` is a 9 m × 12 m room with five
pieces of furniture known to the planner. Each case adds *unmodelled*
obstacles, placed relative to the planned route so that they do what the
thesis describes (a box on the path, a U-shaped trap at the start, a narrow
passage, …). Every case of a chapter uses the same lab, start and goal.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import FDESValueError
from ..sim.geometry import hypot
from ..sim.planner import plan, thin
from ..sim.world import Map, MovingObstacle, Polygon, box, u_shape

__all__ = ["Case", "GOAL", "START", "case", "ch3_case", "ch5_case", "lab", "route"]

START = (2000.0, 2000.0, 60.0)    # x mm, y mm, heading deg
GOAL = (6500.0, 9500.0)
CLEARANCE_MM = 450.0              # configuration space: half-width 250 mm + 200 mm margin
SUBGOAL_SPACING_MM = 1000.0


def lab() -> Map:
    """The known lab: walls and five pieces of furniture (a cabinet, a table, a desk, ...)."""
    return Map(obstacles=(
        box(400, 7000, 800, 2400),      # cabinet on the left wall
        box(4200, 6000, 2000, 1000),    # central table
        box(8300, 4000, 1400, 1200),    # desk on the right wall
        box(2000, 11500, 2400, 600),    # shelf at the top
        box(6500, 700, 2000, 800),      # bench at the bottom
    ))


def route(known: Map | None = None) -> np.ndarray:
    """The planned subgoals from START to GOAL on the known map (Voronoi, A*, thinned)."""
    known = lab() if known is None else known
    r = plan(known, START[:2], GOAL, CLEARANCE_MM)
    return thin(r, SUBGOAL_SPACING_MM)


def _along(r, frac):
    """The point at fraction ``frac`` of the route's length, and the route's direction there."""
    pts = np.vstack([START[:2], r])
    seg = np.diff(pts, axis=0)
    length = hypot(*seg.T)
    s = frac * length.sum()
    k = int(np.searchsorted(np.cumsum(length), s))
    k = min(k, len(seg) - 1)
    t = (s - (np.cumsum(length)[k] - length[k])) / length[k]
    return pts[k] + t * seg[k], math.degrees(math.atan2(float(seg[k][1]), float(seg[k][0])))


@dataclass(frozen=True)
class Case:
    """One experiment: the known map the planner sees and the world the robot meets."""

    name: str
    description: str
    known: Map
    world: Map
    start: tuple = START
    goal: tuple = GOAL


def _with(known: Map, *extra: Polygon, moving: tuple[MovingObstacle, ...] = ()) -> Map:
    return Map(known.width_mm, known.height_mm, known.obstacles + tuple(extra), moving)


def ch5_case(n: int) -> Case:
    """Cases I–III of §5.5, and case 4: the periodically approaching obstacle of §5.7.

    Examples
    --------
    >>> [len(ch5_case(k).world.obstacles) - len(lab().obstacles) for k in (1, 2, 3)]
    [1, 2, 2]
    """
    known = lab()
    r = route(known)
    if n == 1:
        p, _ = _along(r, 0.45)
        return Case("I", "a box on the planned path", known, _with(known, box(*p, 600, 600)))
    if n == 2:
        toward = math.degrees(math.atan2(GOAL[1] - START[1], GOAL[0] - START[0]))
        trap = u_shape(START[0] + 250 * math.cos(math.radians(toward)),
                       START[1] + 250 * math.sin(math.radians(toward)),
                       width=1500, depth=1200, thickness=150, opening_deg=toward + 180)
        p, _ = _along(r, 0.65)
        return Case("II", "a U-shaped trap at the start, a second obstacle on the way",
                    known, _with(known, trap, box(*p, 700, 500)))
    if n == 3:
        p, heading = _along(r, 0.5)
        side = math.radians(heading + 90)
        gap, wall = 1000.0, 1800.0
        off = (gap + wall) / 2
        walls = [box(p[0] + s * off * math.cos(side), p[1] + s * off * math.sin(side),
                     400, wall, heading) for s in (-1, 1)]
        return Case("III", "a narrow passage (1 m wide) across the route", known,
                    _with(known, *walls))
    if n == 4:
        p, heading = _along(r, 0.4)
        side = math.radians(heading + 90)
        near = p + 700 * np.array([math.cos(side), math.sin(side)])
        far = p + 2200 * np.array([math.cos(side), math.sin(side)])
        mover = MovingObstacle(box(0, 0, 500, 500), (tuple(far), tuple(near)), 300.0,
                               mode="pingpong")
        return Case("moving", "an obstacle that periodically approaches the route and "
                    "moves away (§5.7, Fig. 5.13)", known, _with(known, moving=(mover,)))
    raise FDESValueError(f"case: expected 1, 2, 3 or 4, got {n!r}")


def ch3_case(n: int) -> Case:
    """Cases I–IV of §3.4.2.

    I: a U-shaped obstacle on the way, its mouth towards the robot; II: two
    closely spaced obstacles across the way (a 700 mm gap); III: a wall along
    the route that ends in a block across it, a sudden change of shape; IV: a
    narrow corridor (900 mm) along the route.

    Examples
    --------
    >>> [ch3_case(k).name for k in (1, 2, 3, 4)]
    ['I', 'II', 'III', 'IV']
    """
    known = lab()
    r = route(known)
    p, heading = _along(r, 0.45)
    ahead = np.array([math.cos(math.radians(heading)), math.sin(math.radians(heading))])
    side = np.array([-ahead[1], ahead[0]])
    if n == 1:
        trap = u_shape(*(p + 300 * ahead), width=1600, depth=1200, thickness=150,
                       opening_deg=heading + 180)
        return Case("I", "a U-shaped obstacle on the way to the target", known,
                    _with(known, trap))
    if n == 2:
        gap, w = 700.0, 900.0
        pair = [box(*(p + s * (gap + w) / 2 * side), w, 500, heading + 90) for s in (-1, 1)]
        return Case("II", "two closely spaced obstacles (700 mm apart) across the way", known,
                    _with(known, *pair))
    if n == 3:
        wall = box(*(p + 600 * side), 2000, 200, heading)
        block = box(*(p + 1000 * ahead + 250 * side), 400, 900, heading)
        return Case("III", "a wall along the route ending in a block: a sudden change of "
                    "shape", known, _with(known, wall, block))
    if n == 4:
        gap, t = 900.0, 200.0
        walls = [box(*(p + s * (gap + t) / 2 * side), 2400, t, heading) for s in (-1, 1)]
        return Case("IV", "a narrow corridor (900 mm wide) along the route", known,
                    _with(known, *walls))
    raise FDESValueError(f"case: expected 1, 2, 3 or 4, got {n!r}")


def case(chapter: int, n: int) -> Case:
    """The case ``n`` of Chapter 3 or 5."""
    if chapter not in (3, 5):
        raise FDESValueError(f"chapter: expected 3 or 5, got {chapter!r}")
    return ch3_case(n) if chapter == 3 else ch5_case(n)
