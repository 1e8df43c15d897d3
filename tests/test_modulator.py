"""The behaviour modulator of §4.4: against a loop-by-loop model, Theorem 1, Remarks 1–2."""

import os
from dataclasses import fields, replace

import numpy as np
import pytest
import reference as ref
import sympy
from hypothesis import assume, given
from hypothesis import strategies as st

from fdes_theory import strategies as fst
from fdes_theory.behavior import (
    CARRY,
    Behavior,
    Modulator,
    ModulatorState,
    SensorFDES,
    arbitration,
    decide,
    des,
    initial_state,
    operation_count,
)
from fdes_theory.errors import FDESUnderflowError
from fdes_theory.membership import partition
from fdes_theory.structure import reach_structure, undesired_transitions


def starts_nonzero(mod):
    """Every F_ij and F_i starts with some possibility (a zero state stays zero forever)."""
    return all(b.initial_state.max() > 0 and all(f.initial_state.max() > 0 for f in b.sensors)
               for b in mod.behaviors)


def run(mod, data, cycles):
    """Decide ``cycles`` times on drawn readings; yield each Decision."""
    state = initial_state(mod)
    for _ in range(cycles):
        z, angles = data.draw(fst.readings(mod))
        d = decide(mod, state, z, angles)
        state = d.state
        yield d, z, angles


@given(fst.modulators(options=True, min_states=1), st.data(),
       st.sampled_from(["fdes", "des", "arbitration"]))
def test_decide_matches_the_loop_model(mod, data, kind):
    # Every option of the modulator (combine, carry, rescale, step1_ties) against the
    # plain-Python loops of tests/reference.py.
    mod = {"fdes": mod, "des": des(mod), "arbitration": arbitration(mod)}[kind]
    state = initial_state(mod)
    for _ in range(3):
        z, angles = data.draw(fst.readings(mod))
        try:
            d = decide(mod, state, z, angles)
        except FDESUnderflowError:         # rescale="none" on drawn states near 2**-511
            assert mod.rescale == "none"
            return
        r = ref.decide(mod, state, z, angles)
        assert d.winner == r["winner"]
        assert d.cooperative.tolist() == r["cooperative"]
        assert np.allclose(d.gamma, r["gamma"], atol=1e-12)
        assert np.allclose(d.predicted, r["predicted"], atol=1e-12)
        assert np.allclose(d.executed, r["executed"], atol=1e-12)
        assert np.allclose(d.beta, r["beta"], atol=1e-12)
        assert np.allclose(d.state.behaviors, r["carried"], atol=1e-12)
        assert all(np.allclose(a, b, atol=1e-12) for a, b in zip(d.state.sensors, r["sensors"]))
        state = d.state


def exact_modulator():
    R = sympy.Rational
    g = reach_structure(3)
    mfs = partition(R(0), R(1), 3)
    s0 = [R(1, 10), R(9, 10), R(1, 10)]
    sensor = SensorFDES(g, mfs, s0, degrees=[R(4, 5)] * 3)
    rev = SensorFDES(g, mfs[::-1], s0, degrees=[R(4, 5)] * 3)
    L = [[0, R(2, 5), R(4, 5)], [R(2, 5), 0, R(2, 5)], [R(4, 5), R(2, 5), 0]]
    W = undesired_transitions(g).astype(int).astype(object)
    bs = [Behavior(f"B{i}", i, (sensor, rev), g, s0, L=L, W=W) for i in (1, 2, 3)]
    return Modulator(tuple(bs), delta=15)


def test_theorem1_holds_exactly_in_rational_arithmetic():
    # Theorem 1, symbolically: every quantity is a Rational and equality is exact.
    mod = exact_modulator()
    R = sympy.Rational
    state = initial_state(mod)
    for z in ([[R(1, 5), R(7, 10)]] * 3, [[R(9, 10), R(1, 3)]] * 3):
        d = decide(mod, state, z, [0, 10, 40])
        assert all(isinstance(v, sympy.Rational | sympy.Integer | int)
                   for v in d.executed.flat)
        assert (d.executed[d.cooperative] == d.predicted[d.cooperative]).all()
        assert not d.cooperative.all()  # B at 40° is outside δ = 15° of the others
        state = d.state
    assert sum(d.beta) > 0 and all(0 <= b <= 1 for b in d.beta)


