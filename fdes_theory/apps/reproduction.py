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

from .. import choices
from ..errors import FDESValueError
from ..sweep import sweep

__all__ = ["ch3_one", "ch3_study", "ch5_calibration_study", "ch5_labs_one", "ch5_labs_study",
           "ch5_one", "ch5_study",
           "ch6_one", "ch6_result", "ch6_settings", "ch6_study", "ch7_one", "ch7_settings",
           "ch7_study"]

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


def ch5_labs_one(setting: dict, *, seeds=range(5), workers=2) -> dict:
    """One plausible lab of Chapter 5's lab study: :func:`nav_study.lab_one`."""
    from . import nav_study

    return nav_study.lab_one(setting, seeds=seeds,
                             mapper=lambda f, t: sweep(f, list(t), workers=workers,
                                                       label="chapter-5 labs"))


def ch5_labs_study(top=5, seeds=range(5), workers=2) -> dict:
    """The Chapter 5 claims on every layout the calibration confirmed:
    :func:`nav_study.lab_study`."""
    from . import nav_study

    return nav_study.lab_study(top, seeds=seeds, workers=workers)


def ch5_calibration_study(workers=2) -> dict:
    """The lab's calibration and its check: :func:`nav_study.calibration_study`."""
    from . import nav_study

    return nav_study.calibration_study(workers=workers)


# --- Chapter 6: Table 6.2 over the open choices ------------------------------------------
#
# The plausible space: the carried-over vector (ch6.carry), the lost ranges of Fig. 6.3
# (ch6.angle_deg, ch6.far_object_pix, ch6.far_goal_pix, each with the alternatives the
# register lists) and the rescaling (ch6.rescale). Design: carry × angle range × object range
# in full (18 settings) at the default goal range, plus the two other goal ranges and the
# other rescaling under both readings (6 settings); the
# default reconstruction and the other reading at its defaults run 100 trials, every other
# setting 20. Perceptual sequencing reads none of these choices: its 100 trials are run once
# and shared by every setting. Case III, 180 s of robot time per trial.

_CH6_OPTIONS = ("carry", "angle_deg", "far_object_pix", "far_goal_pix", "rescale")


def _ch6_params(options: dict):
    from dataclasses import replace

    from .pulling import CH6

    opts = {k: tuple(v) if isinstance(v, list) else v for k, v in options.items()}
    return replace(CH6, **opts)


def _ch6_row(method, seed, m) -> dict:
    return {"method": method, "seed": seed, "anchoring_success": bool(m["anchoring_success"]),
            "goal_reached": bool(m["goal_reached"]), "collisions": int(m["collisions"]),
            "obstacle_collisions": int(m["obstacle_collisions"]),
            "anchoring_cycles": int(m["anchoring_cycles"]),
            "box_collisions": int(m["box_collisions"])}


def _pull_task(task) -> dict:
    from .pull_episode import pull_trial

    method, seed, options, limit = task
    m = pull_trial(3, method, seed, params=_ch6_params(options), time_limit_s=limit)
    return _ch6_row(method, seed, m)


def _calibration_task(task) -> dict:
    from dataclasses import replace

    from .pull_episode import pull_trial, standard_robot

    seed, dropout = task
    robot = replace(standard_robot(), dropout_prob=dropout)
    return {**_ch6_row("sequencing", seed, pull_trial(3, "sequencing", seed, robot=robot,
                                                       time_limit_s=180.0)),
            "dropout_prob": dropout}


def ch6_result(study: dict, **options) -> dict:
    """The stored result of the setting with the default's options changed by ``options``."""
    (default,) = [s for s in study["settings"] if s["default"]]
    want = {**default["options"], **options}
    for s, r in zip(study["settings"], study["results"], strict=True):
        if s["options"] == want:
            return r
    raise FDESValueError(f"options: no stored setting {want!r}")


