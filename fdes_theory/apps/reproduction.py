"""The stored studies behind the claims of Chapters 3, 5, 6 and 7 (see :mod:`fdes_theory.studies`).

Each ``*_study`` function runs one study and returns ``{"design", "settings",
"results"}``; each ``*_one`` recomputes the result of one setting, which the book
uses to re-run a sample of a stored study. The results are lists of rows, one
per seeded episode, in the form the claims register reads
(:mod:`fdes_theory.claims`). Today each study has one setting, the default
reconstruction; a study that varies the open choices lists one setting per
combination it tries.

``python -m fdes_theory claims --recompute`` runs them all and stores them.
"""

from __future__ import annotations

from ..sweep import sweep

__all__ = ["ch3_one", "ch3_study", "ch5_one", "ch5_study", "ch6_one", "ch6_study", "ch7_one",
           "ch7_study"]

_DEFAULT = {"options": {}, "default": True}


def _study(design, one, setting):
    return {"design": design, "settings": [setting], "results": [one(setting)]}


# --- Chapter 3: the four cases, three methods ---------------------------------------------

def ch3_one(setting: dict, *, seeds=(0, 1, 2), time_limit_s=120.0, workers=None) -> dict:
    """§3.4.3's cases and methods over ``seeds``: the rows of :func:`ch3_results.summary`."""
    from . import ch3_results as ch3

    runs = ch3.results(seeds, time_limit_s=time_limit_s, workers=workers)
    return {"rows": ch3.summary(runs)}


def ch3_study(seeds=(0, 1, 2), workers=None) -> dict:
    return _study(f"Cases I–IV × Methods 1–3 × seeds {list(seeds)}, 120 s each; the "
                  f"default reconstruction only", lambda s: ch3_one(s, seeds=seeds,
                                                                     workers=workers), _DEFAULT)


# --- Chapter 5: Table 5.1 -------------------------------------------------------------------

def _nav_task(task) -> dict:
    from .nav_episode import run

    n, name, seed = task
    m = run(5, n, name, seed).metrics
    return {"case": ("I", "II", "III")[n - 1], "coordinator": name, "seed": seed,
            "reached": bool(m["reached"]), "COL": int(m["COL"]), "D_obs_mm": m["D_obs_mm"],
            "D_tra_mm": m["D_tra_mm"], "t_nav_s": m["t_nav_ms"] / 1000.0,
            "dv_deg_s2": m["dv_deg_s2"], "R_cur_mm": m["R_cur_mm"]}


def ch5_one(setting: dict, *, trials=3, workers=None) -> dict:
    """Table 5.1's cases and coordinators over ``trials`` seeds: one row per episode."""
    from .navigation import COORDINATORS

    tasks = [(n, name, s) for n in (1, 2, 3) for name in COORDINATORS for s in range(trials)]
    return {"rows": sweep(_nav_task, tasks, workers=workers, label="chapter-5")}


def ch5_study(trials=3, workers=None) -> dict:
    return _study(f"Table 5.1: Cases I–III × 4 coordinators × {trials} seeds; the default "
                  f"reconstruction only", lambda s: ch5_one(s, trials=trials, workers=workers),
                  _DEFAULT)


# --- Chapter 6: Table 6.2 -------------------------------------------------------------------

def _pull_task(task) -> dict:
    from .pull_episode import pull_trial

    method, seed = task
    m = pull_trial(3, method, seed)
    return {"method": method, "seed": seed, "anchoring_success": bool(m["anchoring_success"]),
            "goal_reached": bool(m["goal_reached"]), "collisions": int(m["collisions"])}


def ch6_one(setting: dict, *, trials=100, workers=None) -> dict:
    """Table 6.2 (Case III) over ``trials`` seeds per method: one row per trial."""
    tasks = [(m, s) for m in ("fdes", "sequencing") for s in range(trials)]
    return {"rows": sweep(_pull_task, tasks, workers=workers, label="chapter-6")}


def ch6_study(trials=100, workers=None) -> dict:
    return _study(f"Table 6.2: Case III × 2 methods × {trials} seeds; the default "
                  f"reconstruction only", lambda s: ch6_one(s, trials=trials, workers=workers),
                  _DEFAULT)


# --- Chapter 7: the three experiments -------------------------------------------------------

def _attention_task(task) -> dict:
    from .attention import run_experiment

    number, seed = task
    run = run_experiment(number, seed)
    return {"experiment": number, "seed": seed,
            "attended": [r.attended_name for r in run.records],
            "weight": [float(r.weight) for r in run.records],
            "bias": [r.bias for r in run.records],
            "n_categories": int(run.records[-1].n_categories)}


def ch7_one(setting: dict, *, seeds=(0, 1, 2, 3, 4), workers=None) -> dict:
    """Experiments 1–3 of §7.4.3 over ``seeds``: one row (the traces) per run."""
    tasks = [(n, s) for n in (1, 2, 3) for s in seeds]
    return {"rows": sweep(_attention_task, tasks, workers=workers, label="chapter-7")}


def ch7_study(seeds=(0, 1, 2, 3, 4), workers=None) -> dict:
    return _study(f"Experiments 1–3 × seeds {list(seeds)}; the default reconstruction only",
                  lambda s: ch7_one(s, seeds=seeds, workers=workers), _DEFAULT)
