"""What Chapter 3's statements (§3.4.3) depend on: a Latin-hypercube study over its lost choices.

Chapter 3 prints no table; :mod:`fdes_theory.apps.ch3_results` turns §3.4.3's
statements into checks on seeded episodes. This study runs them on the calibrated lab
of Chapter 5 (the same lab, §3.4.2), for the default parameter set
(:data:`~fdes_theory.apps.fuzzy_schemas.CH3_PARAMS`) and an ``n``-point Latin hypercube
(:func:`scipy.stats.qmc.LatinHypercube`, seeded) over the choices Fig. 3.10–3.11 left
open (:data:`FACTORS`, through :func:`~fdes_theory.apps.sensitivity.ch3_params`).
Methods 1 and 2 do not read the membership functions, so they run once per seed and
serve every setting.
"""

from __future__ import annotations

from . import ch3_results as ch3
from . import nav_episode as _ne
from .cases import ch3_case
from .nav_episode import Ch3Controller, run_episode
from .sensitivity import ch3_params

__all__ = ["CASES", "DEFAULT", "FACTORS", "READINGS", "design", "one", "rerun", "study",
           "summary"]

#: The choices varied and their plausible ranges
#: (see :class:`~fdes_theory.apps.fuzzy_schemas.Ch3Params`).
FACTORS = {
    "obstacle_range_mm": (1500.0, 3000.0),   # z1^O's range: 3 … 6 robot widths
    "subgoal_range_mm": (2000.0, 4000.0),    # z1^R's range: 2 … 4 subgoal spacings
    "overlap": (0.25, 0.75),                 # λ of every input
}
#: The open readings run beside the default set (one setting per value; every method reads
#: them): how wall-follow's side carries over (``Ch3Params.wall_follow_keep_deg``).
READINGS = {"wall_follow_keep_deg": (15.0, 90.0)}
DEFAULT = {"obstacle_range_mm": 2000.0, "subgoal_range_mm": 3000.0, "overlap": 0.5,
           "wall_follow_keep_deg": 0.0}
CASES = (1, 2, 3, 4)


def design(n: int, *, seed: int = 20062) -> list[dict]:
    """The default first, then an ``n``-point Latin hypercube over :data:`FACTORS`, then
    the default set under each value of :data:`READINGS`.

    Examples
    --------
    >>> [s["default"] for s in design(2)]
    [True, False, False, False, False]
    >>> design(0)[-1]["options"]["wall_follow_keep_deg"]
    90.0
    """
    from scipy.stats import qmc

    out = [{"options": dict(DEFAULT), "default": True}]
    if n >= 1:
        for row in qmc.LatinHypercube(d=len(FACTORS), seed=seed).random(n):
            point = {k: round(float(lo + x * (hi - lo)), 3)
                     for x, (k, (lo, hi)) in zip(row, FACTORS.items(), strict=True)}
            out.append({"options": {**DEFAULT, **point}, "default": False})
    out += [{"options": {**DEFAULT, name: v}, "default": False}
            for name, values in READINGS.items() for v in values]
    return out


def _task(task):
    options, n, method, seed = task
    # Methods 1 and 2 read no membership function, only the readings
    mine = options if method == "fuzzy" else {k: options[k] for k in READINGS if k in options}
    ctl = Ch3Controller(method, params=ch3_params(**mine))
    ep = run_episode(ch3_case(n), ctl, seed, time_limit_s=_ne.CH3_TIME_LIMIT_S)  # never QUICK
    m = ep.metrics
    return {"n": n, "case": ep.case, "coordinator": method, "seed": seed,
            **{k: float(v) for k, v in m.items() if k not in ("reached", "COL")},
            "reached": bool(m["reached"]), "COL": int(m["COL"])}


def _rows_by_key(rows):
    out = {}
    order = list(_ne.CH3_CONTROLLERS)
    for r in sorted(rows, key=lambda r: (r["n"], order.index(r["coordinator"]))):
        out.setdefault((r["n"], r["coordinator"]), []).append(r)
    return out


