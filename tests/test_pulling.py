"""Chapter 6: the box, anchoring, the bearing camera, the two-level coordinator, sequencing."""

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from fdes_theory.apps import pulling as pl
from fdes_theory.apps import sequencing as sq
from fdes_theory.apps.pull_cases import pull_case
from fdes_theory.apps.pull_episode import run_pull
from fdes_theory.behavior import Modulator, initial_state, operation_count
from fdes_theory.errors import FDESError
from fdes_theory.sim.pulling import PullingWorld, box_sonars, correlate
from fdes_theory.sim.robot import RobotSpec
from fdes_theory.sim.world import Map, MovingObstacle, box
from fdes_theory.stats import wilson

QUIET = RobotSpec().without_noise()


def world(**kw):
    return PullingWorld(Map(6000, 4000), (1000, 2000, 0), (2500, 2000, 0), seed=0, robot=QUIET,
                        **kw)


def drive_until_fastened(w, v=200.0, limit=200):
    for _ in range(limit):
        w.step(v, 0.0, 0.05)
        if w.try_fasten():
            return True
    return False


def test_box_follows_the_robot_once_anchored():
    w = world()
    assert drive_until_fastened(w)
    start = np.array(w.box_pose[:2])
    for _ in range(40):                       # turn round (2 s at 90 deg/s), then pull
        w.step(0.0, 90.0, 0.05)
    for _ in range(100):                      # 5 s at 200 mm/s
        w.step(200.0, 0.0, 0.05)
    moved = np.array(w.box_pose[:2]) - start
    assert moved[0] < -600                    # dragged back towards −x
    rope = np.hypot(*(np.array(w.box_pose[:2]) - w.pose[:2]))
    assert rope <= w.box.rope_mm + w.box.length_mm / 2 + 5     # the rope holds it close
    assert w.collisions == 0


def test_an_unanchored_box_stays_put_and_a_misaligned_robot_does_not_fasten():
    w = world()
    w.step(0, 0, 1.0)
    assert np.allclose(w.box_pose, (2500, 2000, 0))
    w2 = PullingWorld(Map(6000, 4000), (1000, 2000, 60), (2500, 2000, 0), seed=0, robot=QUIET)
    for _ in range(100):
        w2.step(200, 0, 0.05)
        assert not w2.try_fasten()


def test_camera_sees_bearings_loses_them_when_occluded_or_facing_away():
    w = world()
    s = w.look(0.0)
    assert abs(s.centroid) < 4 and abs(s.anchor) < 4          # ahead, noise σ = 1°
    assert w.look(120.0).centroid is None                     # panned away: out of view
    hidden = PullingWorld(Map(6000, 4000, obstacles=(box(1800, 2000, 300, 300),)),
                          (1000, 2000, 0), (2500, 2000, 0), seed=0, robot=QUIET)
    assert hidden.look(0.0).centroid is None and hidden.look(0.0).anchor is None
    back = PullingWorld(Map(6000, 4000), (1000, 2000, 0), (2500, 2000, 180), seed=0,
                        robot=QUIET)
    s = back.look(0.0)
    assert s.centroid is not None and s.anchor is None        # the tape faces away


def test_range_by_bearing_misreads_an_obstacle_between_robot_and_box():
    # §6.5 Case II: the sonar correlated with the box's bearing hits the obstacle first.
    clear = world()
    _, r_clear = correlate(QUIET, clear.sonar(), clear.look(0.0).centroid)
    blocked = PullingWorld(Map(6000, 4000, moving=(MovingObstacle(box(0, 0, 200, 200),
                                                                  ((1700, 2300),), 0.0),)),
                           (1000, 2000, 0), (2500, 2000, 0), seed=0, robot=QUIET)
    s = blocked.look(0.0)
    assert s.centroid is not None                             # the camera sees past it
    _, r_blocked = correlate(QUIET, blocked.sonar(), s.centroid)
    assert r_clear == pytest.approx(2500 - 200 - 1250, abs=5)
    assert r_blocked < r_clear - 500                          # read as the box: too close
    extent = clear.look(0.0).extent
    assert extent == pytest.approx(np.degrees(np.arctan2(200, 1300)), abs=0.5)  # the near face
    mask = box_sonars(QUIET, 0.0, extent)
    assert mask[[3, 4]].all() and not mask[[0, 7, 8, 15]].any()


