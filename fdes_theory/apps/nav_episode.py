"""One navigation episode of Chapter 3 or 5 in the simulator, and the metrics of §5.5.

Each decision cycle the robot reads its sonar ring and its odometry, updates
its subgoals, lets a *controller* weigh the motor schemas into a heading, and
drives for one cycle t_p with the velocity law of §3.4.2 / §5.5 (Ω = κθ,
v = 180 − |Ω|, both scaled by O_a·C_a for the FDES-based coordinators).
Everything is seeded: the same case, controller and seed give the same
trajectory to the last digit.
"""

from __future__ import annotations

import functools
import math
import os
from dataclasses import dataclass, field

import numpy as np

from ..errors import FDESValueError
from ..sim.metrics import episode_metrics
from ..sim.planner import Subgoals
from ..sim.robot import _checked_pose
from ..sim.world import World
from . import fuzzy_schemas as fs
from . import navigation as nav
from .cases import Case, case
from .cases import route as planned_route

__all__ = ["CH3_CONTROLLERS", "Ch3Controller", "Ch5Controller", "Episode", "controller", "episodes",
           "max_time_s", "run_episode", "table_5_1", "table_rows"]

SUBGOAL_RADIUS_MM = 400.0
_INF = float("inf")
CH3_CONTROLLERS = {"schema": 1, "unmodulated": 2, "fuzzy": 3}


def max_time_s(default: float = 300.0) -> float:
    """Robot-time limit of an episode; ``FDES_QUICK=1`` (set by the tests) shortens it."""
    return 20.0 if os.environ.get("FDES_QUICK") else default


@dataclass(frozen=True)
class Ch5Controller:
    """A Chapter 5 coordinator: ``unmodulated``, ``des``, ``arbitration`` or ``fdes``."""

    name: str
    params: nav.NavParams = nav.CH5
    modulate: bool = True     # False: drive as if O_a·C_a = 1 (Fig. 5.13a)
    trace: bool = False       # True: run_episode records explain() for every cycle
    coord: object = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "coord", nav.coordinator(self.name, self.params))

    def start(self):
        return nav.start(self.coord)

    def _situation(self, est, nearest, second, points, ranges):
        """The schemas' headings (∠V1, ∠V2, ∠V3) and the readings z_ij of one cycle."""
        if self.params.detect_mm != _INF:
            points = nav.detected(points, est, self.params)
        angles, d1, d2 = nav._situation(est, nearest, second, points)
        return angles, nav._readings(angles, float(ranges.min()), d1, d2)

    def decide(self, memory, est, nearest, second, points, ranges):
        angles, z = self._situation(est, nearest, second, points, ranges)
        beta, oc, memory, d = nav.step(self.coord, memory, angles, z)
        winner = -1 if d is None else d.winner
        oc = oc if self.modulate else 1.0
        heading = nav._heading(beta, angles) if beta.any() else None
        return heading, oc, memory, beta, winner

    def explain(self, memory, est, nearest, second, points, ranges):
        """Why this cycle's decision (``decide``'s inputs): a
        :class:`~fdes_theory.explain.DecisionExplanation`, None when unmodulated."""
        if self.coord is None:
            return None
        from ..explain import explain_decision

        angles, z = self._situation(est, nearest, second, points, ranges)
        return explain_decision(self.coord, memory, z, np.array(angles))


@dataclass(frozen=True)
class Ch3Controller:
    """A Chapter 3 method: ``schema`` (1), ``unmodulated`` (2) or ``fuzzy`` (3), §3.4.2."""

    name: str
    params: fs.Ch3Params = fs.CH3_PARAMS

    def start(self):
        return None

    def decide(self, memory, est, nearest, second, points, ranges):
        args = (est[:2], est[2], nearest, second, points)
        weights = fs.METHODS[CH3_CONTROLLERS[self.name]](*args, params=self.params)
        v = (weights[:, None] * fs.motor_schemas(*args)).sum(axis=0)
        heading = None if not v.any() else math.degrees(math.atan2(float(v[1]), float(v[0])))
        return heading, 1.0, None, weights, -1


