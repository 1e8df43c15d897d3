"""One box-pulling episode of Chapter 6 in the simulator, and Table 6.2 over seeded trials.

Each decision cycle the robot reads its sonar ring, its odometry and its
camera, builds the schemas V1–V6 and the inputs z_ij (:mod:`fdes_theory.apps.pulling`), lets a
coordinator weigh the schemas, and drives for one cycle with Ω = κ∠A,
v = 180 − |Ω| (§6.5). The cycle lasts 250 ms while anchoring and 50 ms after.
When the anchoring behaviour fires (the FDES coordinator: anchor-object
reaches its highest-activity state; perceptual sequencing: the machine enters
anchor-object) one 3000 ms cycle executes anchor-object: the robot steers at
the anchor (re-aiming at every camera frame, every 250 ms) and the tape
fastens if its front meets the tape squarely. Then *object-anchored* occurs
whether or not the tape held (the behaviour "occurs only one time", §6.3),
and the robot navigates to the goal.

:func:`pull_trial` is a pure function of (case, method, seed) returning the
metrics, so that trials can be run in parallel.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np

from ..behavior import initial_state
from ..errors import FDESValueError
from ..sim.geometry import hypot, libm, rotate
from ..sim.planner import Subgoals
from ..sim.pulling import PullingWorld, box_sonars, correlate
from ..sim.robot import RobotSpec
from ..stats import count_ci, wilson
from . import pulling as pl
from . import sequencing as sq
from .pull_cases import PullCase, pull_case, route

__all__ = ["METHODS", "THESIS_TABLE_6_2", "Choice", "FDESCoordinator", "PullEpisode", "Percept",
           "Sequencer", "Tracker", "coordinator", "max_time_s", "perceive", "pull_trial",
           "arbiter_summary", "misread", "run_pull", "standard_robot", "table_6_2",
           "table_rows"]

METHODS = ("fdes", "sequencing")
THESIS_TABLE_6_2 = {"fdes": (0.9, 0), "sequencing": (0.6, 4)}   # success, collisions (10 trials)


def max_time_s(default: float = 180.0) -> float:
    """Robot-time limit of an episode; ``FDES_QUICK=1`` shortens it."""
    return 40.0 if os.environ.get("FDES_QUICK") else default


# --------------------------------------------------------------------------- perception

@dataclass
class Tracker:
    """What the robot remembers of the box and the anchor between camera frames (map frame)."""

    box_xy: np.ndarray
    box_range: float
    anchor_xy: np.ndarray | None = None
    anchor_range: float = math.inf
    anchor_time: float = -math.inf
    lost: int = 0                 # camera frames since the box was last seen


@dataclass(frozen=True)
class Percept:
    angles: np.ndarray          # V1 … V6, world frame, degrees
    z: dict                     # z_ij keyed (i, j)
    anchor_seen: bool
    box_seen: bool


def _ahead(est, bearing_deg, dist):
    a = math.radians(est[2] + bearing_deg)
    return np.array(est[:2]) + dist * np.array([math.cos(a), math.sin(a)])


def _towards(est, xy) -> float:
    """World-frame direction (degrees) from the estimate's position to ``xy``, by math."""
    return math.degrees(math.atan2(float(xy[1]) - est[1], float(xy[0]) - est[0]))


