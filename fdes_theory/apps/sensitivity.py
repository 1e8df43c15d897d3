"""How much Chapter 5's results depend on the values chosen where the thesis is silent.

Fig. 5.4's membership functions are lost, so :data:`~fdes_theory.apps.navigation.CH5`
chooses their ranges and the overlap λ (§4.5). This module varies one chosen value at a
time around that set (:data:`VARIATIONS`), runs seeded FDES episodes for each variant,
and reports success, collisions and path length per variant and case.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..errors import FDESValueError
from . import navigation as nav
from .cases import ch5_case
from .nav_episode import Ch5Controller, run_episode

__all__ = ["VARIATIONS", "sensitivity", "variant"]

#: One-at-a-time variations of the chosen Chapter 5 values, CH5's among them; obstacle_mm's
#: widest is the sonar's whole range (5 m), detect_mm's finite ones a sphere of influence.
VARIATIONS = {
    "obstacle_mm": ((0.0, 600.0), (0.0, 1000.0), (0.0, 1500.0), (0.0, 5000.0)),
    "subgoal_gap_mm": ((0.0, 600.0), (0.0, 1000.0), (0.0, 1500.0)),
    "overlap": (0.1, 0.2, 0.35),
    "detect_mm": (1000.0, 2000.0, float("inf")),
}


def variant(name: str, value) -> nav.NavParams:
    """:data:`~fdes_theory.apps.navigation.CH5` with one chosen value replaced.

    Examples
    --------
    >>> variant("overlap", 0.35).overlap
    0.35
    """
    if name not in VARIATIONS:
        raise FDESValueError(f"name: expected a chosen value ({', '.join(VARIATIONS)}), "
                             f"got {name!r}")
    return dataclasses.replace(nav.CH5, **{name: value})


def _trial(task):
    name, value, case, seed, coordinator, limit = task
    ctl = Ch5Controller(coordinator, params=variant(name, value))
    m = run_episode(ch5_case(case), ctl, seed, time_limit_s=limit).metrics
    return {"parameter": name, "value": value, "case": case, "seed": seed,
            "reached": bool(m["reached"]), "collisions": int(m["COL"]),
            "D_tra_mm": float(m["D_tra_mm"])}


def sensitivity(*, cases=(1, 2, 3), seeds=(0,), coordinator: str = "fdes",
                time_limit_s: float | None = None, mapper=map) -> list[dict]:
    """One row per (parameter, value, case): success rate, mean collisions, mean D_tra
    of the episodes that reached the goal (NaN when none did).

    The CH5 set itself is run once per case and listed under every parameter.
    ``mapper`` runs the trials (a parallel, order-keeping map gives the same rows).
    """
    tasks, seen = [], {}
    for name, values in VARIATIONS.items():
        for value in values:
            for c in cases:
                for s in seeds:
                    tasks.append((name, value, c, s, coordinator, time_limit_s))
    # the base set appears once per parameter: run it once
    key = lambda t: (variant(t[0], t[1]), t[2], t[3])  # noqa: E731
    unique = []
    for t in tasks:
        if key(t) not in seen:
            seen[key(t)] = len(unique)
            unique.append(t)
    results = list(mapper(_trial, unique))
    trials = [dict(results[seen[key(t)]], parameter=t[0], value=t[1]) for t in tasks]
    rows: dict = {}
    for t in trials:
        rows.setdefault((t["parameter"], t["value"], t["case"]), []).append(t)
    out = []
    for (name, value, c), ts in rows.items():
        ok = [t["D_tra_mm"] for t in ts if t["reached"]]
        out.append({"parameter": name, "value": value, "case": c, "trials": len(ts),
                    "success_rate": sum(t["reached"] for t in ts) / len(ts),
                    "collisions_mean": float(np.mean([t["collisions"] for t in ts])),
                    "D_tra_mm": float(np.mean(ok)) if ok else float("nan")})
    return out
