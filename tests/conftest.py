import functools
import json
import os
import signal

import pytest
from hypothesis import HealthCheck, settings

# The whole suite must stay within a few minutes on two cores.
settings.register_profile("default", max_examples=60, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("thorough", max_examples=1000, deadline=None)
# make mutants (tests/mutation/score.py): the same examples for every mutant and every run,
# so a score does not depend on the seed; no example database carried between mutants.
# Fewer examples than the default: a surviving mutant runs every test that covers its
# function, and at 60 examples the survivors alone took most of a run's hour.
settings.register_profile("mutation", max_examples=25, deadline=None, derandomize=True,
                          database=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


# --- make mutants (tests/mutation/score.py) ------------------------------------------------
# mutmut runs a mutant's tests in its mutants folder, in a process whose MUTANT_UNDER_TEST
# names the mutant; mutmut-stats.json there holds each test's duration on the original code.

def _under_a_mutant():
    return "__mutmut_" in os.environ.get("MUTANT_UNDER_TEST", "")


@functools.cache
def _mutmut_durations():
    try:
        with open("mutmut-stats.json") as f:
            return json.load(f)["duration_by_test"]
    except (OSError, ValueError, KeyError):
        return {}


@functools.cache
def _mutation_tests():
    """``[tool.fdes_theory.mutation] tests`` of pyproject.toml: {module file: test files}."""
    import tomllib

    try:
        with open("pyproject.toml", "rb") as f:
            tool = tomllib.load(f)["tool"]
    except (OSError, KeyError):
        return {}
    return tool.get("fdes_theory", {}).get("mutation", {}).get("tests", {})


def _files_for_mutant(name):
    """The test files a mutant of ``name``'s module runs (None: all that cover it)."""
    module = name.rpartition("__mutmut_")[0].rpartition(".")[0]
    return _mutation_tests().get(module.replace(".", "/") + ".py")


def pytest_collection_modifyitems(config, items):
    """Under a mutant: only the test files its module is given in pyproject.toml
    (``[tool.fdes_theory.mutation] tests``), and the quickest tests first: the first failure
    ends the run (``-x``), so a mutant that a quick test kills costs no slow test."""
    if not _under_a_mutant():
        return
    files = _files_for_mutant(os.environ["MUTANT_UNDER_TEST"])
    if files is not None:
        keep = [item for item in items if item.nodeid.split("::")[0] in files]
        dropped = [item for item in items if item.nodeid.split("::")[0] not in files]
        if dropped:
            config.hook.pytest_deselected(items=dropped)
            items[:] = keep
    durations = _mutmut_durations()
    items.sort(key=lambda item: durations.get(item.nodeid, 0.0))


def _out_of_time(signum, frame):
    os._exit(36)  # mutmut's exit status for a timeout


@pytest.hookimpl(wrapper=True)
def pytest_runtest_call(item):
    """Under a mutant, each test gets ten times its CPU time on the original code (at least
    5 s): a mutant that loops forever is reported as a timeout within seconds, whatever the
    load of the machine."""
    if not _under_a_mutant():
        return (yield)
    signal.signal(signal.SIGPROF, _out_of_time)
    signal.setitimer(signal.ITIMER_PROF, max(5.0, 10 * _mutmut_durations().get(item.nodeid, 0)))
    try:
        return (yield)
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