def perceive(world: PullingWorld, tracker: Tracker, est, subgoal, *, anchored: bool,
             params: pl.PullParams = pl.CH6) -> Percept:
    """Sonar, camera and odometry to V1–V6 and z_ij; updates ``tracker`` in place.

    Three readings here are choices (registered in :mod:`fdes_theory.choices`):
    while the box is lost the camera tries the pans ``params.search_pan_deg``
    in turn around the remembered bearing (§6.2 assumes the box stays in view
    and keeps the last V5; ``()`` does just that); sonar echoes within
    ``params.box_echo_margin_mm`` of the believed box's footprint are the box's
    (None: only the sonars whose beams overlap the camera's view of it, §6.5);
    a sighting of the anchor is trusted for ``params.anchor_memory_s``.
    """
    spec, box = world.robot, world.box
    ranges = world.sonar()
    max_r = spec.sonar_range_mm
    front, half_box = spec.length_mm / 2, box.length_mm / 2
    box_seen = anchor_seen = False
    obstacle = ranges.copy()
    if not anchored:
        aim = pl.wrap(_towards(est, tracker.box_xy) - est[2])
        sweep = params.search_pan_deg
        if sweep:                                            # search while lost
            aim = aim + sweep[tracker.lost % len(sweep)]
        s = world.look(float(aim))
        tracker.lost = 0 if s.centroid is not None else tracker.lost + 1
        if s.centroid is not None:
            box_seen = True
            _, r = correlate(spec, ranges, s.centroid)
            if r < max_r:
                tracker.box_range = r
            tracker.box_xy = _ahead(est, s.centroid, tracker.box_range + front + half_box)
        if s.anchor is not None:
            _, r = correlate(spec, ranges, s.anchor)
            if r < max_r:
                tracker.anchor_range = r
            if math.isfinite(tracker.anchor_range):
                anchor_seen = True
                tracker.anchor_xy = _ahead(est, s.anchor, tracker.anchor_range + front)
                tracker.anchor_time = world.time_s
        bearing = pl.wrap(_towards(est, tracker.box_xy) - est[2])
        if s.extent is None:   # not in view: the extent of the remembered box
            dist = max(hypot(*(tracker.box_xy - est[:2])), 1.0)
            corner = math.sqrt(half_box * half_box + half_box * half_box)
            extent = math.degrees(math.asin(min(1.0, corner / dist)))
        else:
            bearing, extent = s.centroid, s.extent
        mask = box_sonars(spec, float(bearing), extent)
        if params.box_echo_margin_mm is not None:
            # close to the box the sonars' mounts see it at other angles than the camera
            # does (parallax): an echo inside the believed box's footprint is the box's too
            mount = np.asarray(spec.sonar_mounts, dtype=float)
            a = np.radians(est[2] + mount[:, 2])
            echo = (np.array(est[:2]) + rotate(mount[:, :2], est[2])
                    + ranges[:, None] * np.stack([libm(math.cos, a), libm(math.sin, a)],
                                                 axis=-1))
            corner = math.sqrt(half_box * half_box + half_box * half_box)
            inside = hypot(*(echo - tracker.box_xy).T) <= corner + params.box_echo_margin_mm
            mask |= inside & (ranges < max_r)
        obstacle[mask] = max_r          # readings classified as the box (§6.5, Case II)
    recent = (tracker.anchor_xy is not None
              and world.time_s - tracker.anchor_time <= params.anchor_memory_s)
    points = world.sonar_points(obstacle, est)
    angles, force = pl.schemas(est, subgoal, tracker.box_xy,
                               tracker.anchor_xy if recent else None, points,
                               anchored=anchored)
    z = pl.readings(angles, force, subgoal_mm=hypot(*(np.asarray(subgoal) - est[:2])),
                    anchor_mm=tracker.anchor_range if recent else max_r,
                    object_mm=tracker.box_range, obstacle_mm=float(obstacle.min()),
                    anchor_seen=recent, anchored=anchored,
                    unseen_align_deg=params.unseen_align_deg)
    return Percept(angles, z, anchor_seen, box_seen)


# --------------------------------------------------------------------------- coordinators

def heading_of(beta, angles) -> float | None:
    """∠ of Σ β_i V_i (unit vectors), degrees; None when every β is 0."""
    re = im = 0.0            # Σ β_i (cos, sin)(θ_i) in order, by math (no SIMD code)
    for b, a in zip(np.asarray(beta, float).tolist(), np.radians(angles).tolist(), strict=True):
        re, im = re + b * math.cos(a), im + b * math.sin(a)
    return None if math.sqrt(re * re + im * im) < 1e-12 else math.degrees(math.atan2(im, re))