def ch6_settings(*, trials=100, others=20) -> list[dict]:
    """The settings of the Chapter 6 study (see the comment above): options, default, trials."""
    from .pulling import CH6

    alt = {name: choices.choice(f"ch6.{name}") for name in _CH6_OPTIONS}
    values = {name: [choices.data(c.value), *choices.data(c.alternatives)]
              for name, c in alt.items()}
    default = {name: v[0] for name, v in values.items()}
    combos = [dict(default, carry=c, angle_deg=a, far_object_pix=o) for c in values["carry"]
              for a in values["angle_deg"] for o in values["far_object_pix"]]
    combos += [dict(default, carry=c, far_goal_pix=g) for c in values["carry"]
               for g in values["far_goal_pix"][1:]]
    combos += [dict(default, carry=c, rescale=r) for c in values["carry"]
               for r in values["rescale"][1:]]
    out = []
    for o in combos:
        at_defaults = all(o[k] == default[k] for k in _CH6_OPTIONS if k != "carry")
        out.append({"options": o, "default": o == default,
                    "trials": trials if at_defaults else others})
    assert default["carry"] == CH6.carry and sum(s["default"] for s in out) == 1
    return out


def ch6_one(setting: dict, *, seeds=None, sequencing=True, time_limit_s=180.0,
            workers=None, progress=True) -> dict:
    """The result of one setting: FDES trials (seeds 0… or ``seeds``), perceptual
    sequencing's (unless ``sequencing=False``), and §6.5's Case II scene (:func:`misread`)."""
    from .pull_episode import misread

    seeds = list(range(setting.get("trials", 100))) if seeds is None else list(seeds)
    o = setting["options"]
    tasks = [("fdes", k, o, time_limit_s) for k in seeds]
    if sequencing:
        tasks += [("sequencing", k, o, time_limit_s) for k in seeds]
    rows = sweep(_pull_task, tasks, workers=workers, label="chapter-6", progress=progress)
    return {"rows": rows, "misread": misread(_ch6_params(o))}


def ch6_study(trials=100, others=20, calibration=20, workers=None) -> dict:
    """Table 6.2 and §6.5's claims over the Chapter 6 design (about 700 trials)."""
    import time

    from ..sweep import default_workers
    from .pull_episode import misread

    t0 = time.perf_counter()
    settings = ch6_settings(trials=trials, others=others)
    tasks = [("fdes", k, s["options"], 180.0) for s in settings for k in range(s["trials"])]
    tasks += [("sequencing", k, settings[0]["options"], 180.0) for k in range(trials)]
    rows = sweep(_pull_task, tasks, workers=workers, label="chapter-6")
    seq = [r for r in rows if r["method"] == "sequencing"]
    results, at = [], 0
    for s in settings:
        fdes = rows[at:at + s["trials"]]
        at += s["trials"]
        results.append({"rows": fdes + seq, "misread": misread(_ch6_params(s["options"]))})
    # The control arm (perceptual sequencing reads no FDES choice): does a sonar with more
    # dropouts make it collide as often as the thesis's (4 collisions in 10 trials)?
    levels = (0.1, 0.25)
    calib = sweep(_calibration_task, [(k, d) for d in levels for k in range(calibration)],
                  workers=workers, label="chapter-6 calibration") if calibration else []
    design = (f"Case III, 180 s per trial. carry × angle range × object range "
              f"({len(settings) - 6} settings), the two other goal ranges and the other "
              f"rescaling (per_sensor) under both readings (6): {len(settings)} settings; FDES "
              f"{trials} trials at the default "
              f"reconstruction and at the other reading, {others} elsewhere; perceptual "
              f"sequencing (which reads none of these choices) {trials} trials, shared; "
              f"calibration check of the control arm: sequencing with sonar dropout "
              f"{list(levels)}, {calibration} trials each")
    return {"design": design, "settings": settings, "results": results,
            "meta": {"calibration": calib, "trials_run": len(tasks) + len(calib),
                     "workers": workers or default_workers(),
                     "elapsed_s": round(time.perf_counter() - t0)}}


# --- Chapter 7: the three experiments over the open choices ---------------------------------
#
# The plausible space: the carried-over vector (ch7.carry), the rescaling (ch7.rescale:
# per_behavior or per_sensor; 'none' underflows), ART2's learning rule (ch7.art2_learning)
# and, for experiment 2 (the only one it enters), the yellow object's size
# (ch7.exp2_yellow_deg): 2 × 2 × 2 × 4 = 32 settings, seeds 0–4 each. Experiments 1 and 3
# do not depend on experiment 2's scene and are run once per (carry, rescale, learning).

_CH7_SEEDS = (0, 1, 2, 3, 4)


