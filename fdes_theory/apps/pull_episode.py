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

__all__ = ["METHODS", "THESIS_TABLE_6_2", "FDESCoordinator", "PullEpisode", "Percept",
           "Sequencer", "Tracker", "coordinator", "max_time_s", "perceive", "pull_trial",
           "run_pull", "table_6_2"]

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


#: Pan offsets (degrees) tried in turn, around the remembered bearing, while the box is lost.
SEARCH_PAN_DEG = (0.0, 40.0, -40.0, 80.0, -80.0, 120.0, -120.0, 160.0, -160.0)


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
    """Sonar, camera and odometry to V1–V6 and z_ij; updates ``tracker`` in place."""
    spec, box = world.robot, world.box
    ranges = world.sonar()
    max_r = spec.sonar_range_mm
    front, half_box = spec.length_mm / 2, box.length_mm / 2
    box_seen = anchor_seen = False
    obstacle = ranges.copy()
    if not anchored:
        aim = pl.wrap(_towards(est, tracker.box_xy) - est[2])
        aim = aim + SEARCH_PAN_DEG[tracker.lost % len(SEARCH_PAN_DEG)]   # search when lost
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
        # close to the box the sonars' mounts see it at other angles than the camera
        # does (parallax): an echo inside the believed box's footprint is the box's too
        mount = np.asarray(spec.sonar_mounts, dtype=float)
        a = np.radians(est[2] + mount[:, 2])
        echo = (np.array(est[:2]) + rotate(mount[:, :2], est[2])
                + ranges[:, None] * np.stack([libm(math.cos, a), libm(math.sin, a)], axis=-1))
        corner = math.sqrt(half_box * half_box + half_box * half_box)
        inside = hypot(*(echo - tracker.box_xy).T) <= corner + 150.0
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
                    anchor_seen=recent, anchored=anchored)
    return Percept(angles, z, anchor_seen, box_seen)


# --------------------------------------------------------------------------- coordinators

def heading_of(beta, angles) -> float | None:
    """∠ of Σ β_i V_i (unit vectors), degrees; None when every β is 0."""
    re = im = 0.0            # Σ β_i (cos, sin)(θ_i) in order, by math (no SIMD code)
    for b, a in zip(np.asarray(beta, float).tolist(), np.radians(angles).tolist(), strict=True):
        re, im = re + b * math.cos(a), im + b * math.sin(a)
    return None if math.sqrt(re * re + im * im) < 1e-12 else math.degrees(math.atan2(im, re))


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

    def decide(self, memory, p: Percept, anchored: bool):
        """(β (6,), heading, memory, label, fire anchor-object?)."""
        path, mod = self.tree.active({"object-anchored"} if anchored else set())
        task = path[-1]
        beta, d = pl.step(mod, memory[task], p.z, p.angles)
        memory = {**memory, task: d.state}
        fire = False
        if task == pl.ANCHORING:   # anchor-object (B2) holds the highest activity (§6.3, §6.5):
            b2 = [b.priority for b in mod.behaviors].index(2)   # F_2 in its top state, and
            fire = (int(np.argmax(d.executed[b2])) == d.executed.shape[1] - 1  # β_2 the largest
                    and d.beta[b2] >= d.beta.max())
        winner = mod.behaviors[d.winner].name
        return beta, heading_of(beta, p.angles), memory, f"{task}: {winner}", fire


@dataclass(frozen=True)
class Sequencer:
    """Perceptual sequencing (§6.4): the active behaviour alone drives (β one-hot)."""

    params: pl.PullParams = pl.CH6
    name: str = "sequencing"

    def start(self):
        return sq.START

    def decide(self, memory, p: Percept, anchored: bool):
        state = sq.next_state(memory, sq.events(p.z, anchored=anchored, params=self.params))
        beta = np.zeros(6)
        beta[sq.BEHAVIOUR_OF[state] - 1] = 1.0
        fire = state == "anchor-object" and not anchored
        return beta, heading_of(beta, p.angles), state, state, fire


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
    collisions: list = field(default_factory=list)    # robot collisions so far
    z: list = field(default_factory=list)
    metrics: dict = field(default_factory=dict)

    def arrays(self) -> dict:
        names = ("time_s", "pose", "box_pose", "beta", "t_p", "anchored", "collisions")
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


