"""What Chapter 5's claims depend on: a Latin-hypercube study over the lost choices.

The thesis's claims about its navigation results (Table 5.1, §5.6–5.7) are judged
here on the calibrated lab (:data:`~fdes_theory.apps.cases.LAB`, frozen before any
coordinator but the unmodulated one ran on it), for the default reconstruction
(:data:`~fdes_theory.apps.navigation.CH5`) and for settings spread over the plausible
space of what the thesis leaves open (:data:`FACTORS`): the engine's open readings
(``carry``, ``rescale``, ``step1_ties``, when the engine has them), the subgoal radius,
the ranges of Fig. 5.4 and the overlap λ. The settings are a Latin hypercube
(:func:`scipy.stats.qmc.LatinHypercube`, seeded) of ``n`` points, plus the default.

Each setting runs Cases I–III with every coordinator, and the moving obstacle of §5.7
with the FDES coordinator, over a few seeds (:func:`one`); its result is a list of
episode rows. The claims register (:mod:`fdes_theory.claims`, Chapter 5) judges each
claim on every setting's rows; the study is stored as ``ch5``
(:mod:`fdes_theory.studies`). Its default setting runs 20 seeds: its Cases I–III rows are
Table 5.1. The calibration is stored beside it as ``ch5_calibration``
(:func:`calibration_study`).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..errors import FDESValueError
from ..sim.geometry import hypot
from . import navigation as nav
from .cases import ch5_case
from .nav_episode import Ch5Controller, run_episode

__all__ = ["ENGINE_FACTORS", "FACTORS", "THESIS_TABLE", "calibration_markdown",
           "calibration_study", "cells", "design", "factors", "feasibility_markdown",
           "full_limit_s", "lab_claims_markdown", "lab_one", "lab_rerun", "lab_study",
           "lab_tasks", "matches", "one", "params_of", "per_setting", "plausible_labs", "rerun",
           "study", "table_markdown"]

#: The open choices the study varies and their plausible ranges. Continuous: (low, high);
#: categorical: a tuple of values. Each range is what the text allows (see
#: :mod:`fdes_theory.choices`, section "Chapter 5").
FACTORS = {
    "obstacle_low_mm": (300.0, 900.0),     # f11's low peak: the body's edge … 1.5 × §6.4's 600 mm
    "obstacle_high_mm": (1500.0, 5000.0),  # f11's high peak: … the sonar's range
    "subgoal_gap_mm": (500.0, 1500.0),     # f12's top: ½ … 1½ × the subgoal spacing
    "angle_low_deg": (0.0, 30.0),          # f13's low peak: 0 … 2δ (δ = 15°, §5.3, §6.4)
    "overlap": (0.2, 0.45),                # λ: l12 = 0.4 … l13 = 0.8 through eq. 4.18–4.19
    "subgoal_radius": ("growing", "fixed"),
}

#: The engine's open readings (§4.4): varied only when the engine has the option.
ENGINE_FACTORS = {
    "carry": ("executed", "predicted"),
    "rescale": ("per_sensor", "per_behavior"),   # "none" underflows within ~100 cycles: the
    "step1_ties": ("lower", "higher"),            # thesis's runs of thousands of cycles rescaled
}

CASES = (1, 2, 3)
COORDINATORS = nav.COORDINATORS
MOVING = 4                      # the case of §5.7


def factors() -> dict:
    """Every factor the study varies: :data:`FACTORS` and the engine's :data:`ENGINE_FACTORS`."""
    return {**FACTORS, **ENGINE_FACTORS}


def default_options(base: nav.NavParams = nav.CH5) -> dict:
    """The default reconstruction's values of :func:`factors`."""
    out = {"obstacle_low_mm": base.obstacle_mm[0], "obstacle_high_mm": base.obstacle_mm[1],
           "subgoal_gap_mm": base.subgoal_gap_mm[1], "angle_low_deg": base.angle_deg[0],
           "overlap": base.overlap, "subgoal_radius": base.subgoal_radius}
    out.update({k: getattr(base, k) for k in ENGINE_FACTORS})
    return out