@dataclass(frozen=True)
class Choice:
    """What a coordinator decided in one cycle.

    ``winner`` is the behaviour (1–6) that drives or wins the Arbiter; ``levels``
    the activity state (0 low, 1 medium, 2 high) where each behaviour's
    *predicted* vector ṡ_i is largest (Step 1 of §4.4), ``executed_levels`` the
    same for the executed s̃̇_i, and ``cooperative`` which behaviours the Arbiter
    let keep their own events (−1 and False for behaviours not in the active
    modulator, and for every behaviour under sequencing).
    """

    beta: np.ndarray
    heading: float | None
    memory: object
    label: str
    fire: bool
    winner: int
    levels: np.ndarray
    executed_levels: np.ndarray
    cooperative: np.ndarray


@dataclass(frozen=True)
class FDESCoordinator:
    """The two-level FDES coordinator (Fig. 6.1, 6.4): a decision tree of two modulators."""

    params: pl.PullParams = pl.CH6
    name: str = "fdes"
    tree: object = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "tree", pl.decomposition(self.params))

    def start(self):
        return {label: initial_state(mod) for label, mod in
                zip(self.tree.labels, self.tree.children, strict=True)}

    def decide(self, memory, p: Percept, anchored: bool) -> Choice:
        path, mod = self.tree.active({"object-anchored"} if anchored else set())
        task = path[-1]
        beta, d = pl.step(mod, memory[task], p.z, p.angles)
        memory = {**memory, task: d.state}
        fire = False
        prios = [b.priority for b in mod.behaviors]
        if task == pl.ANCHORING:   # anchor-object (B2) holds the highest activity (§6.3, §6.5):
            b2 = prios.index(2)    # F_2 in its top state, and β_2 the largest
            fire = (int(np.argmax(d.executed[b2])) == d.executed.shape[1] - 1
                    and d.beta[b2] >= d.beta.max())
        idx = [k - 1 for k in prios]
        levels, executed, coop = np.full(6, -1), np.full(6, -1), np.zeros(6, bool)
        levels[idx] = d.predicted.argmax(axis=1)
        executed[idx] = d.executed.argmax(axis=1)
        coop[idx] = d.cooperative
        winner = mod.behaviors[d.winner]
        return Choice(beta, heading_of(beta, p.angles), memory, f"{task}: {winner.name}", fire,
                      winner.priority, levels, executed, coop)


@dataclass(frozen=True)
class Sequencer:
    """Perceptual sequencing (§6.4): the active behaviour alone drives (β one-hot)."""

    params: pl.PullParams = pl.CH6
    name: str = "sequencing"

    def start(self):
        return sq.START

    def decide(self, memory, p: Percept, anchored: bool) -> Choice:
        state = sq.next_state(memory, sq.events(p.z, anchored=anchored, params=self.params))
        beta = np.zeros(6)
        beta[sq.BEHAVIOUR_OF[state] - 1] = 1.0
        fire = state == "anchor-object" and not anchored
        return Choice(beta, heading_of(beta, p.angles), state, state, fire,
                      sq.BEHAVIOUR_OF[state], np.full(6, -1), np.full(6, -1), beta > 0)


def coordinator(method: str, params: pl.PullParams = pl.CH6):
    if method not in METHODS:
        raise FDESValueError(f"method: expected one of {', '.join(METHODS)}, got {method!r}")
    return FDESCoordinator(params) if method == "fdes" else Sequencer(params)


# --------------------------------------------------------------------------- episodes

