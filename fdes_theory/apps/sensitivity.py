"""How much the navigation results depend on the values chosen where the thesis is silent.

The membership functions of Chapter 3 (Fig. 3.10–3.11) and Chapter 5 (Fig. 5.4) are
lost, so :data:`~fdes_theory.apps.fuzzy_schemas.CH3_PARAMS` and
:data:`~fdes_theory.apps.navigation.CH5` choose their ranges and overlaps (§4.5). This
module varies one chosen value at a time around a chapter's set (:data:`CH3_VARIATIONS`,
:data:`VARIATIONS`), runs seeded episodes for each variant, and reports success,
collisions and path length per variant and case.
"""

from __future__ import annotations

import dataclasses
import inspect

import numpy as np

from ..errors import FDESValueError
from ..membership import partition
from . import fuzzy_schemas as fs
from . import navigation as nav
from .cases import case
from .nav_episode import Ch3Controller, Ch5Controller, controller, run_episode

__all__ = ["CH3_VARIATIONS", "VARIATIONS", "ch3_params", "chosen_value", "sensitivity",
           "variant"]

#: One-at-a-time variations of the chosen Chapter 5 values, CH5's among them; obstacle_mm's
#: widest reaches the sonar's whole range (5 m), detect_mm's finite ones a sphere of
#: influence. (The claims study of :mod:`~fdes_theory.apps.nav_study` varies them jointly.)
VARIATIONS = {
    "obstacle_mm": ((300.0, 1500.0), (600.0, 2400.0), (600.0, 5000.0)),
    "subgoal_gap_mm": ((0.0, 600.0), (0.0, 1000.0), (0.0, 1500.0)),
    "overlap": (0.2, 0.3, 0.45),
    "detect_mm": (1000.0, 2000.0, float("inf")),
}

#: One-at-a-time variations of the chosen Chapter 3 values (the middle one is CH3_PARAMS's);
#: see :func:`ch3_params` for what each one changes.
CH3_VARIATIONS = {
    "obstacle_range_mm": (1500.0, 2000.0, 3000.0),
    "subgoal_range_mm": (2000.0, 3000.0, 4000.0),
    "overlap": (0.25, 0.5, 0.75),
}


def ch3_params(*, obstacle_range_mm: float = 2000.0, subgoal_range_mm: float = 3000.0,
               overlap: float = 0.5, wall_follow_keep_deg: float = 0.0) -> fs.Ch3Params:
    """:data:`~fdes_theory.apps.fuzzy_schemas.CH3_PARAMS`'s recipe with its three choices open
    (and the reading ``wall_follow_keep_deg``, :class:`~fdes_theory.apps.fuzzy_schemas.Ch3Params`).

    Every input is split into three equal triangles (§4.5.5) crossing at ``overlap``
    (λ, §4.5.3): the closest-obstacle distance (z₁ᴼ = z₁ᵂ = z₂ᴿ = z₂ᵀ) on
    ``[0, obstacle_range_mm]``, the nearest-subgoal distance z₁ᴿ on
    ``[0, subgoal_range_mm]`` and the second-subgoal distance z₁ᵀ one subgoal spacing
    (1000 mm) further, the angles on [0°, 180°] (eq. 3.8 fixes the middle set at 90°).
    The output sets of β stay as they are. The defaults give CH3_PARAMS itself.

    Examples
    --------
    >>> ch3_params() == fs.CH3_PARAMS
    True
    >>> ch3_params(subgoal_range_mm=2000).target_distance[-1].xs[-1]
    3000.0
    """
    d = partition(0.0, float(obstacle_range_mm), 3, overlap=overlap)
    a = partition(0, 180, 3, overlap=overlap)
    return dataclasses.replace(
        fs.CH3_PARAMS, obstacle_distance=d, obstacle_angle=a, cooperation_angle=a,
        subgoal_distance=partition(0, float(subgoal_range_mm), 3, overlap=overlap),
        target_distance=partition(0, float(subgoal_range_mm) + 1000.0, 3, overlap=overlap),
        wall_follow_keep_deg=wall_follow_keep_deg)


def _chapter(chapter):
    if chapter not in (3, 5):
        raise FDESValueError(f"chapter: expected 3 or 5, got {chapter!r}")
    return CH3_VARIATIONS if chapter == 3 else VARIATIONS


def _check_name(name, variations):
    if name not in variations:
        raise FDESValueError(f"name: expected a chosen value ({', '.join(variations)}), "
                             f"got {name!r}")


def chosen_value(name: str, *, chapter: int = 5):
    """The value the chapter's parameter set chose for ``name`` (one of its variations).

    Examples
    --------
    >>> chosen_value("overlap"), chosen_value("overlap", chapter=3)
    (0.2, 0.5)
    """
    variations = _chapter(chapter)
    _check_name(name, variations)
    if chapter == 5:
        return getattr(nav.CH5, name)
    return inspect.signature(ch3_params).parameters[name].default