@given(fst.modulators(), st.data())
def test_des_gives_beta_in_0_half_1_for_three_states(mod, data):
    # §5.6.2: with crisp states and events (Remark 1) and N = 3, β_i ∈ {0, 1/2, 1}
    # (in general the N levels k/(N − 1)), for models whose FDESs start non-zero.
    assume(starts_nonzero(mod))
    mod = des(mod)
    levels = set(np.arange(mod.behaviors[0].n_states) / (mod.behaviors[0].n_states - 1))
    for d, _, _ in run(mod, data, 4):
        assert set(d.beta.tolist()) <= levels
        assert all(set(s.tolist()) <= {0.0, 1.0} and s.sum() == 1 for s in d.executed)


@given(fst.modulators(), st.data())
def test_des_coordinator_is_fully_observable_and_controllable(mod, data):
    # §5.6.2 claims the DES coordinator always gives O_a = C_a = 1. It holds exactly when
    # (i) the F_i start crisp (initial_state does this for DES) and are fully observable,
    # (ii) L has a zero diagonal, and (iii) W marks only transitions absent from the
    # structure (W of §4.5.4). strategies.modulators() builds exactly such models.
    assume(starts_nonzero(mod))
    mod = des(mod)
    for d, _, _ in run(mod, data, 4):
        assert (d.observability == 1).all() and (d.controllability == 1).all()


def test_des_claim_needs_crisp_states():
    # With the fuzzy initial states [0.1 0.9 0.1] of §5.3 kept, the first DES step is not
    # crisp and O < 1: the claim depends on condition (i).
    mod = des(exact_modulator())
    fuzzy = initial_state(exact_modulator())
    d = decide(mod, fuzzy, [[0.9, 0.1]] * 3, [0, 0, 0])
    assert (d.observability < 1).any()


@given(fst.modulators(), st.data())
def test_arbitration_leaves_exactly_one_behaviour_active(mod, data):
    # Remark 2: [B̂] = {B̂} and β_i = 0 for every other behaviour.
    mod = arbitration(mod)
    for d, _, _ in run(mod, data, 3):
        assert d.cooperative.sum() == 1 and d.cooperative[d.winner]
        others = np.arange(len(d.beta)) != d.winner
        assert (d.beta[others] == 0).all()


@given(fst.modulators(), st.data())
def test_with_a_wide_threshold_every_behaviour_cooperates(mod, data):
    # Type I arrangement: with δ = 180° all behaviours cooperate and nothing is modified.
    from dataclasses import replace

    mod = replace(mod, delta=180.0)
    for d, _, _ in run(mod, data, 2):
        assert d.cooperative.all() and (d.executed == d.predicted).all()


@given(fst.modulators(), st.data())
def test_the_winner_has_the_highest_activity_level_and_priority(mod, data):
    # Steps 1–3: no behaviour sits in a higher state, and none in the same state outranks B̂.
    for d, _, _ in run(mod, data, 2):
        level = d.predicted.argmax(axis=1)
        assert level[d.winner] == level.max()
        same = level == level[d.winner]
        assert mod.priorities[d.winner] == mod.priorities[same].max()


def test_delta_matrix_picks_the_row_of_the_winner():
    # Step 4: δ_ij applies when B_i wins and B_j is compared.
    base = exact_modulator()
    delta = np.zeros((3, 3))
    delta[2, 0] = 50  # B3 winning admits B1 within 50°
    mod = Modulator(base.behaviors, delta=delta)
    d = decide(mod, initial_state(mod), [[0.5, 0.5]] * 3, [30, 10, 0])
    assert d.winner == 2 and d.cooperative.tolist() == [True, False, True]