def test_determinism_to_the_last_digit():
    a = run_pull(pull_case(2), "fdes", 5, time_limit_s=8.0).arrays()
    b = run_pull(pull_case(2), "fdes", 5, time_limit_s=8.0).arrays()
    for k in a:
        assert np.array_equal(a[k], b[k]), k
    c = run_pull(pull_case(2), "fdes", 6, time_limit_s=8.0).arrays()
    assert not np.array_equal(a["pose"], c["pose"])


def test_table_6_1_and_priorities():
    # §6.3, Table 6.1: anchoring runs B2…B6, navigate-to-goal B1 and B6, with these inputs.
    for task, rows in pl.TABLE_6_1.items():
        mod = pl.modulator(task)
        assert [b.priority for b in mod.behaviors] == list(rows)
        assert [len(b.sensors) for b in mod.behaviors] == [len(j) for j in rows.values()]
    assert [b.name for b in pl.single_level().behaviors] == list(pl.BEHAVIORS)
    assert pl.modulator(pl.ANCHORING).delta == 15.0          # δ = 15° (§6.3)
    assert pl.PIX_MM == 20.0                                  # §5.8: 35.1 m ↔ 1755 pix


def test_membership_mappings_of_section_6_3():
    m = pl.membership_sets()
    ev = lambda mfs, zs: np.array([[f(z) for f in mfs] for z in zs])  # noqa: E731
    d, a = np.linspace(0, 3000, 13), np.linspace(0, 60, 13)
    assert np.array_equal(ev(m[(2, 2)], d), ev(m[(1, 1)], d)[:, ::-1])   # f22 = f11^(4−e)
    assert np.array_equal(ev(m[(3, 1)], a), ev(m[(2, 1)], a))            # f31 = f21
    assert np.array_equal(ev(m[(4, 2)], a), ev(m[(3, 1)], a)[:, ::-1])   # f42 = f31^(4−e)
    assert np.array_equal(ev(m[(5, 1)], d), ev(m[(4, 1)], d)[:, ::-1])   # f51 = f41^(4−e)
    assert np.array_equal(ev(m[(6, 1)], d), ev(m[(4, 1)], d))            # f61 = f41
    assert np.array_equal(ev(m[(6, 2)], a), ev(m[(3, 1)], a)[:, ::-1])   # f62 = f31^(4−e)
    # §6.4: the thresholds are peaks: z11 = 10 pix is where go-to-goal is least active,
    # z41 = 30 pix where swirl-object is most active, 15° the medium angle.
    assert ev(m[(1, 1)], [200.0])[0].tolist() == [1.0, 0.0, 0.0]
    assert ev(m[(4, 1)], [600.0])[0].tolist() == [0.0, 0.0, 1.0]
    assert ev(m[(2, 1)], [15.0])[0].tolist() == [0.0, 1.0, 0.0]


def test_the_decision_tree_switches_modulators_on_object_anchored():
    from fdes_theory.apps.pull_episode import FDESCoordinator

    ctl = FDESCoordinator()
    ep = run_pull(pull_case(1), "fdes", 1, time_limit_s=150.0)
    a = ep.arrays()
    assert ep.metrics["anchoring_attempted"]
    k = int(np.argmax(a["anchored"]))
    assert k > 0 and a["anchored"][k:].all() and not a["anchored"][:k].any()
    assert all(lbl.startswith("anchoring") for lbl in ep.label[:k])
    assert all(lbl.startswith("navigate-to-goal") for lbl in ep.label[k:])
    assert (a["beta"][:k, 0] == 0).all()                 # B1 is not in the anchoring tree
    assert (a["beta"][k:, 1:5] == 0).all()               # only B1 and B6 navigate
    # §6.5: 250 ms while anchoring, one 3000 ms anchor-object cycle, 50 ms after
    assert set(a["t_p"][:k - 1]) == {0.25} and a["t_p"][k - 1] == 3.0
    assert set(a["t_p"][k:]) == {0.05}
    assert set(ctl.start()) == {pl.ANCHORING, pl.NAVIGATE}


