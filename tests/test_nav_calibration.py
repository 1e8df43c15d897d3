"""The calibrated lab, the open readings as options, the Chapter 3/5 claims studies (issue 14)."""

import dataclasses
import os
from types import SimpleNamespace

import numpy as np
import pytest

from fdes_theory import claims, studies
from fdes_theory.apps import calibration as cal
from fdes_theory.apps import cases, ch3_study, nav_study
from fdes_theory.apps import navigation as nav
from fdes_theory.apps.nav_episode import (
    LONGEST_SUCCESS_S,
    Ch5Controller,
    case_time_limit_s,
    run_episode,
)
from fdes_theory.errors import FDESValueError


def test_targets_are_table_5_1s_unmodulated_row():
    # Table 5.1 (thesis text, lines ~1966-1984): Unmodulated 2388 8204 43953 1 (Case I),
    # 878 8519 68530 2 (Case II), 2671 8730 49617 2 (Case III).
    assert cal.TARGETS == {
        "I": {"D_obs_mm": 2388.0, "D_tra_mm": 8204.0, "t_nav_s": 43.953, "COL": 1.0},
        "II": {"D_obs_mm": 878.0, "D_tra_mm": 8519.0, "t_nav_s": 68.530, "COL": 2.0},
        "III": {"D_obs_mm": 2671.0, "D_tra_mm": 8730.0, "t_nav_s": 49.617, "COL": 2.0}}
    for c, row in nav_study.THESIS_TABLE.items():
        if c[1] == "unmodulated":
            t = cal.TARGETS[c[0]]
            assert row[:4] == (t["D_obs_mm"], t["D_tra_mm"], t["t_nav_s"] * 1000, t["COL"])
    # Case I's target is faster than the velocity law allows (§5.5: v ≤ 180 mm/s): the
    # t_nav tolerance has to admit it
    speed = cal.TARGETS["I"]["D_tra_mm"] / cal.TARGETS["I"]["t_nav_s"]
    assert speed > 180 and cal.TOLERANCE["t_nav_s"] * 180 > speed - 180


def test_the_frozen_lab_is_the_calibrations_result():
    # the lab's defaults hold exactly what the search found, and the stored calibration
    # study records it (frozen before any other coordinator ran on the lab)
    assert {k: getattr(cases.LAB, k) for k in cases.CALIBRATED} == cases.CALIBRATED
    assert cases.LAB == cases.LabParams()
    stored = studies.load("ch5_calibration")
    assert stored["results"][0]["search"]["values"] == cases.CALIBRATED
    assert stored["results"][0]["radius_slope"] == nav.CH5.radius_slope
    for stage in stored["results"][0]["search"]["stages"]:
        assert stage["best"]["loss"] == min(g["loss"] for g in stage["confirmed"])
        assert set(stage["best"]["point"]) == set(cal.GRIDS[stage["case"]])


def test_every_calibrated_field_is_searched():
    searched = {k for grid in cal.GRIDS.values() for k in grid}
    assert set(cases.CALIBRATED) == searched


def test_the_search_keeps_each_stages_best_and_hands_it_on():
    # a fake episode: the metrics are a function of the lab, so the best point is known
    def fake(task):
        lab, n, seed = task
        t = cal.TARGETS[("I", "II", "III")[n - 1]]
        off = abs(lab.route_length_mm - 7800.0) + abs(lab.case3_gap_mm - 900.0)
        return {"D_obs_mm": t["D_obs_mm"] + off, "D_obs_body_mm": 0.0,
                "D_tra_mm": t["D_tra_mm"], "t_nav_s": t["t_nav_s"], "COL": t["COL"],
                "reached": True, "seed": seed}

    got = cal.search((0,), mapper=lambda f, tasks: [fake(t) for t in tasks])
    assert got["values"]["route_length_mm"] == 7800.0 and got["values"]["case3_gap_mm"] == 900.0
    assert [s["case"] for s in got["stages"]] == ["I", "II", "III"]
    with pytest.raises(FDESValueError, match="seeds"):
        cal.search(())


def test_loss_penalises_a_lab_the_unmodulated_robot_cannot_cross():
    ok = {**cal.TARGETS["II"], "reached": 1.0}
    half = {**cal.TARGETS["II"], "reached": 0.5}
    assert cal.loss("II", ok) == 0 and cal.loss("II", half) == pytest.approx(5.0)


