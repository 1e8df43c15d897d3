"""The benchmark suite: the FDES engine against the straightforward baseline, in one run.

    python benchmarks/suite.py [--json] [--quick]      # or: python -m fdes_theory bench

Cases (medians of repeated timings; nothing here is asserted by the tests):

- ``fij_step``: one F_ij step with its unobservable part (eq. 4.6–4.8), N = E = 3:
  the package's general step, the batched engine per automaton, the naive loops;
- ``decision_cycle``: one Chapter 5 decision cycle (§5.3: M = 3, J = 9, N = 3;
  prediction, Arbiter, action execution, O and C) by :func:`fdes_theory.behavior.decide`
  (the packed form of :mod:`fdes_theory.packed`: compiled with numba when installed),
  by the same packed form in numpy calls, by the reference cycle that defines it
  (``decide(..., form="reference")``, behaviour by behaviour), by the naive baseline
  (``benchmarks/naive.py``) and by the plain-Python oracle of the tests
  (``tests/reference.py``);
- ``ch7_model``: a Chapter 7-like model built from the core, N = 5 states, six
  feature FDESs per object (Fig. 7.5 structures), several objects;
- ``batch``: F_ij steps per second of :class:`fdes_theory.batch.BatchFDES`
  stepping many automata at once, on one core;
- ``episode``: one Chapter 5 episode (Case I, FDES coordinator, seed 0, 300 s robot time):
  its wall time, and its CPU time per decision cycle (``episode_us_per_cycle``) against
  the same world's physics alone with the logged commands replayed
  (``physics_us_per_cycle``), their ratio, and the sonar alone.

Each timed variant is first checked to give the same decision as ``decide``.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
import time
import timeit
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
for path in (HERE.parent, HERE.parent / "tests", HERE):
    if str(path) not in sys.path:
        sys.path.insert(0, str(path))

import naive  # noqa: E402  (benchmarks/naive.py)
import reference  # noqa: E402  (tests/reference.py)

from fdes_theory import packed  # noqa: E402
from fdes_theory.automaton import event_next_states  # noqa: E402
from fdes_theory.batch import BatchFDES  # noqa: E402
from fdes_theory.behavior import (  # noqa: E402
    Behavior,
    Modulator,
    SensorFDES,
    decide,
    initial_state,
    operation_count,
)
from fdes_theory.membership import partition  # noqa: E402
from fdes_theory.structure import event_matrices, reach_structure  # noqa: E402

CH5_READINGS = ((500.0, 300.0, 40.0), (500.0, 300.0, 60.0), (500.0, 40.0, 60.0))
CH5_ANGLES = [10.0, 20.0, 100.0]
# Table 7.1: the feature vectors of the four objects of Fig. 7.2
TABLE_7_1 = ((0.6583, 0.1394, 0.1335, 0.5361, 0.0761, 0.6307),
             (0.7419, 0.3517, 0.2101, 0.3238, 0.1174, 0.6806),
             (0.8107, 0.7, 0.1396, 0.0244, 0.0642, 0.629),
             (0.9102, 0.602, 0.0788, 0.0736, 0.1597, 0.7233))


def median_us(call, *, repeat: int, number: int, stat=statistics.median) -> float:
    """The median (or ``stat``) over ``repeat`` runs of the mean time of ``number`` calls,
    in µs."""
    call()  # warm up
    runs = timeit.Timer(call).repeat(repeat=repeat, number=number)
    return stat(runs) / number * 1e6


def _same_decision(d, r) -> None:
    """Check a baseline's result (a dict) against decide()'s Decision."""
    assert d.winner == r["winner"], (d.winner, r["winner"])
    assert np.allclose(d.beta, r["beta"], atol=1e-12)
    assert np.allclose(d.executed, r["executed"], atol=1e-12)
    if "observability" in r and d.observability is not None:
        assert np.allclose(d.observability, r["observability"], atol=1e-12)
        assert np.allclose(d.controllability, r["controllability"], atol=1e-12)


class _numpy_packed_path:
    """Within: decide()'s packed form in numpy calls even where numba is installed."""

    def __enter__(self):
        self.saved = list(packed._KERNEL)
        packed._KERNEL[:] = [None]

    def __exit__(self, *exc):
        packed._KERNEL[:] = self.saved


def compiled() -> bool:
    """Whether decide() runs the packed cycle compiled (numba installed, FDES_NUMBA ≠ 0)."""
    return (packed._KERNEL[0] if packed._KERNEL else packed._load_kernel()) is not None


def _reference_cycle(mod, state, readings, angles):
    return decide(mod, state, readings, angles, form="reference")