def run_pull(scenario: PullCase, method: str, seed: int, *, time_limit_s: float | None = None,
             params: pl.PullParams = pl.CH6, robot: RobotSpec | None = None,
             camera=None) -> PullEpisode:
    """Run one episode and return its log with ``metrics`` filled in.

    ``robot`` replaces the standard robot (with ``params.sonar_rays`` rays per beam)
    and ``camera`` the standard :class:`~fdes_theory.sim.pulling.BearingCameraSpec`,
    e.g. faulty ones from :mod:`fdes_theory.apps.faults`.
    """
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise FDESValueError(f"seed: expected a whole number ≥ 0, got {seed!r}")
    if not isinstance(scenario, PullCase):
        raise FDESValueError(f"case: expected a PullCase, got {type(scenario).__name__}")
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
    while world.time_s < limit:
        est = world.odometry()
        subgoal, _ = goals.update(est[:2]) if anchored else goals.current()
        if anchored and goals.done:
            reached = True
            break
        p = perceive(world, tracker, est, subgoal, anchored=anchored, params=params)
        beta, heading, memory, label, fire = ctl.decide(memory, p, anchored)
        ep.time_s.append(world.time_s)
        ep.pose.append(world.pose)
        ep.box_pose.append(world.box_pose)
        ep.beta.append(beta)
        ep.anchored.append(anchored)
        ep.label.append(label)
        ep.collisions.append(world.collisions)
        ep.z.append(p.z)
        if not anchored:
            anchor_cycles += 1
        if fire and not anchored:
            ep.t_p.append(params.t_anchor_object_s)
            _anchor_object(world, params)
            attempted, anchored, anchor_time = True, True, world.time_s
            continue
        t_p = params.t_navigate_s if anchored else params.t_anchoring_s
        v, omega = pl.velocity_command(0.0 if heading is None else heading - est[2], params)
        ep.t_p.append(t_p)
        world.step(v, omega, t_p)
    box_to_goal = hypot(*(np.asarray(world.box_pose[:2]) - scenario.goal))
    ep.metrics = {"case": scenario.name, "method": method, "seed": int(seed),
                  "anchoring_attempted": attempted, "anchoring_success": world.anchored,
                  "anchoring_cycles": anchor_cycles, "anchoring_time_s": anchor_time,
                  "collisions": world.collisions, "box_collisions": world.box_collisions,
                  "goal_reached": reached, "delivered": bool(reached and world.anchored),
                  "box_to_goal_mm": box_to_goal, "time_s": world.time_s,
                  "decision_cycles": len(ep.time_s)}
    return ep


def standard_robot(params: pl.PullParams = pl.CH6) -> RobotSpec:
    """The Chapter 6 robot: the standard one with ``params.sonar_rays`` rays per sonar beam."""
    return RobotSpec(rays_per_beam=params.sonar_rays)


def pull_trial(case: int, method: str, seed: int, *, time_limit_s: float | None = None,
               robot: RobotSpec | None = None, camera=None) -> dict:
    """The metrics of one episode of Case ``case`` (1–3) with ``method``: a pure function.

    Examples
    --------
    >>> m = pull_trial(3, "fdes", 0, time_limit_s=2.0)
    >>> m["case"], m["method"], m["goal_reached"], m["time_s"] >= 2.0
    ('III', 'fdes', False, True)
    """
    return run_pull(pull_case(case), method, seed, time_limit_s=time_limit_s,
                    robot=robot, camera=camera).metrics


# --------------------------------------------------------------------------- Table 6.2

def _trial_task(task):
    method, seed, limit = task
    return pull_trial(3, method, seed, time_limit_s=limit)


def table_6_2(trials: int, seed: int = 0, *, time_limit_s: float | None = None,
              workers: int | None = None, scheduler: str | None = None,
              progress: bool = False) -> list[dict]:
    """Table 6.2: Case III over ``trials`` seeded episodes per method (seeds seed…).

    Rows hold the rates with Wilson 95 % intervals, the collisions in total
    and per trial (mean and a Student-t 95 % interval, cut at 0). The trials run through
    :func:`fdes_theory.sweep.sweep` (``workers`` local processes, default every
    core, or the Dask cluster at ``scheduler``); the table does not depend on it.
    """
    from ..sweep import sweep

    if isinstance(trials, bool) or not isinstance(trials, int) or trials < 1:
        raise FDESValueError(f"trials: expected a whole number ≥ 1, got {trials!r}")
    tasks = [(m, seed + k, time_limit_s) for m in METHODS for k in range(trials)]
    results = sweep(_trial_task, tasks, workers=workers, scheduler=scheduler, progress=progress,
                    label="table-6.2")
    rows = []
    for m in METHODS:
        got = [r for r in results if r["method"] == m]
        ok = sum(r["anchoring_success"] for r in got)
        goal = sum(r["goal_reached"] for r in got)
        col = np.array([r["collisions"] for r in got], float)
        rows.append({"method": m, "trials": len(got), "anchoring_success_rate": ok / len(got),
                     "anchoring_success_ci": wilson(ok, len(got)),
                     "collisions_total": int(col.sum()),
                     "collisions_per_trial": float(col.mean()),
                     "collisions_per_trial_ci": count_ci(col),
                     "goal_reached_rate": goal / len(got),
                     "goal_reached_ci": wilson(goal, len(got)),
                     "trials_with_collisions": int((col > 0).sum()),
                     "box_collisions_total": int(sum(r["box_collisions"] for r in got)),
                     "failures_with_box_hit": int(sum(not r["anchoring_success"]
                                                      and r["box_collisions"] > 0
                                                      for r in got))})
    return rows
