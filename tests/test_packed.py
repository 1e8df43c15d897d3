"""The packed form of the decision cycle gives the reference cycle's numbers, bit for bit.

decide() defines one decision cycle (§4.4, Fig. 4.4) by the reference cycle of
fdes_theory.behavior (behaviour by behaviour, exact or float); float models run it in the
packed form of fdes_theory.packed, as numpy calls or, with numba installed, as one compiled
kernel (fdes_theory._packed_kernel). Every Decision field of both packed forms must equal the
reference's (np.array_equal), and the numpy and numba forms each other to the last bit (-0.0
included), for every model shape and every option of the modulator. Hypothesis draws them;
plain parametrised tests pin the edges that chance rarely draws: an all-zero column of
possibilities under the DES coordinator, membership functions with gaps, exact ties in Steps 1
and 3, N = 1, unequal J_i, N and J_i above 7, E ≠ N, functions other than PiecewiseLinear.
"""

import pickle
import re
from dataclasses import fields, replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fdes_theory import packed
from fdes_theory import strategies as fst
from fdes_theory._compiled import compiled_module
from fdes_theory.apps.navigation import modulator as ch5_modulator
from fdes_theory.behavior import (
    CARRY,
    RESCALE,
    STEP1_TIES,
    Behavior,
    Decision,
    Modulator,
    ModulatorState,
    SensorFDES,
    _packed_decision,
    arbitration,
    decide,
    des,
    initial_state,
)
from fdes_theory.errors import FDESUnderflowError, FDESValueError
from fdes_theory.membership import PiecewiseLinear, partition, triangle
from fdes_theory.structure import from_patterns, reach_structure, undesired_transitions
from fdes_theory.textbook import example_modulator

try:
    from fdes_theory._packed_kernel import kernel as _compiled
except ImportError:  # numba (the `fast` extra) is optional
    _compiled = None

FORMS = ["numpy", pytest.param("numba", marks=pytest.mark.skipif(
    _compiled is None, reason="numba (the fast extra) is not installed"))]
OPTIONS = [dict(carry=c, rescale=r, step1_ties=t) for c in CARRY for r in RESCALE
           for t in STEP1_TIES]
KINDS = {"fdes": lambda m: m, "des": des, "arbitration": arbitration}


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


def numbers(x):
    """Every number, flat, None as NaN (a field holds arrays, tuples of them, or None)."""
    if x is None:
        return [np.nan]
    if isinstance(x, ModulatorState):
        return numbers((x.sensors, x.behaviors))
    if isinstance(x, tuple | list):
        return [v for item in x for v in numbers(item)]
    return np.asarray(x, dtype=float).ravel().tolist()


def assert_same(fast: Decision, ref: Decision):
    """Every field of the packed Decision equals the reference's: same numbers, shapes,
    types (np.array_equal, None where None)."""
    for f in fields(Decision):
        a, b = getattr(fast, f.name), getattr(ref, f.name)
        assert type(a) is type(b), f.name
        assert np.array_equal(numbers(a), numbers(b), equal_nan=True), f.name
        if isinstance(a, np.ndarray):
            assert a.shape == b.shape and a.dtype == b.dtype, f.name
    for a, b in zip((fast.state.sensors, fast.sensor_outputs), (ref.state.sensors,
                                                                   ref.sensor_outputs)):
        assert [np.shape(x) for x in a] == [np.shape(x) for x in b]


def packed_form(form, mod, state, z, angles):
    """decide() through one packed form (numpy or numba); None if the form declines."""
    lay = mod._layout
    assert lay is not None, "the packed form covers every float model"
    s = packed.pack(state.sensors, state.behaviors, lay, state.__dict__.get("_packed"))
    assert s is not None
    flat = [float(v) for v in packed._flat(lay, z)]
    raw = packed._run(lay, s, flat, [float(a) for a in angles],
                      _compiled if form == "numba" else None)
    return None if raw is None else _packed_decision(lay, raw)


def reference(mod, state, z, angles):
    return decide(mod, state, z, angles, form="reference")


def check_cycles(form, mod, inputs):
    """Run the reference and the packed form side by side over ``inputs`` (each cycle's
    readings and angles), each from its own memory; compare every cycle. Returns the
    reference's Decisions (stopping early at an FDESUnderflowError, where the packed form
    must have declined)."""
    ref_state = fast_state = initial_state(mod)
    out = []
    for z, angles in inputs:
        try:
            ref = reference(mod, ref_state, z, angles)
        except FDESUnderflowError:
            assert mod.rescale == "none"
            assert packed_form(form, mod, fast_state, z, angles) is None
            return out
        fast = packed_form(form, mod, fast_state, z, angles)
        assert fast is not None
        assert_same(fast, ref)
        auto = decide(mod, fast_state, z, angles)     # decide() itself, through the packed form
        assert bits(auto) == bits(fast)
        out.append(ref)
        ref_state, fast_state = ref.state, fast.state
    return out


# --- Hypothesis: every option, every drawn shape --------------------------------------------