def test_an_integer_delta_is_read_as_degrees_in_floats():
    # δ given as ints (a scalar or the matrix of Step 4) is the same angle as the floats, in
    # the reference (exact model) and the packed form (float model), kept as a float array.
    from itertools import product

    from fdes_theory.textbook import example_modulator

    z, angles = [[0.5, 0.5]] * 3, [30, 10, 0]
    for base, ints in product((exact_modulator(), example_modulator()),
                              (20, [[0, 0, 0], [0, 0, 0], [50, 0, 0]])):
        mod = Modulator(base.behaviors, delta=ints)
        floats = Modulator(base.behaviors, delta=np.asarray(ints, dtype=float))
        assert mod.delta.dtype == np.float64
        got = decide(mod, initial_state(mod), z, angles)
        want = decide(floats, initial_state(floats), z, angles)
        assert got.winner == want.winner and got.cooperative.tolist() == want.cooperative.tolist()


@given(fst.modulators())
def test_operation_count_matches_the_thesis_formula_when_e_equals_n(mod):
    # §4.4.1: (2M + J)·N³ elementary operations per decision cycle when every E = N.
    assert operation_count(mod) == operation_count(mod, formula=True)


def test_mean_and_max_combination_differ_as_eq_4_13_says():
    from dataclasses import replace

    mod = exact_modulator()
    z = [[0.1, 0.8]] * 3
    mean = decide(mod, initial_state(mod), z, [0, 0, 0]).gamma
    top = decide(replace(mod, combine="max"), initial_state(mod), z, [0, 0, 0]).gamma
    assert (top >= mean).all() and (top > mean).any()


def test_without_rescaling_the_states_decay_until_the_cycle_raises():
    # Why Modulator(rescale="none") is not the default (a choice the thesis leaves open): the
    # max-product multiplies possibilities below 1 every cycle, and F_i's events take their
    # possibilities from the already shrinking F_ij states, so the decay compounds until the
    # numbers leave floating point; the cycle says so instead of returning zeros.
    from dataclasses import replace

    from fdes_theory.textbook import example_modulator

    raw = replace(example_modulator(), rescale="none")
    state, tops = initial_state(raw), []
    with pytest.raises(FDESUnderflowError, match=r"^rescale='none': behaviour 'B\d'.*"
                                                 r"use rescale='per_behavior'"):
        for _ in range(60):
            state = decide(raw, state, [[0.3, 0.7]] * 3, [0, 10, 90]).state
            tops.append(state.behaviors.max())
    assert len(tops) > 3 and tops[-1] < 1e-8 * tops[0] and (np.diff(tops) < 0).all()


@given(fst.modulators(), st.data())
def test_normalised_states_keep_a_fully_possible_state(mod, data):
    from dataclasses import replace

    for d, _, _ in run(replace(mod, rescale="per_sensor"), data, 4):
        for s in (d.state.behaviors, *d.state.sensors):
            top = s.max(axis=-1)
            assert ((top == 0) | np.isclose(top, 1)).all()


@given(fst.modulators(), st.data())
def test_per_behavior_rescaling_keeps_the_joint_maximum_of_each_behaviour(mod, data):
    # rescale="per_behavior": one factor for all F_ij outputs of a behaviour, their joint
    # maximum, so their ratios are those of the unrescaled outputs; F_i by its own maximum.
    from dataclasses import replace

    mod = replace(mod, rescale="per_behavior")
    state = initial_state(mod)
    for _ in range(3):
        z, angles = data.draw(fst.readings(mod))
        d = decide(mod, state, z, angles)
        try:
            raw = decide(replace(mod, rescale="none"), state, z, angles, form="reference")
        except FDESUnderflowError:         # drawn states near 2**-511
            return
        for out, unscaled in zip(d.sensor_outputs, raw.sensor_outputs, strict=True):
            top = unscaled.max()
            assert out.max() in (0.0, 1.0)
            assert np.allclose(out * top, unscaled, rtol=1e-12, atol=0)
        top = d.state.behaviors.max(axis=1)
        assert ((top == 0) | (top == 1)).all()
        state = d.state


