"""Sensor faults injected into the simulated robot, and how each coordinator degrades.

The thesis's case for FDES is robustness to vague, noisy sensing (§1, §5.6). This
module makes that claim testable: it builds a faulty robot for a fault ``kind`` at a
``level``, runs seeded Chapter 5 episodes with every coordinator, and summarises
success and collisions with 95 % confidence intervals, plus a one-sided test of
"FDES does better than X".

Fault kinds (levels are the x axis of a degradation curve):

``dropout``
    probability that a sonar reading is lost (reads the maximum range), 0 … 1;
``spurious``
    probability of a spurious short echo, uniform in [0, true range), 0 … 1;
``dead``
    number of dead sonars, the ones nearest the heading first (no echo ever);
``slip``
    odometry over-reports distance and turn by this fraction (wheel slip);
``occlusion``, ``false_detection`` (Chapter 6's camera, :func:`pull_degradation`)
    probability that a frame sees nothing, or reports the box at a random bearing.

The level replaces the standard robot's own value of that kind (:class:`RobotSpec`
has 2 % dropouts, 1 % spurious echoes, no dead sonar and no slip) and keeps the rest
of its noise: level 0 of ``dropout`` is a robot that never loses an echo.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy import stats

from ..errors import FDESValueError, count, real_number, sequence
from ..sim.robot import RobotSpec
from ..stats import count_ci, wilson
from . import navigation as nav
from .nav_episode import run

__all__ = ["CAMERA_FAULTS", "FAULT_KINDS", "compare", "degradation", "faulty_camera",
           "faulty_robot", "pull_degradation", "pull_trial", "summarise", "trial"]

FAULT_KINDS = ("dropout", "spurious", "dead", "slip")
#: Chapter 6's camera faults (:func:`pull_degradation` only).
CAMERA_FAULTS = ("occlusion", "false_detection")


def faulty_robot(kind: str, level, base: RobotSpec | None = None) -> RobotSpec:
    """``base`` (default: the standard robot) with a fault of ``kind`` at ``level``.

    Examples
    --------
    >>> faulty_robot("dropout", 0.3).dropout_prob
    0.3
    >>> faulty_robot("dead", 2).dead_sonars        # the two forward-facing sonars
    (3, 4)
    >>> faulty_robot("dropout", 2)
    Traceback (most recent call last):
    ...
    fdes_theory.errors.FDESValueError: level: expected a probability in [0, 1], got 2
    """
    base = RobotSpec() if base is None else base
    if kind not in FAULT_KINDS:
        raise FDESValueError(f"kind: expected one of {', '.join(FAULT_KINDS)}, got {kind!r}")
    if kind == "dead":
        k = count(level, "level")
        if k > base.n_sonars:
            raise FDESValueError(f"level: expected at most {base.n_sonars} dead sonars, got {k}")
        nearest = np.argsort(np.abs(np.asarray(base.sonar_angles_deg)), kind="stable")
        return dataclasses.replace(base, dead_sonars=tuple(int(i) for i in nearest[:k]))
    level = real_number(level, "level")
    if kind == "slip":
        if level < 0:
            raise FDESValueError(f"level: expected a slip fraction ≥ 0, got {level}")
        return dataclasses.replace(base, odo_slip=level)
    if not 0 <= level <= 1:
        raise FDESValueError(f"level: expected a probability in [0, 1], got {level}")
    field = "dropout_prob" if kind == "dropout" else "spurious_prob"
    return dataclasses.replace(base, **{field: level})


def trial(kind: str, level, coordinator: str, case: int, seed: int, *,
          time_limit_s: float | None = None) -> dict:
    """One Chapter 5 episode under a fault: a dict of the task and its §5.5 metrics.

    A pure function of its arguments (the seed fixes every noise stream), so trials
    can run in any order or process.
    """
    ep = run(5, case, coordinator, seed, robot=faulty_robot(kind, level),
             time_limit_s=time_limit_s)
    m = ep.metrics
    return {"kind": kind, "level": level, "coordinator": coordinator, "case": case,
            "seed": seed, "reached": bool(m["reached"]), "collisions": int(m["COL"]),
            "t_nav_ms": float(m["t_nav_ms"])}


def degradation(kind: str, levels, *, case: int = 2, seeds=tuple(range(10)),
                coordinators=nav.COORDINATORS, time_limit_s: float | None = None,
                mapper=map) -> list[dict]:
    """Every trial of a degradation study: ``levels`` × ``coordinators`` × ``seeds``.

    ``mapper`` runs the trials (the built-in ``map`` by default; a parallel map that
    keeps the order, e.g. ``Pool.map``, gives the same results faster).
    """
    return _study(trial, faulty_robot, kind, levels, coordinators, nav.COORDINATORS,
                  "coordinators", case, seeds, time_limit_s, mapper)


def _study(run, check_fault, kind, levels, names, allowed, field, case, seeds, limit, mapper):
    """The trials ``run(kind, level, name, case, seed)`` of ``levels × names × seeds``,
    validated first and mapped in that order."""
    levels = sequence(levels, "levels", "fault levels")
    names = sequence(names, field, "names")
    seeds = [count(s, "seeds") for s in sequence(seeds, "seeds", "seeds (whole numbers)")]
    for n in names:
        if n not in allowed:
            raise FDESValueError(f"{field}: expected names among {', '.join(allowed)}, "
                                 f"got {n!r}")
    for lv in levels:
        check_fault(kind, lv)  # fail fast on a bad kind or level
    tasks = [(run, (kind, lv, n, case, s), limit) for lv in levels for n in names for s in seeds]
    return list(mapper(_run_task, tasks))


def _run_task(task):
    run, args, limit = task
    return run(*args, time_limit_s=limit)


def faulty_camera(kind: str, level):
    """Chapter 6's bearing camera with a fault: ``occlusion`` (a frame sees nothing) or
    ``false_detection`` (the box reported at a random bearing), each with probability
    ``level``.

    Examples
    --------
    >>> faulty_camera("occlusion", 0.2).miss_prob
    0.2
    """
    from ..sim.pulling import BearingCameraSpec

    if kind not in CAMERA_FAULTS:
        raise FDESValueError(f"kind: expected one of {', '.join(CAMERA_FAULTS)}, got {kind!r}")
    level = real_number(level, "level")
    if not 0 <= level <= 1:
        raise FDESValueError(f"level: expected a probability in [0, 1], got {level}")
    field = "miss_prob" if kind == "occlusion" else "false_prob"
    return BearingCameraSpec(**{field: level})


def pull_trial(kind: str, level, method: str, case: int, seed: int, *,
               time_limit_s: float | None = None) -> dict:
    """One Chapter 6 episode under a sonar, odometry or camera fault; ``reached`` is
    anchoring success (Table 6.2)."""
    from .pull_episode import pull_trial as run_trial
    from .pull_episode import standard_robot

    if kind in CAMERA_FAULTS:
        robot, camera = standard_robot(), faulty_camera(kind, level)
    else:
        robot, camera = faulty_robot(kind, level, base=standard_robot()), None
    m = run_trial(case, method, seed, time_limit_s=time_limit_s, robot=robot, camera=camera)
    return {"kind": kind, "level": level, "coordinator": method, "case": case, "seed": seed,
            "reached": bool(m["anchoring_success"]), "collisions": int(m["collisions"]),
            "goal_reached": bool(m["goal_reached"])}


def pull_degradation(kind: str, levels, *, case: int = 3, seeds=tuple(range(10)),
                     methods=("fdes", "sequencing"), time_limit_s: float | None = None,
                     mapper=map) -> list[dict]:
    """:func:`degradation` for Chapter 6's box pulling: ``levels`` × ``methods`` × ``seeds``."""
    check = faulty_camera if kind in CAMERA_FAULTS else faulty_robot
    return _study(pull_trial, check, kind, levels, methods, ("fdes", "sequencing"), "methods",
                  case, seeds, time_limit_s, mapper)