def test_route_clearance_bounds_what_a_lab_can_give_d_obs():
    # §5.5's D_obs is a mean distance to the nearest obstacle; a robot on the route cannot
    # average more than the route's own clearance with a sensor that sees every surface
    for n in (1, 3):
        assert cal.route_clearance(n) < cal.TARGETS[("I", "II", "III")[n - 1]]["D_obs_mm"]


def test_feasibility_counts_nest_and_the_stored_search_meets_all_four_nowhere():
    # of the layouts screened, those the robot always crossed; of those, the ones within the
    # tolerance on each metric; a layout within on all four is within on each
    found = studies.load("ch5_calibration")["results"][0]["search"]
    feas = cal.feasibility(found)
    for st in found["stages"]:
        f = feas[st["case"]]
        assert f["points"] == len(st["grid"]) >= f["reached"]
        assert f["all"] <= min(f[k] for k in cal.TOLERANCE) <= f["reached"]
    # the finding the Chapter 5 page reports: no searched layout meets the whole tolerance
    assert all(f["all"] == 0 for f in feas.values())


def test_time_limit_is_twice_the_cases_longest_success():
    # Table 5.1: the longest successful t_nav is FDES 81930 ms (I), DES 153441 ms (II),
    # FDES 86598 ms (III)
    assert LONGEST_SUCCESS_S == {"I": 81.930, "II": 153.441, "III": 86.598}
    if not os.environ.get("FDES_QUICK"):
        assert case_time_limit_s(cases.ch5_case(2)) == pytest.approx(2 * 153.441)
    assert nav_study.full_limit_s(3) == pytest.approx(2 * 86.598)
    assert nav_study.full_limit_s(4) == 120.0


def test_the_subgoal_radius_grows_with_the_distance_travelled():
    # §5.8 (lines 2107-2113): the Table 5.1 runs increased the radius of uncertainty of a
    # subgoal with the distance travelled (Fig. 5.17)
    ep = run_episode(cases.ch5_case(1), Ch5Controller("unmodulated"), 0, time_limit_s=4.0)
    a = ep.arrays()
    travelled = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(a["estimate"][:, :2],
                                                                   axis=0).T))])
    assert np.allclose(a["radius"], 400.0 + nav.CH5.radius_slope * travelled)
    fixed = dataclasses.replace(nav.CH5, subgoal_radius="fixed")
    ep = run_episode(cases.ch5_case(1), Ch5Controller("unmodulated", fixed), 0, time_limit_s=2.0)
    assert set(ep.arrays()["radius"]) == {400.0}


def test_radius_slope_is_a_least_squares_line_through_the_origin():
    from types import SimpleNamespace

    d = np.linspace(0, 8000, 50)
    pose = np.c_[d, np.zeros(50), np.zeros(50)]
    est = np.c_[d, 0.02 * d, np.zeros(50)]       # the error grows 2 cm per m
    ep = SimpleNamespace(arrays=lambda: {"pose": pose, "estimate": est})
    assert cal.radius_slope([ep]) == pytest.approx(0.02, rel=1e-3)


def test_the_engine_options_pass_through():
    for carry, rescale, ties in (("executed", "per_sensor", "higher"),
                                 ("predicted", "per_behavior", "lower")):
        p = dataclasses.replace(nav.CH5, carry=carry, rescale=rescale, step1_ties=ties)
        for name in ("fdes", "des", "arbitration"):
            mod = nav.coordinator(name, p)
            assert (mod.carry, mod.rescale, mod.step1_ties) == (carry, rescale, ties)


def test_the_claims_design_spans_the_plausible_ranges():
    s = nav_study.design(8)
    assert s[0]["default"] and not any(x["default"] for x in s[1:])
    assert s[0]["options"] == nav_study.default_options()
    for name, space in nav_study.factors().items():
        vals = [x["options"][name] for x in s[1:]]
        if isinstance(space[0], str):
            assert set(vals) <= set(space) and len(set(vals)) > 1
        else:
            assert min(vals) >= space[0] and max(vals) <= space[1]
            assert max(vals) - min(vals) > 0.5 * (space[1] - space[0])   # it spreads
    p = nav_study.params_of(s[3]["options"])
    o = s[3]["options"]
    assert p.obstacle_mm == (o["obstacle_low_mm"], o["obstacle_high_mm"])
    with pytest.raises(FDESValueError, match="options"):
        nav_study.params_of({"kappa": 2.0})
    assert nav_study.params_of(nav_study.default_options()) == nav.CH5