class _Ep:   # what ch3_results.summary reads of an Episode
    def __init__(self, row):
        self.case, self.coordinator, self.metrics = row["case"], row["coordinator"], row


def summary(rows) -> list[dict]:
    """:func:`ch3_results.summary` of stored episode rows."""
    return ch3.summary({k: [_Ep(r) for r in v] for k, v in _rows_by_key(rows).items()})


def _result(episodes) -> dict:
    """A setting's result: ``rows`` (the :func:`summary` rows the claims register reads)
    and ``episodes`` (one row per episode)."""
    episodes = list(episodes)
    return {"rows": summary(episodes), "episodes": episodes}


def one(setting: dict, *, seeds=(0, 1), mapper=map) -> dict:
    """One setting's result: every case × method × seed."""
    o = setting["options"]
    tasks = [(o, n, m, s) for n in CASES for m in _ne.CH3_CONTROLLERS for s in seeds]
    return _result(mapper(_task, tasks))


def rerun(options: dict, n: int, method: str, seed: int) -> dict:
    """One stored episode row computed again."""
    return _task((options, n, method, seed))


def study(n: int = 8, *, seeds=(0, 1), workers: int | None = 2) -> dict:
    """The stored-study form ``{"design", "settings", "results"}``."""
    from ..sweep import sweep

    def mapper(f, tasks):
        return sweep(f, list(tasks), workers=workers, label="ch3-claims")

    settings = design(n)
    seeds = list(seeds)
    def reading(options):
        return tuple((k, options[k]) for k in READINGS)

    readings = sorted({reading(s["options"]) for s in settings})
    tasks = [(dict(r), c, m, sd) for r in readings for c in CASES
             for m in ("schema", "unmodulated") for sd in seeds]
    tasks += [(s["options"], c, "fuzzy", sd) for s in settings for c in CASES for sd in seeds]
    done = list(mapper(_task, tasks))
    k = len(CASES) * len(seeds)
    fixed = {r: done[i * 2 * k:(i + 1) * 2 * k] for i, r in enumerate(readings)}
    fuzzy = done[len(readings) * 2 * k:]
    results = [_result(fuzzy[i * k:(i + 1) * k] + fixed[reading(s["options"])])
               for i, s in enumerate(settings)]
    text = (f"the default set, a {n}-point Latin hypercube (scipy.stats.qmc, seed 20062) "
            f"over {', '.join(FACTORS)}, and the default set under "
            + ", ".join(f"{k} = {v:g}" for k, vs in READINGS.items() for v in vs)
            + f"; Cases I–IV × Methods 1–3 × seeds {seeds} (Methods 1 and 2 read no "
            f"membership function: run once per reading, shared)")
    return {"design": text, "settings": settings, "results": results}




def readings_markdown(stored: dict) -> str:
    """The default set under each value of :data:`READINGS`, from a stored study: per case
    and method, the episodes that reached the target and the contact episodes per run."""
    from ..report import markdown_table

    names = list(_ne.CH3_CONTROLLERS)
    rows = []
    for s, r in zip(stored["settings"], stored["results"], strict=True):
        o = s["options"]
        if any(o[k] != v for k, v in DEFAULT.items() if k not in READINGS):
            continue
        for n in CASES:
            row = {"reading": ", ".join(f"{k} = {o[k]:g}" for k in READINGS),
                   "case": ("I", "II", "III", "IV")[n - 1]}
            for m in names:
                eps = [e for e in r["episodes"] if e["n"] == n and e["coordinator"] == m]
                contacts = sum(e["COL"] for e in eps) / max(len(eps), 1)
                row[m] = (f"{sum(e['reached'] for e in eps)}/{len(eps)} reached, "
                          f"{contacts:.1f} contacts per run")
            rows.append(row)
    return markdown_table(rows, ["reading", "case", *names],
                          ["reading", "case", *(f"Method {i + 1} ({m})"
                                                for i, m in enumerate(names))])
