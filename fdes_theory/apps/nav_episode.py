"""One navigation episode of Chapter 5 in the simulator, and the metrics of §5.5.

Each decision cycle the robot reads its sonar ring and its odometry, updates
its subgoals, forms the three schemas, lets the coordinator weigh them, and
drives with the velocity law of §5.5 for one cycle t_p. Everything is seeded:
the same case, coordinator and seed give the same trajectory to the last digit.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

import numpy as np

from ..errors import FDESValueError
from ..sim.metrics import episode_metrics
from ..sim.planner import Subgoals
from ..sim.world import World
from . import navigation as nav
from .cases import Case, ch5_case
from .cases import route as planned_route

__all__ = ["Episode", "max_time_s", "run_episode"]

SUBGOAL_RADIUS_MM = 400.0


def max_time_s(default: float = 300.0) -> float:
    """Robot-time limit of an episode; ``FDES_QUICK=1`` (set by the tests) shortens it."""
    return 20.0 if os.environ.get("FDES_QUICK") else default


@dataclass
class Episode:
    """The log of one episode: one row per decision cycle."""

    case: str
    coordinator: str
    seed: int
    route: np.ndarray
    time_s: list = field(default_factory=list)
    pose: list = field(default_factory=list)          # true (x, y, θ)
    estimate: list = field(default_factory=list)      # odometry (x, y, θ)
    beta: list = field(default_factory=list)
    oc: list = field(default_factory=list)            # O_a · C_a
    omega: list = field(default_factory=list)
    v: list = field(default_factory=list)
    t_p: list = field(default_factory=list)
    clearance: list = field(default_factory=list)
    winner: list = field(default_factory=list)
    collisions: int = 0
    reached: bool = False
    metrics: dict = field(default_factory=dict)

    def arrays(self) -> dict:
        """The log as numpy arrays."""
        names = ("time_s", "pose", "estimate", "beta", "oc", "omega", "v", "t_p", "clearance",
                 "winner")
        return {k: np.asarray(getattr(self, k)) for k in names}


def run_episode(case: Case | int, coordinator: str, seed: int, *,
                params: nav.NavParams = nav.CH5, time_limit_s: float | None = None,
                robot=None) -> Episode:
    """Run one episode and return its log with ``metrics`` filled in.

    Parameters
    ----------
    case
        A :class:`~fdes_theory.apps.cases.Case` or the number of a Chapter 5 case.
    coordinator
        One of ``"unmodulated"``, ``"des"``, ``"arbitration"``, ``"fdes"``.
    seed
        Seeds the sensor and odometry noise.
    """
    case = ch5_case(case) if isinstance(case, int) else case
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise FDESValueError(f"seed: expected a whole number ≥ 0, got {seed!r}")
    coord = nav.coordinator(coordinator, params)
    limit = max_time_s() if time_limit_s is None else time_limit_s
    route = planned_route(case.known)
    world = World(case.world, case.start, seed=int(seed), robot=robot)
    goals = Subgoals(route, SUBGOAL_RADIUS_MM)
    memory = nav.start(coord)
    ep = Episode(case.name, coordinator, int(seed), route)
    while world.time_s < limit:
        est = world.odometry()
        nearest, second = goals.update(est[:2])
        if goals.done:
            ep.reached = True
            break
        ranges = world.sonar()
        s = nav.schemas(est, nearest, second, world.sonar_points(ranges, est))
        d1 = float(np.hypot(*(np.asarray(nearest) - est[:2])))
        d2 = float(np.hypot(*(np.asarray(second) - est[:2])))
        z = nav.inputs(s, float(ranges.min()), d1, d2)
        beta, oc, memory, decision = nav.step(coord, memory, s, z)
        err = nav.heading(beta, s) - est[2] if np.any(beta) else 0.0
        v, omega, t_p = nav.velocity_command(err, oc, params)
        ep.time_s.append(world.time_s)
        ep.pose.append(world.pose)
        ep.estimate.append(est)
        ep.beta.append(np.asarray(beta, float))
        ep.oc.append(oc)
        ep.omega.append(omega)
        ep.v.append(v)
        ep.t_p.append(t_p)
        ep.clearance.append(world.clearance())
        ep.winner.append(-1 if decision is None else decision.winner)
        world.step(v, omega, t_p)
    ep.collisions = world.collisions
    a = ep.arrays()
    ep.metrics = episode_metrics(a["pose"][:, :2], a["omega"], a["t_p"], a["clearance"],
                                 ep.collisions, ep.reached, world.time_s)
    return ep