@pytest.mark.parametrize("form", FORMS)
@settings(max_examples=60, deadline=None)
@given(fst.modulators(options=True, gaps=True, zero_states=True, sensor_events=True,
                      sensor_measures=True, min_states=1), st.data(),
       st.sampled_from(sorted(KINDS)))
def test_packed_form_gives_the_reference_numbers(form, mod, data, kind):
    mod = KINDS[kind](mod)
    inputs = [data.draw(fst.readings(mod, lo=-0.5, hi=1.5)) for _ in range(3)]
    check_cycles(form, mod, inputs)


@settings(max_examples=40, deadline=None)
@given(fst.modulators(options=True, gaps=True, sensor_events=True, sensor_measures=True,
                      min_states=1), st.data(), st.sampled_from(sorted(KINDS)))
def test_numpy_and_numba_forms_agree_to_the_last_bit(mod, data, kind):
    if _compiled is None:
        pytest.skip("numba (the fast extra) is not installed")
    mod = KINDS[kind](mod)
    state = initial_state(mod)
    for _ in range(3):
        z, angles = data.draw(fst.readings(mod, lo=-0.5, hi=1.5))
        a, b = (packed_form(f, mod, state, z, angles) for f in ("numpy", "numba"))
        assert bits(a) == bits(b)
        if a is None:
            return
        state = a.state


# --- Deterministic edges ------------------------------------------------------------------


