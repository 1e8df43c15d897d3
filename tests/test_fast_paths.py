"""The simulator's quick paths give the same numbers as the straightforward ones.

World.clearance (through World.clearances, many poses at once) computes each distinct
(point, segment) distance once and tests every obstacle for containing the robot's
centre in one array operation; World.sonar calls chipmunk's segment query directly
from one buffer. Both must agree exactly with the plain formulas
(geometry.segment_distance and points_in_polygon over every outline; pymunk's public
Space.segment_query_first), including poses where the robot overlaps an obstacle.
"""

import numpy as np
import pytest

from fdes_theory.apps.cases import ch5_case
from fdes_theory.sim import world as world_module
from fdes_theory.sim.geometry import outline_segments, points_in_polygon, segment_distance
from fdes_theory.sim.robot import body_corners
from fdes_theory.sim.world import World


def plain_clearance(w: World) -> float:
    """D_obs of §5.5 as the definition reads: least outline distance, 0 if one is inside."""
    corners = body_corners(w.robot, w.pose)
    body = outline_segments(corners)
    outlines = w.obstacle_outlines()
    segs = np.concatenate([w.map.static_segments()] + [outline_segments(p)
                                                       for p in outlines[len(w.map.obstacles):]])
    d = segment_distance(body[:, None, 0], body[:, None, 1], segs[None, :, 0],
                         segs[None, :, 1]).min()
    centre = np.array(w.pose[:2])
    if any(points_in_polygon(p, corners).any() or points_in_polygon(centre, p).any()
           for p in outlines):
        return 0.0
    return float(d)


def poses(w: World, k: int, seed: int):
    """Random poses over the map, and poses on and next to every obstacle vertex."""
    rng = np.random.default_rng(seed)
    out = [(rng.uniform(0, w.map.width_mm), rng.uniform(0, w.map.height_mm),
            rng.uniform(-180, 180)) for _ in range(k)]
    for p in w.obstacle_outlines():
        for v in p[:3]:
            out += [(v[0] + dx, v[1] + dy, rng.uniform(-180, 180))
                    for dx, dy in rng.normal(0, 300, (2, 2))]
    return out


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_clearance_is_the_plain_formula(n):
    scenario = ch5_case(n)
    w = World(scenario.world, scenario.start, seed=0)
    seen_zero = False
    for x, y, theta in poses(w, 40, n):
        w._body.position, w._body.angle = (x, y), np.radians(theta)
        got = w.clearance()
        assert got == plain_clearance(w)
        seen_zero |= got == 0.0
    assert seen_zero   # some poses overlap an obstacle


def test_clearance_with_the_moving_obstacle_elsewhere():
    scenario = ch5_case(4)
    w = World(scenario.world, scenario.start, seed=0)
    w.step(100.0, 20.0, 7.0)           # the obstacle has moved on
    assert w.clearance() == plain_clearance(w)


@pytest.mark.parametrize("n", [1, 4])
def test_sonar_direct_queries_are_the_public_query(n, monkeypatch):
    scenario = ch5_case(n)
    fast = World(scenario.world, scenario.start, seed=3)
    plain = World(scenario.world, scenario.start, seed=3)
    for k in range(5):
        fast.step(150.0, 15.0 * k, 0.5)
        plain.step(150.0, 15.0 * k, 0.5)
        a = fast.sonar()
        with monkeypatch.context() as m:
            m.setattr(world_module, "_CP", None)
            b = plain.sonar()
        assert np.array_equal(a, b)


# --- The packed decision cycle (fdes_theory.fastpath, issue 7) ----------------------------------
#
# decide() on a float modulator whose behaviours have equally many sensors (Chapter 5: M = 3,
# J_i = 3, N = 3) takes the packed path: one compiled kernel when numba is installed, else numpy
# calls on the same layout. Both must give the numbers of the general, behaviour-by-behaviour
# definition (_decide_general) and of the previous batched path (_decide_float) to the last bit.

import re  # noqa: E402
from dataclasses import fields, replace  # noqa: E402

from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from fdes_theory import fastpath  # noqa: E402
from fdes_theory import strategies as fst  # noqa: E402
from fdes_theory.apps.navigation import modulator as ch5_modulator  # noqa: E402
from fdes_theory.behavior import (  # noqa: E402
    Decision,
    ModulatorState,
    _angles,
    _decide_float,
    _decide_general,
    _float_states,
    arbitration,
    decide,
    des,
    initial_state,
)
from fdes_theory.errors import FDESValueError  # noqa: E402

try:
    from fdes_theory._kernel import kernel as _compiled
except ImportError:  # numba (the `fast` extra) is optional
    _compiled = None

PATHS = ["numpy", pytest.param("numba", marks=pytest.mark.skipif(
    _compiled is None, reason="numba (the fast extra) is not installed"))]