@dataclass
class PullEpisode:
    """The log of one episode: one row per decision cycle."""

    case: str
    method: str
    seed: int
    route: np.ndarray
    time_s: list = field(default_factory=list)
    pose: list = field(default_factory=list)
    box_pose: list = field(default_factory=list)
    beta: list = field(default_factory=list)
    t_p: list = field(default_factory=list)
    anchored: list = field(default_factory=list)      # object-anchored at this cycle
    label: list = field(default_factory=list)
    winner: list = field(default_factory=list)        # the behaviour (1–6) that won / drove
    levels: list = field(default_factory=list)        # predicted activity state of B1…B6
    executed_levels: list = field(default_factory=list)   # executed activity state of B1…B6
    cooperative: list = field(default_factory=list)   # which behaviours kept their events
    collisions: list = field(default_factory=list)    # robot collisions so far
    z: list = field(default_factory=list)
    metrics: dict = field(default_factory=dict)

    def arrays(self) -> dict:
        names = ("time_s", "pose", "box_pose", "beta", "t_p", "anchored", "winner", "levels",
                 "executed_levels", "cooperative", "collisions")
        return {k: np.asarray(getattr(self, k)) for k in names}


def _anchor_object(world: PullingWorld, params: pl.PullParams) -> None:
    """One anchor-object cycle: 3000 ms steering at the anchor; the tape fastens on contact."""
    frames = max(1, round(params.t_anchor_object_s / params.t_anchoring_s))
    steps = max(1, round(params.t_anchoring_s / world.dt))
    aim = 0.0
    for _ in range(frames):
        s = world.look(aim)
        aim = s.anchor if s.anchor is not None else (s.centroid if s.centroid is not None
                                                    else 0.0)
        v, omega = pl.velocity_command(aim, params)
        for _ in range(steps):
            if world.try_fasten():
                v, omega = 0.0, 0.0
            world.step(v, omega, world.dt)
        aim = 0.0 if world.anchored else aim - omega * params.t_anchoring_s


def _at_wall(world: PullingWorld, margin_mm: float = 30.0) -> bool:
    """Whether the robot's body is within ``margin_mm`` of the room's walls (else an obstacle)."""
    x, y, _ = world.pose
    reach = math.hypot(world.robot.length_mm, world.robot.width_mm) / 2 + margin_mm
    return min(x, y, world.map.width_mm - x, world.map.height_mm - y) <= reach


