"""A small deterministic 2-D simulator of a Pioneer 3-AT in the thesis's lab.

- :mod:`~fdes_theory.sim.world`: polygons, maps, moving obstacles and the
  pymunk :class:`World` (true pose, collisions, sonar, odometry, clearance);
- :mod:`~fdes_theory.sim.robot`: the robot's spec and its sensor models;
- :mod:`~fdes_theory.sim.planner`: configuration space, Voronoi roadmap, A*
  and subgoal tracking (§3.2, §5.2);
- :mod:`~fdes_theory.sim.metrics`: the navigation measures of §5.5;
- :mod:`~fdes_theory.sim.pulling`: Chapter 6's box, anchor, tow rope and
  bearing camera (:class:`~fdes_theory.sim.pulling.PullingWorld`);
- :mod:`~fdes_theory.sim.raycast`: every sonar ray of a cycle cast at once
  (chipmunk's polygon query, vectorised or compiled);
- :mod:`~fdes_theory.sim.geometry`: the plane geometry underneath.

Nothing in a simulation loop calls numpy's CPU-dispatched functions (its SIMD sin,
arctan2, hypot, power, dot, ...): the same seed gives the same trajectory on any
x86-64 CPU with AVX2 and FMA (``tests/sim/test_cpu_independence.py``).

Units: millimetres, seconds, degrees.
"""

from .metrics import episode_metrics
from .planner import Subgoals, plan, roadmap
from .pulling import BearingCameraSpec, BoxSpec, PullingWorld
from .robot import RobotSpec
from .world import Map, MovingObstacle, Polygon, World, box, u_shape

__all__ = [
    "BoxSpec",
    "BearingCameraSpec",
    "Map",
    "MovingObstacle",
    "Polygon",
    "PullingWorld",
    "RobotSpec",
    "Subgoals",
    "World",
    "box",
    "episode_metrics",
    "plan",
    "roadmap",
    "u_shape",
]
