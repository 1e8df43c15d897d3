"""Calibrating the lost lab on the control arm: the unmodulated coordinator against Table 5.1.

The figures that held the lab (Fig. 3.2) and the cases (Fig. 5.6a, 5.9a, 5.11a) are
lost, and the lab decides the outcome. The unmodulated coordinator (β_i = 1, §5.2)
has no membership function and no Arbiter: fitting the room to its row of Table 5.1
says nothing about the FDES coordinator, so this is where the lab's free values are
set, and only here. The procedure (:func:`search`), in three stages on
:class:`~fdes_theory.apps.cases.LabParams`:

1. Case I fixes the shared values: a grid over the route length, the box's side, its
   offset from the route and where along the route it stands;
2. Case II, with stage 1's values frozen: a grid over the U's depth and width, and the
   second box's side, offset from the route and place along it (the U's mouth faces the
   goal: in earlier grids, facing sideways or away, it never let the unmodulated robot
   out);
3. Case III, likewise: a grid over the passage's width, its walls' length, its
   offset from the route and where along the route it stands.

Each grid point runs the unmodulated coordinator on three seeds and scores the mean
(D_obs, D_tra, t_nav, COL) against :data:`TARGETS` with :func:`loss`; the five best are
scored again on ten seeds, and the best of those is kept. The result was frozen into
:data:`~fdes_theory.apps.cases.CALIBRATED` before any other coordinator ran on the lab.
:func:`achieved` re-measures a lab on more seeds and :func:`within` checks it against
:data:`TOLERANCE`.

D_obs is what the robot senses: the nearest sonar reading measured from the robot's
position (eq. 3.3's origin), averaged over the decision cycles.

The odometry's error is calibrated here too, for the growing subgoal radius of §5.8
(:func:`radius_slope`): the least-squares slope of the true position error against the
distance driven, over 25 observations from the unmodulated runs (the thesis fits its
Fig. 5.17 to 25 observations).
"""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np

from ..errors import FDESValueError
from ..sim.geometry import distance_to_segments, hypot
from . import nav_episode as _ne
from .cases import LAB, LabParams, ch5_case
from .nav_episode import Ch5Controller, run_episode

__all__ = ["GRIDS", "TARGETS", "TOLERANCE", "achieved", "case_obstacle_distance", "feasibility",
           "loss",
           "radius_slope", "route_clearance", "search", "unmodulated_episode", "within"]

#: Table 5.1, the unmodulated coordinator: D_obs (mm), D_tra (mm), t_nav (s), COL.
TARGETS = {
    "I": {"D_obs_mm": 2388.0, "D_tra_mm": 8204.0, "t_nav_s": 43.953, "COL": 1.0},
    "II": {"D_obs_mm": 878.0, "D_tra_mm": 8519.0, "t_nav_s": 68.530, "COL": 2.0},
    "III": {"D_obs_mm": 2671.0, "D_tra_mm": 8730.0, "t_nav_s": 49.617, "COL": 2.0},
}

#: The tolerance the calibrated lab must meet, per metric: relative for D_obs, D_tra and
#: t_nav, absolute (contact episodes per trial) for COL. Case I's target cannot be met
#: exactly: 8204 mm in 43.953 s is 187 mm/s, above the 180 mm/s the velocity law allows
#: (§5.5), so t_nav's tolerance must admit at least +4 %.
TOLERANCE = {"D_obs_mm": 0.20, "D_tra_mm": 0.10, "t_nav_s": 0.15, "COL": 0.75}

#: The grids of the three stages: LabParams field → values tried.
GRIDS = {
    "I": {"route_length_mm": (7800.0, 8000.0, 8200.0),
          "case1_box_mm": (400.0, 600.0),
          "case1_offset_mm": (0.0, 200.0),
          "case1_at": (0.1, 0.2, 0.35, 0.5, 0.65, 0.8, 0.9)},
    "II": {"case2_u_depth_mm": (1200.0, 2400.0, 3600.0),
           "case2_u_width_mm": (1200.0, 1500.0),
           "case2_offset_mm": (200.0, 400.0),
           "case2_box_mm": (400.0, 700.0),
           "case2_at": (0.3, 0.6, 0.9)},
    "III": {"case3_gap_mm": (700.0, 900.0, 1100.0),
            "case3_wall_mm": (1000.0, 1800.0),
            "case3_offset_mm": (0.0, 500.0),
            "case3_at": (0.1, 0.25, 0.5, 0.75, 0.9)},
}

_NUMBER = {"I": 1, "II": 2, "III": 3}