def test_sequencing_machine_transitions():
    e = dict.fromkeys(sq.EVENTS, False)
    assert sq.next_state("go-to-object", {**e, "aobs": True, "anch": True}) == "swirl-obstacle"
    assert sq.next_state("go-to-object", {**e, "gobj": True}) == "go-to-object"
    assert sq.next_state("go-to-object", e) == "go-to-anchor"       # near, not misaligned
    assert sq.next_state("swirl-object", {**e, "ganc": True}) == "go-to-anchor"
    assert sq.next_state("go-to-anchor", {**e, "ganc": True}) == "go-to-anchor"
    assert sq.next_state("go-to-anchor", {**e, "anch": True, "ganc": True}) == "anchor-object"
    assert sq.next_state("anchor-object", e) == "anchor-object"
    assert sq.next_state("anchor-object", {**e, "anchored": True}) == "go-to-goal"
    assert sq.next_state("swirl-obstacle", e) == "go-to-object"
    assert sq.next_state("go-to-goal", {**e, "goal": True}) == "at-goal"
    assert sq.next_state("swirl-obstacle-anchored", e) == "go-to-goal"
    assert set(sq.TRANSITIONS) == set(sq.STATES)
    for rules in sq.TRANSITIONS.values():
        assert all(t in sq.STATES and ev in sq.EVENTS for ev, _, t in rules)
    with pytest.raises(FDESError, match="state"):
        sq.next_state("dance", e)


def test_sequencing_events_are_the_thresholds_of_section_6_4():
    z = pl.readings([0, 0, 0, 90, 0, 90], None, subgoal_mm=200, anchor_mm=200, object_mm=599,
                    obstacle_mm=600, anchor_seen=True, anchored=False)
    on = {k for k, v in sq.events(z, anchored=False).items() if v}
    assert on == {"anch", "ganc", "goal"}        # z62 = 0 (no force): no α_aobs; z41 < 600
    z[(6, 2)], z[(4, 2)] = 15.0, 15.0
    on = {k for k, v in sq.events(z, anchored=False).items() if v}
    assert {"aobs", "sobj"} <= on


def test_sequencing_drives_one_behaviour_at_a_time():
    ep = run_pull(pull_case(3), "sequencing", 0, time_limit_s=30.0)
    b = ep.arrays()["beta"]
    assert ((b == 0) | (b == 1)).all() and (b.sum(axis=1) == 1).all()


def test_operation_count_example_7():
    # §4.4.2 Example 7: six behaviours with J_i = 3 and N = 3 need 810 operations, three 405.
    b = pl.behavior(1)
    three = type(b)(b.name, 1, (b.sensors[0],) * 3, b.structure, b.initial_state)
    six = Modulator(tuple(type(b)(f"B{i}", i, three.sensors, b.structure, b.initial_state)
                          for i in range(1, 7)))
    half = Modulator(six.behaviors[:3])
    assert operation_count(six) == operation_count(six, formula=True) == 810
    assert operation_count(half) == 405
    # this application: J = 9 over six behaviours; the two levels run 8 or 3 of them
    assert operation_count(pl.single_level()) == (2 * 6 + 9) * 27
    assert operation_count(pl.modulator(pl.ANCHORING)) == (2 * 5 + 8) * 27
    assert operation_count(pl.modulator(pl.NAVIGATE)) == (2 * 2 + 3) * 27


def test_wilson_interval_contains_the_rate_and_narrows():
    lo, hi = wilson(9, 10)
    assert lo < 0.9 < hi and 0 <= lo and hi <= 1
    lo2, hi2 = wilson(90, 100)
    assert hi2 - lo2 < hi - lo
    assert wilson(0, 10)[0] == 0 and wilson(10, 10)[1] == pytest.approx(1, abs=1e-12)