def _numbers(x) -> list:
    """Every number in a Decision field, flat (None as NaN)."""
    if x is None:
        return [np.nan]
    if hasattr(x, "behaviors"):  # a ModulatorState
        return _numbers((*x.sensors, x.behaviors))
    if isinstance(x, tuple | list):
        return [v for item in x for v in _numbers(item)]
    return np.ravel(x).astype(float).tolist()


def _same_bits(d, other) -> None:
    """Another path's Decision must be decide()'s to the last bit."""
    from dataclasses import fields

    for f in fields(d):
        a, b = (np.array(_numbers(getattr(x, f.name))) for x in (d, other))
        assert a.tobytes() == b.tobytes(), f.name


# --------------------------------------------------------------------------- models

def ch5_modulator():
    from fdes_theory.apps.navigation import modulator

    return modulator()


def synthetic_modulator(n: int = 3, m: int = 3, j: int = 3, *, seed: int = 0) -> Modulator:
    """M behaviours of J sensor FDESs each, N states, reach structures (Fig. 5.3 family),
    partition membership functions on [0, 1], d_e = 0.8, the L and W of §4.5."""
    from fdes_theory.structure import inconsistency_matrix, undesired_transitions

    rng = np.random.default_rng(seed)
    g = reach_structure(n)
    mfs = partition(0.0, 1.0, n)
    L = inconsistency_matrix([0.2] * (n - 1))
    W = undesired_transitions(g)
    s0 = np.full(n, 0.1)
    s0[n // 2] = 0.9

    def sensor():
        order = mfs if rng.random() < 0.5 else mfs[::-1]
        return SensorFDES(g, order, s0, degrees=[0.8] * n, L=L, W=W)

    return Modulator(tuple(Behavior(f"B{i + 1}", i + 1, tuple(sensor() for _ in range(j)), g,
                                    s0, L=L, W=W) for i in range(m)), delta=15.0)


def ch7_modulator(objects: int = 4) -> Modulator:
    """A Chapter 7-like attention model from the core: per object six feature FDESs and
    F_i, N = E = 5 (Fig. 7.5: F_i1, F_i2 may rise to any level at once, F_i3 by two,
    the others by one), five partition sets per feature on [0, 1], d_e = 0.8."""
    from fdes_theory.structure import inconsistency_matrix, undesired_transitions

    n = 5
    ups = (n, n, 2, 1, 1, 1)
    mfs = partition(0.0, 1.0, n)
    L = inconsistency_matrix([0.2] * (n - 1))
    s0 = (0.9, 0.1, 0.1, 0.1, 0.1)
    g = reach_structure(n)
    sensors = tuple(SensorFDES(reach_structure(n, up=u), mfs, s0, degrees=[0.8] * n, L=L,
                               W=undesired_transitions(reach_structure(n, up=u)))
                    for u in ups)
    return Modulator(tuple(Behavior(f"object-{i + 1}", i + 1, sensors, g, s0, L=L,
                                    W=undesired_transitions(g)) for i in range(objects)),
                     delta=5.0)


def ch7_inputs(objects: int):
    readings = tuple(TABLE_7_1[i % len(TABLE_7_1)] for i in range(objects))
    angles = [float(-30 + 60 * i / max(objects - 1, 1)) for i in range(objects)]
    return readings, angles


def synthetic_inputs(mod, seed: int = 1):
    rng = np.random.default_rng(seed)
    readings = tuple(tuple(float(v) for v in rng.random(len(b.sensors))) for b in mod.behaviors)
    return readings, [float(a) for a in rng.uniform(-180, 180, len(mod.behaviors))]


# --------------------------------------------------------------------------- cases

def bench_decide(mod, readings, angles, *, repeat, number, baselines=("naive",),
                 stat=statistics.median) -> dict:
    """decide() and the baselines on one cycle of ``mod``, in µs."""
    state = initial_state(mod)
    d = decide(mod, state, readings, angles)
    out = {"decide_us": median_us(lambda: decide(mod, state, readings, angles),
                                  repeat=repeat, number=number, stat=stat)}
    if "forms" in baselines:
        _same_bits(d, _reference_cycle(mod, state, readings, angles))
        out["reference_cycle_us"] = median_us(
            lambda: _reference_cycle(mod, state, readings, angles), repeat=repeat,
            number=max(1, number // 10), stat=stat)
        with _numpy_packed_path():
            _same_bits(d, decide(mod, state, readings, angles))
            out["packed_numpy_us"] = median_us(lambda: decide(mod, state, readings, angles),
                                               repeat=repeat, number=number, stat=stat)
    slow = max(1, number // 20)
    if "naive" in baselines:
        _same_decision(d, naive.decide(mod, state, readings, angles))
        out["naive_us"] = median_us(lambda: naive.decide(mod, state, readings, angles),
                                    repeat=repeat, number=slow, stat=stat)
    if "reference" in baselines:
        _same_decision(d, reference.decide(mod, state, readings, angles))
        out["reference_us"] = median_us(lambda: reference.decide(mod, state, readings, angles),
                                        repeat=repeat, number=slow, stat=stat)
    out["operations"] = operation_count(mod)
    return out


def bench_fij_step(*, repeat, number, n: int = 3) -> dict:
    """One F_ij step (eq. 4.8, unobservable part included), N = E = n, in µs."""
    g = reach_structure(n)
    p = event_matrices(g, np.ones(n)) > 0
    s, c, d = np.linspace(0.2, 0.9, n), np.linspace(0.9, 0.1, n), np.full(n, 0.8)
    batch = BatchFDES(g)
    general = lambda: event_next_states(s, event_matrices(g, c), d)  # noqa: E731
    loops = lambda: naive.fdes_step(s, [naive.event_matrix(p[e], c[e]) for e in range(n)], d)  # noqa: E731
    assert np.allclose(general(), loops()[0], atol=1e-12)
    assert np.array_equal(batch.event_next_states(s[None], c[None], d)[0], general())
    return {"general_us": median_us(general, repeat=repeat, number=number),
            "batch_single_us": median_us(lambda: batch.next_state(s[None], c[None], d),
                                         repeat=repeat, number=number),
            "naive_us": median_us(loops, repeat=repeat, number=max(1, number // 20))}


def bench_batch(*, repeat, n: int = 3, n_events: int | None = None, automata: int = 16384,
                cycles: int = 20, stat=statistics.median) -> float:
    """F_ij steps per second of BatchFDES.run: ``automata`` × ``cycles`` steps, d_e = 0.8."""
    g = reach_structure(n, n_events=n_events)
    e = n if n_events is None else n_events
    rng = np.random.default_rng(0)
    s = rng.random((automata, n))
    c = rng.random((cycles, automata, e))
    batch = BatchFDES(g)
    seconds = median_us(lambda: batch.run(s, c, 0.8), repeat=repeat, number=1, stat=stat) * 1e-6
    return automata * cycles / seconds


def bench_episode(*, repeat) -> dict:
    """One Chapter 5 episode (Case I, FDES, seed 0, 300 s robot time; 20 s under
    ``FDES_QUICK=1``, as the tests set it): wall time (s), and CPU time per decision cycle
    of the whole episode, of its physics alone and of its sonar alone (µs).

    The physics alone is the same world stepped with the episode's logged wheel commands
    replayed (``World.step``: the same physics steps, no sensing, no decision); the
    replay must retrace the episode's poses exactly. The sonar alone is a fresh world's
    sonar read at each cycle's logged pose estimate. CPU times (``process_time``): other
    work on the machine slows the wall clock, not these. A one-second episode runs first,
    untimed: what a process pays once (loading numba's compiled kernels from their cache,
    planning the case's route, which every later episode of the process reuses) is not
    a cost per cycle; ``--quick`` times a single episode, which would otherwise carry it
    all (the full run's median of three does not)."""
    from fdes_theory.apps.cases import case
    from fdes_theory.apps.nav_episode import max_time_s, run
    from fdes_theory.sim.robot import _checked_pose
    from fdes_theory.sim.world import World

    run(5, 1, "fdes", 0, time_limit_s=1.0)      # untimed: the once-per-process costs
    times, cpu, ep = [], [], None
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        ep = run(5, 1, "fdes", 0, time_limit_s=max_time_s())
        times.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    scenario, n = case(5, 1), len(ep.time_s)
    commands = list(zip(ep.v, ep.omega, ep.t_p, strict=True))

    def physics():
        world = World(scenario.world, scenario.start, seed=0)
        c = time.process_time()
        for v, omega, t_p in commands[:-1]:
            world.step(v, omega, t_p)
        final = world.pose
        world.step(*commands[-1])
        used = time.process_time() - c
        assert final == ep.pose[-1], "the replayed physics left the episode's trajectory"
        return used

    def sonar():
        world = World(scenario.world, scenario.start, seed=0)
        c = time.process_time()
        for est in ep.estimate:
            world._sonar(_checked_pose(est))
        return time.process_time() - c

    per_cycle = 1e6 / max(n, 1)
    episode_us = statistics.median(cpu) * per_cycle
    physics_us = statistics.median(physics() for _ in range(max(repeat, 3))) * per_cycle
    sonar_us = statistics.median(sonar() for _ in range(max(repeat, 3))) * per_cycle
    return {"episode_s": statistics.median(times), "cpu_s": statistics.median(cpu),
            "cycles": n, "robot_time_s": ep.time_s[-1] if ep.time_s else 0.0,
            "reached": bool(ep.reached), "episode_us_per_cycle": episode_us,
            "physics_us_per_cycle": physics_us, "sonar_us_per_cycle": sonar_us}


def growth(*, repeat: int = 5, number: int = 50) -> list[dict]:
    """decide() time as N, M, J vary (the others at Chapter 5's values), and the batch
    cost per F_ij step as E varies; with the thesis's operation count (2M + J)·N³.

    Each figure is the quickest of ``repeat`` runs (the least disturbed by other work on
    the machine), not the median."""
    rows = []
    for n in (2, 3, 4, 5, 6, 8):
        rows.append(dict(vary="N", n=n, m=3, j=3, **_decide_row(n, 3, 3, repeat, number)))
    for m in (1, 2, 3, 4, 6, 8):
        rows.append(dict(vary="M", n=3, m=m, j=3, **_decide_row(3, m, 3, repeat, number)))
    for j in (1, 2, 3, 4, 6, 8):
        rows.append(dict(vary="J", n=3, m=3, j=j, **_decide_row(3, 3, j, repeat, number)))
    for e in (1, 2, 3, 4, 5, 6, 8):
        ns = bench_batch(repeat=repeat, n=8, n_events=e, automata=8192, cycles=5, stat=min)
        rows.append(dict(vary="E", n=8, e=e, batch_ns_per_step=1e9 / ns, operations=e * 64))
    return rows


def _decide_row(n, m, j, repeat, number):
    mod = synthetic_modulator(n, m, j)
    z, a = synthetic_inputs(mod)
    r = bench_decide(mod, z, a, repeat=repeat, number=number, stat=min)
    return {"decide_us": r["decide_us"], "naive_us": r["naive_us"],
            "operations": r["operations"]}


# --------------------------------------------------------------------------- all

def _rounded(x, digits):
    return None if x is None else round(x, digits)


def run_all(*, quick: bool = False, episode: bool = True) -> dict:
    """Every case; the four headline figures first (medians)."""
    rep, num = (3, 20) if quick else (15, 200)
    ch5 = bench_decide(ch5_modulator(), CH5_READINGS, CH5_ANGLES, repeat=rep, number=num,
                       baselines=("naive", "reference", "forms"))
    fij = bench_fij_step(repeat=rep, number=num)
    steps = bench_batch(repeat=3 if quick else 7)
    ch7 = {}
    for k in (4, 16):
        z, a = ch7_inputs(k)
        r = bench_decide(ch7_modulator(k), z, a, repeat=rep, number=max(1, num // 4))
        ch7[f"ch7_{k}_objects_decide_us"] = round(r["decide_us"], 1)
        ch7[f"ch7_{k}_objects_naive_us"] = round(r["naive_us"], 1)
    ep = bench_episode(repeat=1 if quick else 3) if episode else {"episode_s": None}
    doc = {
        "decision_cycle_us": round(ch5["decide_us"], 2),
        "naive_decision_cycle_us": round(ch5["naive_us"], 1),
        "batch_fdes_steps_per_s": float(f"{steps:.4g}"),
        "episode_s": None if ep["episode_s"] is None else round(ep["episode_s"], 3),
        "speedup_vs_naive": round(ch5["naive_us"] / ch5["decide_us"], 1),
        "reference_cycle_us": round(ch5["reference_cycle_us"], 1),
        "speedup_vs_reference_cycle": round(ch5["reference_cycle_us"] / ch5["decide_us"], 1),
        "packed_numpy_decision_cycle_us": round(ch5["packed_numpy_us"], 2),
        "compiled": compiled(),
        "reference_decision_cycle_us": round(ch5["reference_us"], 1),
        "fij_step_general_us": round(fij["general_us"], 2),
        "fij_step_naive_us": round(fij["naive_us"], 1),
        "fij_step_batch_single_us": round(fij["batch_single_us"], 2),
        **ch7,
        "episode_us_per_cycle": _rounded(ep.get("episode_us_per_cycle"), 1),
        "physics_us_per_cycle": _rounded(ep.get("physics_us_per_cycle"), 1),
        "episode_to_physics_ratio": (None if not ep.get("physics_us_per_cycle") else
                                     round(ep["episode_us_per_cycle"]
                                           / ep["physics_us_per_cycle"], 2)),
        "sonar_us_per_cycle": _rounded(ep.get("sonar_us_per_cycle"), 1),
        "episode_cpu_s": None if ep.get("cpu_s") is None else round(ep["cpu_s"], 3),
        "episode_cycles": ep.get("cycles"),
        "episode_robot_time_s": ep.get("robot_time_s"),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "quick": quick,
    }
    return doc


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="one JSON object")
    parser.add_argument("--quick", action="store_true", help="fewer repetitions")
    args = parser.parse_args(argv)
    doc = run_all(quick=args.quick)
    print(json.dumps(doc, indent=None if args.json else 2))
    return doc


if __name__ == "__main__":
    main()
