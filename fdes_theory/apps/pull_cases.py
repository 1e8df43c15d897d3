"""The task environments of §6.5 (Fig. 6.6 is lost): Cases I–III of the box-pulling robot.

One small room (8 m × 8 m: "the environment used in the experiment is
relatively small", §6.5) with the same start, box and goal in every case.
The box lies in the opposite direction to the goal (Case I's description),
its anchor turned 30° away from the robot so that the robot has to swirl
round the box to line up with it.

- Case I: two obstacles move across the box-to-goal path (at p1 and p2);
- Case II: one obstacle moves across the start-to-box path, one across the
  box-to-goal path;
- Case III: a stationary obstacle between the start and the box (Table 6.2).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..errors import FDESValueError
from ..sim.geometry import hypot
from ..sim.planner import plan, thin
from ..sim.world import Map, MovingObstacle, box

__all__ = ["BOX_POSE", "GOAL", "PullCase", "START", "pull_case", "route"]

ROOM = (8000.0, 8000.0)
START = (4800.0, 3000.0, 180.0)        # facing the box
BOX_POSE = (2300.0, 3000.0, 150.0)     # its anchor faces 150 + 180 = −30°
GOAL = (5800.0, 5800.0)
CLEARANCE_MM = 450.0
SUBGOAL_SPACING_MM = 1000.0


@dataclass(frozen=True)
class PullCase:
    """One environment: the known map, the world, the start, the box and the goal."""

    name: str
    description: str
    known: Map
    world: Map
    start: tuple = START
    box_pose: tuple = BOX_POSE
    goal: tuple = GOAL


def _crossing(a, b, frac, amplitude, speed, delay=0.0):
    """An obstacle going back and forth across the segment a→b at fraction ``frac``."""
    a, b = np.asarray(a[:2], float), np.asarray(b[:2], float)
    p = a + frac * (b - a)
    d = (b - a) / hypot(*(b - a))
    n = np.array([-d[1], d[0]])
    ends = (tuple(p + amplitude * n), tuple(p - amplitude * n))
    return MovingObstacle(box(0, 0, 400, 400), ends, speed, mode="pingpong",
                          start_delay_s=delay)


@lru_cache(maxsize=16)
def _route(known: Map, box_xy: tuple, goal: tuple) -> np.ndarray:
    r = thin(plan(known, box_xy, goal, CLEARANCE_MM), SUBGOAL_SPACING_MM)
    # In an open room the plan is one straight leg; subgoals every SUBGOAL_SPACING_MM
    # along it keep "distance to the nearest subgoal" (z11) in its range, as in §3.2.
    pts = np.vstack([box_xy, r])
    along = np.concatenate([[0.0], np.cumsum(hypot(*np.diff(pts, axis=0).T))])
    s = np.arange(SUBGOAL_SPACING_MM, along[-1], SUBGOAL_SPACING_MM)
    dense = np.column_stack([np.interp(s, along, pts[:, 0]), np.interp(s, along, pts[:, 1])])
    out = np.vstack([dense, r[-1:]]) if len(dense) else r[-1:].copy()
    out.setflags(write=False)
    return out


def route(scenario: PullCase | int = 1) -> np.ndarray:
    """The planned subgoals from the box to the goal on the case's known map (read-only).

    Examples
    --------
    >>> r = route(1)
    >>> r[-1].tolist() == list(GOAL), np.hypot(*np.diff(r, axis=0).T).round().tolist()
    (True, [1000.0, 1000.0, 1000.0, 482.0])
    """
    c = pull_case(scenario) if isinstance(scenario, int) else scenario
    return _route(c.known, tuple(c.box_pose[:2]), tuple(c.goal))


def pull_case(n: int) -> PullCase:
    """Case ``n`` (1, 2 or 3) of §6.5.

    Examples
    --------
    >>> [(pull_case(k).name, len(pull_case(k).world.moving)) for k in (1, 2, 3)]
    [('I', 2), ('II', 2), ('III', 0)]
    """
    known = Map(*ROOM)
    if n == 1:
        movers = (_crossing(BOX_POSE, GOAL, 0.4, 1100, 250), _crossing(BOX_POSE, GOAL, 0.75,
                                                                        1100, 250, delay=5.0))
        return PullCase("I", "two obstacles moving across the box-to-goal path", known,
                        Map(*ROOM, moving=movers))
    if n == 2:
        movers = (_crossing(START, BOX_POSE, 0.5, 1300, 150),
                  _crossing(BOX_POSE, GOAL, 0.6, 1100, 250))
        return PullCase("II", "one obstacle moving across the start-to-box path, one across "
                        "the box-to-goal path", known, Map(*ROOM, moving=movers))
    if n == 3:
        p = np.asarray(START[:2]) + 0.45 * (np.asarray(BOX_POSE[:2]) - START[:2])
        # 250 mm off the line of sight: the camera sees past it, the robot's body does not
        return PullCase("III", "a stationary obstacle between the start and the box", known,
                        Map(*ROOM, obstacles=(box(p[0], p[1] + 250, 400, 400),)))
    raise FDESValueError(f"case: expected 1, 2 or 3, got {n!r}")
