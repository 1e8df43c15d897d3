"""Chapters 3 and 5 in the simulator: the coordinators' laws, determinism and the command."""

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest

from fdes_theory.apps import navigation as nav
from fdes_theory.apps.cases import GOAL, ch3_case, ch5_case, lab, route
from fdes_theory.apps.nav_episode import run
from fdes_theory.sim.planner import static_clearance

SHORT = 6.0  # robot seconds: enough for a few hundred decision cycles


def test_same_seed_same_trajectory_to_the_last_digit():
    a = run(5, 1, "fdes", 3, time_limit_s=SHORT).arrays()
    b = run(5, 1, "fdes", 3, time_limit_s=SHORT).arrays()
    for key in a:
        assert np.array_equal(a[key], b[key]), key
    c = run(5, 1, "fdes", 4, time_limit_s=SHORT).arrays()
    assert not np.array_equal(a["pose"], c["pose"])


@pytest.mark.parametrize("chapter,name", [(3, "schema"), (3, "unmodulated"), (3, "fuzzy"),
                                          (5, "unmodulated"), (5, "des"), (5, "arbitration"),
                                          (5, "fdes")])
def test_every_coordinator_drives(chapter, name):
    ep = run(chapter, 1, name, 0, time_limit_s=3.0)
    a = ep.arrays()
    assert len(a["time_s"]) > 20
    assert np.hypot(*(a["pose"][-1, :2] - a["pose"][0, :2])) > 50   # it moved
    assert ((0 < a["oc"]) & (a["oc"] <= 1)).all()
    assert (a["v"] >= 0).all() and (np.abs(a["omega"]) <= 180).all()
    assert set(ep.metrics) >= {"D_obs_mm", "D_tra_mm", "t_nav_ms", "COL", "dv_deg_s2",
                               "R_cur_mm", "reached"}


def test_des_in_the_simulator_has_three_weights_and_no_modulation():
    # §5.6.2: β ∈ {0, 0.5, 1} and O_a = C_a = 1, so the DES robot never slows down.
    a = run(5, 2, "des", 1, time_limit_s=SHORT).arrays()
    assert set(np.unique(a["beta"])) <= {0.0, 0.5, 1.0}
    assert (a["oc"] == 1).all()


def test_arbitration_lets_one_behaviour_act():
    a = run(5, 2, "arbitration", 1, time_limit_s=SHORT).arrays()
    assert ((a["beta"] > 0).sum(axis=1) <= 1).all()


def test_fdes_modulates_speed_and_cycle_length():
    # §5.5: v, Ω and t_p scale with O_a·C_a ≤ 1.
    a = run(5, 2, "fdes", 1, time_limit_s=SHORT).arrays()
    assert (a["oc"] < 1).any()
    assert np.allclose(a["t_p"], np.maximum(0.05 * a["oc"], nav.CH5.t_p_min_s))
    assert np.allclose(a["v"], a["oc"] * (180 - np.abs(a["omega"])))


def test_membership_mappings_of_section_5_3():
    mod = nav.modulator()
    b1, b2, b3 = mod.behaviors
    z = np.linspace(0, 2500, 11)
    ev = lambda mfs: np.array([[f(x) for f in mfs] for x in z])  # noqa: E731
    assert np.array_equal(ev(b2.sensors[0].mfs), ev(b1.sensors[0].mfs))          # f21 = f11
    assert np.array_equal(ev(b2.sensors[1].mfs), ev(b1.sensors[1].mfs)[:, ::-1])  # f22 = f12^(4−e)
    assert np.array_equal(ev(b3.sensors[0].mfs), ev(b1.sensors[0].mfs)[:, ::-1])  # f31 = f11^(4−e)
    a = np.linspace(0, 180, 7)
    ang = lambda mfs: np.array([[f(x) for f in mfs] for x in a])  # noqa: E731
    assert np.array_equal(ang(b3.sensors[1].mfs), ang(b1.sensors[2].mfs)[:, ::-1])
    # f11 rises with the obstacle distance: far means high activity of go-to-target
    assert ev(b1.sensors[0].mfs)[-1].argmax() == 2 and ev(b1.sensors[0].mfs)[0].argmax() == 0
    assert [b.priority for b in mod.behaviors] == [1, 2, 3]
    assert mod.delta == 15 and (b1.sensors[0].degrees == 0.8).all()


def test_avoid_obstacle_runs_along_the_obstacle_on_the_heading_side():
    # §5.2: V3 ⟂ the repulsive force, directed towards the robot's current orientation.
    for heading in (30.0, 150.0):
        s = nav.schemas((0, 0, heading), (1000, 0), (2000, 0), np.array([[0.0, 600.0]]))
        assert abs(abs(nav.wrap(s.avoid_obstacle - 90)) - 90) < 1e-9   # along the x axis
        assert abs(nav.wrap(s.avoid_obstacle - heading)) <= 90


