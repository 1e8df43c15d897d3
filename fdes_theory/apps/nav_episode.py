"""One navigation episode of Chapter 3 or 5 in the simulator, and the metrics of §5.5.

Each decision cycle the robot reads its sonar ring and its odometry, updates
its subgoals, lets a *controller* weigh the motor schemas into a heading, and
drives for one cycle t_p with the velocity law of §3.4.2 / §5.5 (Ω = κθ,
v = 180 − |Ω|, both scaled by O_a·C_a for the FDES-based coordinators).
Everything is seeded: the same case, controller and seed give the same
trajectory to the last digit.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np

from .._compiled import compiled_module
from ..errors import FDESValueError
from ..sim.metrics import episode_metrics
from ..sim.planner import Subgoals
from ..sim.robot import _checked_pose
from ..sim.world import World
from . import fuzzy_schemas as fs
from . import navigation as nav
from .cases import Case, case, route_between

__all__ = ["CH3_CONTROLLERS", "Ch3Controller", "Ch5Controller", "Episode", "controller", "episodes",
           "case_time_limit_s", "max_time_s", "run_episode", "summarise", "table_5_1", "table_rows"]

SUBGOAL_RADIUS_MM = 400.0      # Chapter 3's subgoal radius (Chapter 5: NavParams)
CH3_SUBGOAL_PICK = "nearest"    # §3.2: "the nearest subgoal ... with respect to current robot's …"
CH3_TIME_LIMIT_S = 120.0        # Chapter 3 prints no times: a fixed limit for every case
MOVING_TIME_LIMIT_S = 120.0     # the moving obstacle of §5.7 (no row in Table 5.1)
QUICK_TIME_LIMIT_S = 20.0       # FDES_QUICK=1: every episode this short
_INF = float("inf")
CH3_CONTROLLERS = {"schema": 1, "unmodulated": 2, "fuzzy": 3}

#: Table 5.1's longest successful t_nav per case, s (Case I: FDES 81.930; Case II: DES
#: 153.441; Case III: FDES 86.598): the time limit is a multiple of it (NavParams).
LONGEST_SUCCESS_S = {"I": 81.930, "II": 153.441, "III": 86.598}


def max_time_s(default: float = 300.0) -> float:
    """Robot-time limit of an episode; ``FDES_QUICK=1`` (set by the tests) shortens it."""
    return QUICK_TIME_LIMIT_S if os.environ.get("FDES_QUICK") else default


def case_time_limit_s(scenario: Case, params: nav.NavParams = nav.CH5) -> float:
    """The time limit of a Chapter 5 case: ``time_limit_factor`` × the case's longest
    successful t_nav in Table 5.1 (:data:`LONGEST_SUCCESS_S`); the moving obstacle of
    §5.7, which has no row, gets :data:`MOVING_TIME_LIMIT_S`. ``FDES_QUICK`` shortens it.

    Examples
    --------
    >>> from fdes_theory.apps.cases import ch5_case
    >>> round(case_time_limit_s(ch5_case(2)) if not os.environ.get("FDES_QUICK") else 306.882, 3)
    306.882
    """
    base = LONGEST_SUCCESS_S.get(scenario.name)
    return max_time_s(MOVING_TIME_LIMIT_S if base is None else params.time_limit_factor * base)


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

    def _situation(self, est, nearest, second, points, sensed):
        """The schemas' headings (∠V1, ∠V2, ∠V3) and the readings z_ij of one cycle.

        ``sensed`` is ``(ranges, distances)``: the raw sonar ranges (an array) and the
        distances from the robot's position to where each reading ends
        (:func:`nav.reading_distances`, a list); z₁₁ is the least of one or the other
        (``params.obstacle_origin``)."""
        params = self.params
        if params.detect_mm != _INF:
            points = nav.detected(points, est, params)
        angles, d1, d2 = nav._situation(est, nearest, second, points)
        ranges, dist = sensed
        z11 = min(dist) if params.obstacle_origin == "robot" else float(ranges.min())
        return angles, nav._readings(angles, z11, d1, d2)

    def decide(self, memory, est, nearest, second, points, sensed):
        angles, z = self._situation(est, nearest, second, points, sensed)
        beta, oc, memory, winner = nav.step(self.coord, memory, angles, z)
        oc = oc if self.modulate else 1.0
        b = beta.tolist()
        heading = nav._heading(b, angles) if any(b) else None
        return heading, oc, memory, beta, winner

    def explain(self, memory, est, nearest, second, points, sensed):
        """Why this cycle's decision (``decide``'s inputs): a
        :class:`~fdes_theory.explain.DecisionExplanation`, None when unmodulated."""
        if self.coord is None:
            return None
        from ..explain import explain_decision

        angles, z = self._situation(est, nearest, second, points, sensed)
        return explain_decision(self.coord, nav.memory_state(self.coord, memory), z,
                                np.array(angles))


@dataclass(frozen=True)
class Ch3Controller:
    """A Chapter 3 method: ``schema`` (1), ``unmodulated`` (2) or ``fuzzy`` (3), §3.4.2."""

    name: str
    params: fs.Ch3Params = fs.CH3_PARAMS

    def start(self):
        return None

    def decide(self, memory, est, nearest, second, points, sensed):
        # memory: wall-follow's side of the cycle before (Ch3Params.wall_follow_keep_deg)
        args = (est[:2], est[2], nearest, second, points)
        weights = fs.METHODS[CH3_CONTROLLERS[self.name]](*args, params=self.params)
        schemas = fs.motor_schemas(*args, side=memory, keep_deg=self.params.wall_follow_keep_deg)
        v = (weights[:, None] * schemas).sum(axis=0)
        heading = None if not v.any() else math.degrees(math.atan2(float(v[1]), float(v[0])))
        return heading, 1.0, fs.wall_side(schemas[2], schemas[3]), weights, -1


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
    clearance: list = field(default_factory=list)     # true body clearance, mm
    d_obs: list = field(default_factory=list)         # nearest reading from the centre, mm
    radius: list = field(default_factory=list)        # the subgoals' radius, mm
    winner: list = field(default_factory=list)
    collisions: int = 0
    reached: bool = False
    metrics: dict = field(default_factory=dict)
    trace: list = field(default_factory=list)         # explanations, with trace=True

    def arrays(self) -> dict:
        """The log as numpy arrays."""
        names = ("time_s", "pose", "estimate", "beta", "oc", "omega", "v", "t_p", "clearance",
                 "d_obs", "radius", "winner")
        return {k: np.asarray(getattr(self, k)) for k in names}


def _subgoal_settings(ctl):
    """(pick, radius mode, radius at the start, growth per mm) of a controller's chapter."""
    p = getattr(ctl, "params", None)
    if isinstance(p, nav.NavParams):
        slope = p.radius_slope if p.subgoal_radius == "growing" else 0.0
        return p.subgoal_pick, p.subgoal_radius_mm, slope
    return CH3_SUBGOAL_PICK, SUBGOAL_RADIUS_MM, 0.0