def unmodulated_episode(n: int, seed: int, *, lab: LabParams = LAB):
    """The control arm's episode of case ``n`` (1–3) on ``lab``, as the calibration runs it
    (the time limit is twice the case's longest success in Table 5.1, never shortened)."""
    ctl = Ch5Controller("unmodulated")
    limit = ctl.params.time_limit_factor * _ne.LONGEST_SUCCESS_S[("I", "II", "III")[n - 1]]
    return run_episode(ch5_case(n, lab), ctl, seed, time_limit_s=limit)


def _episode(task):
    lab, n, seed = task
    m = unmodulated_episode(n, seed, lab=lab).metrics
    return {"D_obs_mm": m["D_obs_mm"], "D_obs_body_mm": m["D_obs_body_mm"],
            "D_tra_mm": m["D_tra_mm"], "t_nav_s": m["t_nav_ms"] / 1000.0,
            "COL": float(m["COL"]), "reached": bool(m["reached"]), "seed": seed}


def _mean(rows):
    ok = [r for r in rows if r["reached"]]
    out = {k: float(np.mean([r[k] for r in ok])) if ok else float("nan")
           for k in ("D_obs_mm", "D_obs_body_mm", "D_tra_mm", "t_nav_s")}
    out["COL"] = float(np.mean([r["COL"] for r in rows]))
    out["reached"] = len(ok) / len(rows)
    return out


def loss(case_name: str, got: dict) -> float:
    """The calibration's score of a case's mean metrics ``got`` (lower is better).

    Σ over D_obs, D_tra and t_nav of |got − target| / target, plus
    |COL − target| / max(target, 1), plus 10 × the share of trials that did not reach
    the goal (the thesis's unmodulated robot reached it in every case).

    Examples
    --------
    >>> loss("I", {**TARGETS["I"], "reached": 1.0})
    0.0
    """
    t = TARGETS[case_name]
    rel = sum(abs(got[k] - t[k]) / t[k] for k in ("D_obs_mm", "D_tra_mm", "t_nav_s"))
    if rel != rel:      # no trial reached the goal: the metrics are NaN
        rel = 3.0
    return float(rel + abs(got["COL"] - t["COL"]) / max(t["COL"], 1.0)
                 + 10.0 * (1.0 - got["reached"]))


def _grid(stage):
    names = list(GRIDS[stage])
    return [dict(zip(names, values, strict=True))
            for values in itertools.product(*GRIDS[stage].values())]


def search(seeds=(0, 1, 2), *, confirm_seeds=range(10), top: int = 5, base: LabParams = LAB,
           mapper=map, stages=("I", "II", "III"), values: dict | None = None,
           previous: dict | None = None) -> dict:
    """Run the stages; returns ``{"values": {field: value}, "stages": [...]}``.

    Each stage screens its grid on ``seeds``, then scores the ``top`` best points again
    on ``confirm_seeds`` and keeps the best of those (a point that does well on three
    seeds by luck does not survive ten). ``stages`` lists, per stage, every grid point
    with its screening metrics and loss, and the confirmed points. ``mapper(func, tasks)``
    runs the episodes (e.g. a parallel sweep); the tasks carry their seeds, so the result
    does not depend on the mapper. ``stages`` and ``values`` (the earlier stages'
    choices) run a part of the search; ``previous`` (an earlier result with the same
    seeds) lends the scores of the grid points it already ran with the same values.
    """
    seeds, confirm_seeds = list(seeds), list(confirm_seeds)
    if not seeds or not confirm_seeds:
        raise FDESValueError("seeds: expected at least one seed, got none")
    values, done = dict(values or {}), []
    known = {}
    if previous is not None and list(previous.get("seeds", [])) == seeds:
        before = {}
        for st in previous["stages"]:
            for g in st["grid"]:
                lab = dataclasses.replace(base, **before, **g["point"])
                known[(st["case"], _key(_fields(lab, st["case"])))] = g
            before.update(st["best"]["point"])

    def score(stage, points, run_seeds):
        labs = [dataclasses.replace(base, **values, **p) for p in points]
        todo = [i for i, lab in enumerate(labs)
                if run_seeds is not seeds or (stage, _key(_fields(lab, stage))) not in known]
        tasks = [(labs[i], _NUMBER[stage], s) for i in todo for s in run_seeds]
        rows = list(mapper(_episode, tasks))
        k, out = len(run_seeds), []
        for i, p in enumerate(points):
            lab = _fields(labs[i], stage)
            if i in todo:
                j = todo.index(i)
                got = _mean(rows[j * k:(j + 1) * k])
                out.append({"point": p, "lab": lab, "got": got, "loss": loss(stage, got)})
            else:
                out.append({**known[(stage, _key(lab))], "point": p, "lab": lab})
        return out

    for stage in stages:
        scored = score(stage, _grid(stage), seeds)
        best = sorted(scored, key=lambda r: r["loss"])[:top]
        confirmed = score(stage, [b["point"] for b in best], confirm_seeds)
        winner = min(confirmed, key=lambda r: r["loss"])
        values.update(winner["point"])
        done.append({"case": stage, "grid": scored, "confirmed": confirmed, "best": winner})
    return {"values": values, "stages": done, "seeds": seeds, "confirm_seeds": confirm_seeds}