def params_of(options: dict, base: nav.NavParams = nav.CH5) -> nav.NavParams:
    """The NavParams of one setting's ``options`` (keys of :func:`factors`).

    Examples
    --------
    >>> p = params_of({"obstacle_low_mm": 500.0, "overlap": 0.3})
    >>> p.obstacle_mm, p.overlap
    ((500.0, 2400.0), 0.3)
    """
    o = dict(options)
    unknown = set(o) - set(FACTORS) - set(ENGINE_FACTORS)
    if unknown:
        raise FDESValueError(f"options: unknown choices {sorted(unknown)}")
    lo = o.pop("obstacle_low_mm", base.obstacle_mm[0])
    hi = o.pop("obstacle_high_mm", base.obstacle_mm[1])
    gap = o.pop("subgoal_gap_mm", base.subgoal_gap_mm[1])
    a = o.pop("angle_low_deg", base.angle_deg[0])
    return dataclasses.replace(base, obstacle_mm=(float(lo), float(hi)),
                               subgoal_gap_mm=(0.0, float(gap)),
                               angle_deg=(float(a), 180.0), **o)


def design(n: int, *, seed: int = 20061) -> list[dict]:
    """The settings: the default reconstruction first, then an ``n``-point Latin hypercube.

    Each categorical factor takes the stratum its coordinate falls in (the hypercube
    spreads every factor evenly, so each value appears about equally often).

    Examples
    --------
    >>> s = design(4)
    >>> len(s), s[0]["default"], sum(x["default"] for x in s)
    (5, True, 1)
    """
    from scipy.stats import qmc

    fs = factors()
    out = [{"options": default_options(), "default": True}]
    if n < 1:
        return out
    u = qmc.LatinHypercube(d=len(fs), seed=seed).random(n)
    for row in u:
        opts = {}
        for x, (name, space) in zip(row, fs.items(), strict=True):
            if isinstance(space[0], str):
                opts[name] = space[min(int(x * len(space)), len(space) - 1)]
            else:
                opts[name] = round(float(space[0] + x * (space[1] - space[0])), 3)
        out.append({"options": opts, "default": False})
    return out


def _row(ep, n, seed):
    m = ep.metrics
    a = ep.arrays()
    row = {"case": ep.case, "coordinator": ep.coordinator, "seed": seed,
           **{k: float(v) for k, v in m.items() if k not in ("reached", "COL")},
           "reached": bool(m["reached"]), "COL": int(m["COL"]),
           "b3_wins": float(np.mean(a["winner"] == 2)) if len(a["winner"]) else math.nan}
    if n == MOVING:
        row.update(_moving_speeds(ep))
    return row


def _moving_speeds(ep) -> dict:
    """Mean O_a·C_a and v with the moving obstacle near (< 1.5 m) and far (> 2.5 m)."""
    a = ep.arrays()
    scenario = ch5_case(MOVING)
    mover = scenario.world.moving[0]
    where = np.array([mover.position_at(t) for t in a["time_s"]])
    d = hypot(*(a["pose"][:, :2] - where).T)
    near, far = d < 1500.0, d > 2500.0
    mean = lambda x, m: float(np.mean(x[m])) if m.any() else math.nan  # noqa: E731
    return {"oc_near": mean(a["oc"], near), "oc_far": mean(a["oc"], far),
            "v_near": mean(a["v"], near), "v_far": mean(a["v"], far)}


def full_limit_s(n: int, params: nav.NavParams = nav.CH5) -> float:
    """Case ``n``'s time limit, never shortened by ``FDES_QUICK`` (a stored study's rows
    must not depend on it): ``time_limit_factor`` × Table 5.1's longest success."""
    from .nav_episode import LONGEST_SUCCESS_S, MOVING_TIME_LIMIT_S

    name = {1: "I", 2: "II", 3: "III"}.get(n)
    return MOVING_TIME_LIMIT_S if name is None else params.time_limit_factor * \
        LONGEST_SUCCESS_S[name]


def _task(task):
    options, n, name, seed = task
    params = params_of(options)
    ep = run_episode(ch5_case(n), Ch5Controller(name, params), seed,
                     time_limit_s=full_limit_s(n, params))
    return _row(ep, n, seed)


def rerun(options: dict, n: int, coordinator: str, seed: int) -> dict:
    """One stored row computed again (the page re-runs a sample of each stored study)."""
    return _task((options, n, coordinator, seed))


def tasks(setting: dict, seeds) -> list:
    """The episodes of one setting: Cases I–III × every coordinator, and §5.7 with FDES."""
    o = setting["options"]
    out = [(o, n, name, s) for n in CASES for name in COORDINATORS for s in seeds]
    return out + [(o, MOVING, "fdes", s) for s in seeds]