def test_inputs_follow_section_5_3():
    s = nav.Schemas(go_to_target=10.0, route_follow=40.0, avoid_obstacle=100.0)
    z = nav.inputs(s, 700.0, 500.0, 1300.0)
    assert z == ((700.0, 800.0, 90.0), (700.0, 800.0, 60.0), (700.0, 90.0, 60.0))


def test_velocity_law():
    v, omega, t_p = nav.velocity_command(-200.0)     # a heading error of −200° is +160°
    assert (v, omega, t_p) == (20.0, 160.0, 0.05)
    assert nav.velocity_command(90.0, 0.0)[2] == nav.CH5.t_p_min_s


def test_the_planned_route_keeps_its_clearance():
    r = route()
    assert (static_clearance(lab(), r) >= 450 - 1e-6).all()
    assert np.allclose(r[-1], GOAL)


def test_an_episode_follows_the_route_from_its_own_start_to_its_own_goal():
    # A lab with another route length moves the start and the goal (LabParams); the episode
    # must plan between those, not the default lab's (the calibration searches this length).
    from fdes_theory.apps.cases import LabParams
    from fdes_theory.apps.nav_episode import Ch5Controller, run_episode

    short = LabParams(route_length_mm=7000.0)
    ep = run_episode(ch5_case(1, short), Ch5Controller("unmodulated"), 0, time_limit_s=0.5)
    assert np.allclose(ep.route[-1], short.goal)
    assert np.allclose(ep.route, route(params=short))
    assert not np.allclose(short.goal, GOAL)


@pytest.mark.parametrize("make,n", [(ch3_case, k) for k in (1, 2, 3, 4)]
                         + [(ch5_case, k) for k in (1, 2, 3, 4)])
def test_cases_add_unmodelled_obstacles_only(make, n):
    c = make(n)
    assert c.world.obstacles[:len(c.known.obstacles)] == c.known.obstacles
    assert len(c.world.obstacles) > len(c.known.obstacles) or c.world.moving


def test_nav_command_prints_metrics_as_json(tmp_path):
    out = tmp_path / "run.png"
    cmd = [sys.executable, "-m", "fdes_theory", "nav", "--chapter", "5", "--case", "1",
           "--coordinator", "fdes", "--seed", "2", "--time-limit", "2", "--json",
           "--plot", str(out)]
    r = subprocess.run(cmd, capture_output=True, text=True, check=True)
    doc = json.loads(r.stdout)
    assert doc["coordinator"] == "fdes" and doc["seed"] == 2 and out.stat().st_size > 1000
    again = subprocess.run(cmd, capture_output=True, text=True)
    assert again.returncode == 2 and "--force" in again.stderr and not again.stdout


def test_reproduce_table_5_1_rows():
    from fdes_theory.apps.nav_episode import table_5_1

    rows = table_5_1(1, 0, time_limit_s=1.0)
    assert [(r["case"], r["coordinator"]) for r in rows] == [
        (c, k) for c in ("I", "II", "III") for k in nav.COORDINATORS]
    assert all(0 <= r["success_rate"] <= 1 and r["trials"] == 1 for r in rows)


def test_reproduce_command_json():
    r = subprocess.run([sys.executable, "-m", "fdes_theory", "reproduce", "table-5.1",
                        "--trials", "1", "--time-limit", "0.5", "--json"],
                       capture_output=True, text=True, check=True)
    doc = json.loads(r.stdout)
    rows = doc["rows"]
    assert len(rows) == 12 and set(rows[0]) >= {
        "case", "coordinator", "trials", "success_rate", "collisions_mean", "D_obs_mm",
        "D_tra_mm", "t_nav_ms", "dv_deg_s2", "R_cur_mm", "trials_with_collision",
        "D_obs_body_mm", "success_ci", "collisions_ci"}
    assert all(0 <= r["trials_with_collision"] <= r["trials"] for r in rows)
    # issue 14: the control arm's targets and achieved values, per case
    cal = doc["calibration"]
    assert set(cal) == {"I", "II", "III"}
    assert cal["I"]["target"] == {"D_obs_mm": 2388.0, "D_tra_mm": 8204.0, "t_nav_s": 43.953,
                                  "COL": 1.0}
    assert set(cal["II"]["achieved"]) == {"D_obs_mm", "D_tra_mm", "t_nav_s", "COL"}


def test_switching_modulation_off_drives_at_full_speed():
    # Fig. 5.13(a): the same coordinator without velocity and frequency modulation.
    from fdes_theory.apps.nav_episode import Ch5Controller, run_episode

    a = run_episode(ch5_case(4), Ch5Controller("fdes", modulate=False), 0,
                    time_limit_s=SHORT).arrays()
    assert (a["oc"] == 1).all() and np.allclose(a["t_p"], 0.05)
    assert np.allclose(a["v"], 180 - np.abs(a["omega"]))