def _ch7_params(options: dict):
    from dataclasses import replace

    from ..art2 import ART2Params
    from .attention import CH7

    p = CH7
    if "carry" in options:
        p = replace(p, carry=options["carry"])
    if "art2_learning" in options:
        p = replace(p, art2=replace(p.art2, learning=options["art2_learning"]))
    if "exp2_yellow_deg" in options:
        p = replace(p, exp2_yellow_deg=tuple(options["exp2_yellow_deg"]))
    if "rescale" in options:
        p = replace(p, rescale=options["rescale"])
    assert isinstance(p.art2, ART2Params)
    return p


def _attention_task(task) -> dict:
    from .attention import run_experiment

    number, seed, options = task
    run = run_experiment(number, seed, params=_ch7_params(options))
    rs = run.records
    return {"experiment": number, "seed": seed,
            "attended": [r.attended_name for r in rs],
            "weight": [float(r.weight) for r in rs],
            "bias": [r.bias for r in rs],
            "n_learned": [int(r.n_learned) for r in rs],
            "n_categories": int(rs[-1].n_categories),
            "pan_deg": [float(r.pan_deg) for r in rs],
            "tilt_deg": [float(r.tilt_deg) for r in rs]}


def ch7_settings() -> list[dict]:
    """The 16 settings of the Chapter 7 study (see the comment above)."""
    names = {"carry": "ch7.carry", "rescale": "ch7.rescale",
             "art2_learning": "ch7.art2_learning", "exp2_yellow_deg": "ch7.exp2_yellow_deg"}
    values = {k: [choices.data(choices.value(n)),
                  *choices.data(choices.choice(n).alternatives)] for k, n in names.items()}
    default = {k: v[0] for k, v in values.items()}
    out = []
    for c in values["carry"]:
        for r in values["rescale"][:2]:              # 'none' underflows: not run
            for learning in values["art2_learning"]:
                for size in sorted(values["exp2_yellow_deg"]):
                    o = {"carry": c, "rescale": r, "art2_learning": learning,
                         "exp2_yellow_deg": size}
                    out.append({"options": o, "default": o == default})
    return out


def ch7_one(setting: dict, *, seeds=_CH7_SEEDS, experiments=(1, 2, 3), workers=None,
            progress=True) -> dict:
    """Experiments 1–3 of §7.4.3 under one setting over ``seeds``: one row (traces) per run."""
    tasks = [(n, s, setting["options"]) for n in experiments for s in seeds]
    return {"rows": sweep(_attention_task, tasks, workers=workers, label="chapter-7",
                          progress=progress)}


def ch7_study(seeds=_CH7_SEEDS, workers=None) -> dict:
    """The Chapter 7 claims over carry × ART2 learning × experiment 2's yellow size."""
    import time

    from ..sweep import default_workers

    t0 = time.perf_counter()
    settings = ch7_settings()
    shared = {}
    for s in settings:
        o = s["options"]
        shared.setdefault((o["carry"], o["rescale"], o["art2_learning"]), o)
    tasks = [(n, k, o) for o in shared.values() for n in (1, 3) for k in seeds]
    tasks += [(2, k, s["options"]) for s in settings for k in seeds]
    rows = sweep(_attention_task, tasks, workers=workers, label="chapter-7")
    n13 = 2 * len(seeds)
    by_pair = {key: rows[j * n13:(j + 1) * n13] for j, key in enumerate(shared)}
    exp2 = rows[len(shared) * n13:]
    results = []
    for j, s in enumerate(settings):
        o = s["options"]
        r13 = by_pair[(o["carry"], o["rescale"], o["art2_learning"])]
        results.append({"rows": [r for r in r13 if r["experiment"] == 1]
                        + exp2[j * len(seeds):(j + 1) * len(seeds)]
                        + [r for r in r13 if r["experiment"] == 3]})
    design = (f"carry × rescale (per_behavior, per_sensor) × ART2 learning rule × experiment "
              f"2's yellow size: {len(settings)} settings, seeds {list(seeds)}; experiments 1 "
              f"and 3 (which the size does not enter) run once per carry, rescale and learning "
              f"rule")
    return {"design": design, "settings": settings, "results": results,
            "meta": {"runs": len(tasks), "workers": workers or default_workers(),
                     "elapsed_s": round(time.perf_counter() - t0)}}