def bits(x):
    """Every number of a Decision field as its 64 bits (so -0.0 ≠ 0.0), None and bools kept."""
    if x is None:
        return None
    if isinstance(x, Decision):
        return [bits(getattr(x, f.name)) for f in fields(Decision)]
    if isinstance(x, ModulatorState):
        return bits((x.sensors, x.behaviors))
    if isinstance(x, tuple | list):
        return [bits(v) for v in x]
    a = np.asarray(x)
    if a.dtype == bool or a.dtype.kind == "i":
        return (a.shape, a.tolist())
    return (a.shape, np.ascontiguousarray(a, dtype=float).view(np.int64).tolist())


def _flat(x):
    """Every number, flat, None as NaN: the general path may differ in the sign of a zero."""
    if x is None:
        return [np.nan]
    if isinstance(x, ModulatorState):
        return _flat((x.sensors, x.behaviors))
    if isinstance(x, tuple | list):
        return [v for item in x for v in _flat(item)]
    return np.asarray(x, dtype=float).ravel().tolist()


def packed(path, mod, state, z, angles):
    """decide() through one packed path (or None if that path does not apply)."""
    lay = mod._layout
    s = fastpath._packed_state(state, lay)
    flat = [float(v) for zs in zip(*z) for v in zs]
    angles = [float(a) for a in angles]
    if path == "numba":
        return fastpath._decide_compiled(_compiled, lay, mod, s, flat, angles)
    return fastpath._decide_numpy(lay, mod, s, flat, angles)


def assert_same(fast, old, general):
    for f in fields(Decision):
        a, b, c = (getattr(d, f.name) for d in (fast, old, general))
        assert bits(a) == bits(b), f.name                   # the previous fast path, bit for bit
        assert np.array_equal(_flat(a), _flat(c), equal_nan=True), f.name   # the definition
        assert type(a) is type(b), f.name


@st.composite
def packed_modulators(draw):
    """Modulators of fst.modulators with J_i equal (truncated to the fewest), random sensor L
    and W (as Chapter 5 gives every F_ij), random combine, normalisation and coordinator."""
    mod = draw(fst.modulators())
    per = min(len(b.sensors) for b in mod.behaviors)
    n = mod.behaviors[0].n_states
    behaviors = []
    for b in mod.behaviors:
        sensors = tuple(replace(f, L=b.L if draw(st.booleans()) else None,
                                W=b.W if draw(st.booleans()) else None,
                                degrees=f.degrees if draw(st.integers(0, 3)) else None)
                        for f in b.sensors[:per])
        behaviors.append(replace(b, sensors=sensors, L=b.L if draw(st.integers(0, 3)) else None,
                                 W=b.W if draw(st.integers(0, 3)) else None))
    mod = replace(mod, behaviors=tuple(behaviors), combine=draw(st.sampled_from(["mean", "max"])),
                  normalize=draw(st.booleans()))
    assert mod._layout is not None and n == mod._layout.n
    return {"fdes": mod, "des": des(mod), "arbitration": arbitration(mod)}[
        draw(st.sampled_from(["fdes", "des", "arbitration"]))]


@pytest.mark.parametrize("path", PATHS)
@settings(max_examples=40)
@given(packed_modulators(), st.data())
def test_packed_cycle_gives_the_numbers_of_the_general_path(path, mod, data):
    state = initial_state(mod)
    for _ in range(3):
        z, angles = data.draw(fst.readings(mod, lo=-0.5, hi=1.5))
        fast = packed(path, mod, state, z, angles)
        states = _float_states(mod, state, z)
        assert fast is not None and states is not None
        a = _angles(angles, len(mod.behaviors))
        assert_same(fast, _decide_float(mod, states, z, a), _decide_general(mod, state, z, a))
        state = fast.state


@pytest.mark.parametrize("path", PATHS)
def test_chapter5_cycles_are_bit_identical(path):
    # §5.3's modulator on 60 cycles of readings in the chapter's ranges (obstacle and
    # subgoal-gap distances in mm, angles between behaviours in degrees), all three coordinators.
    rng = np.random.default_rng(5)
    per_pair = replace(ch5_modulator(), delta=rng.uniform(0, 60, (3, 3)))   # δ as an M×M matrix
    for mod in (ch5_modulator(), des(ch5_modulator()), arbitration(ch5_modulator()), per_pair):
        state = initial_state(mod)
        for _ in range(60):
            near, gap, a1, a2 = rng.uniform([0, -300, 0, 0], [1500, 1300, 180, 180])
            z = ((near, gap, a1), (near, gap, a2), (near, a1, a2))
            angles = rng.uniform(-180, 180, 3)
            fast = packed(path, mod, state, z, angles)
            a = _angles(angles, 3)
            assert_same(fast, _decide_float(mod, _float_states(mod, state, z), z, a),
                        _decide_general(mod, state, z, a))
            assert bits(decide(mod, state, z, angles)) == bits(fast)
            state = fast.state