@given(fst.modulators(), st.data(), st.sampled_from(["executed", "predicted"]))
def test_carry_chooses_the_vector_the_next_cycle_starts_from(mod, data, carry):
    # carry="executed": F_i keeps ṡ̃_i (after the Arbiter); "predicted": ṡ_i (Prediction
    # stage); both rescaled by their own maximum. The F_ij keep their outputs either way, and
    # O, C and β describe the Action-execution step either way.
    from dataclasses import replace

    from fdes_theory.automaton import normalize

    mod = replace(mod, carry=carry)
    other = replace(mod, carry="predicted" if carry == "executed" else "executed")
    state = initial_state(mod)
    for _ in range(3):
        z, angles = data.draw(fst.readings(mod))
        d, e = decide(mod, state, z, angles), decide(other, state, z, angles)
        source = d.predicted if carry == "predicted" else d.executed
        assert (d.state.behaviors == normalize(source)).all()
        for a, b in zip(d.state.sensors, e.state.sensors, strict=True):
            assert (a == b).all()
        assert (d.beta == e.beta).all() and d.winner == e.winner
        assert (d.observability == e.observability).all()
        assert (d.controllability == e.controllability).all()
        state = d.state


def test_carry_predicted_lets_a_deactivated_behaviour_keep_its_level():
    # Issue 15's mechanism in miniature: B₁ is outside δ of the winner, so its executed state
    # is pushed towards state 1 (eq. 4.14–4.15); carrying ṡ̃ starts it low next cycle,
    # carrying ṡ starts it where its own prediction put it.
    from dataclasses import replace

    from fdes_theory.textbook import example_modulator

    mod = replace(example_modulator(), delta=5.0)
    z, angles = [[0.9, 0.9], [0.95, 0.95], [0.2, 0.2]], [90.0, 0.0, 0.0]
    d = {c: decide(replace(mod, carry=c), initial_state(mod), z, angles) for c in CARRY}
    i = 0
    assert not d["executed"].cooperative[i]
    assert d["executed"].state.behaviors[i].argmax() < d["predicted"].state.behaviors[i].argmax()


def test_normalize_is_a_deprecated_alias_of_rescale():
    from dataclasses import replace

    from fdes_theory.textbook import example_modulator

    base = example_modulator()
    with pytest.warns(DeprecationWarning, match="rescale='none'"):
        off = replace(base, normalize=False)
    assert off.rescale == "none"
    with pytest.warns(DeprecationWarning, match="rescale='per_sensor'"):
        on = Modulator(base.behaviors, delta=15.0, normalize=True)
    assert on.rescale == "per_sensor" and on.delta == base.delta
    with pytest.warns(DeprecationWarning, match="Modulator.rescale") as caught:
        assert on.normalize is True and off.normalize is False
    assert [str(w.message) for w in caught] == [
        "Modulator.normalize is deprecated: read Modulator.rescale"] * 2
    if "MUTANT_UNDER_TEST" not in os.environ:  # (make mutants: a trampoline frame in between)
        # attributed to the line that read the property (stacklevel=2)
        assert {(w.filename, w.lineno) for w in caught} == {(__file__, caught[0].lineno)}
        assert "assert on.normalize" in open(__file__).read().splitlines()[caught[0].lineno - 1]
    with pytest.warns(DeprecationWarning):       # given, it decides rescale
        assert Modulator(base.behaviors, normalize=True, rescale="none").rescale == "per_sensor"
    with pytest.raises(TypeError):   # the options are keyword-only
        Modulator(base.behaviors, 15.0, "mean", False, True, "predicted")
    import inspect

    sig = inspect.signature(Modulator)  # help() and IDEs show the alias, keyword-only
    assert sig.parameters["normalize"].kind is inspect.Parameter.KEYWORD_ONLY
    assert sig.parameters["normalize"].default is None
    assert list(sig.parameters)[:-1] == [f.name for f in fields(Modulator)]