class _Compiled:
    """A Chapter 5 controller's decision cycle, subgoals to velocity command, as one compiled
    call (:mod:`fdes_theory.apps._nav_kernel`) with its constants and work arrays; call it
    with the pose estimate, the Subgoals (updated as ``update`` does) and the packed memory
    (updated in place): it returns the true pose, B̂'s index (−2: the goal is reached;
    −1: the packed decision declined, decide in Python on ``ranges`` and ``points``) and
    ``out`` as a list (v, Ω, t_p, O_a·C_a, β₁, β₂, β₃, D_obs, the number of echo points,
    the index of the first subgoal not reached, of the nearest and of the second
    nearest)."""

    def __init__(self, module, ctl, world, velocity, goals):
        p, lay = ctl.params, ctl.coord._layout
        (mx, my, ux, uy, hx, hy), sonar, self.dead = world._sonar_constants()
        options = [p.obstacle_origin == "robot", ctl.modulate, velocity.kappa,
                   velocity.v_max_mm_s, velocity.t_p_s, velocity.t_p_min_s,
                   p.subgoal_pick == "nearest"]
        (edges, segment, called, step_rows, step_q, form_rows, form_matrix, n_terms, any_l,
         priorities, limits, levels, divisors, n, m, per, ev, flags) = lay.kernel_constants
        self.floats, self.ints = module.pack(
            dict(mx=mx, my=my, ux=ux, uy=uy, hx=hx, hy=hy, sonar=sonar,
                 mounts=np.array(nav._mount_lists(world.robot)), options=options,
                 route=goals._route, edges=edges, segment=segment, step_q=step_q,
                 form_matrix=form_matrix, limits=limits, levels=levels, divisors=divisors),
            dict(called=called, step_rows=step_rows, form_rows=form_rows, priorities=priorities,
                 scalars=[n_terms, any_l, n, m, per, ev, flags]))
        s = world.robot.n_sonars
        # work_size and work_views in Python (called once an episode: nothing to compile)
        self.work = np.empty(module.work_size.py_func(s))
        _, self.ranges, self.points, self.out = module.work_views.py_func(self.work, s)
        self.gauss, self.u = np.empty(s), np.empty((3, s))
        self.kernel, self.world = module.kernel, world
        self.normal, self.uniform = world._rng["sonar"].standard_normal, world._rng["sonar"].random

    def __call__(self, est, goals, memory):
        world, gauss, u = self.world, self.gauss, self.u
        self.normal(out=gauss)              # World._sonar's draws, from its stream
        self.uniform(out=u)
        true = world.pose
        winner = self.kernel(world._scene_planes().data, true[0], true[1], true[2], est[0],
                             est[1], est[2], goals._next, float(goals.radius_mm), gauss, u,
                             self.dead, memory, self.floats, self.ints, self.work)
        values = self.out.tolist()
        goals._next = int(values[9])
        return true, winner, values


