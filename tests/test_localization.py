"""§5.8: the odometry-error model, the invocation rule, scan matching on the large map."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from fdes_theory.apps import localization as loc
from fdes_theory.errors import FDESError
from fdes_theory.sim.geometry import wrap_deg
from fdes_theory.sim.planner import static_clearance
from fdes_theory.sim.robot import RobotSpec
from fdes_theory.sim.world import World

coord = st.floats(-20000, 20000, allow_nan=False)
angle = st.floats(-179.9, 180.0, allow_nan=False)
pose = st.tuples(coord, coord, angle)


# --------------------------------------------------------------------------- the equations

def test_error_update_by_hand():
    # §5.8: xE = 0.5 xE' + 0.5 (x_odo − x_loc), likewise y and θ.
    # xE' = 100, x_odo = 5000, x_loc = 4800: 50 + 100 = 150;
    # yE' = 0, y_odo = 0, y_loc = 40: 0 + 0.5·(−40) = −20;
    # θE' = 10, θ_odo − θ_loc = 179 − (−179) = 358 ≡ −2 (wrapped): 5 − 1 = 4.
    assert loc.update_error((100.0, 0.0, 10.0), (5000.0, 0.0, 179.0),
                            (4800.0, 40.0, -179.0)) == (150.0, -20.0, 4.0)
    # a second fix at the same place and the same localised pose: halfway again
    # (175 = 75 + 100, −30 = −10 − 20, 1 = 2 − 1)
    assert loc.update_error((150.0, -20.0, 4.0), (5000.0, 0.0, 179.0),
                            (4800.0, 40.0, -179.0)) == (175.0, -30.0, 1.0)


def test_corrected_pose_by_hand():
    # §5.8: x̂ = x_odo − xE, ŷ = y_odo − yE, θ̂ = θ_odo − θE (θ wrapped)
    assert loc.correct((5000.0, 0.0, 179.0), (150.0, -20.0, 4.0)) == (4850.0, 20.0, 175.0)
    assert loc.correct((0.0, 0.0, -178.0), (0.0, 0.0, 4.0)) == (0.0, 0.0, 178.0)


@given(pose)
def test_no_error_no_correction(odo):
    x, y, th = loc.correct(odo, (0.0, 0.0, 0.0))
    assert (x, y) == odo[:2] and th == pytest.approx(wrap_deg(odo[2]), abs=1e-9)


@given(pose, st.tuples(st.floats(-3000, 3000), st.floats(-3000, 3000), st.floats(-60, 60)),
       st.integers(1, 12))
def test_a_constant_offset_is_learnt_geometrically(truth, offset, fixes):
    # A perfect localiser (x_loc = truth) and odometry off by a constant offset c:
    # after n fixes from xE = 0 the remaining error is c − xE = 0.5ⁿ c.
    odo = (truth[0] + offset[0], truth[1] + offset[1], truth[2] + offset[2])
    e = (0.0, 0.0, 0.0)
    for _ in range(fixes):
        e = loc.update_error(e, odo, truth)
    for k in range(3):
        assert offset[k] - e[k] == pytest.approx(0.5 ** fixes * offset[k], abs=1e-6)


@given(pose, pose, st.tuples(coord, coord, st.floats(-90, 90)))
def test_the_estimate_lies_between_the_old_one_and_the_new_offset(odo, loc_pose, prev):
    e = loc.update_error(prev, odo, loc_pose)
    new = (odo[0] - loc_pose[0], odo[1] - loc_pose[1], wrap_deg(odo[2] - loc_pose[2]))
    for k in range(3):
        assert min(prev[k], new[k]) - 1e-9 <= e[k] <= max(prev[k], new[k]) + 1e-9
    assert abs(e[2]) <= max(abs(prev[2]), 180.0)


@given(pose, pose)
def test_a_fully_learnt_error_corrects_to_the_localised_pose(odo, loc_pose):
    # the fixed point: xE' = x_odo − x_loc is kept, and x̂ = x_loc
    e = (odo[0] - loc_pose[0], odo[1] - loc_pose[1], wrap_deg(odo[2] - loc_pose[2]))
    e2 = loc.update_error(e, odo, loc_pose)
    assert e2 == pytest.approx(e, abs=1e-9)
    x, y, th = loc.correct(odo, e2)
    assert (x, y) == pytest.approx(loc_pose[:2], abs=1e-6)
    assert abs(wrap_deg(th - loc_pose[2])) < 1e-6


@pytest.mark.parametrize("changed, moved, expected", [
    (False, 0.0, False), (False, 1999.9, False), (False, 2000.0, False),  # "exceeds 2 m"
    (False, 2000.1, True), (True, 0.0, True), (True, 5000.0, True)])
def test_invocation_rule(changed, moved, expected):
    # §5.8: invoked when the subgoal changes or the distance from the last fix exceeds 2 m
    assert loc.should_localize(changed, moved) is expected


@pytest.mark.parametrize("call, match", [
    (lambda: loc.should_localize(1, 0.0), "subgoal_changed: expected a bool"),
    (lambda: loc.should_localize(True, -1.0), "moved_mm"),
    (lambda: loc.update_error((0, 0), (0, 0, 0), (0, 0, 0)), "previous"),
    (lambda: loc.update_error((0, 0, 0), (0, 0, 0), (0, 0, 0), gain=2), "gain"),
    (lambda: loc.fit_radius([0.0], [1.0]), "travelled_mm: expected more than"),
    (lambda: loc.run("teleport", 0), "mode: expected one of"),
    (lambda: loc.run("radius", 0), "coef: mode 'radius' needs"),
])
def test_bad_input(call, match):
    with pytest.raises(FDESError, match=match):
        call()


def test_fit_radius_recovers_a_line():
    d = np.linspace(0, 20000, 25)
    coef = loc.fit_radius(d, 50 + 0.03 * d)
    assert coef == pytest.approx([0.03, 50.0], rel=1e-9)


# --------------------------------------------------------------------------- the map

def test_the_floor_has_the_printed_size():
    # §5.8: 35.1 m × 23.76 m, 1755 × 1188 pixels
    f = loc._field(loc.LOC)
    assert f.values.shape == (1188, 1755)
    m = loc.floor()
    assert (m.width_mm, m.height_mm) == (35100.0, 23760.0)


def test_distance_field_agrees_with_the_exact_clearance():
    m = loc.floor()
    f = loc._field(loc.LOC)
    rng = np.random.default_rng(3)
    p = rng.uniform([0, 0], [m.width_mm, m.height_mm], size=(400, 2))
    exact = static_clearance(m, p)
    assert np.abs(f(p) - exact).max() <= 2 * loc.LOC.pixel_mm    # one pixel each way


def test_predicted_ranges_match_the_simulated_sonar():
    spec = RobotSpec().without_noise()
    f = loc._field(loc.LOC)
    pose = (17500.0, 12000.0, 75.0)
    w = World(loc.floor(), pose, seed=0, robot=spec)
    pred = loc.predicted_ranges(f, spec, [pose])[0]
    assert np.abs(pred - w.sonar()).max() <= 3 * loc.LOC.pixel_mm


def test_the_route_keeps_its_clearance():
    r = loc.floor_route()
    assert r[-1].tolist() == list(loc.LOC.goal)
    assert static_clearance(loc.floor(), r).min() >= loc.LOC.clearance_mm - 1e-6


# --------------------------------------------------------------------------- scan matching

@pytest.mark.parametrize("true, offset", [
    ((17500.0, 12000.0, 80.0), (350.0, -300.0, 5.0)),
    ((13000.0, 8300.0, 3.0), (-250.0, 200.0, -4.0)),
])
def test_scan_matching_recovers_a_known_pose(true, offset):
    f = loc._field(loc.LOC)
    w = World(loc.floor(), true, seed=5)          # noisy sonar
    ranges = w.sonar()
    guess = tuple(a + b for a, b in zip(true, offset))
    x, y, th = loc.match_scan(f, w.robot, ranges, guess, rng=11)
    assert np.hypot(x - true[0], y - true[1]) < 80.0
    assert abs(wrap_deg(th - true[2])) < 2.0
    assert loc.match_scan(f, w.robot, ranges, guess, rng=11) == (x, y, th)   # seeded


def test_the_matcher_scores_the_true_pose_best():
    f = loc._field(loc.LOC)
    spec = RobotSpec()
    true = (17500.0, 12000.0, 80.0)
    r = loc.predicted_ranges(f, spec, [true])[0]
    others = [(17800.0, 12000.0, 80.0), (17500.0, 12300.0, 80.0), (17500.0, 12000.0, 90.0)]
    c = loc.scan_cost(f, spec, r, [true] + others)
    assert c[0] == 0.0 and (c[1:] > 0).all()


# --------------------------------------------------------------------------- episodes

@pytest.fixture(scope="module")
def short_localized():
    return loc.run("localized", 4, time_limit_s=30.0)


def test_an_episode_is_deterministic(short_localized):
    again = loc.run("localized", 4, time_limit_s=30.0)
    assert np.array_equal(again.episode.arrays()["pose"], short_localized.episode.arrays()["pose"])
    assert [f.error for f in again.fixes] == [f.error for f in short_localized.fixes]


def test_fixes_follow_the_invocation_rule(short_localized):
    fixes = short_localized.fixes
    assert fixes, "30 s at up to 180 mm/s must trigger a fix"
    last = np.array(loc.LOC.start[:2])
    e = (0.0, 0.0, 0.0)
    for f in fixes:
        moved = np.hypot(*(np.array(f.odometry[:2]) - last))
        assert f.reason == "subgoal" or moved > loc.LOC.fix_distance_mm
        e = loc.update_error(e, f.odometry, f.localized)
        assert f.error == e                                         # §5.8's update, exactly
        last = np.array(f.odometry[:2])
    # between fixes the coordinator used x̂ = x_odo − xE
    t, odo, err = short_localized.log[-1]
    assert short_localized.episode.estimate[-1] == loc.correct(odo, err)


def test_the_matcher_explains_each_scan_at_least_as_well_as_the_truth(short_localized):
    # The search's law: it finds a pose whose predicted ranges fit the recorded
    # scan no worse than the true pose's do.  Closeness to the truth is not a
    # law: with sonar noise a corridor scan can be fitted better a few hundred
    # mm along the corridor (seed 4's first fix: 325 mm, cost 15 vs 41 at the
    # truth), which is why §5.8 corrects odometry by the fix, not to it.
    # The accuracy over a study is what the Chapter 5 localisation page shows.
    errors = short_localized.fix_errors()
    assert errors.shape == (len(short_localized.fixes), 3)
    f, spec, cap = loc._field(loc.LOC), RobotSpec(), loc.LOC.range_cap_mm
    for fix, (loc_err, _, _) in zip(short_localized.fixes, errors):
        assert loc_err == pytest.approx(np.hypot(fix.localized[0] - fix.true[0],
                                                 fix.localized[1] - fix.true[1]))
        assert len(fix.ranges) == spec.n_sonars
        at_fix, at_truth = loc.scan_cost(f, spec, fix.ranges, [fix.localized, fix.true],
                                         cap_mm=cap)
        assert at_fix <= at_truth + 1.0


def test_the_radius_grows_with_the_distance():
    lr = loc.run("radius", 0, coef=[0.05, 0.0], time_limit_s=10.0)
    radii = [r for _, _, r in lr.log]
    assert radii[0] == loc.LOC.subgoal_radius_mm
    assert all(b >= a for a, b in zip(radii, radii[1:])) and radii[-1] > radii[0]