def controller(chapter: int, name: str, *, trace: bool = False):
    """The controller ``name`` of Chapter 3 or 5; ``trace`` (Chapter 5) records explanations."""
    names = CH3_CONTROLLERS if chapter == 3 else nav.COORDINATORS
    if name not in names:
        raise FDESValueError(f"coordinator: chapter {chapter} has {', '.join(names)}; "
                             f"got {name!r}")
    return Ch3Controller(name) if chapter == 3 else Ch5Controller(name, trace=trace)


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
    trace: list = field(default_factory=list)         # explanations, with trace=True

    def arrays(self) -> dict:
        """The log as numpy arrays."""
        names = ("time_s", "pose", "estimate", "beta", "oc", "omega", "v", "t_p", "clearance",
                 "winner")
        return {k: np.asarray(getattr(self, k)) for k in names}


@functools.lru_cache(maxsize=16)
def _cached_route(known):
    r = planned_route(known)
    r.flags.writeable = False
    return r


def _planned(known):
    """``cases.route(known)``: planned once per map (a Map is frozen, the planner a pure
    function of it), a fresh copy for every episode."""
    try:
        return _cached_route(known).copy()
    except TypeError:  # pragma: no cover - an unhashable map
        return planned_route(known)


def run_episode(scenario: Case, ctl, seed: int, *, time_limit_s: float | None = None,
                robot=None, velocity=nav.CH5, route=None, pose=None) -> Episode:
    """Run one episode and return its log with ``metrics`` filled in.

    Parameters
    ----------
    scenario
        A :class:`~fdes_theory.apps.cases.Case` (see :func:`~fdes_theory.apps.cases.case`).
    ctl
        A controller from :func:`controller`.
    seed
        Seeds the sensor and odometry noise.
    route
        The subgoals (K, 2); default :func:`~fdes_theory.apps.cases.route` of
        ``scenario.known`` (the lab's start and goal).
    pose
        Where the robot believes it is: a callable ``pose(world, goals)`` returning
        ``(x, y, θ)``, called once per decision cycle before the subgoals are updated
        (it may also change ``goals.radius_mm``); default ``world.odometry()``. See
        :mod:`fdes_theory.apps.localization` (§5.8).
    """
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise FDESValueError(f"seed: expected a whole number ≥ 0, got {seed!r}")
    limit = max_time_s() if time_limit_s is None else time_limit_s
    route = _planned(scenario.known) if route is None else route
    world = World(scenario.world, scenario.start, seed=int(seed), robot=robot)
    goals = Subgoals(route, SUBGOAL_RADIUS_MM)
    memory = ctl.start()
    ep = Episode(scenario.name, ctl.name, int(seed), route)
    moving = []         # where the moving obstacles were at each cycle, for the clearances
    while world.time_s < limit:
        est = world.odometry() if pose is None else pose(world, goals)
        nearest, second = goals.update(est[:2])
        if goals.done:
            ep.reached = True
            break
        # world.sonar() and world.sonar_points(ranges, est), with one trigonometry
        ranges, points = world._sonar(_checked_pose(est))
        if getattr(ctl, "trace", False):  # "why did this behaviour win at cycle k?"
            ep.trace.append(ctl.explain(memory, est, nearest, second, points, ranges))
        heading, oc, memory, beta, winner = ctl.decide(memory, est, nearest, second, points,
                                                       ranges)
        err = 0.0 if heading is None else heading - est[2]
        v, omega, t_p = nav.velocity_command(err, oc, velocity)
        ep.time_s.append(world.time_s)
        ep.pose.append(world.pose)
        ep.estimate.append(est)
        ep.beta.append(np.asarray(beta, float))
        ep.oc.append(oc)
        ep.omega.append(omega)
        ep.v.append(v)
        ep.t_p.append(t_p)
        if world.map.moving:
            moving.append(world.moving_positions)
        ep.winner.append(winner)
        world.step(v, omega, t_p)
    # D_obs(k) of every cycle at once: world.clearance() at each logged pose, the same numbers
    if ep.pose:
        ep.clearance = world.clearances(ep.pose, moving if moving else None).tolist()
    ep.collisions = world.collisions
    a = ep.arrays()
    ep.metrics = episode_metrics(a["pose"][:, :2], a["omega"], a["t_p"], a["clearance"],
                                 ep.collisions, ep.reached, world.time_s)
    return ep


