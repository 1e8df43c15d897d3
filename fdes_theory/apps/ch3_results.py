"""Chapter 3's navigation results (§3.4.3) over seeded episodes, next to what the thesis reports.

The thesis prints no table for Chapter 3: §3.4.3 and Fig. 3.12–3.16 describe, for
each of Cases I–IV and Methods 1–3, whether the robot reached the target, whether
it collided, and how the methods compare in path length, time and smoothness.
:data:`THESIS` records those statements; :func:`results` runs every case and method
over several seeds (sensor noise differs per seed), :func:`summary` reduces the
episodes to one row per case and method, and :func:`claims` checks each statement
of §3.4.3 against the rows.
"""

from __future__ import annotations

import numpy as np

from ..errors import FDESValueError
from .nav_episode import CH3_CONTROLLERS, episodes

__all__ = ["CASES", "METHOD_NAMES", "THESIS", "claims", "results", "summary"]

CASES = ("I", "II", "III", "IV")
METHOD_NAMES = {"schema": "Method 1", "unmodulated": "Method 2", "fuzzy": "Method 3"}

#: §3.4.3, per (case, method): did the robot reach the target, did it collide
#: (None: the thesis does not say).
THESIS = {
    # Method 1: "Both in Cases I and II, the robot is trapped in a local minimum and fails
    # to reach the target"; in Cases III and IV it "exhibits oscillatory trajectories" and
    # is compared with Method 3 by travelled distance and time, so it arrived.
    ("I", "schema"): {"reached": False, "collided": None},
    ("II", "schema"): {"reached": False, "collided": None},
    ("III", "schema"): {"reached": True, "collided": None},
    ("IV", "schema"): {"reached": True, "collided": None},
    # Method 2: "In Case I (Fig. 3.12(c)) and III (Fig. 3.14(c)), the robot collided with
    # the obstacle at point p"; it "produces the shortest traveled distance", so it arrived.
    ("I", "unmodulated"): {"reached": True, "collided": True},
    ("II", "unmodulated"): {"reached": True, "collided": None},
    ("III", "unmodulated"): {"reached": True, "collided": True},
    ("IV", "unmodulated"): {"reached": True, "collided": None},
    # Method 3: "successfully completed the navigational tasks ... collision-less navigation"
    **{(c, "fuzzy"): {"reached": True, "collided": False} for c in CASES},
}


def results(seeds, *, cases=(1, 2, 3, 4), time_limit_s: float | None = None,
            workers: int | None = None, scheduler: str | None = None) -> dict:
    """``{(case number, method): [Episode per seed]}`` for every case and Chapter 3 method.

    The episodes run in parallel through :func:`fdes_theory.sweep.sweep` (``workers``
    local processes, default every core, or the Dask cluster at ``scheduler``).
    """
    seeds = list(seeds)
    if not seeds:
        raise FDESValueError("seeds: expected at least one seed, got none")
    keys = [(n, m) for n in cases for m in CH3_CONTROLLERS]
    return episodes(3, keys, seeds, time_limit_s=time_limit_s, workers=workers,
                    scheduler=scheduler, label="chapter-3")


def _mean_sd(values):
    v = np.asarray(values, dtype=float)
    if v.size == 0:
        return float("nan"), float("nan")
    return float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else float("nan")


def summary(runs: dict) -> list[dict]:
    """One row per key of ``runs`` (lists of :class:`~fdes_theory.apps.nav_episode.Episode`).

    Returns
    -------
    list of dict
        ``case, method, trials, reached`` (episodes that reached the target),
        ``collided`` (episodes with at least one collision), ``collisions_mean`` and
        ``collisions_sd`` over all episodes, and the mean and sample sd (NaN below two
        episodes) of ``D_tra_mm``, ``t_nav_s`` and ``dv_deg_s2`` over the episodes
        that reached the target (NaN when none did), then the thesis's ``thesis_reached``
        and ``thesis_collided`` (None where it is silent).

    Examples
    --------
    >>> from fdes_theory.apps.nav_episode import Episode
    >>> ep = Episode("I", "fuzzy", 0, np.zeros((1, 2)), metrics={
    ...     "reached": True, "COL": 2, "D_tra_mm": 9000.0, "t_nav_ms": 60000.0,
    ...     "dv_deg_s2": 10.0})
    >>> row = summary({(1, "fuzzy"): [ep, ep]})[0]
    >>> row["reached"], row["collided"], row["D_tra_mm"], row["D_tra_sd_mm"], row["thesis_collided"]
    (2, 2, 9000.0, 0.0, False)
    """
    rows = []
    for eps in runs.values():
        m = [e.metrics for e in eps]
        ok = [x for x in m if x["reached"]]
        col_mean, col_sd = _mean_sd([x["COL"] for x in m])
        row = {"case": eps[0].case, "method": eps[0].coordinator, "trials": len(eps),
               "reached": len(ok), "collided": sum(x["COL"] > 0 for x in m),
               "collisions_mean": col_mean, "collisions_sd": col_sd}
        for key, out, unit, scale in (("D_tra_mm", "D_tra", "mm", 1.0),
                                      ("t_nav_ms", "t_nav", "s", 1e-3),
                                      ("dv_deg_s2", "dv", "deg_s2", 1.0)):
            mean, sd = _mean_sd([x[key] * scale for x in ok])
            row[f"{out}_{unit}"], row[f"{out}_sd_{unit}"] = mean, sd
        thesis = THESIS.get((row["case"], row["method"]), {"reached": None, "collided": None})
        row["thesis_reached"], row["thesis_collided"] = thesis["reached"], thesis["collided"]
        rows.append(row)
    return rows


