"""The Chapter 5 sensitivity study varies one chosen value at a time (issue 3)."""

import pytest

from fdes_theory.apps import navigation as nav
from fdes_theory.apps.sensitivity import VARIATIONS, sensitivity, variant
from fdes_theory.errors import FDESError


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