def test_ch3_design_and_its_default():
    s = ch3_study.design(3)
    assert s[0]["options"] == ch3_study.DEFAULT and len(s) == 4 + 2    # + the two readings
    from fdes_theory.apps.fuzzy_schemas import CH3_PARAMS
    from fdes_theory.apps.sensitivity import ch3_params

    assert ch3_params(**ch3_study.DEFAULT) == CH3_PARAMS


def test_the_moving_obstacle_claim_reads_near_and_far():
    c = claims.claim("ch5.oc-slows-near-mover")
    row = {"case": "moving", "coordinator": "fdes", "reached": False, "COL": 0}
    assert c.criterion({"rows": [dict(row, oc_near=0.4, oc_far=0.9)] * 3}) is True
    assert c.criterion({"rows": [dict(row, oc_near=0.9, oc_far=0.4)] * 3}) is False
    assert c.criterion({"rows": [dict(row, oc_near=float("nan"), oc_far=0.4)]}) is None


def test_stored_rows_match_a_rerun():
    # the book re-runs samples of the stored studies; here the cheapest one
    st = studies.load("ch5")
    k = next(i for i, s in enumerate(st["settings"]) if s["default"])
    row = next(r for r in st["results"][k]["rows"]
               if r["case"] == "I" and r["coordinator"] == "unmodulated")
    again = nav_study.rerun(st["settings"][k]["options"], 1, "unmodulated", row["seed"])
    ok, how = nav_study.matches([row], [again], st)
    assert ok, how


def test_the_plausible_labs_are_the_confirmed_layouts_ranked_and_lab_0_is_frozen():
    found = studies.load("ch5_calibration")["results"][0]["search"]
    labs = nav_study.plausible_labs(found)
    merged = {k: v for lay in labs[0]["layouts"].values() for k, v in lay.items()}
    assert merged == cases.CALIBRATED
    for c in ("I", "II", "III"):
        losses = [lab["loss"][c] for lab in labs]
        assert losses == sorted(losses)
        assert len({tuple(sorted(lab["layouts"][c].items())) for lab in labs}) == len(labs)


def test_the_lab_study_reruns_on_its_own_layout():
    # a row of a lab other than the frozen one, computed again on that lab's layout; on the
    # frozen lab's layout it would be another episode (the layouts differ)
    st = studies.load("ch5_labs")
    assert [s["default"] for s in st["settings"]] == [True] + [False] * (len(st["settings"]) - 1)
    row = next(r for r in st["results"][1]["rows"]
               if r["case"] == "I" and r["coordinator"] == "unmodulated")
    ok, how = nav_study.matches([row], [nav_study.lab_rerun(st["settings"][1], row)], st)
    assert ok, how
    frozen = nav_study.lab_rerun(st["settings"][0], row)
    assert frozen != row


def test_a_ch3_result_keeps_its_episodes_and_their_summary():
    rows = [{"n": 1, "case": "I", "coordinator": m, "seed": 0, "reached": True, "COL": 0,
             "D_tra_mm": 8000.0, "t_nav_ms": 50000.0, "dv_deg_s2": 10.0}
            for m in ("schema", "unmodulated", "fuzzy")]
    got = ch3_study._result(iter(rows))        # a mapper may hand back an iterator
    assert len(got["episodes"]) == 3 and [r["method"] for r in got["rows"]] == [
        "schema", "unmodulated", "fuzzy"]


def test_the_case_obstacle_reading_of_d_obs_never_reads_nearer():
    # ch5.d_obs_reading's alternative counts a subset of the surfaces, so every distance is
    # at least the all-surface one, along the route and along a run
    for n in (1, 2, 3):
        assert cal.route_clearance(n, surfaces="case") >= cal.route_clearance(n)
    c = cases.ch5_case(1)
    ep = SimpleNamespace(pose=[(*c.start[:2], 0.0), (4500.0, 6000.0, 90.0)])
    from fdes_theory.sim.planner import static_clearance
    everything = static_clearance(c.world, np.asarray(ep.pose)[:, :2]).mean()
    assert cal.case_obstacle_distance(1, ep) >= everything
    with pytest.raises(FDESValueError, match="surfaces"):
        cal.route_clearance(1, surfaces="walls")