def model(n=3, counts=(2, 2, 2), *, events=None, mfs=None, degrees=0.8, sensor_state=None,
          state=None, measures=True, sensor_structure=None, behavior_structure=None, **options):
    """M = len(counts) behaviours of counts[i] sensors, N states, the §4.5 L and W; each
    sensor with ``events`` events (default N), membership functions ``mfs(e)``, the given
    initial states (default 0.9 in the middle state, 0.1 elsewhere)."""
    s0 = np.full(n, 0.1)
    s0[n // 2] = 0.9
    sensor_state = s0 if sensor_state is None else np.asarray(sensor_state, float)
    state = s0 if state is None else np.asarray(state, float)
    L = inconsistency_matrix_n(n)
    g = reach_structure(n) if behavior_structure is None else behavior_structure
    behaviors = []
    for i, k in enumerate(counts):
        sensors = []
        for jj in range(k):
            e = n if events is None else events[(i + jj) % len(events)]
            sg = (sensor_structure(e) if sensor_structure is not None
                  else reach_structure(n, n_events=e) if e <= n
                  else from_patterns(shifts(n, e)))
            fs = (partition(0.0, 1.0, e) if e > 1 else (triangle(0.0, 0.0, 1.0),)) \
                if mfs is None else mfs(e)
            fs = fs if (i + jj) % 2 == 0 else fs[::-1]
            sensors.append(SensorFDES(sg, fs, sensor_state,
                                      degrees=None if degrees is None else [degrees] * e,
                                      L=L if measures else None,
                                      W=undesired_transitions(reach_structure(n))
                                      if measures else None))
        behaviors.append(Behavior(f"B{i + 1}", i + 1, tuple(sensors), g, state, L=L,
                                  W=undesired_transitions(g)))
    return Modulator(tuple(behaviors), delta=20.0, **options)


def shifts(n, e):
    """E > N events: event e moves state k to k + e (mod N)."""
    p = np.zeros((e, n, n), bool)
    for ev in range(e):
        p[ev, np.arange(n), (np.arange(n) + ev) % n] = True
    return p


def inconsistency_matrix_n(n):
    from fdes_theory.structure import inconsistency_matrix

    return inconsistency_matrix([0.3] * (n - 1)) if n > 1 else np.zeros((1, 1))


def inputs_for(mod, cycles=4, seed=0, lo=-0.2, hi=1.2):
    rng = np.random.default_rng(seed)
    return [(tuple(tuple(float(v) for v in rng.uniform(lo, hi, len(b.sensors)))
                   for b in mod.behaviors),
             [float(a) for a in rng.uniform(-180, 180, len(mod.behaviors))])
            for _ in range(cycles)]


def with_sensors(base, change, **behaviour):
    """``base`` with ``change`` applied to every sensor FDES (and ``behaviour``'s fields set
    on every behaviour)."""
    return replace(base, behaviors=tuple(
        replace(b, sensors=tuple(map(change, b.sensors)), **behaviour) for b in base.behaviors))


class Wrapped:
    """A membership function that is not a PiecewiseLinear (the packed form calls it)."""

    def __init__(self, f):
        self.f = f

    def __call__(self, z):
        return self.f(z)


SHAPES = {
    "N=1": dict(n=1, counts=(1, 2)),
    "N=2": dict(n=2, counts=(3, 1)),
    "J_i unequal": dict(counts=(1, 3, 2)),
    "N=9": dict(n=9, counts=(2, 1)),
    "J_i=9": dict(counts=(9, 2, 9)),
    "M=1, J_i=8": dict(counts=(8,)),
    "E=2<N": dict(events=(2, 3)),
    "E=5>N": dict(events=(5, 3, 1)),
    "no degrees, no sensor L/W": dict(degrees=None, measures=False),
    "called functions": dict(mfs=lambda e: tuple(Wrapped(f) for f in partition(0.0, 1.0, e))),
    "mixed functions": dict(mfs=lambda e: (Wrapped(partition(0.0, 1.0, e)[0]),
                                           *partition(0.0, 1.0, e)[1:])),
    "breakpoints too close for a slope": dict(mfs=lambda e: (
        PiecewiseLinear((0.0, 5e-324), (0.0, 1.0)), *partition(0.0, 1.0, e)[1:])),
    "gaps": dict(mfs=lambda e: fst._gapped(e)),
    "a constant function (one breakpoint)": dict(mfs=lambda e: (
        PiecewiseLinear((0.5,), (0.3,)), *partition(0.0, 1.0, e)[1:])),
}


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("shape", sorted(SHAPES))
def test_every_shape_runs_packed_with_the_reference_numbers(form, shape):
    base = model(**SHAPES[shape])
    assert base._layout is not None
    for options in OPTIONS:
        for kind in ("fdes", "des", "arbitration"):
            mod = KINDS[kind](replace(base, **options))
            got = check_cycles(form, mod, inputs_for(mod, cycles=4))
            assert len(got) == 4                   # none of these underflows in 4 cycles


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("combine", ["mean", "max"])
def test_des_with_a_zero_sensor_state_keeps_zero_events(form, combine):
    # Remark 1 makes the events crisp: 1 at the largest possibility *if one is positive*. A
    # DES modulator whose F_ij start at zero gives F_i an all-zero γ_i, whose crisp form is
    # all zero (eq. 4.17), so F_i predicts nothing: ṡ_i = 0. (A crisp step that took ≥ 0
    # would fire event 1 with possibility 1 instead.)
    mod = des(model(sensor_state=np.zeros(3), combine=combine))
    for z, angles in inputs_for(mod, cycles=3):
        state = initial_state(mod)
        assert not np.concatenate(state.sensors).any()
        fast, ref = packed_form(form, mod, state, z, angles), reference(mod, state, z, angles)
        assert_same(fast, ref)
        assert not ref.gamma.any() and not ref.predicted.any() and not ref.executed.any()
        assert not fast.predicted.any() and (fast.beta == 0).all()


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("crisp", [False, True])
@pytest.mark.parametrize("degrees", [None, 0.8])
def test_a_reading_in_a_gap_of_the_membership_functions(form, crisp, degrees):
    # Every f_ij^e(z) = 0 in a gap: every event of F_ij is empty (eq. 4.11), crisp or not, so
    # its next state is only the unobservable part's identity term (1 − d_e)·s (eq. 4.6–4.8),
    # zero without degrees of observability.
    mod = model(mfs=fst._gapped, degrees=degrees, crisp=crisp)
    state = initial_state(mod)
    gap = 0.25                              # between the first two narrow triangles (peaks 0, .5)
    assert all(f(gap) == 0 for f in mod.behaviors[0].sensors[0].mfs)
    z = tuple((gap,) * len(b.sensors) for b in mod.behaviors)
    fast, ref = packed_form(form, mod, state, z, [0.0, 10.0, 90.0]), reference(
        mod, state, z, [0.0, 10.0, 90.0])
    assert_same(fast, ref)
    outputs = np.concatenate(ref.sensor_outputs)
    if degrees is None:
        assert not outputs.any() and not ref.gamma.any()
    else:   # rescaled to 1: (1 − d)·s is proportional to s
        s0 = np.concatenate(state.sensors)
        assert np.allclose(outputs, s0 / s0.max(axis=1, keepdims=True))


def tie_model(**options):
    """F_ij and F_i whose events lead every state to state e (reach rule, down = up = N), so
    ṡ_ij ∝ (f_ij^e(z)) and ṡ_i ∝ γ_i: a reading where two functions are equal gives an exact
    tie in Step 1."""
    n = 3
    jump = reach_structure(n, down=n, up=n)
    one = [0.0, 1.0, 0.0]
    sensors = (SensorFDES(jump, partition(0.0, 1.0, n), one),)
    return Modulator(tuple(Behavior(f"B{k}", prio, sensors, jump, one)
                           for k, prio in ((1, 1), (2, 3), (3, 2))), delta=0.0, **options)


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("ties", STEP1_TIES)
def test_exact_ties_in_step_1_and_step_3(form, ties):
    # §4.4 Step 1 groups each behaviour by the state where ṡ_i is largest; z = 0.75 makes
    # f¹ = 0, f² = f³ = 0.5, an exact tie between states 2 and 3; z = 0.5 puts B₂ in state 2
    # alone. Step 3 then picks the highest priority (B₂: 3, B₃: 2, B₁: 1) among the behaviours
    # of the highest group, whatever their order in the modulator.
    mod = tie_model(step1_ties=ties)
    state = initial_state(mod)
    z, angles = ((0.75,), (0.5,), (0.75,)), [0.0, 0.0, 0.0]
    fast, ref = packed_form(form, mod, state, z, angles), reference(mod, state, z, angles)
    assert_same(fast, ref)
    assert ref.predicted[0, 1] == ref.predicted[0, 2] > ref.predicted[0, 0]
    if ties == "lower":   # B₁, B₂, B₃ all in state 2: Step 3 picks B₂ (priority 3)
        assert ref.winner == 1
    else:                 # B₁ and B₃ in state 3, B₂ in state 2: Step 3 picks B₃ (priority 2)
        assert ref.winner == 2


def test_the_layout_pads_unequal_sensor_counts_and_event_counts():
    mod = model(counts=(1, 3, 2), events=(2, 5))
    lay = mod._layout
    assert (lay.per, lay.counts, lay.events) == (3, (1, 3, 2), 5)
    state = initial_state(mod)
    s = packed.pack(state.sensors, state.behaviors, lay)
    empty = [jj * lay.m + i for i in range(lay.m) for jj in range(lay.counts[i], lay.per)]
    assert empty and not s[:, empty].any()         # the empty columns hold zero states
    d = decide(mod, state, inputs_for(mod)[0][0], [0.0, 30.0, 60.0])
    assert [x.shape for x in d.state.sensors] == [(1, 3), (3, 3), (2, 3)]
    assert not d.state.__dict__["_packed"][0][:, empty].any()


# --- rescale="none": the thesis's algebra, until it underflows ---------------------------------


@pytest.mark.parametrize("form", FORMS)
def test_rescale_none_raises_before_the_states_underflow(form):
    # Without rescaling the states decay at every cycle (the F_i's events take their
    # possibilities from the already shrinking F_ij states): the cycle that brings a vector
    # below 2**-511 raises, naming the behaviour and the remedy, instead of letting it become
    # zero silently; the packed form declines exactly there.
    mod = replace(example_modulator(), rescale="none")
    state = initial_state(mod)
    z, angles = [[0.3, 0.7]] * 3, [0.0, 10.0, 90.0]
    for cycle in range(3000):  # noqa: B007  (the cycle it raised at, after the loop)
        fast = packed_form(form, mod, state, z, angles)
        try:
            ref = reference(mod, state, z, angles)
        except FDESUnderflowError as err:
            assert fast is None
            with pytest.raises(FDESUnderflowError, match=re.escape(str(err))):
                decide(mod, state, z, angles)
            assert re.search(r"behaviour 'B\d'", str(err)) and "per_behavior" in str(err)
            break
        assert_same(fast, ref)
        state = ref.state
    else:
        pytest.fail("the unrescaled states never decayed")
    assert cycle > 3
    # just before, the states were tiny but not zero: nothing was lost silently
    assert (state.behaviors > 0).all() and state.behaviors.min() < 1e-50


def test_per_behavior_is_none_up_to_positive_factors():
    # One common factor for all F_ij outputs of a behaviour (and one for each F_i) leaves
    # every ratio eq. 4.13 and Steps 1–5 see unchanged: the same winners, cooperative sets,
    # β and O as the unrescaled algebra (up to rounding), cycle after cycle, while
    # per-sensor rescaling changes γ_i's relative weights.
    mod = ch5_modulator()
    rng = np.random.default_rng(3)
    runs = {r: replace(mod, rescale=r) for r in ("none", "per_behavior")}
    states = {r: initial_state(m) for r, m in runs.items()}
    for cycle in range(100):  # noqa: B007  (how many cycles were compared, after the loop)
        near, gap, a1, a2 = rng.uniform([0, -300, 0, 0], [1500, 1300, 180, 180])
        z = ((near, gap, a1), (near, gap, a2), (near, a1, a2))
        angles = list(rng.uniform(-180, 180, 3))
        try:
            d = {r: decide(m, states[r], z, angles) for r, m in runs.items()}
        except FDESUnderflowError:   # the unrescaled algebra leaves floating point
            break
        a, b = d["none"], d["per_behavior"]
        assert a.winner == b.winner and (a.cooperative == b.cooperative).all()
        assert np.allclose(a.beta, b.beta, rtol=1e-12, atol=0)
        assert np.allclose(a.observability, b.observability, rtol=1e-9, atol=1e-12)
        g = a.gamma / b.gamma.max(axis=1, keepdims=True)
        assert np.allclose(g / g.max(axis=1, keepdims=True),
                           b.gamma / b.gamma.max(axis=1, keepdims=True), rtol=1e-12)
        states = {r: d[r].state for r in runs}
    assert cycle >= 5


# --- The Chapter 5 modulator, the memory, the kernel ---------------------------------------------


@pytest.mark.parametrize("form", FORMS)
def test_chapter5_cycles_are_bit_identical_under_every_option(form):
    # §5.3's modulator on 15 cycles of readings in the chapter's ranges (obstacle and
    # subgoal-gap distances in mm, angles between behaviours in degrees), all three
    # coordinators, δ also as an M×M matrix, every option.
    rng = np.random.default_rng(5)
    inputs = []
    for _ in range(15):
        near, gap, a1, a2 = rng.uniform([0, -300, 0, 0], [1500, 1300, 180, 180])
        inputs.append((((near, gap, a1), (near, gap, a2), (near, a1, a2)),
                       list(rng.uniform(-180, 180, 3))))
    per_pair = replace(ch5_modulator(), delta=rng.uniform(0, 60, (3, 3)))
    for options in OPTIONS:
        for mod in (ch5_modulator(), des(ch5_modulator()), arbitration(ch5_modulator()),
                    per_pair):
            check_cycles(form, replace(mod, **options), inputs)


def test_decide_takes_the_packed_form_on_chapter5():
    mod = ch5_modulator()
    assert mod._layout is not None
    d = decide(mod, initial_state(mod), ((500.0, 300.0, 40.0),) * 3, np.array([10.0, 20.0, 100.0]))
    assert "_packed" in d.state.__dict__          # the memory is the packed layout's views
    assert d.state.behaviors.base is d.state.__dict__["_packed"][0]


def test_exact_models_take_the_reference():
    import sympy

    R = sympy.Rational
    base = example_modulator()
    exact = with_sensors(base, lambda f: replace(f, degrees=[R(4, 5)] * 3))
    assert exact._layout is None and base._layout is not None


def test_the_memory_is_views_of_the_packed_array():
    # A state changed in place (it is a view of the packed array) is seen by the next cycle,
    # exactly as a state built from scratch; a state moved out of [0, 1] is reported by the
    # reference's checks, naming it.
    mod = ch5_modulator()
    z, angles = ((800.0, 100.0, 30.0), (800.0, 100.0, 50.0), (800.0, 30.0, 50.0)), [0.0, 5.0, 60.0]
    state = decide(mod, initial_state(mod), z, angles).state
    state.behaviors[1, 2] = 0.25
    state.sensors[2][0, 0] = 0.5
    fresh = ModulatorState(tuple(s.copy() for s in state.sensors), state.behaviors.copy())
    assert "_packed" not in fresh.__dict__
    assert bits(decide(mod, state, z, angles)) == bits(decide(mod, fresh, z, angles))
    assert_same(decide(mod, fresh, z, angles), reference(mod, fresh, z, angles))
    state.behaviors[0, 0] = 1.5                   # out of range: the reference's checks
    assert packed.pack(state.sensors, state.behaviors, mod._layout) is None
    with pytest.raises(FDESValueError, match=r"^state\.behaviors: expected values in \[0, 1\]"):
        decide(mod, state, z, angles)


def test_the_next_cycle_reads_the_packed_memory_without_a_copy():
    # The memory a packed cycle returns is views of one packed array, which the next cycle
    # takes as it is (decide() packs nothing); a state built from scratch is packed anew.
    from fdes_theory.behavior import _packed_memory

    mod = ch5_modulator()
    z, angles = ((800.0, 100.0, 30.0),) * 3, [0.0, 5.0, 60.0]
    state = decide(mod, initial_state(mod), z, angles).state
    packed_array = state.__dict__["_packed"][0]
    assert _packed_memory(mod, state) is packed_array
    same_shapes = replace(mod, rescale="per_sensor")  # another layout, of the same shapes
    assert same_shapes._layout is not mod._layout
    assert _packed_memory(same_shapes, state) is packed_array
    nxt = decide(mod, state, z, angles).state
    assert nxt.behaviors.base is nxt.__dict__["_packed"][0]
    fresh = ModulatorState(tuple(s.copy() for s in state.sensors), state.behaviors.copy())
    assert _packed_memory(mod, fresh) is not packed_array
    assert (_packed_memory(mod, fresh) == packed_array).all()


@pytest.mark.parametrize("without", ["L", "W"])
@pytest.mark.parametrize("form", ["auto", "reference"])
def test_a_behaviour_without_l_or_w_leaves_the_behaviours_o_or_c_undefined(without, form):
    # Decision.observability (controllability) is None unless every F_i has an L (a W), also
    # when every F_ij has one; the sensors' own O and C are kept.
    base = example_modulator()
    b0 = replace(base.behaviors[0], **{without: None})
    mod = replace(base, behaviors=(b0, *base.behaviors[1:]))
    d = decide(mod, initial_state(mod), [[0.2, 0.9]] * 3, [0.0, 10.0, 90.0], form=form)
    other = "controllability" if without == "L" else "observability"
    assert getattr(d, "observability" if without == "L" else "controllability") is None
    assert getattr(d, other) is not None and getattr(d, other).shape == (3,)
    sensor_o = d.sensor_observability if without == "L" else d.sensor_controllability
    assert all(o is not None for per in sensor_o for o in per)


def without_matrices(base, gone):
    """``base`` with the matrices named in ``gone`` (L, W) removed from every automaton."""
    return with_sensors(base, lambda f: replace(f, **gone), **gone)


@pytest.mark.parametrize("without", ["L", "W", "LW"])
def test_a_model_without_any_l_or_w_has_no_o_or_c_in_either_form(without):
    # With no L (W) anywhere, on no sensor and no behaviour, the packed form computes no O
    # (C), and decide() reports None for them as the reference does.
    mod = without_matrices(example_modulator(), dict.fromkeys(without))
    z, angles = [[0.2, 0.9]] * 3, [0.0, 10.0, 90.0]
    state = initial_state(mod)
    auto, ref = decide(mod, state, z, angles), reference(mod, state, z, angles)
    assert_same(auto, ref)
    for matrix, measure in (("L", "observability"), ("W", "controllability")):
        if matrix in without:
            assert getattr(auto, measure) is None
            assert all(v is None for per in getattr(auto, "sensor_" + measure) for v in per)
        else:
            assert getattr(auto, measure) is not None


@pytest.mark.parametrize("form", FORMS)
def test_one_state_and_only_a_zero_w(form):
    # N = 1 without any L, each W the zero 1×1 matrix (no undesired transition): C = 1.
    mod = without_matrices(model(n=1, counts=(1, 2)), {"L": None})
    assert all(b.W is not None and not b.W.any() for b in mod.behaviors)
    check_cycles(form, mod, inputs_for(mod, cycles=2))
    assert decide(mod, initial_state(mod), *inputs_for(mod, cycles=1)[0]).controllability.tolist() \
        == [1.0, 1.0]


def test_exact_breakpoints_are_tabled_with_the_reference_numbers():
    # Membership functions with Fraction breakpoints are PiecewiseLinear too: the layout
    # tables them (none is called one by one), in floats, with the reference's numbers.
    from fractions import Fraction

    def exact(f):
        return PiecewiseLinear(tuple(map(Fraction, f.xs)), tuple(map(Fraction, f.ys)))

    base = example_modulator()
    mod = with_sensors(base, lambda s: replace(s, mfs=tuple(map(exact, s.mfs))))
    assert mod._layout is not None and not mod._layout.called_functions
    assert not base._layout.called_functions
    for form in ("numpy", *(["numba"] if _compiled is not None else [])):
        check_cycles(form, mod, inputs_for(mod, cycles=3))


def test_breakpoints_too_close_for_a_slope_warn_of_nothing():
    # A slope that overflows (breakpoints 5e-324 apart) sends the function to be called one
    # by one, quietly: no numpy warning reaches the user.
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        mod = model(**SHAPES["breakpoints too close for a slope"])
        assert len(mod._layout.called_functions) > 0
        decide(mod, initial_state(mod), *inputs_for(mod, cycles=1)[0])


@pytest.mark.parametrize("form", FORMS)
def test_a_fuzzy_winner_alone(form):
    # cooperate=False without crisp events (arbitration() sets both): only B̂ acts, on fuzzy
    # events, in both packed forms with the reference's numbers.
    mod = replace(model(), cooperate=False)
    assert not mod.crisp
    check_cycles(form, mod, inputs_for(mod, cycles=3))


def test_a_memory_of_another_modulator_is_reported_as_the_reference_reports_it():
    # A state must be of the modulator's own shapes: a packed memory made by a modulator of
    # other sensor counts (and its unpacked copy) gets the reference's error, not a numpy one.
    mine, other = model(counts=(1, 3, 2)), model(counts=(2, 2, 2))
    z_other, angles = inputs_for(other, cycles=1)[0]
    z_mine = inputs_for(mine, cycles=1)[0][0]
    packed_memory = decide(other, initial_state(other), z_other, angles).state
    unpacked = ModulatorState(tuple(s.copy() for s in packed_memory.sensors),
                              packed_memory.behaviors.copy())
    for state in (packed_memory, unpacked):
        with pytest.raises(FDESValueError) as ref:
            reference(mine, state, z_mine, angles)
        with pytest.raises(FDESValueError) as auto:
            decide(mine, state, z_mine, angles)
        assert str(auto.value) == str(ref.value)
        assert str(ref.value).startswith("state: expected the state of this modulator")


def test_a_state_of_nested_lists_or_other_float_types_gives_the_same_numbers():
    # A hand-made ModulatorState of nested lists, or of float32 arrays, is read as the
    # float64 arrays it spells (float32 → float64 is exact), in both forms.
    mod = example_modulator()
    state, z, angles = initial_state(mod), [[0.2, 0.9]] * 3, [0.0, 10.0, 90.0]
    lists = ModulatorState(tuple(s.tolist() for s in state.sensors), state.behaviors.tolist())
    mixed = ModulatorState(state.sensors, state.behaviors.tolist())
    f32 = ModulatorState(tuple(s.astype(np.float32) for s in state.sensors),
                         state.behaviors.astype(np.float32))
    f64 = ModulatorState(tuple(s.astype(float) for s in f32.sensors), f32.behaviors.astype(float))
    for hand_made, same_as in ((lists, state), (mixed, state), (f32, f64)):
        want = bits(decide(mod, same_as, z, angles))
        for form in ("auto", "reference"):
            assert bits(decide(mod, hand_made, z, angles, form=form)) == want


@pytest.mark.skipif(_compiled is None, reason="numba (the fast extra) is not installed")
@settings(max_examples=200)
@given(st.floats(-1e6, 1e6), st.floats(-1e6, 1e6))
def test_the_kernel_computes_python_float_modulo(x, y):
    from fdes_theory._packed_kernel import _pymod

    r = _pymod(x - y + 180.0, 360.0)
    assert np.float64(r).view(np.int64) == np.float64((x - y + 180.0) % 360.0).view(np.int64)


def test_fdes_numba_0_keeps_numpy(monkeypatch):
    # FDES_NUMBA=0 selects the numpy form even where numba is installed; same numbers.
    mod = ch5_modulator()
    z, angles = ((300.0, 600.0, 80.0), (300.0, 600.0, 20.0), (300.0, 80.0, 20.0)), [0.0, 40.0, 90.0]
    default = decide(mod, initial_state(mod), z, angles)
    monkeypatch.setattr(packed, "_KERNEL", [])
    monkeypatch.setenv("FDES_NUMBA", "0")
    assert packed._load_kernel() is None
    assert bits(decide(mod, initial_state(mod), z, angles)) == bits(default)


@pytest.mark.parametrize("form", FORMS)
def test_a_reading_exactly_at_a_breakpoint_takes_the_breakpoint_value(form):
    # At a breakpoint x_k a membership function is y_k exactly (np.interp's value); the
    # segment before it would give slope·(x_k − x_{k−1}) + y_{k−1} = 0.17999999999999994
    # here, not 0.18. The packed forms take the segment that starts at the breakpoint.
    f = PiecewiseLinear((0.034, 0.857, 0.9), (0.73, 0.18, 0.0))
    assert f(0.857) == 0.18
    mod = model(counts=(1, 1), mfs=lambda e: (f, *partition(0.0, 1.0, e)[1:]))
    state = initial_state(mod)
    z, angles = [[0.857], [0.857]], [0.0, 10.0]
    fast = packed_form(form, mod, state, z, angles)
    ref = reference(mod, state, z, angles)
    assert_same(fast, ref)
    assert bits(fast) == bits(ref)


@pytest.mark.parametrize("form", FORMS)
def test_step4_edges_in_the_packed_forms(form):
    # As the reference (test_modulator): a gap of exactly δ + 1e-9 cooperates and one float
    # more does not; 0° and 359° are 1° apart.
    mod = example_modulator()
    state, z = initial_state(mod), [[0.2, 0.9]] * 3
    delta = 9.999999999
    for d, angles, coop in ((delta, [0.0, 80.0, 90.0], [False, True, True]),
                            (np.nextafter(delta, 0), [0.0, 80.0, 90.0], [False, False, True]),
                            (1.0, [0.0, 180.0, 359.0], [True, False, True]),
                            (0.9, [0.0, 180.0, 359.0], [False, False, True])):
        m = Modulator(mod.behaviors, delta=float(d))
        fast = packed_form(form, m, state, z, angles)
        assert fast.winner == 2 and fast.cooperative.tolist() == coop
        assert_same(fast, reference(m, state, z, angles))


@pytest.mark.parametrize("numba", [True, False])
def test_a_called_function_out_of_range_and_a_state_out_of_range_are_reported(numba, monkeypatch):
    # The packed forms decline what the reference must report: a membership function (called
    # one by one) that returns 1.5, and a state moved above 1 (numpy form: its own check).
    if not numba:
        monkeypatch.setattr(packed, "_KERNEL", [])
        monkeypatch.setenv("FDES_NUMBA", "0")
    elif _compiled is None:
        pytest.skip("numba (the fast extra) is not installed")
    bad = model(counts=(1, 1), mfs=lambda e: (Wrapped(lambda z: 1.5), *partition(0.0, 1.0, e)[1:]))
    with pytest.raises(FDESValueError) as info:
        decide(bad, initial_state(bad), [[0.5], [0.5]], [0.0, 10.0])
    assert str(info.value) == "possibilities: expected values in [0, 1], got 1.5 at index (0,)"
    mod = model(counts=(1, 1), mfs=lambda e: (Wrapped(partition(0.0, 1.0, e)[0]),
                                              *partition(0.0, 1.0, e)[1:]))
    state = decide(mod, initial_state(mod), [[0.5], [0.5]], [0.0, 10.0]).state
    state.behaviors[0, 0] = 1.5
    with pytest.raises(FDESValueError, match=r"^state\.behaviors: expected values in \[0, 1\]"):
        decide(mod, state, [[0.5], [0.5]], [0.0, 10.0])


def test_without_numba_the_numpy_form_runs(monkeypatch):
    # numba is an optional extra: when it cannot be imported the packed form runs in numpy,
    # with the same numbers.
    import sys

    mod = ch5_modulator()
    z, angles = ((300.0, 600.0, 80.0), (300.0, 600.0, 20.0), (300.0, 80.0, 20.0)), [0.0, 40.0, 90.0]
    default = decide(mod, initial_state(mod), z, angles)
    monkeypatch.setattr(packed, "_KERNEL", [])
    monkeypatch.delenv("FDES_NUMBA", raising=False)
    monkeypatch.delitem(sys.modules, "fdes_theory._packed_kernel", raising=False)
    monkeypatch.setitem(sys.modules, "numba", None)  # `import numba` fails
    assert packed._load_kernel() is None and packed._KERNEL == [None]
    assert bits(decide(mod, initial_state(mod), z, angles)) == bits(default)


def test_a_kernel_that_fails_to_import_for_another_reason_is_an_error():
    # Only a missing numba means "no compiled form"; a wrong module name is not hidden.
    with pytest.raises(ModuleNotFoundError, match="fdes_theory.no_such_kernel"):
        compiled_module("no_such_kernel")


@pytest.mark.skipif(_compiled is None, reason="numba (the fast extra) is not installed")
def test_with_numba_every_cycle_runs_the_compiled_kernel(monkeypatch):
    # With the fast extra installed (and FDES_NUMBA not 0) the packed cycle is the compiled
    # kernel, once per decision; the numpy form is the fallback only.
    monkeypatch.delenv("FDES_NUMBA", raising=False)
    monkeypatch.setattr(packed, "_KERNEL", [])
    assert packed._load_kernel() is _compiled
    calls = []

    def spy(*args):
        calls.append(1)
        return _compiled(*args)

    monkeypatch.setattr(packed, "_KERNEL", [spy])
    mod = ch5_modulator()
    z, angles = ((300.0, 600.0, 80.0), (300.0, 600.0, 20.0), (300.0, 80.0, 20.0)), [0.0, 40.0, 90.0]
    state = initial_state(mod)
    for _ in range(3):
        state = decide(mod, state, z, angles).state
    assert len(calls) == 3
    # and with membership functions that the packed form calls one by one
    called = model(**SHAPES["called functions"])
    decide(called, initial_state(called), [[0.2, 0.9]] * 3, [0.0, 10.0, 90.0])
    assert len(calls) == 4


def test_numpy_float_readings_take_the_packed_form_and_bad_ones_are_reported():
    # Readings as numpy floats (what a simulator's arrays give) are as good as Python
    # floats for the packed form, bit for bit; a numpy NaN or infinity is reported as the
    # Python one is.
    mod = example_modulator()
    state, angles = initial_state(mod), [0.0, 80.0, 90.0]
    lay = mod._layout
    s = packed.pack(state.sensors, state.behaviors, lay)
    z = [[0.2, 0.9], [0.4, 0.1], [0.7, 0.3]]
    as_numpy = [[np.float64(v) for v in zi] for zi in z]
    fast = packed.cycle(lay, s, as_numpy, angles)
    assert fast is not None
    assert bits(list(fast)) == bits(list(packed.cycle(lay, s, z, angles)))
    # (with membership functions the packed form calls, an infinity has a value in [0, 1])
    called = model(**SHAPES["called functions"])
    for m in (mod, called):
        for bad in (np.float64("nan"), np.float64("inf")):
            with pytest.raises(FDESValueError, match=r"^readings\[0\]\[1\]: expected a finite"):
                decide(m, initial_state(m), [[np.float64(0.2), bad], *as_numpy[1:]], angles)


@pytest.mark.parametrize("form", FORMS)
def test_rescale_none_packed_stops_strictly_below_two_to_the_minus_511(form):
    # As the reference (test_modulator): F_12's output tops at its state's top; at exactly
    # 2**-511 the packed form goes on with the reference's numbers, one float below it
    # declines (and the reference raises).
    g = reach_structure(3)
    sensor = SensorFDES(g, partition(0.0, 1.0, 3), [0.1, 0.9, 0.1])
    mod = Modulator(tuple(Behavior(f"B{i + 1}", i + 1, (sensor,) * 3, g, [0.1, 0.9, 0.1])
                          for i in range(2)), delta=15.0, rescale="none")
    s = [0.1, 0.9, 0.1]
    z, angles = [[0.0] * 3] * 2, [0.0, 90.0]
    for top, declines in ((packed.UNDERFLOW, False), (np.nextafter(packed.UNDERFLOW, 0), True)):
        state = ModulatorState((np.array([s, [top, 0, 0], s]), np.array([s] * 3)),
                               np.array([s, s]))
        fast = packed_form(form, mod, state, z, angles)
        if declines:
            assert fast is None
            with pytest.raises(FDESUnderflowError):
                reference(mod, state, z, angles)
        else:
            assert_same(fast, reference(mod, state, z, angles))


def test_modulator_and_memory_survive_pickling():
    # Sweeps send modulators and states to worker processes: a pickled memory is no longer
    # views of its packed array, so it is packed afresh, with the same numbers.
    mod = replace(ch5_modulator(), carry="predicted", rescale="per_behavior")
    z, angles = ((900.0, 50.0, 10.0), (900.0, 50.0, 170.0), (900.0, 10.0, 170.0)), [5.0, 0.0, 3.0]
    state = decide(mod, initial_state(mod), z, angles).state
    mod2, state2 = pickle.loads(pickle.dumps((mod, state)))
    assert (mod2.carry, mod2.rescale) == ("predicted", "per_behavior") and mod2._layout is not None
    assert state2.behaviors.base is not state2.__dict__["_packed"][0]   # repacked on entry
    assert bits(decide(mod2, state2, z, angles)) == bits(decide(mod, state, z, angles))


def test_the_packed_form_does_not_import_the_reference():
    # One engine, two forms, no import circle: fdes_theory.packed (and its kernel) import
    # nothing of fdes_theory.behavior, which imports them.
    import subprocess
    import sys

    code = ("import sys, fdes_theory.packed as p; p._load_kernel(); "
            "print('fdes_theory.behavior' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "False"