def one(setting: dict, *, seeds=(0, 1, 2), mapper=map) -> dict:
    """The result of one setting: ``{"rows": [one row per episode]}``."""
    return {"rows": list(mapper(_task, tasks(setting, list(seeds))))}


def _sweep_settings(task, per: list, workers, label: str) -> list:
    """Every setting's tasks (``per``, a list per setting) in one sweep; one
    ``{"rows": [...]}`` per setting."""
    from ..sweep import sweep

    rows = sweep(task, [t for ts in per for t in ts], workers=workers, label=label)
    out, k = [], 0
    for ts in per:
        out.append({"rows": rows[k:k + len(ts)]})
        k += len(ts)
    return out


def study(n: int = 12, *, seeds=(0, 1, 2), default_seeds=range(20),
          workers: int | None = 2) -> dict:
    """The whole study, in the stored-study form ``{"design", "settings", "results"}``.

    The default setting runs ``default_seeds`` (its Cases I–III rows are Table 5.1 over
    that many seeds per cell), every other setting ``seeds``."""
    settings = design(n)
    seeds, default_seeds = list(seeds), list(default_seeds)
    per = [tasks(s, default_seeds if s["default"] else seeds) for s in settings]
    results = _sweep_settings(_task, per, workers, "ch5-claims")
    names = ", ".join(factors())
    text = (f"the default reconstruction (seeds {default_seeds[0]}…{default_seeds[-1]}) and a "
            f"{n}-point Latin hypercube (scipy.stats.qmc, seed 20061) over {names} (seeds "
            f"{seeds}); each setting runs Cases I–III × {len(COORDINATORS)} coordinators and "
            "§5.7's moving obstacle (FDES); each case's time limit is twice its longest "
            "successful t_nav in Table 5.1")
    return {"design": text, "settings": settings, "results": results}


# --- the lab as a lost choice: the layouts the calibration confirmed -----------------------

def plausible_labs(found: dict, top: int = 5) -> list[dict]:
    """The layouts the calibration's search confirmed, ranked: per rank ``k`` (0 is the
    frozen lab), each case's ``k``-th best confirmed point and its loss on ten seeds.

    Every one of them was kept for fitting the control arm (the unmodulated row), none
    for anything else; they are the plausible labs the page runs the claims on.

    Examples
    --------
    >>> from fdes_theory import studies
    >>> labs = plausible_labs(studies.load("ch5_calibration")["results"][0]["search"])
    >>> len(labs), labs[0]["loss"]["I"] <= labs[1]["loss"]["I"]
    (5, True)
    """
    by_case = {st["case"]: sorted(st["confirmed"], key=lambda g: g["loss"])
               for st in found["stages"]}
    top = min([top, *map(len, by_case.values())])
    return [{"rank": k, "layouts": {c: dict(v[k]["point"]) for c, v in by_case.items()},
             "loss": {c: v[k]["loss"] for c, v in by_case.items()}} for k in range(top)]


def _lab_task(task):
    fields, n, name, seed = task
    from .cases import LAB

    lab = dataclasses.replace(LAB, **fields)
    ep = run_episode(ch5_case(n, lab), Ch5Controller(name), seed, time_limit_s=full_limit_s(n))
    return _row(ep, n, seed)


def lab_tasks(setting: dict, seeds) -> list:
    """The episodes of one plausible lab: Cases I–III, each on its own case's layout, with
    every coordinator at the default reconstruction."""
    lay = setting["options"]["layouts"]
    return [(lay[c], n, name, s) for c, n in zip(("I", "II", "III"), CASES, strict=True)
            for name in COORDINATORS for s in seeds]


def lab_rerun(setting: dict, row: dict) -> dict:
    """A stored row of the lab study computed again, on its setting's layout."""
    n = {"I": 1, "II": 2, "III": 3}[row["case"]]
    return _lab_task((setting["options"]["layouts"][row["case"]], n, row["coordinator"],
                      row["seed"]))


def lab_one(setting: dict, *, seeds=range(5), mapper=map) -> dict:
    """The result of one plausible lab: ``{"rows": [one row per episode]}``."""
    return {"rows": list(mapper(_lab_task, lab_tasks(setting, list(seeds))))}