def _fields(lab: LabParams, stage: str) -> dict:
    """The fields of ``lab`` that case ``stage`` reads (the route and its own obstacles)."""
    mine = f"case{_NUMBER[stage]}_"
    return {f.name: getattr(lab, f.name) for f in dataclasses.fields(lab)
            if f.name == "route_length_mm" or f.name.startswith(mine)}


def _key(d: dict):
    return tuple(sorted(d.items()))


def achieved(seeds, *, lab: LabParams = LAB, mapper=map) -> dict:
    """``{case: {"target", "achieved", "rows"}}``: the unmodulated row of ``lab`` on ``seeds``."""
    seeds = list(seeds)
    tasks = [(lab, _NUMBER[c], s) for c in TARGETS for s in seeds]
    rows = list(mapper(_episode, tasks))
    k = len(seeds)
    return {c: {"target": TARGETS[c], "achieved": _mean(rows[i * k:(i + 1) * k]),
                "rows": rows[i * k:(i + 1) * k]}
            for i, c in enumerate(TARGETS)}


def within(case_name: str, got: dict, tolerance: dict = TOLERANCE) -> dict:
    """Per metric, whether ``got`` meets :data:`TOLERANCE` against the case's target.

    Examples
    --------
    >>> within("I", {"D_obs_mm": 2000.0, "D_tra_mm": 8300.0, "t_nav_s": 47.0, "COL": 1.0})
    {'D_obs_mm': True, 'D_tra_mm': True, 't_nav_s': True, 'COL': True}
    """
    t = TARGETS[case_name]
    out = {}
    for k in ("D_obs_mm", "D_tra_mm", "t_nav_s"):
        out[k] = bool(abs(got[k] - t[k]) <= tolerance[k] * t[k])
    out["COL"] = bool(abs(got["COL"] - t["COL"]) <= tolerance["COL"])
    return out


def feasibility(found: dict) -> dict:
    """What the search's screening says about the tolerance: per case, how many grid
    points it ran, in how many the unmodulated robot reached the goal on every seed, and,
    of those, how many meet :data:`TOLERANCE` on each metric and on all four at once.

    ``found`` is :func:`search`'s result. A case where no point meets all four at once is
    one where the layouts searched trade one metric against another.

    Examples
    --------
    >>> got = {**TARGETS["I"], "reached": 1.0}
    >>> found = {"stages": [{"case": "I", "grid": [{"got": got},
    ...                                             {"got": {**got, "reached": 0.5}}]}]}
    >>> feasibility(found)["I"]
    {'points': 2, 'reached': 1, 'D_obs_mm': 1, 'D_tra_mm': 1, 't_nav_s': 1, 'COL': 1, 'all': 1}
    """
    out = {}
    for st in found["stages"]:
        ok = [within(st["case"], g["got"]) for g in st["grid"] if g["got"]["reached"] == 1]
        out[st["case"]] = {"points": len(st["grid"]), "reached": len(ok),
                           **{k: sum(w[k] for w in ok) for k in TOLERANCE},
                           "all": sum(all(w.values()) for w in ok)}
    return out


def radius_slope(episodes, *, n: int = 25) -> float:
    """The growth of the odometry's position error per mm driven (§5.8, Fig. 5.17).

    From each episode's log, the true position error |odometry − truth| and the
    odometry's path length so far; ``n`` observations spread evenly over all the
    cycles; the least-squares line through the origin (no error before the robot
    moves) gives the slope, mm per mm.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> ep = SimpleNamespace(arrays=lambda: {"pose": np.array([[0, 0, 0], [1000, 0, 0]]),
    ...                                      "estimate": np.array([[0, 0, 0], [1000, 10, 0]])})
    >>> round(radius_slope([ep], n=2), 6)
    0.01
    """
    d, e = [], []
    for ep in episodes:
        a = ep.arrays()
        est, true = np.asarray(a["estimate"])[:, :2], np.asarray(a["pose"])[:, :2]
        step = hypot(*np.diff(est, axis=0).T)
        d.append(np.concatenate([[0.0], np.cumsum(step)]))
        e.append(hypot(*(est - true).T))
    d, e = np.concatenate(d), np.concatenate(e)
    idx = np.linspace(0, len(d) - 1, n).round().astype(int)
    x, y = d[idx], e[idx]
    xy, xx = math.fsum((x * y).tolist()), math.fsum((x * x).tolist())   # no BLAS
    return xy / xx if xx > 0 else 0.0