def claims(rows: list[dict]) -> list[dict]:
    """Each statement of §3.4.3 checked against :func:`summary`'s rows.

    Returns
    -------
    list of dict
        ``claim`` (the thesis's statement, in short), ``ours`` (what the rows show)
        and ``holds``: True, False, or None when the rows cannot decide it (e.g. a
        comparison of path lengths when a method never arrived).
    """
    by = {(r["case"], r["method"]): r for r in rows}
    cases = [c for c in CASES if all((c, m) in by for m in METHOD_NAMES)]
    out = []

    def add(claim, ours, holds):
        out.append({"claim": claim, "ours": ours, "holds": holds})

    # reached / collided, cell by cell where the thesis says something
    for c in cases:
        for m in METHOD_NAMES:
            r, t = by[(c, m)], THESIS[(c, m)]
            if t["reached"] is not None:
                k = r["reached"] if t["reached"] else r["trials"] - r["reached"]
                word = "reaches" if t["reached"] else "does not reach"
                add(f"Case {c}: {METHOD_NAMES[m]} {word} the target",
                    f"reached in {r['reached']} of {r['trials']} episodes", k == r["trials"])
            if t["collided"] is not None:
                k = r["collided"] if t["collided"] else r["trials"] - r["collided"]
                word = "collides" if t["collided"] else "does not collide"
                add(f"Case {c}: {METHOD_NAMES[m]} {word}",
                    f"collided in {r['collided']} of {r['trials']} episodes "
                    f"({r['collisions_mean']:.1f} collisions on average)",
                    k == r["trials"])
    if not cases:
        return out
    # Method 2 "experiences the highest number of collisions"
    total = {m: sum(by[(c, m)]["collisions_mean"] for c in cases) for m in METHOD_NAMES}
    add("Method 2 collides the most", ", ".join(
        f"{METHOD_NAMES[m]} {total[m]:.1f}" for m in METHOD_NAMES) + " collisions per episode "
        "(summed over the cases)", total["unmodulated"] >= max(total.values()))
    # Method 2 has "the shortest traveled distance and navigation time, and the smoothest
    # trajectory"; Method 1 a "higher traveled distance, and higher navigation time" than 3
    for key, what in (("D_tra_mm", "the shortest path"), ("t_nav_s", "the shortest time"),
                      ("dv_deg_s2", "the smoothest trajectory (least Δv)")):
        wins, seen = 0, 0
        for c in cases:
            vals = {m: by[(c, m)][key] for m in METHOD_NAMES if by[(c, m)]["reached"]}
            if "unmodulated" in vals and len(vals) > 1:
                seen += 1
                wins += vals["unmodulated"] <= min(vals.values())
        add(f"Method 2 has {what}", f"in {wins} of the {seen} cases where it and another "
            "method arrived", None if seen == 0 else wins == seen)
    for key, what in (("D_tra_mm", "a longer path"), ("t_nav_s", "a longer time")):
        both = [c for c in ("III", "IV") if c in cases
                and by[(c, "schema")]["reached"] and by[(c, "fuzzy")]["reached"]]
        longer = sum(by[(c, "schema")][key] > by[(c, "fuzzy")][key] for c in both)
        add(f"Cases III, IV: Method 1 has {what} than Method 3",
            f"in {longer} of the {len(both)} cases where both arrived" if both else
            "Method 1 or Method 3 never arrived in Cases III and IV",
            None if not both else longer == len(both))
    return out