def variant(name: str, value, *, chapter: int = 5):
    """The chapter's parameter set with one chosen value replaced.

    Chapter 5: :data:`~fdes_theory.apps.navigation.CH5` with the field ``name``
    replaced; Chapter 3: :func:`ch3_params` with the keyword ``name``.

    Examples
    --------
    >>> variant("overlap", 0.35).overlap
    0.35
    >>> variant("obstacle_range_mm", 3000.0, chapter=3).obstacle_distance[1].xs
    (0.0, 1500.0, 3000.0)
    """
    variations = _chapter(chapter)
    _check_name(name, variations)
    if chapter == 3:
        return ch3_params(**{name: value})
    return dataclasses.replace(nav.CH5, **{name: value})


def _trial(task):
    chapter, name, value, n, seed, coordinator, limit = task
    params = variant(name, value, chapter=chapter)
    ctl = (Ch3Controller(coordinator, params=params) if chapter == 3
           else Ch5Controller(coordinator, params=params))
    m = run_episode(case(chapter, n), ctl, seed, time_limit_s=limit).metrics
    return {"parameter": name, "value": value, "case": n, "seed": seed,
            "reached": bool(m["reached"]), "collisions": int(m["COL"]),
            "D_tra_mm": float(m["D_tra_mm"])}


def sensitivity(*, chapter: int = 5, cases=None, seeds=(0,), coordinator: str | None = None,
                time_limit_s: float | None = None, mapper=map) -> list[dict]:
    """One row per (parameter, value, case) of the chapter's one-at-a-time study.

    Parameters
    ----------
    chapter
        5 (default: :data:`VARIATIONS` around CH5, coordinator ``fdes``, cases 1–3) or 3
        (:data:`CH3_VARIATIONS` around CH3_PARAMS, coordinator ``fuzzy``, cases 1–4).
    cases, seeds, coordinator
        What to run for every variant; None picks the chapter's default.
    time_limit_s
        Robot time per episode (None: :func:`~fdes_theory.apps.nav_episode.max_time_s`).
    mapper
        Runs the trials, ``mapper(func, tasks)``; a parallel, order-keeping map such
        as ``lambda f, t: sweep(f, list(t))`` gives the same rows.

    Returns
    -------
    list of dict
        ``parameter, value, chosen`` (whether it is the chapter's own value), ``case,
        trials, success_rate, collisions_mean`` and ``D_tra_mm``, the mean path length
        of the episodes that reached the goal (NaN when none did). The chapter's own
        set is run once per case and seed and listed under every parameter.

    Examples
    --------
    >>> rows = sensitivity(chapter=3, cases=(2,), time_limit_s=0.2)
    >>> len(rows), rows[1]["chosen"], sorted(rows[1])[:3]
    (9, True, ['D_tra_mm', 'case', 'chosen'])
    """
    variations = _chapter(chapter)
    coordinator = ("fuzzy" if chapter == 3 else "fdes") if coordinator is None else coordinator
    controller(chapter, coordinator)  # validates the name before anything runs
    cases = ((1, 2, 3, 4) if chapter == 3 else (1, 2, 3)) if cases is None else tuple(cases)
    for n in cases:
        case(chapter, n)  # validates the case number before anything runs
    seeds = tuple(seeds)
    tasks = [(chapter, name, value, n, s, coordinator, time_limit_s)
             for name, values in variations.items() for value in values
             for n in cases for s in seeds]
    # the chapter's own set appears once per parameter: run it once
    key = lambda t: (variant(t[1], t[2], chapter=chapter), t[3], t[4])  # noqa: E731
    seen, unique = {}, []
    for t in tasks:
        if key(t) not in seen:
            seen[key(t)] = len(unique)
            unique.append(t)
    results = list(mapper(_trial, unique))
    trials = [dict(results[seen[key(t)]], parameter=t[1], value=t[2]) for t in tasks]
    rows: dict = {}
    for t in trials:
        rows.setdefault((t["parameter"], t["value"], t["case"]), []).append(t)
    out = []
    for (name, value, n), ts in rows.items():
        ok = [t["D_tra_mm"] for t in ts if t["reached"]]
        out.append({"parameter": name, "value": value,
                    "chosen": value == chosen_value(name, chapter=chapter), "case": n,
                    "trials": len(ts),
                    "success_rate": sum(t["reached"] for t in ts) / len(ts),
                    "collisions_mean": float(np.mean([t["collisions"] for t in ts])),
                    "D_tra_mm": float(np.mean(ok)) if ok else float("nan")})
    return out