def from_rows(rows) -> dict:
    """The ``"calibration"`` object of ``reproduce table-5.1``: per case, the unmodulated
    targets, what the unmodulated rows of ``rows`` (from
    :func:`~fdes_theory.apps.nav_episode.table_rows`) achieved, and whether each metric
    meets :data:`TOLERANCE`.

    Examples
    --------
    >>> row = {"case": "I", "coordinator": "unmodulated", "D_obs_mm": 2000.0,
    ...        "D_tra_mm": 8300.0, "t_nav_ms": 47000.0, "collisions_mean": 1.0,
    ...        "success_rate": 1.0}
    >>> from_rows([row])["I"]["within"]
    {'D_obs_mm': True, 'D_tra_mm': True, 't_nav_s': True, 'COL': True}
    """
    out = {}
    for r in rows:
        if r["coordinator"] != "unmodulated" or r["case"] not in TARGETS:
            continue
        got = {"D_obs_mm": r["D_obs_mm"], "D_tra_mm": r["D_tra_mm"],
               "t_nav_s": r["t_nav_ms"] / 1000.0, "COL": r["collisions_mean"]}
        out[r["case"]] = {"target": TARGETS[r["case"]], "achieved": got,
                          "reached": r["success_rate"], "tolerance": TOLERANCE,
                          "within": within(r["case"], got)}
    return out


def _case_segments(c) -> np.ndarray:
    """The edges (E, 2, 2) of the obstacles case ``c`` adds to the lab (walls and furniture
    left out)."""
    return np.concatenate([o.edges for o in c.world.obstacles[len(c.known.obstacles):]])


def route_clearance(n: int, *, lab: LabParams = LAB, step_mm: float = 20.0,
                    surfaces: str = "all") -> float:
    """The mean distance from the planned route to the nearest wall or obstacle of case
    ``n``'s world, sampled every ``step_mm`` along the route from the start.

    What a perfect range sensor, seeing every surface however far, would average on a robot
    that follows the route exactly; the unmodulated robot's D_obs is near it (it weaves
    about the route). It shows how far a lab can go towards Table 5.1's D_obs.
    ``surfaces="case"`` counts only the obstacles the case adds (§5.5's box, U or
    passage), the other reading of §5.5's "distance to the nearest obstacle".

    Examples
    --------
    >>> round(route_clearance(1) / 100) > 10
    True
    >>> route_clearance(1, surfaces="case") > route_clearance(1)
    True
    """
    from ..sim.planner import static_clearance
    from .cases import route

    if surfaces not in ("all", "case"):
        raise FDESValueError(f"surfaces: expected 'all' or 'case', got {surfaces!r}")
    c = ch5_case(n, lab)
    pts = np.vstack([c.start[:2], route(c.known, lab)])
    seg = np.diff(pts, axis=0)
    length = hypot(*seg.T)
    samples = np.vstack([pts[k] + t[:, None] * seg[k]
                         for k in range(len(seg))
                         for t in [np.arange(0.0, 1.0, step_mm / length[k])]])
    if surfaces == "case":
        return float(distance_to_segments(samples, _case_segments(c)).mean())
    return float(static_clearance(c.world, samples).mean())


def case_obstacle_distance(n: int, episode, *, lab: LabParams = LAB) -> float:
    """The mean distance (mm) from the robot's true position to the nearest obstacle that
    case ``n`` adds to the lab, over the episode's decision cycles: D_obs under the reading
    that counts the case's obstacles only (the map's, not the sonar's).

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> c = ch5_case(1)
    >>> ep = SimpleNamespace(pose=[(*c.start[:2], 0.0)])
    >>> case_obstacle_distance(1, ep) > 1000
    True
    """
    p = np.asarray(episode.pose, dtype=float)[:, :2]
    return float(distance_to_segments(p, _case_segments(ch5_case(n, lab))).mean())


def _odometry_episode(task):
    import dataclasses as dc

    from . import navigation as nav

    n, seed = task
    params = dc.replace(nav.CH5, subgoal_radius="fixed")
    return run_episode(ch5_case(n), Ch5Controller("unmodulated", params), seed,
                       time_limit_s=params.time_limit_factor
                       * _ne.LONGEST_SUCCESS_S[("I", "II", "III")[n - 1]])


def fit_radius_slope(seeds=range(4), *, mapper=map) -> float:
    """§5.8's radius model for the calibrated lab: :func:`radius_slope` of the unmodulated
    coordinator's runs in Cases I–III (fixed radius), rounded to 0.001 mm per mm. This is
    the value frozen as ``NavParams.radius_slope``."""
    eps = list(mapper(_odometry_episode, [(n, s) for n in (1, 2, 3) for s in seeds]))
    return round(radius_slope(eps), 3)