def run_pull(scenario: PullCase, method: str, seed: int, *, time_limit_s: float | None = None,
             params: pl.PullParams = pl.CH6, robot: RobotSpec | None = None,
             camera=None) -> PullEpisode:
    """Run one episode and return its log with ``metrics`` filled in.

    ``robot`` replaces the standard robot (:func:`standard_robot`) and
    ``camera`` the standard :class:`~fdes_theory.sim.pulling.BearingCameraSpec`,
    e.g. faulty ones from :mod:`fdes_theory.apps.faults`.

    Collisions are the simulator's contact episodes (a new episode after
    0.1 s touching nothing); each is attributed to a wall when the robot's
    body is within 30 mm of one at the end of the cycle in which it began,
    and otherwise to an obstacle (``obstacle_collisions``).
    """
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise FDESValueError(f"seed: expected a whole number ≥ 0, got {seed!r}")
    if not isinstance(scenario, PullCase):
        raise FDESValueError(f"case: expected a PullCase, got {type(scenario).__name__}")
    if not isinstance(params, pl.PullParams):
        raise FDESValueError(f"params: expected a PullParams, got {type(params).__name__}")
    ctl = coordinator(method, params)
    limit = max_time_s() if time_limit_s is None else float(time_limit_s)
    r = route(scenario)
    world = PullingWorld(scenario.world, scenario.start, scenario.box_pose, seed=int(seed),
                         robot=standard_robot(params) if robot is None else robot,
                         camera=camera)
    goals = Subgoals(r, params.near_goal_pix * pl.PIX_MM)
    est0 = world.odometry()
    d0 = hypot(*(np.asarray(scenario.box_pose[:2]) - est0[:2]))
    tracker = Tracker(np.asarray(scenario.box_pose[:2], float),
                      d0 - world.robot.length_mm / 2 - world.box.length_mm / 2)
    memory = ctl.start()
    ep = PullEpisode(scenario.name, method, int(seed), r)
    anchored = attempted = reached = False
    anchor_cycles, anchor_time = 0, math.nan
    wall_hits = 0
    while world.time_s < limit:
        est = world.odometry()
        subgoal, _ = goals.update(est[:2]) if anchored else goals.current()
        if anchored and goals.done:
            reached = True
            break
        p = perceive(world, tracker, est, subgoal, anchored=anchored, params=params)
        c = ctl.decide(memory, p, anchored)
        memory = c.memory
        ep.time_s.append(world.time_s)
        ep.pose.append(world.pose)
        ep.box_pose.append(world.box_pose)
        ep.beta.append(c.beta)
        ep.anchored.append(anchored)
        ep.label.append(c.label)
        ep.winner.append(c.winner)
        ep.levels.append(c.levels)
        ep.executed_levels.append(c.executed_levels)
        ep.cooperative.append(c.cooperative)
        ep.collisions.append(world.collisions)
        ep.z.append(p.z)
        if not anchored:
            anchor_cycles += 1
        before = world.collisions
        if c.fire and not anchored:
            ep.t_p.append(params.t_anchor_object_s)
            _anchor_object(world, params)
            attempted, anchored, anchor_time = True, True, world.time_s
        else:
            t_p = params.t_navigate_s if anchored else params.t_anchoring_s
            v, omega = pl.velocity_command(0.0 if c.heading is None else c.heading - est[2],
                                           params)
            ep.t_p.append(t_p)
            world.step(v, omega, t_p)
        if world.collisions > before and _at_wall(world):
            wall_hits += world.collisions - before
    box_to_goal = hypot(*(np.asarray(world.box_pose[:2]) - scenario.goal))
    ep.metrics = {"case": scenario.name, "method": method, "seed": int(seed),
                  "carry": params.carry if method == "fdes" else None,
                  "anchoring_attempted": attempted, "anchoring_success": world.anchored,
                  "anchoring_cycles": anchor_cycles, "anchoring_time_s": anchor_time,
                  "collisions": world.collisions,
                  "obstacle_collisions": world.collisions - wall_hits,
                  "box_collisions": world.box_collisions,
                  "goal_reached": reached, "delivered": bool(reached and world.anchored),
                  "box_to_goal_mm": box_to_goal, "time_s": world.time_s,
                  "decision_cycles": len(ep.time_s)}
    return ep


def standard_robot(params: pl.PullParams = pl.CH6) -> RobotSpec:
    """The Chapter 6 robot: the standard one at ``params.robot_mass_kg`` (§6.5: about 32 kg)
    with ``params.sonar_rays`` rays per sonar beam. Chapter 5's robot is unchanged.

    Examples
    --------
    >>> standard_robot().mass_kg, RobotSpec().mass_kg
    (32.0, 20.0)
    """
    return RobotSpec(rays_per_beam=params.sonar_rays, mass_kg=params.robot_mass_kg)


def pull_trial(case: int, method: str, seed: int, *, time_limit_s: float | None = None,
               params: pl.PullParams = pl.CH6, robot: RobotSpec | None = None,
               camera=None) -> dict:
    """The metrics of one episode of Case ``case`` (1–3) with ``method``: a pure function.

    Examples
    --------
    >>> m = pull_trial(3, "fdes", 0, time_limit_s=2.0)
    >>> m["case"], m["method"], m["carry"], m["goal_reached"], m["time_s"] >= 2.0
    ('III', 'fdes', 'predicted', False, True)
    """
    return run_pull(pull_case(case), method, seed, time_limit_s=time_limit_s, params=params,
                    robot=robot, camera=camera).metrics


# --------------------------------------------------------------------------- Table 6.2

def _trial_task(task):
    method, seed, limit, params = task
    return pull_trial(3, method, seed, time_limit_s=limit, params=params)