def test_decide_takes_the_packed_path_on_chapter5():
    mod = ch5_modulator()
    assert mod._layout is not None
    d = decide(mod, initial_state(mod), ((500.0, 300.0, 40.0),) * 3, np.array([10.0, 20.0, 100.0]))
    assert "_packed" in d.state.__dict__          # the memory is the packed layout's views
    assert d.state.behaviors.base is d.state.__dict__["_packed"][0]


def test_the_memory_is_views_of_the_packed_array():
    # A state changed in place (it is a view of the packed array) is seen by the next cycle,
    # exactly as a state built from scratch; a state moved out of [0, 1] takes the general path.
    mod = ch5_modulator()
    z, angles = ((800.0, 100.0, 30.0), (800.0, 100.0, 50.0), (800.0, 30.0, 50.0)), [0.0, 5.0, 60.0]
    state = decide(mod, initial_state(mod), z, angles).state
    state.behaviors[1, 2] = 0.25
    state.sensors[2][0, 0] = 0.5
    fresh = ModulatorState(tuple(s.copy() for s in state.sensors), state.behaviors.copy())
    assert "_packed" not in fresh.__dict__
    assert bits(decide(mod, state, z, angles)) == bits(decide(mod, fresh, z, angles))
    a = _angles(angles, 3)
    assert_same(decide(mod, fresh, z, angles),
                _decide_float(mod, _float_states(mod, fresh, z), z, a),
                _decide_general(mod, fresh, z, a))
    state.behaviors[0, 0] = 1.5                   # out of range: the general path's checks
    assert fastpath._packed_state(state, mod._layout) is None
    with pytest.raises(FDESValueError) as general:
        _decide_general(mod, state, z, a)
    with pytest.raises(FDESValueError, match=re.escape(str(general.value))):
        decide(mod, state, z, angles)


def test_layout_applies_only_where_its_sums_are_exact():
    # Unequal sensor counts, or N > 7 (numpy then sums pairwise), keep the previous paths.
    from fdes_theory.behavior import Behavior, Modulator, SensorFDES
    from fdes_theory.membership import partition
    from fdes_theory.structure import reach_structure

    def mod(n, counts):
        g = reach_structure(n)
        s0 = np.full(n, 0.5)
        return Modulator(tuple(Behavior(f"B{i}", i, tuple(SensorFDES(g, partition(0, 1, n), s0)
                                                           for _ in range(k)), g, s0)
                               for i, k in enumerate(counts)))

    assert mod(3, [2, 2])._layout is not None
    assert mod(7, [1, 1, 1])._layout is not None
    assert mod(8, [1, 1])._layout is None
    assert mod(3, [2, 1])._layout is None
    assert mod(3, [8, 8])._layout is None


@pytest.mark.skipif(_compiled is None, reason="numba (the fast extra) is not installed")
@settings(max_examples=200)
@given(st.floats(-1e6, 1e6), st.floats(-1e6, 1e6))
def test_the_kernel_computes_python_float_modulo(x, y):
    from fdes_theory._kernel import _pymod

    r = _pymod(x - y + 180.0, 360.0)
    assert np.float64(r).view(np.int64) == np.float64((x - y + 180.0) % 360.0).view(np.int64)


def test_fdes_numba_0_keeps_numpy(monkeypatch):
    # FDES_NUMBA=0 selects the numpy form even where numba is installed; same numbers.
    mod = ch5_modulator()
    z, angles = ((300.0, 600.0, 80.0), (300.0, 600.0, 20.0), (300.0, 80.0, 20.0)), [0.0, 40.0, 90.0]
    default = decide(mod, initial_state(mod), z, angles)
    monkeypatch.setattr(fastpath, "_KERNEL", [])
    monkeypatch.setenv("FDES_NUMBA", "0")
    assert fastpath._load_kernel() is None
    assert bits(decide(mod, initial_state(mod), z, angles)) == bits(default)


def test_modulator_and_memory_survive_pickling():
    # Sweeps send modulators and states to worker processes: a pickled memory is no longer
    # views of its packed array, so it is packed afresh, with the same numbers.
    import pickle

    mod = ch5_modulator()
    z, angles = ((900.0, 50.0, 10.0), (900.0, 50.0, 170.0), (900.0, 10.0, 170.0)), [5.0, 0.0, 3.0]
    state = decide(mod, initial_state(mod), z, angles).state
    mod2, state2 = pickle.loads(pickle.dumps((mod, state)))
    assert mod2._layout is not None
    assert fastpath._packed_state(state2, mod2._layout) is not None
    assert state2.behaviors.base is not state2.__dict__["_packed"][0]   # repacked on entry
    assert bits(decide(mod2, state2, z, angles)) == bits(decide(mod, state, z, angles))
