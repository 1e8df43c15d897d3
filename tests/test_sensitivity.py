"""The sensitivity studies of Chapters 5 and 3 vary one chosen value at a time (issue 3)."""

from dataclasses import fields

import numpy as np
import pytest

from fdes_theory.apps import fuzzy_schemas as fs
from fdes_theory.apps import navigation as nav
from fdes_theory.apps.sensitivity import (
    CH3_VARIATIONS,
    VARIATIONS,
    ch3_params,
    chosen_value,
    sensitivity,
    variant,
)
from fdes_theory.errors import FDESError
from fdes_theory.fis import infer
from fdes_theory.sweep import sweep


def test_each_variation_lists_the_chosen_value_and_changes_only_itself():
    for name, values in VARIATIONS.items():
        assert getattr(nav.CH5, name) in values
        for v in values:
            p = variant(name, v)
            assert getattr(p, name) == v
            assert {k: x for k, x in vars(p).items() if k != name} == {
                k: x for k, x in vars(nav.CH5).items() if k != name}
    with pytest.raises(FDESError, match="^name:"):
        variant("kappa", 2.0)


def test_the_base_set_runs_once_and_every_cell_gets_a_row():
    calls = []

    def counting_map(f, tasks):
        tasks = list(tasks)
        calls.extend(tasks)
        return map(f, tasks)

    rows = sensitivity(cases=(1,), seeds=(0,), time_limit_s=1.0, mapper=counting_map)
    n_values = sum(len(v) for v in VARIATIONS.values())
    assert len(rows) == n_values
    assert len(calls) == n_values - len(VARIATIONS) + 1  # CH5 itself once, not thrice
    base = [r for r in rows if getattr(nav.CH5, r["parameter"]) == r["value"]]
    assert len(base) == len(VARIATIONS)
    same = lambda r: repr({k: v for k, v in r.items() if k not in ("parameter", "value")})  # noqa: E731
    assert {same(r) for r in base} == {same(base[0])}  # repr: NaN equals NaN


# --- Chapter 3 (Fig. 3.10-3.11 are lost: the ranges of CH3_PARAMS are choices) -----------------

INPUTS = ("obstacle_distance", "obstacle_angle", "subgoal_distance", "target_distance",
          "cooperation_angle")
CHANGES = {"obstacle_range_mm": {"obstacle_distance"},
           "subgoal_range_mm": {"subgoal_distance", "target_distance"},
           "overlap": set(INPUTS)}


def changed(p):
    return {f.name for f in fields(fs.Ch3Params) if f.compare
            and getattr(p, f.name) != getattr(fs.CH3_PARAMS, f.name)}


def test_ch3_variations_list_the_chosen_set_and_change_only_their_own_sets():
    assert ch3_params() == fs.CH3_PARAMS
    assert set(CH3_VARIATIONS) == set(CHANGES)
    for name, values in CH3_VARIATIONS.items():
        base = chosen_value(name, chapter=3)
        assert base in values and values[len(values) // 2] == base
        assert variant(name, base, chapter=3) == fs.CH3_PARAMS
        for v in values:
            if v != base:
                assert changed(variant(name, v, chapter=3)) == CHANGES[name]


def test_a_wider_obstacle_range_is_the_chosen_fis_at_a_scaled_distance():
    # Three equal triangles on [0, R] (§4.5.5): FS_O sees the distance z under range R as the
    # distance z·2000/R under the chosen range, so widening R makes every obstacle look nearer.
    z = np.array([[150.0, 30.0], [700.0, 170.0], [1300.0, 95.0], [2400.0, 10.0]])
    base = chosen_value("obstacle_range_mm", chapter=3)
    for r in CH3_VARIATIONS["obstacle_range_mm"]:
        p = variant("obstacle_range_mm", r, chapter=3)
        scaled = z * [base / r, 1.0]
        for fis in ("fs_o", "fs_w"):
            assert infer(getattr(p, fis), z) == pytest.approx(
                infer(getattr(fs.CH3_PARAMS, fis), scaled), abs=1e-9)


def test_ch3_study_runs_the_chosen_set_once_per_case_and_in_parallel_gives_the_same_rows():
    calls = []

    def counting_map(f, tasks):
        tasks = list(tasks)
        calls.extend(tasks)
        return map(f, tasks)

    rows = sensitivity(chapter=3, cases=(2,), seeds=(0,), time_limit_s=0.5, mapper=counting_map)
    n_values = sum(len(v) for v in CH3_VARIATIONS.values())
    assert len(rows) == n_values and len(calls) == n_values - len(CH3_VARIATIONS) + 1
    assert all(c[5] == "fuzzy" for c in calls)   # Method 3 by default
    assert sum(r["chosen"] for r in rows) == len(CH3_VARIATIONS)
    parallel = sensitivity(chapter=3, cases=(2,), seeds=(0,), time_limit_s=0.5,
                           mapper=lambda f, t: sweep(f, list(t), workers=2, progress=False))
    assert repr(parallel) == repr(rows)  # repr: NaN equals NaN


@pytest.mark.parametrize("kw,arg", [
    ({"chapter": 4}, "chapter"),
    ({"chapter": 3, "coordinator": "fdes"}, "coordinator"),
    ({"chapter": 5, "coordinator": "fuzzy"}, "coordinator"),
    ({"chapter": 3, "cases": (5,)}, "case"),
])
def test_bad_study_arguments_name_themselves(kw, arg):
    with pytest.raises(FDESError, match=f"^{arg}:"):
        sensitivity(**kw, time_limit_s=0.1)


def test_unknown_ch3_value_is_refused():
    with pytest.raises(FDESError, match="^name:"):
        variant("obstacle_mm", 1000.0, chapter=3)
    with pytest.raises(FDESError, match="^chapter:"):
        chosen_value("overlap", chapter=6)


def test_detected_keeps_exactly_the_points_within_the_radius():
    # eq. 3.3 sums over the points detected in a cycle; detect_mm = inf keeps every echo
    import dataclasses

    import numpy as np

    pts = np.array([[100.0, 0.0], [0.0, 999.0], [1000.0, 1.0], [-3000.0, 0.0]])
    assert np.array_equal(nav.detected(pts, (0, 0, 0)), pts)
    near = dataclasses.replace(nav.CH5, detect_mm=1000.0)
    assert nav.detected(pts, (0, 0, 45), near).tolist() == [[100.0, 0.0], [0.0, 999.0]]
    assert nav.detected(pts, (-3000, 0, 0), near).tolist() == [[-3000.0, 0.0]]
    assert nav.detected(np.zeros((0, 2)), (0, 0, 0), near).shape == (0, 2)