def table_rows(results) -> list[dict]:
    """Table 6.2's rows (one per method, in :data:`METHODS` order) from trial metrics.

    Rates carry Wilson 95 % intervals; collisions are counted two ways: contact
    episodes (total, and per trial with a Student-t 95 % interval cut at 0) and
    trials with any collision (a rate with its Wilson interval), each also for
    collisions with an obstacle rather than a wall.
    """
    rows = []
    for m in METHODS:
        got = [r for r in results if r["method"] == m]
        if not got:
            continue
        n = len(got)
        ok = sum(r["anchoring_success"] for r in got)
        goal = sum(r["goal_reached"] for r in got)
        col = np.array([r["collisions"] for r in got], float)
        obs = np.array([r["obstacle_collisions"] for r in got], float)
        hit, hit_obs = int((col > 0).sum()), int((obs > 0).sum())
        rows.append({"method": m, "carry": got[0].get("carry"), "trials": n,
                     "anchoring_success_rate": ok / n,
                     "anchoring_success_ci": wilson(ok, n),
                     "collisions_total": int(col.sum()),
                     "collisions_per_trial": float(col.mean()),
                     "collisions_per_trial_ci": count_ci(col),
                     "trials_with_collision": hit,
                     "trials_with_collision_rate": hit / n,
                     "trials_with_collision_ci": wilson(hit, n),
                     "obstacle_collisions_total": int(obs.sum()),
                     "trials_with_obstacle_collision": hit_obs,
                     "trials_with_obstacle_collision_ci": wilson(hit_obs, n),
                     "goal_reached_rate": goal / n,
                     "goal_reached_ci": wilson(goal, n),
                     "box_collisions_total": int(sum(r["box_collisions"] for r in got)),
                     "failures_with_box_hit": int(sum(not r["anchoring_success"]
                                                      and r["box_collisions"] > 0
                                                      for r in got))})
    return rows


def table_6_2(trials: int, seed: int = 0, *, time_limit_s: float | None = None,
              params: pl.PullParams = pl.CH6, methods=METHODS, workers: int | None = None,
              scheduler: str | None = None, progress: bool = False) -> list[dict]:
    """Table 6.2: Case III over ``trials`` seeded episodes per method (seeds seed…).

    ``params`` (e.g. its ``carry``) applies to both methods; only the FDES
    coordinator reads the modulator's options. Rows as :func:`table_rows`.
    The trials run through :func:`fdes_theory.sweep.sweep` (``workers`` local
    processes, default every core, or the Dask cluster at ``scheduler``); the
    table does not depend on it.
    """
    from ..sweep import sweep

    if isinstance(trials, bool) or not isinstance(trials, int) or trials < 1:
        raise FDESValueError(f"trials: expected a whole number ≥ 1, got {trials!r}")
    if not isinstance(params, pl.PullParams):
        raise FDESValueError(f"params: expected a PullParams, got {type(params).__name__}")
    methods = tuple(methods)
    for m in methods:
        if m not in METHODS:
            raise FDESValueError(f"methods: expected some of {', '.join(METHODS)}, got {m!r}")
    tasks = [(m, seed + k, time_limit_s, params) for m in methods for k in range(trials)]
    results = sweep(_trial_task, tasks, workers=workers, scheduler=scheduler, progress=progress,
                    label="table-6.2")
    return table_rows(results)


# --------------------------------------------------------------------------- §6.5, Case II