def lab_study(top: int = 5, *, seeds=range(5), workers: int | None = 2) -> dict:
    """The claims on every plausible lab (:func:`plausible_labs`), in the stored-study form;
    the frozen lab (rank 0) is the default setting."""
    from .. import studies

    found = studies.load("ch5_calibration")["results"][0]["search"]
    settings = [{"options": lab, "default": lab["rank"] == 0}
                for lab in plausible_labs(found, top)]
    seeds = list(seeds)
    results = _sweep_settings(_lab_task, [lab_tasks(s, seeds) for s in settings], workers,
                              "ch5-labs")
    text = (f"the {len(settings)} layouts per case the calibration confirmed (ranked by their "
            f"loss on ten seeds; rank 0 is the frozen lab), each running Cases I–III × "
            f"{len(COORDINATORS)} coordinators at the default reconstruction on seeds {seeds}")
    return {"design": text, "settings": settings, "results": results}


def lab_claims_markdown(stored: dict, *, skip=("ch5.oc-slows-near-mover",)) -> str:
    """Each Chapter 5 study claim's verdict on every plausible lab of ``stored`` (the
    ``ch5_labs`` study), with each lab's calibration loss per case. ``skip``: the claims
    the lab study cannot judge (§5.7's moving obstacle is not in it)."""
    from ..claims import CLAIMS, StudyClaim, _word
    from ..report import markdown_table

    mine = [c for c in CLAIMS
            if isinstance(c, StudyClaim) and c.study == "ch5" and c.id not in skip]
    ranks = [s["options"]["rank"] for s in stored["settings"]]
    rows = [{"claim": "calibration loss (I / II / III)",
             **{k: " / ".join(f"{s['options']['loss'][c]:.2f}" for c in ("I", "II", "III"))
                for k, s in zip(ranks, stored["settings"], strict=True)}}]
    rows += [{"claim": c.text, **{k: _word(c.criterion(r))
                                  for k, r in zip(ranks, stored["results"], strict=True)}}
             for c in mine]
    heads = ["claim"] + [f"lab {k}" + (" (frozen)" if k == 0 else "") for k in ranks]
    return markdown_table(rows, ["claim", *ranks], heads)


# --- the stored studies of the Chapter 5 page -----------------------------------------------

def calibration_study(seeds=range(10), *, search_seeds=(0, 1, 2), radius_seeds=range(4),
                      workers: int | None = 2, search: dict | None = None) -> dict:
    """The calibration of :mod:`~fdes_theory.apps.calibration` and its check: the search
    (``search``: one already run, else it runs on ``search_seeds``), the radius growth
    (:func:`~fdes_theory.apps.calibration.fit_radius_slope`), and the unmodulated row of
    the frozen lab on ``seeds``."""
    from ..sweep import sweep
    from . import calibration as cal

    def mapper(f, tasks):
        return sweep(f, list(tasks), workers=workers, label="calibration")

    found = cal.search(search_seeds, mapper=mapper) if search is None else search
    slope = cal.fit_radius_slope(radius_seeds, mapper=mapper)
    got = cal.achieved(list(seeds), mapper=mapper)
    return {"design": "three staged grids (calibration.GRIDS) of the unmodulated coordinator "
                      f"on seeds {list(found['seeds'])}, the five best of each confirmed on seeds "
                      f"{list(found['confirm_seeds'])}, scored by calibration.loss; the radius "
                      f"growth fitted on seeds {list(radius_seeds)}; the frozen lab re-measured "
                      f"on seeds {list(seeds)}",
            "settings": [{"options": found["values"], "default": True}],
            "results": [{"search": found, "radius_slope": slope, "achieved": got}]}


def matches(stored_rows, new_rows, stored: dict, *, rtol: float = 0.02) -> tuple[bool, str]:
    """Whether re-run rows match the stored ones: to the last digit when this machine's
    reproducibility key is the study's (:func:`fdes_theory.sweep.reproducibility_key`),
    else every number within ``rtol`` (booleans, counts and names exactly).

    Examples
    --------
    >>> from fdes_theory.sweep import reproducibility_key
    >>> matches([{"a": 1.0}], [{"a": 1.0}], {"reproducibility_key": reproducibility_key()})
    (True, 'identical to the last digit (same floating point)')
    """
    from .. import studies
    from ..sweep import reproducibility_key

    a = studies._restore(studies._clean(list(stored_rows)))
    b = studies._restore(studies._clean(list(new_rows)))
    if stored.get("reproducibility_key", stored.get("fingerprint")) == reproducibility_key():
        ok = _equal(a, b)
        return ok, ("identical to the last digit (same floating point)" if ok else
                    "DIFFERENT from the stored numbers on the same floating point")
    ok = len(a) == len(b) and all(_close(x, y, rtol) for x, y in zip(a, b, strict=True))
    return ok, (f"another machine's floating point: within {rtol:.0%}" if ok else
                f"another machine's floating point: NOT within {rtol:.0%}")