@pytest.mark.parametrize("call,match", [
    (lambda: pl.modulator("dance"), "task"),
    (lambda: pl.behavior(7), "i: expected"),
    (lambda: run_pull(pull_case(1), "magic", 0), "method"),
    (lambda: run_pull(pull_case(1), "fdes", -1), "seed"),
    (lambda: pull_case(4), "case"),
    (lambda: PullingWorld(Map(), (1000, 1000, 0), (1100, 1000, 0), seed=0), "box_pose"),
])
def test_bad_input(call, match):
    with pytest.raises(FDESError, match=match):
        call()


def test_initial_states_are_the_printed_ones():
    # §6.3: every FDES starts at [0.1, 0.9, 0.1]
    s = initial_state(pl.modulator(pl.ANCHORING))
    assert np.allclose(s.behaviors, [0.1, 0.9, 0.1])
    assert all(np.allclose(x, [0.1, 0.9, 0.1]) for x in s.sensors)


# --- laws (hypothesis) ----------------------------------------------------------------------

angles = st.floats(-720, 720, allow_nan=False)


@given(angles, st.floats(0, 90), st.floats(0, 90))
def test_box_mask_grows_with_the_extent(bearing, a, b):
    small, large = sorted((a, b))
    m_small, m_large = box_sonars(QUIET, bearing, small), box_sonars(QUIET, bearing, large)
    assert (m_large | ~m_small).all()                # small ⊆ large


@given(angles)
def test_correlation_picks_the_nearest_sonar_axis(bearing):
    k, r = correlate(QUIET, np.arange(16.0), bearing)
    diff = np.abs((np.asarray(QUIET.sonar_angles_deg) - bearing + 180) % 360 - 180)
    assert diff[k] == diff.min() and r == k


@given(angles)
def test_velocity_law_of_section_6_5(err):
    # Ω = κ∠A (κ = 1) with ∠A wrapped to [−180, 180), and v = 180 − |Ω| ≥ 0
    v, omega = pl.velocity_command(err)
    assert -180 <= omega < 180 and v == pytest.approx(180 - abs(omega)) and v >= 0


# --- the reconstruction's options (issue 15) ------------------------------------------------

def test_example_6_splits_the_behaviours_unlike_table_6_1():
    # §4.4.2, Example 6 (text line 1665): navigate-to-goal i = 1…3, anchoring i = 4…6. Table 6.1
    # (§6.3) is the chapter's definition and the code's: anchoring B2…B6, navigate B1 and B6.
    example_6 = {pl.NAVIGATE: (1, 2, 3), pl.ANCHORING: (4, 5, 6)}
    table = {task: tuple(rows) for task, rows in pl.TABLE_6_1.items()}
    assert table != example_6
    assert table == {pl.ANCHORING: (2, 3, 4, 5, 6), pl.NAVIGATE: (1, 6)}
    tree = pl.decomposition()
    assert [[b.priority for b in m.behaviors] for m in tree.children] == [[2, 3, 4, 5, 6], [1, 6]]


def test_chapter_6_robot_weighs_32_kg_and_chapter_5_robot_is_unchanged():
    # §6.5 (line 2271): "The robot is weighed about 32 kg".
    from fdes_theory.apps.pull_episode import standard_robot

    assert pl.CH6.robot_mass_kg == 32.0 and standard_robot().mass_kg == 32.0
    assert RobotSpec().mass_kg == 20.0
    w = PullingWorld(Map(6000, 4000), (1000, 2000, 0), (2500, 2000, 0), seed=0,
                     robot=standard_robot())
    assert w.body.mass == pytest.approx(32.0)