# --- the two readings of §5.2 and eq. 3.3 that the code had wrong (issue 14) -----------------

def test_subgoals_are_the_geometrically_nearest_and_second_nearest():
    # §5.2 (thesis text, lines 1783-1784): V1 is "directed to the second nearest subgoal with
    # respect to the current robot's position", V2 "to the nearest subgoal with respect to the
    # current robot's position"; line 1781: "Once the robot reaches closer to a subgoal point,
    # the subgoal is discarded and the available closest Voronoi vertex is redefined as the
    # next subgoal". §3.2 (line 923) and the notation list (lines 388-392) say the same.
    from fdes_theory.sim.planner import Subgoals

    route_ = [[0, 3000], [0, 1000], [0, 2000], [0, 4000]]   # not in order of distance
    sg = Subgoals(route_, radius_mm=100, pick="nearest")
    nearest, second = sg.update((0, 0))
    assert nearest.tolist() == [0, 1000] and second.tolist() == [0, 2000]
    old = Subgoals(route_, radius_mm=100, pick="route")    # the earlier misreading
    assert old.update((0, 0))[0].tolist() == [0, 3000]
    # D2 − D1 (z12 of §5.3) is never negative with the nearest-first reading
    rng = np.random.default_rng(0)
    sg = Subgoals(route(), radius_mm=400, pick="nearest")
    for p in rng.uniform((0, 0), (9000, 12000), (200, 2)):
        n, s = sg._nearest_two(p, 0)
        assert np.hypot(*(s - p)) >= np.hypot(*(n - p))
    with pytest.raises(Exception, match="pick"):
        Subgoals(route_, radius_mm=100, pick="closest")


def test_chapter_5_episodes_use_the_nearest_subgoals():
    # NavParams.subgoal_pick defaults to §5.2's reading; Chapter 3 reads §3.2 the same way.
    from fdes_theory.apps.nav_episode import CH3_SUBGOAL_PICK, Ch5Controller, _subgoal_settings

    assert nav.CH5.subgoal_pick == "nearest" and CH3_SUBGOAL_PICK == "nearest"
    assert _subgoal_settings(Ch5Controller("fdes"))[0] == "nearest"


def test_obstacle_distance_is_measured_from_the_robots_position():
    # Eq. 3.3 (line 955) measures D(x_o, y_o) between the obstacle point and the robot's
    # position (x_r, y_r); §5.3 (line 1822): "z11 = distance to the closest obstacle with
    # respect to current robot's position". A sonar on the body's edge reads ≈ 250 mm less.
    from fdes_theory.apps.nav_episode import Ch5Controller
    from fdes_theory.sim.robot import RobotSpec, sonar_points

    spec = RobotSpec()
    ranges = np.full(16, spec.sonar_range_mm)
    ranges[4] = 1000.0                                  # the front sonar at +10°
    pose = (3000.0, 4000.0, 30.0)
    pts = sonar_points(spec, ranges, pose)
    from_centre = float(np.hypot(*(pts[0] - pose[:2])))
    assert nav.nearest_reading(spec, ranges) == pytest.approx(from_centre, abs=1e-6)
    assert from_centre > 1000.0 + 240                   # the mount sits on the front face
    sensed = (ranges, nav.reading_distances(spec, ranges))
    _, z = Ch5Controller("fdes")._situation(pose, (3000, 6000), (3000, 7000), pts, sensed)
    assert z[0][0] == z[1][0] == z[2][0] == pytest.approx(from_centre)
    raw = Ch5Controller("fdes", params=dataclasses.replace(nav.CH5, obstacle_origin="transducer"))
    assert raw._situation(pose, (3000, 6000), (3000, 7000), pts, sensed)[1][0][0] == 1000.0


def test_d_obs_is_the_nearest_reading_and_the_body_clearance_is_kept():
    # §5.5: D_obs(k) "is the distance to the nearest obstacle in the k-th decision cycle",
    # here as the robot senses it (nearest reading from its position); the true clearance of
    # the body is a second column.
    from fdes_theory.sim.robot import RobotSpec

    ep = run(5, 1, "unmodulated", 0, time_limit_s=3.0, robot=RobotSpec().without_noise())
    a = ep.arrays()
    assert ep.metrics["D_obs_mm"] == pytest.approx(float(np.mean(a["d_obs"])))
    assert ep.metrics["D_obs_body_mm"] == pytest.approx(float(np.mean(a["clearance"])))
    assert (a["d_obs"] > a["clearance"]).all()         # the centre is farther than the body


def test_nav_params_reject_unknown_readings():
    for field_, bad in (("subgoal_pick", "closest"), ("obstacle_origin", "edge"),
                        ("subgoal_radius", "huge"), ("time_limit_factor", 0.0),
                        ("radius_slope", -1.0)):
        with pytest.raises(Exception, match=field_):
            dataclasses.replace(nav.CH5, **{field_: bad})