def _compiled(ctl, world, velocity, goals):
    """:class:`_Compiled` for ``ctl``, or None: without numba (or with ``FDES_NUMBA=0``),
    for Chapter 3's methods, unmodulated summation, tracing, a detection radius, or a
    coordinator whose packed form is not Chapter 5's (three behaviours of three sensors,
    every automaton with an L and a W, no membership function called one by one)."""
    if not isinstance(ctl, Ch5Controller) or ctl.coord is None or ctl.trace:
        return None
    lay = getattr(ctl.coord, "_layout", None)
    if (lay is None or lay.called_functions or (lay.m, lay.per) != (3, 3) or not lay.equal_counts
            or lay.has_L is not True or lay.has_W is not True
            or not (lay.behaviors_have_L and lay.behaviors_have_W)
            or ctl.params.detect_mm != _INF or not isinstance(velocity, nav.NavParams)
            or type(goals) is not Subgoals):
        return None
    module = _NAV_KERNEL[0] if _NAV_KERNEL else _load_nav_kernel()
    return None if module is None else _Compiled(module, ctl, world, velocity, goals)


_NAV_KERNEL = []  # [the compiled cycle's module, or None] once looked up


def _load_nav_kernel():
    """:mod:`fdes_theory.apps._nav_kernel`, or None without numba (or with ``FDES_NUMBA=0``)."""
    _NAV_KERNEL[:] = [compiled_module("apps._nav_kernel")]
    return _NAV_KERNEL[0]


#: The fields of an Episode that run_episode logs once per cycle, in its order.
_ROW = ("time_s", "pose", "estimate", "beta", "oc", "omega", "v", "t_p", "d_obs", "radius",
        "winner")


