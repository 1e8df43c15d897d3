"""Parallel sweeps: task order, the same results whatever the workers, progress, Dask."""

import io
import json

import numpy as np
import pytest

from fdes_theory.errors import FDESTypeError, FDESValueError
from fdes_theory.sweep import _Progress, sweep


def noisy_mean(task):
    """A seeded Monte Carlo task: its result depends only on the task."""
    seed, n = task
    return float(np.random.default_rng(seed).standard_normal(n).mean())


def fail_on_three(x):
    if x == 3:
        raise RuntimeError("task 3 failed")
    return x


TASKS = [(seed, 1000 + 10 * seed) for seed in range(8)]


def test_results_are_in_task_order_and_do_not_depend_on_the_workers():
    serial = sweep(noisy_mean, TASKS, workers=1, progress=False)
    assert serial == [noisy_mean(t) for t in TASKS]
    assert sweep(noisy_mean, TASKS, workers=2, progress=False) == serial
    assert sweep(noisy_mean, TASKS[::-1], workers=2, progress=False) == serial[::-1]


def test_an_error_in_a_task_reaches_the_caller():
    with pytest.raises(RuntimeError, match="task 3 failed"):
        sweep(fail_on_three, range(6), workers=2, progress=False)


def test_empty_sweep():
    assert sweep(noisy_mean, [], workers=2) == []


def test_progress_on_stderr(capsys):
    sweep(noisy_mean, TASKS[:3], workers=1, label="demo")
    err = capsys.readouterr().err
    assert "demo: 3/3 tasks" in err and err.endswith("\n")
    sweep(noisy_mean, TASKS[:3], workers=1, progress=False)
    assert capsys.readouterr().err == ""


def test_progress_is_a_bar_that_ends_on_its_last_state():
    out = io.StringIO()
    bar = _Progress(100, "p", True, stream=out)
    for _ in range(100):
        bar.update()
    text = out.getvalue()
    last = text.replace("\r", "\n").strip().splitlines()[-1]
    assert last.startswith("p: 100/100 tasks |") and text.endswith("\n")
    quiet = io.StringIO()
    bar = _Progress(5, "q", False, stream=quiet)
    for _ in range(5):
        bar.update()
    assert quiet.getvalue() == ""


@pytest.mark.parametrize("kwargs, error, message", [
    (dict(func=3, tasks=[1]), FDESTypeError, r"func: expected a callable"),
    (dict(func=abs, tasks=5), FDESTypeError, r"tasks: expected an iterable"),
    (dict(func=abs, tasks="abc"), FDESTypeError, r"tasks: expected an iterable"),
    (dict(func=abs, tasks=[1], workers=0), FDESValueError, r"workers"),
    (dict(func=abs, tasks=[1], scheduler="localhost"), FDESValueError,
     r"scheduler: expected a Dask scheduler address"),
])
def test_bad_arguments_are_named(kwargs, error, message):
    with pytest.raises(error, match=message):
        sweep(progress=False, **kwargs)


def test_dask_cluster_gives_the_same_results():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster:
        address = cluster.scheduler_address
        got = sweep(noisy_mean, TASKS, scheduler=address, progress=False)
    assert got == sweep(noisy_mean, TASKS, workers=1, progress=False)


def test_unreachable_scheduler_is_reported(monkeypatch):
    pytest.importorskip("distributed")
    monkeypatch.setattr("fdes_theory.sweep.CONNECT_TIMEOUT", "1s")
    with pytest.raises(FDESValueError, match=r"scheduler: cannot reach a Dask scheduler"):
        sweep(noisy_mean, TASKS, scheduler="tcp://127.0.0.1:9", progress=False)


def test_table_5_1_is_the_same_on_one_or_two_workers():
    from fdes_theory.apps.nav_episode import table_5_1

    one = table_5_1(1, 3, time_limit_s=0.3, workers=1)
    two = table_5_1(1, 3, time_limit_s=0.3, workers=2)
    assert json.dumps(one) == json.dumps(two)   # NaN-safe exact comparison


def test_bench_command_prints_the_four_medians(monkeypatch, capsys):
    # FDES_QUICK shortens the episode; the numbers are timings, so only their kind is checked.
    # The suite first checks that the naive baseline decides as decide() does.
    from fdes_theory.cli import main

    monkeypatch.setenv("FDES_QUICK", "1")
    assert main(["bench", "--json", "--quick"]) == 0
    doc = json.loads(capsys.readouterr().out)
    for key in ("decision_cycle_us", "naive_decision_cycle_us", "batch_fdes_steps_per_s",
                "episode_s"):
        assert isinstance(doc[key], float) and doc[key] > 0
    assert doc["episode_robot_time_s"] <= 20.0 + 1e-9


def test_reproduce_rejects_bad_workers(capsys):
    from fdes_theory.cli import main

    assert main(["reproduce", "table-5.1", "--workers", "0"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--workers" in err


def test_fingerprint_tells_floating_point_apart():
    # seeded runs agree to the last digit only where numpy's SIMD code and libm agree;
    # the fingerprint is stable in a process and changes with the CPU features numpy uses
    import subprocess
    import sys

    from fdes_theory.sweep import fingerprint

    here = fingerprint()
    assert here == fingerprint() and len(here) == 16
    code = "from fdes_theory.sweep import fingerprint; print(fingerprint())"
    same = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True).stdout.strip()
    assert same == here


def test_fingerprint_changes_when_numpy_gives_up_its_avx512_code():
    import os
    import subprocess
    import sys

    import pytest
    from numpy._core._multiarray_umath import __cpu_dispatch__

    from fdes_theory.sweep import fingerprint

    off = [f for f in ("X86_V4", "AVX512_ICL", "AVX512_SPR", "AVX512_SKX") if f in __cpu_dispatch__]
    if "X86_V4" not in off and "AVX512_SKX" not in off:
        pytest.skip("numpy dispatches no AVX-512 code on this machine")
    code = "from fdes_theory.sweep import fingerprint; print(fingerprint())"
    env = dict(os.environ, NPY_DISABLE_CPU_FEATURES=" ".join(off))
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    if run.returncode != 0:
        pytest.skip(f"numpy refused NPY_DISABLE_CPU_FEATURES={' '.join(off)}")
    assert run.stdout.strip() != fingerprint()