def _equal(a, b):
    if isinstance(a, float) and isinstance(b, float) and a != a and b != b:
        return True
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_equal(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_equal(x, y) for x, y in zip(a, b, strict=True))
    return a == b


def _close(a, b, rtol):
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_close(a[k], b[k], rtol) for k in a)
    if isinstance(a, float) and isinstance(b, float):
        return (a != a and b != b) or abs(a - b) <= rtol * max(abs(a), abs(b), 1.0)
    return a == b


def per_setting(claim, stored: dict) -> list:
    """A study claim's criterion on every setting of ``stored`` (True, False or None)."""
    return [claim.criterion(r) for r in stored["results"]]


# --- presenting the stored studies (the Chapter 5 page) -------------------------------------

#: Table 5.1 as printed: (D_obs mm, D_tra mm, t_nav ms, COL, Δv deg/s²); None = "Fail".
THESIS_TABLE = {
    ("I", "unmodulated"): (2388, 8204, 43953, 1, 34), ("I", "des"): (2599, 9320, 52865, 0, 78),
    ("I", "arbitration"): None, ("I", "fdes"): (2017, 8437, 81930, 0, 45),
    ("II", "unmodulated"): (878, 8519, 68530, 2, 122),
    ("II", "des"): (1277, 26347, 153441, 0, 167),
    ("II", "arbitration"): None, ("II", "fdes"): (1554, 10591, 124601, 0, 97),
    ("III", "unmodulated"): (2671, 8730, 49617, 2, 119), ("III", "des"): None,
    ("III", "arbitration"): None, ("III", "fdes"): (2948, 9382, 86598, 0, 77),
}


def cells(rows) -> list[dict]:
    """The Table 5.1 rows (:func:`~fdes_theory.apps.nav_episode.summarise`) of stored
    episode rows, in the thesis's order."""
    from .nav_episode import summarise

    out = []
    for c in ("I", "II", "III"):
        for name in COORDINATORS:
            mine = [r for r in rows if r["case"] == c and r["coordinator"] == name]
            if mine:
                out.append(summarise(mine))
    return out


