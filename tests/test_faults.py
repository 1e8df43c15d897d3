"""Fault injection (issue 8): dead sonars, dropouts, spurious echoes, wheel slip, and the
statistics of a degradation study."""

import dataclasses

import numpy as np
import pytest

from fdes_theory.apps.faults import compare, degradation, faulty_robot, summarise, trial
from fdes_theory.errors import FDESError
from fdes_theory.sim.robot import RobotSpec
from fdes_theory.sim.world import Map, World

EXACT = RobotSpec().without_noise()


def test_a_dead_sonar_never_sees_the_wall_it_faces():
    pose = (4500, 11000, 90)  # front face 750 mm from the top wall
    healthy = World(Map(), pose, seed=0, robot=EXACT).sonar()
    dead = World(Map(), pose, seed=0, robot=dataclasses.replace(EXACT, dead_sonars=(3,))).sonar()
    assert healthy[3] < 1000 and dead[3] == EXACT.sonar_range_mm
    np.testing.assert_array_equal(np.delete(dead, 3), np.delete(healthy, 3))


@pytest.mark.parametrize("kind, field", [("dropout", "dropout_prob"),
                                         ("spurious", "spurious_prob")])
def test_fault_rates_set_the_sonar_noise(kind, field):
    assert getattr(faulty_robot(kind, 0.25), field) == 0.25
    # the other noise of the standard robot stays as it was
    assert faulty_robot(kind, 0.25).range_sd_mm == RobotSpec().range_sd_mm


def test_dead_sonars_are_the_ones_facing_forward_first():
    spec = faulty_robot("dead", 4)
    angles = np.abs(np.asarray(spec.sonar_angles_deg))
    assert sorted(angles[list(spec.dead_sonars)]) == sorted(np.sort(angles)[:4])


def test_wheel_slip_makes_odometry_over_report_the_distance():
    spec = dataclasses.replace(EXACT, odo_slip=0.1)
    w = World(Map(), (1000, 1000, 0), seed=0, robot=spec)
    w.step(500.0, 0.0, 2.0)
    true_d = w.pose[0] - 1000
    assert true_d > 900
    assert w.odometry()[0] - 1000 == pytest.approx(1.1 * true_d, rel=1e-6)


@pytest.mark.parametrize("kind, level", [("smoke", 0.1), ("dropout", 1.5), ("spurious", -0.1),
                                         ("dead", 17), ("dead", 0.5), ("slip", -0.2)])
def test_bad_faults_are_named(kind, level):
    with pytest.raises(FDESError, match=r"^(kind|level):"):
        faulty_robot(kind, level)


def test_a_trial_is_a_pure_function_of_its_arguments():
    a = trial("dropout", 0.3, "fdes", 1, seed=4, time_limit_s=5.0)
    b = trial("dropout", 0.3, "fdes", 1, seed=4, time_limit_s=5.0)
    assert a == b and a["coordinator"] == "fdes" and a["level"] == 0.3


def test_the_study_runs_every_cell_in_order_whatever_the_mapper():
    kw = dict(seeds=(0, 1), coordinators=("des", "fdes"), time_limit_s=2.0)
    serial = degradation("spurious", [0.0, 0.5], **kw)
    reverse_map = lambda f, xs: [f(x) for x in xs[::-1]][::-1]  # noqa: E731
    assert degradation("spurious", [0.0, 0.5], mapper=reverse_map, **kw) == serial
    assert [(t["level"], t["coordinator"], t["seed"]) for t in serial] == [
        (lv, c, s) for lv in (0.0, 0.5) for c in ("des", "fdes") for s in (0, 1)]


def test_summary_intervals_contain_the_estimates():
    rng = np.random.default_rng(0)
    ts = [{"level": lv, "coordinator": c, "reached": bool(rng.random() < 0.6),
           "collisions": int(rng.poisson(2))}
          for lv in (0, 0.2) for c in ("des", "fdes") for _ in range(15)]
    for r in summarise(ts):
        lo, hi = r["success_ci"]
        assert 0 <= lo <= r["success_rate"] <= hi <= 1 and r["trials"] == 15
        lo, hi = r["collisions_ci"]
        assert lo <= r["collisions_mean"] <= hi


def test_compare_is_one_sided():
    good = [{"coordinator": "fdes", "reached": True, "collisions": 0}] * 10
    bad = [{"coordinator": "des", "reached": False, "collisions": 3}] * 10
    assert compare(good + bad)["success_p"] < 0.001
    flipped = [dict(t, coordinator="des") for t in good] + [dict(t, coordinator="fdes")
                                                            for t in bad]
    r = compare(flipped)
    assert r["success_p"] == 1.0 and r["collisions_p"] > 0.99
    with pytest.raises(FDESError, match="^trials:"):
        compare(good)