def test_step1_ties_follow_the_option():
    # Step 1 on an exact tie between two states: the lower (default) or the higher one.
    from fdes_theory.behavior import arbitrate

    p = np.array([[0.1, 0.6, 0.6], [0.2, 0.5, 0.3]])
    assert int(arbitrate(p, [1, 2], [0, 0])[0]) == 1           # both in state 2: B₂ by priority
    assert int(arbitrate(p, [1, 2], [0, 0], step1_ties="higher")[0]) == 0   # B₁ alone in 3


def test_membership_functions_other_than_piecewise_linear_are_called_one_by_one():
    # The fast path evaluates PiecewiseLinear functions as one table; any other callable is
    # called as the general path calls it. Wrapping the functions must change nothing.
    from fdes_theory.textbook import example_modulator

    table = example_modulator()
    called = Modulator(tuple(
        Behavior(b.name, b.priority,
                 tuple(SensorFDES(f.structure, tuple((lambda z, g=g: g(z)) for g in f.mfs),
                                  f.initial_state, f.degrees, f.L, f.W) for f in b.sensors),
                 b.structure, b.initial_state, b.L, b.W)
        for b in table.behaviors), delta=table.delta)
    s1, s2 = initial_state(table), initial_state(called)
    for z in ([[0.2, 0.9]] * 3, [[0.0, 1.0], [0.5, 0.25], [-3.0, 7.0]], [[1 / 3, 2 / 3]] * 3):
        a, b = decide(table, s1, z, [0, 10, 90]), decide(called, s2, z, [0, 10, 90])
        assert a.winner == b.winner
        for x, y in ((a.executed, b.executed), (a.beta, b.beta), (a.gamma, b.gamma),
                     (a.observability, b.observability)):
            assert (x == y).all()
        s1, s2 = a.state, b.state


@given(fst.modulators(options=True), st.data())
def test_explanations_follow_the_options(mod, data):
    # explain_decision recomputes the cycle along the reference: its F_ij outputs (rescaled as
    # Modulator.rescale says), Step 1 levels (Modulator.step1_ties) and β are decide()'s.
    from fdes_theory.behavior import _levels
    from fdes_theory.explain import explain_decision

    state = initial_state(mod)
    for _ in range(2):
        z, angles = data.draw(fst.readings(mod))
        try:
            x = explain_decision(mod, state, z, angles)
        except FDESUnderflowError:
            return
        d = x.decision
        for b, out, level in zip(x.behaviors, d.sensor_outputs,
                                 _levels(d.predicted, mod.step1_ties == "higher"), strict=True):
            assert (np.stack([s.output for s in b.sensors]) == out).all()
            assert b.level == level
        assert [float(b.beta) for b in x.behaviors] == d.beta.tolist()
        assert x.winner == d.winner
        state = d.state


# --- rescale="none": which vector stopped the cycle, and where the line is -------------------

def _unrescaled(n_sensors=3):
    g = reach_structure(3)
    sensor = SensorFDES(g, partition(0.0, 1.0, 3), [0.1, 0.9, 0.1])     # d_e = 1
    return Modulator(tuple(Behavior(f"B{i + 1}", i + 1, (sensor,) * n_sensors, g, [0.1, 0.9, 0.1])
                           for i in range(2)), delta=15.0, rescale="none")


def _state(sensors, behaviors):
    return ModulatorState(tuple(np.array(s, dtype=float) for s in sensors),
                          np.array(behaviors, dtype=float))


def _underflow(name, i, value, what):
    return (f"rescale='none': behaviour {name!r} (behaviors[{i}]) has decayed to {value} in "
            f"{what}, below 2**-511, where the thesis's unrescaled algebra underflows in floating "
            "point; use rescale='per_behavior', which equals 'none' up to a positive factor per "
            "automaton (the same beta, O and Arbiter's choices), or exact input")


