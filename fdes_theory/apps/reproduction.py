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

__all__ = ["ch3_one", "ch3_study", "ch5_calibration_study", "ch5_one", "ch5_study",
           "ch6_one", "ch6_study", "ch7_one", "ch7_study"]

_DEFAULT = {"options": {}, "default": True}


def _study(design, one, setting):
    return {"design": design, "settings": [setting], "results": [one(setting)]}


# --- Chapter 3: the four cases, three methods (apps.ch3_study) --------------------------------

def ch3_one(setting: dict, *, seeds=(0, 1), workers=2) -> dict:
    """§3.4.3's cases and methods for one setting: :func:`ch3_study.one`."""
    from . import ch3_study

    return ch3_study.one(setting, seeds=seeds,
                         mapper=lambda f, t: sweep(f, list(t), workers=workers, label="chapter-3"))


def ch3_study(n=8, seeds=(0, 1), workers=2) -> dict:
    """The Chapter 3 claims study: :func:`ch3_study.study`."""
    from . import ch3_study as study

    return study.study(n, seeds=seeds, workers=workers)


# --- Chapter 5: the claims study, Table 5.1, the calibration (apps.nav_study) -----------------

def ch5_one(setting: dict, *, seeds=(0, 1, 2), workers=2) -> dict:
    """One setting of the Chapter 5 claims study: :func:`nav_study.one`."""
    from . import nav_study

    return nav_study.one(setting, seeds=seeds,
                         mapper=lambda f, t: sweep(f, list(t), workers=workers, label="chapter-5"))


def ch5_study(n=12, seeds=(0, 1, 2), default_seeds=range(20), workers=2) -> dict:
    """The Chapter 5 claims study (its default setting is Table 5.1): :func:`nav_study.study`."""
    from . import nav_study

    return nav_study.study(n, seeds=seeds, default_seeds=default_seeds, workers=workers)


def ch5_calibration_study(workers=2) -> dict:
    """The lab's calibration and its check: :func:`nav_study.calibration_study`."""
    from . import nav_study

    return nav_study.calibration_study(workers=workers)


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