def test_worker_processes_give_bit_identical_trials():
    from concurrent.futures import ProcessPoolExecutor

    kw = dict(seeds=(0, 1, 2), coordinators=("arbitration", "fdes"), time_limit_s=2.0)
    serial = degradation("dropout", [0.2], **kw)
    with ProcessPoolExecutor(2) as pool:
        assert degradation("dropout", [0.2], mapper=pool.map, **kw) == serial


def test_degrade_command_prints_trials_and_rows(capsys):
    import json

    from fdes_theory.cli import main

    argv = ["degrade", "--fault", "spurious", "--levels", "0", "0.5", "--trials", "1",
            "--time-limit", "1", "--workers", "1", "--json"]
    assert main(argv) == 0
    doc = json.loads(capsys.readouterr().out)
    assert len(doc["trials"]) == 2 * 4 and len(doc["rows"]) == 2 * 4
    assert {r["level"] for r in doc["rows"]} == {0.0, 0.5}
    from fdes_theory.sweep import reproducibility_key

    # where the study's last digits hold: any x86-64 CPU (AVX-512 or not) with this key
    assert doc["reproducibility_key"] == reproducibility_key()


def test_the_reproducibility_key_ignores_numpys_simd_code():
    # the simulation uses none of numpy's CPU-dispatched functions, so switching numpy's
    # SIMD targets off leaves the key (and, tests/sim/test_cpu_independence.py, the
    # trajectories) unchanged
    import os
    import subprocess
    import sys

    from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__

    from fdes_theory.sweep import reproducibility_key

    off = [t for t in __cpu_dispatch__ if __cpu_features__.get(t)]
    if not off:
        pytest.skip("numpy dispatches nothing beyond its baseline on this CPU")
    code = "from fdes_theory.sweep import reproducibility_key; print(reproducibility_key())"
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env=dict(os.environ, NPY_DISABLE_CPU_FEATURES=" ".join(off)))
    assert run.stdout.strip() == reproducibility_key()


@pytest.mark.parametrize("argv, field", [
    (["--fault", "dropout", "--levels", "1.5"], "level"),
    (["--fault", "dead", "--levels", "0.5"], "level"),
    (["--fault", "dropout", "--levels", "0.1", "--trials", "0"], "--trials"),
])
def test_degrade_command_refuses_bad_arguments(argv, field, capsys):
    from fdes_theory.cli import main

    assert main(["degrade", *argv, "--time-limit", "1", "--workers", "1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"error: {field}")


def test_chapter_6_trials_under_faults_are_pure_and_count_anchoring():
    from fdes_theory.apps.faults import pull_degradation

    kw = dict(seeds=(0,), methods=("fdes", "sequencing"), time_limit_s=3.0)
    a = pull_degradation("spurious", [0.0, 0.5], **kw)
    assert a == pull_degradation("spurious", [0.0, 0.5], **kw)
    assert [(t["level"], t["coordinator"]) for t in a] == [
        (0.0, "fdes"), (0.0, "sequencing"), (0.5, "fdes"), (0.5, "sequencing")]
    assert all(isinstance(t["reached"], bool) and t["collisions"] >= 0 for t in a)
    with pytest.raises(FDESError, match="^methods:"):
        pull_degradation("spurious", [0.0], methods=("des",))


def test_camera_faults_hide_or_misplace_the_box():
    from fdes_theory.apps.faults import faulty_camera
    from fdes_theory.sim.pulling import PullingWorld

    def look(camera):
        w = PullingWorld(Map(4000, 4000), (1000, 2000, 0), (2000, 2000, 0), seed=3, camera=camera)
        return [w.look(0.0) for _ in range(20)]

    clear = look(None)
    assert all(s.centroid is not None and abs(s.centroid) < 5 for s in clear)
    assert all(s.centroid is None and s.anchor is None for s in look(faulty_camera("occlusion", 1)))
    false = look(faulty_camera("false_detection", 1))
    assert all(abs(s.centroid) <= 30.0 for s in false)         # inside the 60° field of view
    assert np.std([s.centroid for s in false]) > 5              # spread over it, not at the box
    assert look(faulty_camera("occlusion", 0)) == clear          # no fault: the same frames
    with pytest.raises(FDESError, match="^level:"):
        faulty_camera("occlusion", 1.5)
    with pytest.raises(FDESError, match="^kind:"):
        faulty_camera("dropout", 0.1)
