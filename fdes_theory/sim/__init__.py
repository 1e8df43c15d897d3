"""A small deterministic 2-D simulator of a Pioneer 3-AT in the thesis's lab.

- :mod:`~fdes_theory.sim.world`: polygons, maps, moving obstacles and the
  pymunk :class:`World` (true pose, collisions, sonar, odometry, clearance);
- :mod:`~fdes_theory.sim.robot`: the robot's spec and its sensor models;
- :mod:`~fdes_theory.sim.planner`: configuration space, Voronoi roadmap, A*
  and subgoal tracking (§3.2, §5.2);
- :mod:`~fdes_theory.sim.metrics`: the navigation measures of §5.5;
- :mod:`~fdes_theory.sim.pulling`: Chapter 6's box, anchor, tow rope and
  bearing camera (:class:`~fdes_theory.sim.pulling.PullingWorld`);
- :mod:`~fdes_theory.sim.geometry`: the plane geometry underneath.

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