def summarise(trials) -> list[dict]:
    """One row per (level, coordinator): success rate with its 95 % Wilson interval,
    mean collisions with a 95 % t interval (cut at 0).

    Examples
    --------
    >>> rows = summarise([{"level": 0, "coordinator": "fdes", "reached": r, "collisions": c}
    ...                   for r, c in [(True, 0), (True, 1), (False, 3)]])
    >>> rows[0]["successes"], rows[0]["trials"], round(rows[0]["success_ci"][0], 3)
    (2, 3, 0.208)
    """
    groups: dict = {}
    for t in trials:
        groups.setdefault((t["level"], t["coordinator"]), []).append(t)
    rows = []
    for (level, coordinator), ts in groups.items():
        n = len(ts)
        k = sum(t["reached"] for t in ts)
        col = np.array([t["collisions"] for t in ts], dtype=float)
        rows.append({"level": level, "coordinator": coordinator, "trials": n, "successes": k,
                     "success_rate": k / n, "success_ci": wilson(k, n),
                     "collisions_mean": float(col.mean()),
                     "collisions_ci": count_ci(col)})
    return rows


def compare(trials, better: str = "fdes", other: str = "des") -> dict:
    """One-sided tests of "``better`` copes with the faults better than ``other``",
    pooled over every level in ``trials``.

    Success: Fisher's exact test on the 2×2 table of reached / not reached
    (alternative: ``better`` succeeds more often). Collisions: the Mann–Whitney U
    test (alternative: ``better`` collides less). Small p-values support the claim.

    Examples
    --------
    >>> ts = ([{"coordinator": "fdes", "reached": True, "collisions": 0}] * 8
    ...       + [{"coordinator": "des", "reached": False, "collisions": 2}] * 8)
    >>> r = compare(ts)
    >>> r["success_p"] < 0.001, r["collisions_p"] < 0.001
    (True, True)
    """
    a = [t for t in trials if t["coordinator"] == better]
    b = [t for t in trials if t["coordinator"] == other]
    if not a or not b:
        raise FDESValueError(f"trials: expected trials of both {better!r} and {other!r}")
    ka, kb = sum(t["reached"] for t in a), sum(t["reached"] for t in b)
    _, p_success = stats.fisher_exact([[ka, len(a) - ka], [kb, len(b) - kb]],
                                      alternative="greater")
    ca = [t["collisions"] for t in a]
    cb = [t["collisions"] for t in b]
    p_col = (1.0 if ca == cb and len(set(ca)) == 1 else
             float(stats.mannwhitneyu(ca, cb, alternative="less").pvalue))
    return {"better": better, "other": other, "trials": (len(a), len(b)),
            "success_rates": (ka / len(a), kb / len(b)), "success_p": float(p_success),
            "collisions_means": (float(np.mean(ca)), float(np.mean(cb))),
            "collisions_p": p_col}