def misread(params: pl.PullParams = pl.CH6, *, cycles: int = 12, seed: int = 3) -> dict:
    """§6.5's Case II limitation in a controlled scene: an obstacle read as the box.

    The robot stands 1.2 m from the box (its anchor on the far side) and runs
    the anchoring modulator for ``cycles`` cycles, once with a clear view and
    once with a 200 mm obstacle 350 mm ahead of its front, just beside the line
    of sight: the camera sees past it, but it lies in the beam of the sonar
    that looks along the box's bearing. Returns, for ``"clear"`` and
    ``"obstacle"``, the believed object distance z₄₁, the nearest-obstacle
    distance z₆₁, β₄ (swirl-object), β₆ (swirl-obstacle) and the last winner.

    Examples
    --------
    >>> m = misread()
    >>> m["obstacle"]["z41_mm"] < m["clear"]["z41_mm"] - 500     # the obstacle is "the box"
    True
    """
    from ..sim.world import Map, MovingObstacle, box

    out = {}
    for label, obstacle in (("clear", False), ("obstacle", True)):
        moving = (MovingObstacle(box(0, 0, 200, 200), ((2600, 3250),), 0.0),) if obstacle else ()
        w = PullingWorld(Map(8000, 8000, moving=moving), (2000, 3000, 0), (3650, 3000, 180),
                         seed=seed, robot=standard_robot(params))
        ctl, tr = FDESCoordinator(params), Tracker(np.array([3650.0, 3000.0]), 1200.0)
        mem = ctl.start()
        for _ in range(cycles):
            p = perceive(w, tr, w.odometry(), (7000, 7000), anchored=False, params=params)
            c = ctl.decide(mem, p, False)
            mem = c.memory
        out[label] = {"z41_mm": float(p.z[(4, 1)]), "z61_mm": float(p.z[(6, 1)]),
                      "beta4": float(c.beta[3]), "beta6": float(c.beta[5]),
                      "winner": int(c.winner)}
    return out


# --------------------------------------------------------------------------- the Arbiter's story

def arbiter_summary(ep: PullEpisode, *, near_mm: float = 100.0) -> dict:
    """What the anchoring modulator's Arbiter did in one FDES episode (the lock-in story).

    Over the anchoring cycles: ``wins`` (how often each of B₂–B₆ won Step 3),
    ``b6_wins_predicted_high`` (the share of B₆'s wins in which its predicted vector
    was largest in *high*), ``first_collision_cycle`` and ``box_moved_cycle`` (the first
    cycle by whose end the box had been pushed more than 50 mm; None if never). Over the
    ``near_anchor_cycles`` (anchor in view within ``near_mm`` and 15°): the share in which
    B₂ cooperated (kept its own events), in which F₂'s predicted and its executed vector
    were largest in *high*, and the largest β₂. Under the executed reading a behaviour that
    does not cooperate starts the next cycle from the state the deactivating events made.

    Examples
    --------
    >>> from fdes_theory.apps.pull_cases import pull_case
    >>> s = arbiter_summary(run_pull(pull_case(3), "fdes", 0, time_limit_s=5.0))
    >>> s["anchoring_cycles"], sum(s["wins"].values()) == s["anchoring_cycles"]
    (20, True)
    """
    if ep.method != "fdes":
        raise FDESValueError(f"ep: expected an FDES episode, got method {ep.method!r}")
    a = ep.arrays()
    k = np.flatnonzero(~a["anchored"])
    winners = a["winner"][k]
    b6 = winners == 6
    hits = np.flatnonzero(np.diff(np.append(a["collisions"], ep.metrics["collisions"])) > 0)
    box = a["box_pose"][:, :2]
    moved = np.flatnonzero(hypot(*(box[k] - box[0]).T) > 50.0)
    near = np.array([j for j in k if ep.z[j][(2, 2)] <= near_mm and ep.z[j][(2, 1)] < 15.0],
                    dtype=int)

    def share(x):
        return float(np.mean(x)) if len(x) else None

    return {"anchoring_cycles": len(k), "wins": {i: int((winners == i).sum()) for i in range(2, 7)},
            "b6_wins_predicted_high": share(a["levels"][k][b6, 5] == 2),
            "first_collision_cycle": int(hits[0]) if len(hits) else None,
            "box_moved_cycle": int(moved[0]) if len(moved) else None,
            "near_anchor_cycles": len(near),
            "near_b2_cooperative": share(a["cooperative"][near, 1]),
            "near_b2_predicted_high": share(a["levels"][near, 1] == 2),
            "near_b2_executed_high": share(a["executed_levels"][near, 1] == 2),
            "near_max_beta2": float(a["beta"][near, 1].max()) if len(near) else None}