def run(chapter: int, n: int, name: str, seed: int, **kw) -> Episode:
    """Shorthand: ``run(5, 1, "fdes", 0)`` runs Chapter 5's Case I with the FDES coordinator."""
    return run_episode(case(chapter, n), controller(chapter, name), seed, **kw)


def _episode_task(task) -> Episode:
    """One episode of a sweep: ``(chapter, case, coordinator, seed, time_limit_s)``."""
    chapter, n, name, seed, limit = task
    return run(chapter, n, name, seed, time_limit_s=limit)


def episodes(chapter: int, keys, seeds, *, time_limit_s: float | None = None,
             workers: int | None = None, scheduler: str | None = None,
             progress: bool = False, label: str = "episodes") -> dict:
    """``{(case, coordinator): [Episode per seed]}`` for every key, run in parallel.

    The episodes run through :func:`fdes_theory.sweep.sweep` on ``workers`` local
    processes (default: every core) or the Dask cluster at ``scheduler``; each
    carries its own seed, so the result does not depend on where it ran.
    """
    from ..sweep import sweep

    keys, seeds = list(keys), list(seeds)
    limit = max_time_s() if time_limit_s is None else time_limit_s
    tasks = [(chapter, n, name, s, limit) for n, name in keys for s in seeds]
    eps = sweep(_episode_task, tasks, workers=workers, scheduler=scheduler, progress=progress,
                label=label)
    k = len(seeds)
    return {key: eps[i * k:(i + 1) * k] for i, key in enumerate(keys)}


def table_5_1(trials: int, seed: int = 0, *, time_limit_s: float | None = None,
              workers: int | None = 1, scheduler: str | None = None,
              progress: bool = False) -> list[dict]:
    """Table 5.1 over ``trials`` seeded episodes per case and coordinator (seeds seed…).

    The episodes run through :func:`fdes_theory.sweep.sweep`: ``workers``
    local processes (default 1: this process; None: every core) or the Dask
    cluster at ``scheduler``. Every episode carries its own seed, so the
    table is the same whatever runs it.
    """
    if isinstance(trials, bool) or not isinstance(trials, int) or trials < 1:
        raise FDESValueError(f"trials: expected a whole number ≥ 1, got {trials!r}")
    keys = [(n, name) for n in (1, 2, 3) for name in nav.COORDINATORS]
    return table_rows(episodes(5, keys, range(seed, seed + trials), time_limit_s=time_limit_s,
                               workers=workers, scheduler=scheduler, progress=progress,
                               label="table-5.1"))


def table_rows(episodes: dict) -> list[dict]:
    """One row per (case, coordinator) key of ``episodes`` (lists of :class:`Episode`).

    Success rate, mean collisions, and the means of the other metrics over the
    episodes that reached the goal (NaN when none did).
    """
    rows = []
    for eps in episodes.values():
        m = [e.metrics for e in eps]
        ok = [x for x in m if x["reached"]]
        row = {"case": eps[0].case, "coordinator": eps[0].coordinator, "trials": len(eps),
               "success_rate": len(ok) / len(eps),
               "collisions_mean": float(np.mean([x["COL"] for x in m]))}
        for key in ("D_obs_mm", "D_tra_mm", "t_nav_ms", "dv_deg_s2", "R_cur_mm"):
            row[key] = float(np.mean([x[key] for x in ok])) if ok else float("nan")
        rows.append(row)
    return rows