def run_episode(scenario: Case, ctl, seed: int, *, time_limit_s: float | None = None,
                robot=None, velocity=None, route=None, pose=None) -> Episode:
    """Run one episode and return its log with ``metrics`` filled in.

    Parameters
    ----------
    scenario
        A :class:`~fdes_theory.apps.cases.Case` (see :func:`~fdes_theory.apps.cases.case`).
    ctl
        A controller from :func:`controller`.
    seed
        Seeds the sensor and odometry noise.
    time_limit_s
        Robot time after which the episode fails; default: Chapter 5's
        :func:`case_time_limit_s`, Chapter 3's :data:`CH3_TIME_LIMIT_S`.
    velocity
        The velocity law's parameters (default: the controller's NavParams, else CH5).
    route
        The subgoals (K, 2); default :func:`~fdes_theory.apps.cases.route_between` the
        scenario's start and goal on ``scenario.known``.
    pose
        Where the robot believes it is: a callable ``pose(world, goals)`` returning
        ``(x, y, θ)``, called once per decision cycle before the subgoals are updated
        (it may also change ``goals.radius_mm``); default ``world.odometry()``. See
        :mod:`fdes_theory.apps.localization` (§5.8).

    Notes
    -----
    The subgoals are the remaining route vertices; V₂ heads for the nearest, V₁ for the
    second nearest (§3.2, §5.2; ``NavParams.subgoal_pick``). With
    ``NavParams.subgoal_radius = "growing"`` the radius grows with the odometry's path
    length (§5.8, Fig. 5.17). ``D_obs_mm`` is the mean of the nearest sonar reading
    measured from the robot's position (what the robot senses, eq. 3.3's origin);
    ``D_obs_body_mm`` the mean true clearance of the body, which only the simulator knows.

    Where numba is installed, a Chapter 5 coordinator's cycle from the subgoals' update to
    the velocity command runs as one compiled call (:mod:`fdes_theory.apps._nav_kernel`);
    Chapter 3's methods, unmodulated summation, tracing, ``FDES_NUMBA=0`` or no numba run
    it in Python. Both give the same episode to the last bit.
    """
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise FDESValueError(f"seed: expected a whole number ≥ 0, got {seed!r}")
    params = getattr(ctl, "params", None)
    params = params if isinstance(params, nav.NavParams) else nav.CH5
    velocity = params if velocity is None else velocity
    if time_limit_s is not None:
        limit = time_limit_s
    elif isinstance(ctl, Ch3Controller):
        limit = max_time_s(CH3_TIME_LIMIT_S)
    else:
        limit = case_time_limit_s(scenario, params)
    route = (route_between(scenario.known, scenario.start, scenario.goal) if route is None
             else route)
    world = World(scenario.world, scenario.start, seed=int(seed), robot=robot)
    pick, radius0, slope = _subgoal_settings(ctl)
    if pose is not None:
        slope = 0.0     # a pose hook sets the radius itself (§5.8's modes)
    goals = Subgoals(route, radius0, pick=pick)
    memory = ctl.start()
    ep = Episode(scenario.name, ctl.name, int(seed), route)
    moving = []         # where the moving obstacles were at each cycle, for the clearances
    travelled, last = 0.0, None
    tracing, has_moving = getattr(ctl, "trace", False), bool(world.map.moving)
    rows = []           # one tuple per cycle, of the fields _ROW names
    mounts = nav._mount_lists(world.robot)
    fast = _compiled(ctl, world, velocity, goals)
    if fast is not None:        # the packed memory, if the start state packs
        s = nav._packed_memory(ctl.coord, memory)
        memory = memory if s is None else s
    while world.time_s < limit:
        est = world.odometry() if pose is None else pose(world, goals)
        if slope:       # §5.8: the radius of uncertainty grows with the distance travelled
            if last is not None:
                dx, dy = est[0] - last[0], est[1] - last[1]
                travelled += math.sqrt(dx * dx + dy * dy)
            last = est
            goals.radius_mm = radius0 + slope * travelled
        if fast is not None and type(memory) is np.ndarray:   # the cycle in one call
            true, winner, (v, omega, t_p, oc, *beta, d_obs, k, _, i, j) = fast(
                est if pose is None else _checked_pose(est), goals, memory)
            if winner >= 0:
                rows.append((world.time_s, true, est, beta, oc, omega, v, t_p, d_obs,
                             goals.radius_mm, winner))
                if has_moving:
                    moving.append(world.moving_positions)
                world.step(v, omega, t_p)
                continue
            if winner == -2:
                ep.reached = True
                break
            nearest, second = goals._route[int(i)].copy(), goals._route[int(j)].copy()
            ranges, points = fast.ranges.copy(), fast.points[:int(k)].copy()
        else:
            nearest, second = goals.update(est[:2])
            if goals.done:
                ep.reached = True
                break
            # world.sonar() and world.sonar_points(ranges, est), with one trigonometry (the
            # odometry is the world's own tuple of floats; a pose hook's answer is checked)
            ranges, points = world._sonar(est if pose is None else _checked_pose(est))
        dist = nav._reading_distances(mounts, ranges)    # reading_distances(), as a list
        sensed = (ranges, dist)
        if tracing:     # "why did this behaviour win at cycle k?"
            ep.trace.append(ctl.explain(memory, est, nearest, second, points, sensed))
        heading, oc, memory, beta, winner = ctl.decide(memory, est, nearest, second, points,
                                                       sensed)
        err = 0.0 if heading is None else heading - est[2]
        v, omega, t_p = nav.velocity_command(err, oc, velocity)
        rows.append((world.time_s, world.pose, est, np.asarray(beta, float), oc, omega, v, t_p,
                     min(dist), goals.radius_mm, winner))
        if has_moving:
            moving.append(world.moving_positions)
        world.step(v, omega, t_p)
    for name, values in zip(_ROW, zip(*rows), strict=False):   # none when no cycle ran
        setattr(ep, name, list(values))
    if ep.beta:                 # the compiled cycle logs β as a list
        ep.beta = list(np.array(ep.beta, dtype=float))
    ep.collisions = world.collisions
    if not ep.pose:
        raise FDESValueError("scenario: the robot starts at the goal; nothing to run")
    # the body's clearance of every cycle at once: world.clearance() at each logged pose
    poses = np.array(ep.pose)
    clearance = world.clearances(poses, np.array(moving) if moving else None)
    ep.clearance = clearance.tolist()
    ep.metrics = episode_metrics(poses[:, :2], np.array(ep.omega), np.array(ep.t_p),
                                 np.array(ep.d_obs), ep.collisions, ep.reached, world.time_s)
    ep.metrics["D_obs_body_mm"] = float(np.mean(clearance))
    return ep


