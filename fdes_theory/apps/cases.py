"""The lab and the experimental cases of Chapters 3 and 5, built from the thesis's descriptions.

The lab map of Fig. 3.2 is lost. What the text fixes: a 9 m × 12 m room
(§3.2), one lab for every case of both chapters (§3.4.2, §5.5: "Using the
navigation environment shown in Fig. 3.2"), and what each case adds (§5.5:
"a box ... placed on the safe path"; "a U-shaped obstacle is placed at the
initial position of the robot and a second obstacle is positioned on the way
to the target"; "the robot is forced to pass through a narrow passage").
Everything else is a reconstruction, held in one frozen :class:`LabParams`
(:data:`LAB`): the start, the goal, the furniture the planner knows, and the
size and place of each case's unmodelled obstacles.

:data:`LAB`'s values come from the calibration of
:mod:`fdes_theory.apps.calibration`: a stated search over a few of them, run
with the *unmodulated* coordinator only (β_i = 1: no membership function, no
Arbiter), against Table 5.1's unmodulated row. Their frozen values are
registered in :mod:`fdes_theory.choices`; no FDES, DES or arbitration result
was looked at to set them.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass

import numpy as np

from ..errors import FDESValueError
from ..sim.geometry import hypot
from ..sim.planner import plan, thin
from ..sim.world import Map, MovingObstacle, Polygon, box, u_shape

__all__ = ["CALIBRATED", "Case", "GOAL", "LAB", "LabParams", "START", "case", "ch3_case",
           "ch5_case", "lab", "route", "route_between"]

CLEARANCE_MM = 450.0              # configuration space: half-width 250 mm + 200 mm margin
SUBGOAL_SPACING_MM = 1000.0


@dataclass(frozen=True)
class LabParams:
    """The reconstructed lab of Fig. 3.2 and the obstacles of every case.

    The defaults are the calibrated lab (:data:`CALIBRATED` lists the values the
    calibration's search set; the others were not searched).

    Attributes
    ----------
    route_length_mm
        Distance from the start to the goal. Start and goal lie on the room's long
        axis (x = 4.5 m), symmetric about its centre; the robot starts facing the goal.
        Calibrated (Table 5.1's unmodulated D_tra is 8.2–8.7 m).
    furniture
        Boxes ``(cx, cy, w, h)`` the planner knows: pieces along the walls, none on the
        room's axis (the thesis's unmodulated robot keeps 2.4–2.7 m from everything in
        the open cases, so the lab is sparse).
    case1_box_mm, case1_at, case1_offset_mm
        Case I (§5.5): a square box of this side on the safe path, in the middle of the
        route's segment at this fraction of its length (between two subgoals), shifted
        this far to the right of the route.
    case2_u_width_mm, case2_u_depth_mm, case2_u_mouth_deg
        Case II: the U around the start, its mouth this many degrees from the direction
        to the goal (0: towards it; 180: away, a trap).
    case2_box_mm, case2_at, case2_offset_mm
        Case II's second obstacle: a box of this side between the subgoals at this
        fraction of the route, shifted this far to the right of it.
    case3_gap_mm, case3_wall_mm, case3_at, case3_offset_mm
        Case III: two walls across the route leaving a passage this wide, each this
        long, at this fraction of the route, the passage's centre shifted this far to
        the right of the route.
    """

    route_length_mm: float = 7800.0
    furniture: tuple = ((400.0, 7000.0, 800.0, 2400.0),     # cabinet on the left wall
                        (8500.0, 4000.0, 1000.0, 1200.0),   # desk on the right wall
                        (1700.0, 11600.0, 2400.0, 800.0),   # shelf at the top
                        (7200.0, 500.0, 2000.0, 1000.0))    # bench at the bottom
    case1_box_mm: float = 600.0
    case1_at: float = 0.35
    case1_offset_mm: float = 200.0
    case2_u_width_mm: float = 1500.0
    case2_u_depth_mm: float = 2400.0
    case2_u_mouth_deg: float = 0.0
    case2_box_mm: float = 700.0
    case2_at: float = 0.6
    case2_offset_mm: float = 400.0
    case3_gap_mm: float = 900.0
    case3_wall_mm: float = 1000.0
    case3_at: float = 0.1
    case3_offset_mm: float = 0.0

    def __post_init__(self):
        for f in dataclasses.fields(self):
            if f.name == "furniture":
                continue
            v = getattr(self, f.name)
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                raise FDESValueError(f"{f.name}: expected a finite number, got {v!r}")
        if not 0 < self.route_length_mm <= 11000:
            raise FDESValueError(f"route_length_mm: expected a length in (0, 11000] mm, got "
                                 f"{self.route_length_mm!r}")
        for name in ("case1_at", "case2_at", "case3_at"):
            if not 0 < getattr(self, name) < 1:
                raise FDESValueError(f"{name}: expected a fraction in (0, 1), got "
                                     f"{getattr(self, name)!r}")

    @property
    def start(self) -> tuple:
        """(x, y, heading): on the room's axis, facing the goal."""
        return (4500.0, 6000.0 - self.route_length_mm / 2, 90.0)

    @property
    def goal(self) -> tuple:
        return (4500.0, 6000.0 + self.route_length_mm / 2)


#: The values :mod:`fdes_theory.apps.calibration`'s search found (unmodulated runs only,
#: screened on seeds 0–2, confirmed on 0–9, the growing subgoal radius), frozen before
#: any other coordinator ran.
CALIBRATED = {"route_length_mm": 7800.0, "case1_box_mm": 600.0, "case1_offset_mm": 200.0,
              "case1_at": 0.35, "case2_u_depth_mm": 2400.0, "case2_u_width_mm": 1500.0,
              "case2_offset_mm": 400.0, "case2_box_mm": 700.0, "case2_at": 0.6,
              "case3_gap_mm": 900.0, "case3_wall_mm": 1000.0, "case3_offset_mm": 0.0,
              "case3_at": 0.1}

LAB = LabParams()
"""The one lab of Chapters 3 and 5 (see :class:`LabParams`; its defaults hold CALIBRATED)."""

START = LAB.start    # x mm, y mm, heading deg
GOAL = LAB.goal


def lab(params: LabParams = LAB) -> Map:
    """The known lab: walls and the furniture along them."""
    return Map(obstacles=tuple(box(*b) for b in params.furniture))


def route(known: Map | None = None, params: LabParams = LAB) -> np.ndarray:
    """The planned subgoals from ``params``' start to its goal on the known map (Voronoi,
    A*, thinned): :func:`route_between` of the lab's start and goal."""
    known = lab(params) if known is None else known
    return route_between(known, params.start, params.goal)


def route_between(known: Map, start, goal) -> np.ndarray:
    """The planned subgoals from ``start`` to ``goal`` on the known map (Voronoi, A*, thinned).

    The route runs on the Voronoi roadmap all the way (no direct start–goal link), so
    every subgoal is a Voronoi vertex (§3.2: "The Voronoi vertices within the optimum
    path are considered as subgoals"), kept at least 1 m apart.

    Examples
    --------
    >>> r = route_between(lab(), START, GOAL)
    >>> bool((r == route()).all()), r[-1].tolist() == list(GOAL)
    (True, True)
    """
    ends = tuple(map(float, start[:2])), tuple(map(float, goal[:2]))
    try:
        return _planned(known, *ends).copy()
    except TypeError:  # pragma: no cover - an unhashable map
        return thin(plan(known, *ends, CLEARANCE_MM, direct=False), SUBGOAL_SPACING_MM)


@functools.lru_cache(maxsize=32)
def _planned(known: Map, start, goal) -> np.ndarray:
    """:func:`route_between`, planned once per map and end points (a Map is frozen and the
    planner a pure function of them: every case and episode of a lab shares its route)."""
    r = thin(plan(known, start, goal, CLEARANCE_MM, direct=False), SUBGOAL_SPACING_MM)
    r.flags.writeable = False
    return r


def _along(r, frac, start, *, midway=False):
    """The point at fraction ``frac`` of the route's length, and the route's direction there.

    ``midway``: the middle of the route's segment there instead, so that an obstacle put
    there lies between two subgoals and covers none (a subgoal under a box could never
    be reached)."""
    pts = np.vstack([start[:2], r])
    seg = np.diff(pts, axis=0)
    length = hypot(*seg.T)
    s = frac * length.sum()
    k = int(np.searchsorted(np.cumsum(length), s))
    k = min(k, len(seg) - 1)
    t = 0.5 if midway else (s - (np.cumsum(length)[k] - length[k])) / length[k]
    return pts[k] + t * seg[k], math.degrees(math.atan2(float(seg[k][1]), float(seg[k][0])))


def _unit(deg):
    return np.array([math.cos(math.radians(deg)), math.sin(math.radians(deg))])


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


def ch5_case(n: int, params: LabParams = LAB) -> Case:
    """Cases I–III of §5.5, and case 4: the periodically approaching obstacle of §5.7.

    Examples
    --------
    >>> [len(ch5_case(k).world.obstacles) - len(lab().obstacles) for k in (1, 2, 3)]
    [1, 2, 2]
    """
    known = lab(params)
    r = route(known, params)
    start, goal = params.start, params.goal

    def make(name, description, *extra, moving=()):
        return Case(name, description, known, _with(known, *extra, moving=moving), start, goal)

    if n == 1:
        p, heading = _along(r, params.case1_at, start, midway=True)
        p = p + params.case1_offset_mm * _unit(heading - 90)
        s = params.case1_box_mm
        return make("I", "a box on the planned path", box(*p, s, s))
    if n == 2:
        toward = math.degrees(math.atan2(goal[1] - start[1], goal[0] - start[0]))
        mouth = toward + params.case2_u_mouth_deg
        t = 150.0
        # the robot (half-length 250 mm) stands 150 mm clear of the U's base, inside it
        centre = np.array(start[:2]) + (params.case2_u_depth_mm / 2 - t - 400.0) * _unit(mouth)
        trap = u_shape(*centre, width=params.case2_u_width_mm, depth=params.case2_u_depth_mm,
                       thickness=t, opening_deg=mouth)
        p, heading = _along(r, params.case2_at, start, midway=True)
        p = p + params.case2_offset_mm * _unit(heading - 90)
        s = params.case2_box_mm
        return make("II", "a U-shaped obstacle at the start, a second obstacle on the way",
                    trap, box(*p, s, s))
    if n == 3:
        p, heading = _along(r, params.case3_at, start)
        side = _unit(heading + 90)
        p = p - params.case3_offset_mm * side
        gap, wall = params.case3_gap_mm, params.case3_wall_mm
        off = (gap + wall) / 2
        walls = [box(*(p + s * off * side), 400, wall, heading) for s in (-1, 1)]
        return make("III", f"a narrow passage ({gap / 1000:g} m wide) across the route",
                    *walls)
    if n == 4:
        p, heading = _along(r, 0.4, start)
        side = _unit(heading + 90)
        near, far = p + 700 * side, p + 2200 * side
        mover = MovingObstacle(box(0, 0, 500, 500), (tuple(far), tuple(near)), 300.0,
                               mode="pingpong")
        return make("moving", "an obstacle that periodically approaches the route and "
                    "moves away (§5.7, Fig. 5.13)", moving=(mover,))
    raise FDESValueError(f"case: expected 1, 2, 3 or 4, got {n!r}")


def ch3_case(n: int, params: LabParams = LAB) -> Case:
    """Cases I–IV of §3.4.2, in the same lab as Chapter 5 (same start and goal).

    I: a U-shaped obstacle on the way, its mouth towards the robot; II: two
    closely spaced obstacles across the way (a 700 mm gap); III: a wall along
    the route that ends in a block across it, a sudden change of shape; IV: a
    narrow corridor (900 mm) along the route.

    Examples
    --------
    >>> [ch3_case(k).name for k in (1, 2, 3, 4)]
    ['I', 'II', 'III', 'IV']
    """
    known = lab(params)
    r = route(known, params)
    start, goal = params.start, params.goal
    p, heading = _along(r, 0.45, start)
    ahead = _unit(heading)
    side = np.array([-ahead[1], ahead[0]])

    def make(name, description, *extra):
        return Case(name, description, known, _with(known, *extra), start, goal)

    if n == 1:
        trap = u_shape(*(p + 300 * ahead), width=1600, depth=1200, thickness=150,
                       opening_deg=heading + 180)
        return make("I", "a U-shaped obstacle on the way to the target", trap)
    if n == 2:
        gap, w = 700.0, 900.0
        pair = [box(*(p + s * (gap + w) / 2 * side), w, 500, heading + 90) for s in (-1, 1)]
        return make("II", "two closely spaced obstacles (700 mm apart) across the way", *pair)
    if n == 3:
        wall = box(*(p + 600 * side), 2000, 200, heading)
        block = box(*(p + 1000 * ahead + 250 * side), 400, 900, heading)
        return make("III", "a wall along the route ending in a block: a sudden change of "
                    "shape", wall, block)
    if n == 4:
        gap, t = 900.0, 200.0
        walls = [box(*(p + s * (gap + t) / 2 * side), 2400, t, heading) for s in (-1, 1)]
        return make("IV", "a narrow corridor (900 mm wide) along the route", *walls)
    raise FDESValueError(f"case: expected 1, 2, 3 or 4, got {n!r}")


def case(chapter: int, n: int, params: LabParams = LAB) -> Case:
    """The case ``n`` of Chapter 3 or 5 in the lab ``params``."""
    if chapter not in (3, 5):
        raise FDESValueError(f"chapter: expected 3 or 5, got {chapter!r}")
    return ch3_case(n, params) if chapter == 3 else ch5_case(n, params)