def table_markdown(rows) -> str:
    """Table 5.1 as a Markdown table, each cell *ours (95 % interval) / thesis*.

    Examples
    --------
    >>> r = {"case": "I", "coordinator": "fdes", "reached": True, "COL": 0,
    ...      **{k: 1.0 for k in ("D_obs_mm", "D_obs_body_mm", "D_tra_mm", "t_nav_ms",
    ...                          "dv_deg_s2", "R_cur_mm")}}
    >>> "| I | fdes | 2/2" in table_markdown([r, r])
    True
    """
    def num(v, ci, scale=1.0, fmt="{:.0f}"):
        if v != v:
            return "–"
        lo, hi = ci
        band = "" if lo != lo else f" ({fmt.format(lo * scale)}–{fmt.format(hi * scale)})"
        return fmt.format(v * scale) + band

    lines = ["| case | coordinator | reached / thesis | contact episodes per trial | "
             "trials with a collision | D_obs (mm) | D_tra (mm) | t_nav (s) | Δv (deg/s²) | "
             "body clearance (mm) |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in cells(rows):
        t = THESIS_TABLE[(r["case"], r["coordinator"])]
        def th(k, f=lambda x: f"{x}", t=t):
            return "Fail" if t is None else f(t[k])
        ok = round(r["success_rate"] * r["trials"])
        lines.append(
            f"| {r['case']} | {r['coordinator']} | {ok}/{r['trials']} / "
            f"{'Fail' if t is None else 'reached'} | "
            f"{num(r['collisions_mean'], r['collisions_ci'], fmt='{:.1f}')} / {th(3)} | "
            f"{r['trials_with_collision']}/{r['trials']} | "
            f"{num(r['D_obs_mm'], r['D_obs_mm_ci'])} / {th(0)} | "
            f"{num(r['D_tra_mm'], r['D_tra_mm_ci'])} / {th(1)} | "
            f"{num(r['t_nav_ms'], r['t_nav_ms_ci'], 1e-3, '{:.1f}')} / "
            f"{th(2, lambda x: f'{x / 1000:.1f}')} | "
            f"{num(r['dv_deg_s2'], r['dv_deg_s2_ci'])} / {th(4)} | "
            f"{num(r['D_obs_body_mm'], r['D_obs_body_mm_ci'])} |")
    return "\n".join(lines)


def calibration_markdown(achieved: dict) -> str:
    """The calibrated unmodulated row: target and achieved side by side, per case and
    metric, with whether each meets :data:`~fdes_theory.apps.calibration.TOLERANCE`."""
    from . import calibration as cal

    lines = ["| case | metric | Table 5.1 (target) | achieved (mean) | tolerance | met |",
             "|---|---|---|---|---|---|"]
    unit = {"D_obs_mm": ("D_obs (mm)", "{:.0f}"), "D_tra_mm": ("D_tra (mm)", "{:.0f}"),
            "t_nav_s": ("t_nav (s)", "{:.1f}"), "COL": ("COL (contacts per trial)", "{:.2f}")}
    for c, v in achieved.items():
        got = v["achieved"]
        ok = cal.within(c, got)
        for k, (label, fmt) in unit.items():
            tol = cal.TOLERANCE[k]
            tol_s = f"± {tol:.0%}" if k != "COL" else f"± {tol:g}"
            lines.append(f"| {c} | {label} | {fmt.format(v['target'][k])} | "
                         f"{fmt.format(got[k])} | {tol_s} | {'yes' if ok[k] else '**no**'} |")
        lines.append(f"| {c} | reached | every run | {got['reached']:.0%} of trials | – | "
                     f"{'yes' if got['reached'] == 1 else '**no**'} |")
    return "\n".join(lines)


def feasibility_markdown(found: dict) -> str:
    """:func:`~fdes_theory.apps.calibration.feasibility` of a search as a table: per case,
    the layouts screened, those where the unmodulated robot always arrived, and how many of
    those meet each metric's tolerance and all four at once."""
    from ..report import markdown_table
    from . import calibration as cal

    rows = [{"case": c, **v} for c, v in cal.feasibility(found).items()]
    keys = ["case", "points", "reached", *cal.TOLERANCE, "all"]
    return markdown_table(rows, keys, ["case", "layouts screened", "always arrived",
                                       "D_obs within", "D_tra within", "t_nav within",
                                       "COL within", "all four within"])


def d_obs_bounds_markdown(achieved: dict, *, seed: int = 0) -> str:
    """Table 5.1's unmodulated D_obs against what the calibrated lab allows, under both
    readings of ``ch5.d_obs_reading``: every surface the sonar sees (the route's mean
    clearance, the stored achieved mean) and the case's own obstacles only (the route's
    mean distance to them, and the unmodulated robot's on ``seed``), with whether the
    last meets the D_obs tolerance."""
    from ..report import markdown_table
    from . import calibration as cal

    tol = cal.TOLERANCE["D_obs_mm"]
    rows = []
    for c, n in (("I", 1), ("II", 2), ("III", 3)):
        target = cal.TARGETS[c]["D_obs_mm"]
        robot = cal.case_obstacle_distance(n, cal.unmodulated_episode(n, seed))
        rows.append({"case": c, "target": f"{target:.0f}",
                     "route": f"{cal.route_clearance(n):.0f}",
                     "achieved": f"{achieved[c]['achieved']['D_obs_mm']:.0f}",
                     "route_case": f"{cal.route_clearance(n, surfaces='case'):.0f}",
                     "robot_case": f"{robot:.0f}",
                     "ok": "yes" if abs(robot - target) <= tol * target else "**no**"})
    return markdown_table(
        rows, ["case", "target", "route", "achieved", "route_case", "robot_case", "ok"],
        ["case", "Table 5.1 D_obs (mm)", "route, every surface (mm)",
         "achieved, nearest sonar reading (mm)", "route, case obstacles only (mm)",
         f"unmodulated robot, case obstacles only (seed {seed}, mm)", f"within ± {tol:.0%}"])