_S = [0.1, 0.9, 0.1]


@pytest.mark.parametrize("sensors, behaviors, angles, message", [
    # one F_ij of B1 decayed (another is all zero, the third fine): its output is named, with
    # the smallest positive top among them
    ([[_S, [1e-200, 0, 0], [0, 0, 0]], [_S] * 3], [_S, _S], [0, 90],
     _underflow("B1", 0, "1e-200", "an output ṡ_ij of its sensors")),
    # F_1 itself decayed: its prediction ṡ_1 = s_1 ∘ (its events) is the first tiny vector
    ([[_S] * 3] * 2, [[1e-200, 0, 0], _S], [0, 90],
     _underflow("B1", 0, "9e-201", "its prediction ṡ_i")),
    # F_1 at 1e-80, deactivated (90° from the winner B2): its prediction is fine, but the
    # deactivating events carry that prediction's possibilities, so ṡ̃_1 is about 1e-160
    ([[_S] * 3] * 2, [[1e-80] * 3, _S], [0, 90],
     _underflow("B1", 0, "9e-161", "its executed state ṡ̃_i")),
])
def test_rescale_none_names_the_vector_that_decayed(sensors, behaviors, angles, message):
    with pytest.raises(FDESUnderflowError) as info:
        decide(_unrescaled(), _state(sensors, behaviors), [[0.5] * 3] * 2, angles)
    assert str(info.value) == message


def test_rescale_none_stops_strictly_below_two_to_the_minus_511():
    # The reading 0 gives event 1 possibility 1 and the others 0 (d_e = 1), so F_12's output
    # tops at exactly its state's top: at 2**-511 the cycle goes on, one float below it stops.
    from fdes_theory.packed import UNDERFLOW

    assert UNDERFLOW == 2.0**-511
    mod, z = _unrescaled(), [[0.0] * 3] * 2
    d = decide(mod, _state([[_S, [UNDERFLOW, 0, 0], _S], [_S] * 3], [_S, _S]), z, [0, 90])
    assert d.sensor_outputs[0][1].max() == UNDERFLOW
    below = np.nextafter(UNDERFLOW, 0)
    with pytest.raises(FDESUnderflowError) as info:
        decide(mod, _state([[_S, [below, 0, 0], _S], [_S] * 3], [_S, _S]), z, [0, 90])
    assert str(info.value) == _underflow("B1", 0, "1.49e-154", "an output ṡ_ij of its sensors")


def test_observability_of_float_input_is_a_float():
    from fdes_theory.textbook import example_modulator

    mod = example_modulator()
    d = decide(mod, initial_state(mod), [[0.2, 0.9]] * 3, [0, 10, 90])
    assert d.observability.dtype == np.float64


def test_operation_count_counts_the_events_of_each_sensor():
    # §4.4.1: E_ij·N² per F_ij step and 2·N·N² per F_i (prediction and execution); a sensor
    # with E = 2 events on N = 3 states counts 2·9, so the count is below (2M + J)·N³.
    from fdes_theory.membership import triangle
    from fdes_theory.structure import from_edges

    g2 = from_edges(3, [(0, 0, 0), (1, 0, 0), (2, 1, 0), (0, 1, 1), (1, 2, 1), (2, 2, 1)])
    sensor = SensorFDES(g2, (triangle(0, 0, 1), triangle(0, 1, 1)), [0.1, 0.9, 0.1])
    mod = Modulator((Behavior("B1", 1, (sensor,), reach_structure(3), [0.1, 0.9, 0.1]),))
    assert operation_count(mod) == 2 * 9 + 2 * 3 * 9 == 72
    assert operation_count(mod, formula=True) == (2 * 1 + 1) * 27 == 81


