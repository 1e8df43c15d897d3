"""Chapter 3's results over seeds, the statements of §3.4.3, and the Fig. 3.12–3.16 figure."""

import matplotlib
import numpy as np
import pytest

from fdes_theory import plotting
from fdes_theory.apps import ch3_results as ch3
from fdes_theory.apps.cases import ch3_case
from fdes_theory.apps.nav_episode import Episode
from fdes_theory.errors import FDESError

matplotlib.use("Agg")


def fake(case, method, reached, col, d_tra=10000.0, t_ms=60000.0, dv=50.0, seed=0):
    return Episode(case, method, seed, np.zeros((1, 2)), metrics={
        "reached": reached, "COL": col, "D_tra_mm": d_tra, "t_nav_ms": t_ms, "dv_deg_s2": dv})


def test_thesis_statements_of_section_3_4_3():
    # §3.4.3: Method 1 "is trapped in a local minimum" in Cases I and II; Method 2 "collided
    # with the obstacle at point p" in Cases I and III; Method 3 "successfully completed the
    # navigational tasks" with "collision-less navigation" in all four cases.
    assert set(ch3.THESIS) == {(c, m) for c in ch3.CASES for m in ch3.METHOD_NAMES}
    assert [c for c in ch3.CASES if ch3.THESIS[(c, "schema")]["reached"] is False] == ["I", "II"]
    assert [c for c in ch3.CASES if ch3.THESIS[(c, "unmodulated")]["collided"]] == ["I", "III"]
    assert all(ch3.THESIS[(c, "fuzzy")] == {"reached": True, "collided": False}
               for c in ch3.CASES)


def test_summary_counts_and_statistics():
    eps = [fake("II", "fuzzy", True, 0, d_tra=9000.0, t_ms=50000.0),
           fake("II", "fuzzy", True, 3, d_tra=11000.0, t_ms=70000.0),
           fake("II", "fuzzy", False, 5, d_tra=30000.0, t_ms=150000.0)]
    (row,) = ch3.summary({(2, "fuzzy"): eps})
    assert (row["trials"], row["reached"], row["collided"]) == (3, 2, 2)
    assert row["collisions_mean"] == pytest.approx(8 / 3)
    assert row["collisions_sd"] == pytest.approx(np.std([0, 3, 5], ddof=1))
    # path and time: only the episodes that arrived
    assert row["D_tra_mm"] == pytest.approx(10000.0)
    assert row["D_tra_sd_mm"] == pytest.approx(np.sqrt(2e6))
    assert row["t_nav_s"] == pytest.approx(60.0)
    assert (row["thesis_reached"], row["thesis_collided"]) == (True, False)
    (none,) = ch3.summary({(1, "schema"): [fake("I", "schema", False, 0)]})
    assert np.isnan(none["D_tra_mm"]) and np.isnan(none["collisions_sd"])


def rows_where(reached, collided, d_tra=None):
    """Summary rows of one episode per cell; ``reached``/``collided`` map (case, method)."""
    runs = {}
    for n, c in enumerate(ch3.CASES, 1):
        for m in ch3.METHOD_NAMES:
            d = (d_tra or {}).get((c, m), 10000.0)
            runs[(n, m)] = [fake(c, m, reached[(c, m)], collided[(c, m)], d_tra=d,
                                 t_ms=d / 0.15)]   # at 150 mm/s
    return ch3.summary(runs)


def thesis_world():
    reached = {k: bool(v["reached"]) or v["reached"] is None for k, v in ch3.THESIS.items()}
    collided = {k: 1 if v["collided"] else 0 for k, v in ch3.THESIS.items()}
    # Method 2 shortest, Method 1 longer than Method 3 (§3.4.3)
    d = {(c, m): {"schema": 14000.0, "unmodulated": 9000.0, "fuzzy": 10000.0}[m]
         for c in ch3.CASES for m in ch3.METHOD_NAMES}
    return reached, collided, d


def test_claims_hold_in_a_world_that_behaves_as_the_thesis_says():
    found = ch3.claims(rows_where(*thesis_world()[:2], d_tra=thesis_world()[2]))
    cells = sum(v is not None for t in ch3.THESIS.values() for v in t.values())
    assert len(found) == cells + 6   # one per cell statement, six comparisons
    by = {c["claim"]: c["holds"] for c in found}
    assert by["Method 2 has the shortest path"] is True
    assert by["Cases III, IV: Method 1 has a longer path than Method 3"] is True
    assert all(c["holds"] is not False for c in found), [c for c in found if not c["holds"]]


def test_claims_fail_where_the_world_differs():
    reached, collided, d = thesis_world()
    reached[("I", "fuzzy")] = False
    collided[("IV", "fuzzy")] = 3
    d[("II", "unmodulated")] = 20000.0
    by = {c["claim"]: c for c in ch3.claims(rows_where(reached, collided, d))}
    assert by["Case I: Method 3 reaches the target"]["holds"] is False
    assert by["Case IV: Method 3 does not collide"]["holds"] is False
    assert by["Method 2 has the shortest path"]["holds"] is False
    assert by["Method 2 collides the most"]["holds"] is False      # Method 3: 3, Method 2: 2
    assert by["Case II: Method 3 reaches the target"]["holds"] is True


def test_comparisons_are_undecided_when_nobody_arrives():
    never = {k: False for k in ch3.THESIS}
    found = ch3.claims(rows_where(never, {k: 0 for k in ch3.THESIS}))
    undecided = [c["claim"] for c in found if c["holds"] is None]
    assert len(undecided) == 5 and all("Method" in c for c in undecided)


def test_results_are_the_same_on_one_or_two_processes():
    one = ch3.results([3], cases=(2,), time_limit_s=0.5, workers=1)
    two = ch3.results([3], cases=(2,), time_limit_s=0.5, workers=2)
    assert list(one) == [(2, m) for m in ch3.METHOD_NAMES]
    for k in one:
        assert np.array_equal(one[k][0].arrays()["pose"], two[k][0].arrays()["pose"])
    with pytest.raises(FDESError, match="^seeds:"):
        ch3.results([])


def test_plot_methods_draws_every_method_and_the_weights():
    runs = ch3.results([0], cases=(1,), time_limit_s=0.5, workers=1)
    eps = [runs[(1, m)][0] for m in ch3.METHOD_NAMES]
    fig = plotting.plot_methods(eps, ch3_case(1), weights=2, weight_names=list("RTOW"))
    assert len(fig.axes) == 4
    assert len(fig.axes[-1].get_lines()) == 4          # β_R, β_T, β_O, β_W
    assert all(ax.get_title() for ax in fig.axes)
    matplotlib.pyplot.close(fig)
