"""The compiled forms of a Chapter 5 episode give the Python forms' numbers.

run_episode decides, where numba is installed, in one compiled call from the sonar to
the velocity command (apps/_nav_kernel.py), and World.clearances of a static scene runs
as one compiled loop (sim/_clearance_kernel.py); without numba (or with FDES_NUMBA=0)
both run in Python and numpy. Both must give the same episode to the last bit.
"""

import dataclasses
import types

import numpy as np
import pytest
from trajectories import canonical

from fdes_theory.apps import localization, nav_episode
from fdes_theory.apps import navigation as nav
from fdes_theory.apps.cases import case
from fdes_theory.apps.faults import faulty_robot
from fdes_theory.apps.nav_episode import Ch5Controller, controller, run_episode
from fdes_theory.sim import world as world_module


@pytest.fixture
def compiled():
    pytest.importorskip("numba")
    if nav_episode._load_nav_kernel() is None:
        pytest.skip("FDES_NUMBA=0: the compiled form is switched off")
    return nav_episode._NAV_KERNEL[0]


def _python(run):
    """``run()`` with the compiled cycle switched off."""
    saved = list(nav_episode._NAV_KERNEL)
    nav_episode._NAV_KERNEL[:] = [None]
    try:
        return run()
    finally:
        nav_episode._NAV_KERNEL[:] = saved


TRANSDUCER = dataclasses.replace(nav.CH5, obstacle_origin="transducer", subgoal_pick="route")

EPISODES = {
    "case1-fdes": lambda: run_episode(case(5, 1), controller(5, "fdes"), 0, time_limit_s=4.0),
    "case1-fdes-to-the-goal": lambda: run_episode(case(5, 1), controller(5, "fdes"), 0,
                                                  time_limit_s=150.0),
    "case4-moving-des": lambda: run_episode(case(5, 4), controller(5, "des"), 1,
                                            time_limit_s=4.0),
    "case3-arbitration-spurious": lambda: run_episode(
        case(5, 3), controller(5, "arbitration"), 2, time_limit_s=4.0,
        robot=faulty_robot("spurious", 0.25)),
    "case2-unmodulated-transducer": lambda: run_episode(
        case(5, 2), Ch5Controller("fdes", TRANSDUCER, modulate=False), 3, time_limit_s=4.0),
    "localized": lambda: localization.run("localized", 0, time_limit_s=4.0),
}


@pytest.mark.parametrize("name", sorted(EPISODES))
def test_compiled_cycle_logs_the_python_cycles_episode(name, compiled):
    fast = EPISODES[name]()
    assert canonical(fast) == canonical(_python(EPISODES[name]))
    assert getattr(fast, "reached", False) == name.endswith("to-the-goal")


def test_a_declined_compiled_decision_is_made_in_python(compiled, monkeypatch):
    # every third cycle the compiled cycle declines after its sonar reading: the Python
    # cycle decides on that reading, and the episode is the same
    calls = [0]

    def declining(*args):
        memory = args[12]
        before = memory.copy()
        winner = compiled.kernel(*args)
        calls[0] += 1
        if calls[0] % 3 == 0:
            memory[...] = before
            return -1
        return winner

    run = EPISODES["case1-fdes"]
    expected = _python(run)
    module = types.SimpleNamespace(**{**vars(compiled), "kernel": declining})
    monkeypatch.setattr(nav_episode, "_NAV_KERNEL", [module])
    assert canonical(run()) == canonical(expected) and calls[0] > 30


def test_the_compiled_cycle_runs_where_it_can(compiled):
    w = nav_episode.World(case(5, 1).world, case(5, 1).start, seed=0)
    goals = nav_episode.Subgoals(np.array([[1000.0, 1000.0], [2000.0, 1000.0]]), 400.0)
    assert nav_episode._compiled(controller(5, "fdes"), w, nav.CH5, goals) is not None
    for ctl in (controller(5, "unmodulated"), controller(3, "fuzzy"),
                controller(5, "fdes", trace=True),
                Ch5Controller("fdes", dataclasses.replace(nav.CH5, detect_mm=1000.0))):
        assert nav_episode._compiled(ctl, w, nav.CH5, goals) is None
    assert isinstance(run_episode(case(5, 1), controller(5, "fdes"), 0,
                                  time_limit_s=0.2).beta[0], np.ndarray)


@pytest.mark.parametrize("n", [1, 2, 3])
def test_compiled_clearances_are_numpys(n, compiled):
    from test_sim_fast_episode import random_poses

    scenario = case(5, n)
    w = nav_episode.World(scenario.world, scenario.start, seed=0)
    poses = random_poses(w, 300, n)
    assert world_module._clearance_kernel() is not None
    fast = w.clearances(poses)
    saved = list(world_module._CLEARANCE_KERNEL)
    world_module._CLEARANCE_KERNEL[:] = [None]
    try:
        slow = w.clearances(poses)
    finally:
        world_module._CLEARANCE_KERNEL[:] = saved
    assert np.array_equal(fast, slow) and (fast == 0).any() and (fast > 0).any()