@pytest.mark.parametrize("carry", ["predicted", "executed"])
def test_the_carried_over_vector_is_the_one_the_option_names(carry):
    # §4.4 / §7.3: the next cycle starts from the predicted ṡ_i or the executed s̃̇_i,
    # each rescaled to a largest possibility of 1.
    params = replace(pl.CH6, carry=carry)
    mod = pl.modulator(pl.ANCHORING, params)
    assert mod.carry == carry
    z = {k: 400.0 for k in pl.membership_sets()}
    z[(2, 1)] = z[(3, 1)] = z[(4, 2)] = 40.0
    _, d = pl.step(mod, initial_state(mod), z, np.array([0.0, 60.0, 60.0, 90.0, 0.0, 0.0]))
    chosen = d.predicted if carry == "predicted" else d.executed
    assert not d.cooperative.all()                       # some behaviour was deactivated
    assert np.allclose(d.state.behaviors, chosen / chosen.max(axis=1, keepdims=True))
    with pytest.raises(FDESError, match="carry: expected one of"):
        replace(pl.CH6, carry="both")


def test_an_unseen_anchor_is_read_at_the_chosen_angle():
    kw = dict(subgoal_mm=1000, anchor_mm=5000, object_mm=900, obstacle_mm=3000,
              anchor_seen=False, anchored=False)
    angles = [0, 10, 10, 90, 0, 0]
    assert pl.readings(angles, None, **kw)[(2, 1)] == 180.0
    z = pl.readings(angles, None, unseen_align_deg=0.0, **kw)
    assert z[(2, 1)] == z[(3, 1)] == z[(4, 2)] == 0.0
    assert pl.readings(angles, None, **{**kw, "anchor_seen": True})[(2, 1)] == 10.0


def test_the_camera_search_is_an_option():
    # §6.2 (line 2170) assumes the box stays in view and keeps the last V5: no search.
    from fdes_theory.apps.pull_episode import Tracker, perceive

    def looked(params, lost):
        w = world()
        tr = Tracker(np.array([2500.0, 2000.0]), 1000.0, lost=lost)
        perceive(w, tr, w.odometry(), (5000, 2000), anchored=False, params=params)
        return w._pan

    assert looked(pl.CH6, 1) == pytest.approx(pl.CH6.search_pan_deg[1], abs=1e-9)
    assert looked(replace(pl.CH6, search_pan_deg=()), 1) == pytest.approx(0.0, abs=1e-9)
    assert looked(pl.CH6, 0) == pytest.approx(0.0, abs=1e-9)


def test_table_rows_count_collisions_two_ways():
    from fdes_theory.apps.pull_episode import table_rows

    base = {"carry": "predicted", "anchoring_success": True, "goal_reached": True,
            "box_collisions": 0}
    rows = table_rows([{**base, "method": "fdes", "collisions": c, "obstacle_collisions": o}
                       for c, o in ((0, 0), (6, 0), (1, 1), (0, 0))])
    (r,) = rows
    assert r["collisions_total"] == 7 and r["trials_with_collision"] == 2
    assert r["trials_with_obstacle_collision"] == 1 and r["obstacle_collisions_total"] == 1
    lo, hi = r["trials_with_collision_ci"]
    assert lo < 0.5 < hi


def test_case_ii_misread_reads_the_obstacle_as_the_box():
    # §6.5, Case II (line 2304): "a dynamic obstacle placed in between the robot and the object
    # leads to erroneous classification of the range data".
    from fdes_theory.apps.pull_episode import misread

    m = misread()
    assert m["obstacle"]["z41_mm"] < m["clear"]["z41_mm"] - 500
    assert m["obstacle"]["z61_mm"] == pytest.approx(m["clear"]["z61_mm"], abs=1.0)


def test_the_arbiter_summary_tells_who_won_and_what_was_carried():
    from fdes_theory.apps.pull_episode import arbiter_summary

    eps = {c: run_pull(pull_case(3), "fdes", 0, time_limit_s=12.0,
                       params=replace(pl.CH6, carry=c)) for c in ("predicted", "executed")}
    for ep in eps.values():
        a = ep.arrays()
        assert set(a["winner"].tolist()) <= {2, 3, 4, 5, 6}
        assert (a["levels"][:, 0] == -1).all()            # B1 is not in the anchoring modulator
        s = arbiter_summary(ep)
        assert s["anchoring_cycles"] == len(a["winner"])
    with pytest.raises(FDESError, match="ep: expected an FDES episode"):
        arbiter_summary(run_pull(pull_case(3), "sequencing", 0, time_limit_s=1.0))