def test_readings_may_be_any_sequence_a_numpy_array_too():
    # readings[i][j] is z_ij whatever holds them: an M×J array decides as the nested lists do,
    # in the packed form and in the reference.
    from fdes_theory.textbook import example_modulator

    mod = example_modulator()
    z = [[0.2, 0.9], [0.4, 0.1], [0.7, 0.7]]
    want = decide(mod, initial_state(mod), z, [0, 10, 90])
    for form in ("auto", "reference"):
        d = decide(mod, initial_state(mod), np.array(z), [0, 10, 90], form=form)
        assert d.winner == want.winner and (d.beta == want.beta).all()
        assert (d.executed == want.executed).all()


def test_step4_allows_a_gap_of_delta_plus_1e_9_degrees_and_not_one_float_more():
    # Step 4's comparison |∠A_i − ∠Â| ≤ δ, with 1e-9° of slack for the rounding of the angles:
    # δ = 9.999999999 lets a gap of exactly 10° cooperate, the next float below δ does not;
    # on the circle 0° and 359° are 1° apart. The reference and the packed form agree.
    from fdes_theory.behavior import arbitrate
    from fdes_theory.textbook import example_modulator

    p = [[0.1, 0.9, 0.1], [0.1, 0.9, 0.1]]
    delta = 9.999999999
    assert delta + 1e-9 == 10.0
    assert arbitrate(p, [1, 2], [0.0, 10.0], delta)[1].tolist() == [True, True]
    assert arbitrate(p, [1, 2], [0.0, 10.0], np.nextafter(delta, 0))[1].tolist() == [False, True]
    assert arbitrate(p, [1, 2], [0.0, 359.0], 1.0)[1].tolist() == [True, True]
    assert arbitrate(p, [1, 2], [0.0, 359.0], 0.9)[1].tolist() == [False, True]
    base = example_modulator()
    for d, coop in ((delta, [False, True, True]), (np.nextafter(delta, 0), [False, False, True])):
        mod = Modulator(base.behaviors, delta=float(d))
        for form in ("auto", "reference"):
            got = decide(mod, initial_state(mod), [[0.2, 0.9]] * 3, [0.0, 80.0, 90.0], form=form)
            assert got.winner == 2 and got.cooperative.tolist() == coop


def test_arbitration_is_the_des_coordinator_without_cooperation():
    # Remark 2: behaviour arbitration is the DES coordinator (crisp events, crisp states)
    # where only B̂ acts, whatever the modulator it is made from.
    from fdes_theory.textbook import example_modulator

    mod = example_modulator()
    assert not mod.crisp and mod.cooperate
    arb = arbitration(mod)
    assert arb.crisp and not arb.cooperate
    assert arb == des(replace(mod, cooperate=False))
    d = decide(arb, initial_state(arb), [[0.2, 0.9]] * 3, [0, 10, 90])
    assert all(sorted(s.tolist()) == [0.0, 0.0, 1.0] for s in d.state.behaviors)


def test_sensors_and_behaviours_keep_their_arguments_as_checked_values():
    # SensorFDES and Behavior read lists once, into the forms every cycle uses: the structure
    # as boolean E×N×N patterns, the membership functions and sensors as tuples, the states,
    # degrees, L and W as float arrays.
    g = reach_structure(3)
    band = [[0, 1, 0], [1, 0, 1], [0, 1, 0]]
    s = SensorFDES(g, list(partition(0.0, 1.0, 3)), [0.1, 0.9, 0.1], degrees=[0.8] * 3, L=band,
                   W=band)
    b = Behavior("B", 1, [s], g, [0.1, 0.9, 0.1], L=band, W=band)
    assert type(s.mfs) is tuple and type(b.sensors) is tuple and b.sensors == (s,)
    for x in (s.structure, b.structure):
        assert x.dtype == bool and x.shape == (3, 3, 3)
    for x in (s.initial_state, s.degrees, s.L, s.W, b.initial_state, b.L, b.W):
        assert type(x) is np.ndarray and x.dtype == np.float64
    assert b.initial_state.tolist() == [0.1, 0.9, 0.1] and b.n_states == 3
    assert type(Modulator([b]).behaviors) is tuple and Modulator([b]).behaviors == (b,)