def run(chapter: int, n: int, name: str, seed: int, **kw) -> Episode:
    """Shorthand: ``run(5, 1, "fdes", 0)`` runs Chapter 5's Case I with the FDES coordinator."""
    return run_episode(case(chapter, n), controller(chapter, name), seed, **kw)


def _episode_task(task) -> Episode:
    """One episode of a sweep: ``(chapter, case, coordinator, seed, time_limit_s[, params])``;
    ``params`` (a NavParams, Chapter 5) replaces the coordinator's parameter set."""
    chapter, n, name, seed, limit, *rest = task
    params = rest[0] if rest else None
    if params is None:
        return run(chapter, n, name, seed, time_limit_s=limit)
    return run_episode(case(chapter, n), Ch5Controller(name, params), seed, time_limit_s=limit)


def episodes(chapter: int, keys, seeds, *, time_limit_s: float | None = None,
             params: nav.NavParams | None = None, workers: int | None = None,
             scheduler: str | None = None, progress: bool = False,
             label: str = "episodes") -> dict:
    """``{(case, coordinator): [Episode per seed]}`` for every key, run in parallel.

    The episodes run through :func:`fdes_theory.sweep.sweep` on ``workers`` local
    processes (default: every core) or the Dask cluster at ``scheduler``; each
    carries its own seed, so the result does not depend on where it ran.
    ``time_limit_s`` None gives every case its own limit (:func:`run_episode`);
    ``params`` (Chapter 5) a parameter set other than CH5.
    """
    from ..sweep import sweep

    keys, seeds = list(keys), list(seeds)
    tasks = [(chapter, n, name, s, time_limit_s, params) for n, name in keys for s in seeds]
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
    table is the same whatever runs it. ``time_limit_s`` None: each case's own
    limit (:func:`case_time_limit_s`).
    """
    if isinstance(trials, bool) or not isinstance(trials, int) or trials < 1:
        raise FDESValueError(f"trials: expected a whole number ≥ 1, got {trials!r}")
    keys = [(n, name) for n in (1, 2, 3) for name in nav.COORDINATORS]
    return table_rows(episodes(5, keys, range(seed, seed + trials), time_limit_s=time_limit_s,
                               workers=workers, scheduler=scheduler, progress=progress,
                               label="table-5.1"))


#: The metrics of a row: means over the episodes that reached the goal.
ROW_METRICS = ("D_obs_mm", "D_obs_body_mm", "D_tra_mm", "t_nav_ms", "dv_deg_s2", "R_cur_mm")


def table_rows(episodes: dict) -> list[dict]:
    """One row per (case, coordinator) key of ``episodes`` (lists of :class:`Episode`).

    Returns
    -------
    list of dict
        ``case, coordinator, trials``; ``success_rate`` with its 95 % Wilson interval
        ``success_ci``; ``collisions_mean`` (contact episodes per trial, over all trials)
        with ``collisions_ci``; ``trials_with_collision`` (trials with at least one
        contact: the thesis counts collision events at points p₁, p₂); and for each of
        :data:`ROW_METRICS` the mean over the trials that reached the goal (NaN when none
        did) with its 95 % Student-t interval ``<metric>_ci``.

    Examples
    --------
    >>> ep = Episode("I", "fdes", 0, np.zeros((1, 2)), collisions=1, metrics={
    ...     "reached": True, "COL": 1, **{k: 1.0 for k in ROW_METRICS}})
    >>> row = table_rows({(1, "fdes"): [ep, ep]})[0]
    >>> row["trials_with_collision"], row["success_rate"], row["D_tra_mm"]
    (2, 1.0, 1.0)
    """
    return [summarise([{"case": e.case, "coordinator": e.coordinator, **e.metrics}
                       for e in eps]) for eps in episodes.values()]


def summarise(metrics: list[dict]) -> dict:
    """:func:`table_rows`' row of one cell from its trials' metrics (dicts with ``case``,
    ``coordinator``, ``reached``, ``COL`` and :data:`ROW_METRICS`), e.g. stored rows."""
    from ..stats import count_ci, mean_ci, wilson

    m = list(metrics)
    if not m:
        raise FDESValueError("metrics: expected at least one trial, got none")
    ok = [x for x in m if x["reached"]]
    cols = [x["COL"] for x in m]
    row = {"case": m[0]["case"], "coordinator": m[0]["coordinator"], "trials": len(m),
           "success_rate": len(ok) / len(m), "success_ci": wilson(len(ok), len(m)),
           "collisions_mean": float(np.mean(cols)), "collisions_ci": count_ci(cols),
           "trials_with_collision": int(sum(c > 0 for c in cols))}
    for key in ROW_METRICS:
        vals = [x[key] for x in ok]
        row[key] = float(np.mean(vals)) if ok else float("nan")
        row[f"{key}_ci"] = mean_ci(vals)
    return row
