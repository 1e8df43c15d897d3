"""Explanations (fdes_theory.explain) and ``step --explain``.

The law of an explanation: the reported term reproduces its component exactly
(exact Rationals: equality; floats: the very same number), no other term of the
max-product is larger, and a component is unexplained (None) exactly when it is 0.
"""

import json
import re
from dataclasses import replace

import numpy as np
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from fdes_theory import strategies as fst
from fdes_theory.algebra import unobservable
from fdes_theory.automaton import next_state, observable_events
from fdes_theory.behavior import (
    Behavior,
    Modulator,
    ModulatorState,
    SensorFDES,
    arbitration,
    defuzzify,
    des,
    initial_state,
)
from fdes_theory.cli import main
from fdes_theory.errors import FDESError, exact
from fdes_theory.explain import explain_decision, explain_next_state
from fdes_theory.membership import triangle
from fdes_theory.structure import reach_structure
from fdes_theory.textbook import example1, example_modulator

R = sympy.Rational


def test_example1_terms():
    # §4.3.1, Example 1: ṡ¹[1] = max{0.36, 0.63, 0} = 0.63, the term of state 2 (index 1)
    # under α¹; ṡ[2] = max{0.18, 0.21, 0.04} = 0.21 from state 2 under α²; ṡ[3] = 0.07
    # from state 2 under α³ (0.7 · 0.1). Exact equality.
    ex = example1(exact=True)
    terms = explain_next_state(ex.state, ex.events)
    assert [(t.from_state, t.event, t.value) for t in terms] == [
        (1, 0, R(63, 100)), (1, 1, R(21, 100)), (1, 2, R(7, 100))]
    assert all(t.part == "event" for t in terms)
    assert terms[0].state_value == R(7, 10) and terms[0].possibility == R(9, 10)


def test_a_term_as_a_dict_holds_a_float_unless_asked_for_the_exact_value():
    # step --explain's entry: a float by default (JSON numbers), the exact value as a string
    # when asked (Rationals do not fit JSON numbers).
    term = explain_next_state(*(lambda ex: (ex.state, ex.events))(example1(exact=True)))[0]
    assert term.as_dict() == {"from_state": 1, "event": 0, "value": 0.63}
    assert term.as_dict(exact=True) == {"from_state": 1, "event": 0, "value": "63/100"}


@given(st.floats(-720, 720), st.floats(-720, 720))
def test_the_angle_gap_of_an_explanation_is_the_distance_on_the_circle(a, b):
    # Step 4 compares action angles on the circle (359° and 1° are 2° apart); a decision's
    # explanation reports that gap: in [0°, 180°], symmetric, and the shorter way round.
    from fdes_theory.explain import _angle_gap

    gap = _angle_gap(a, b)
    assert 0 <= gap <= 180
    assert gap == pytest.approx(_angle_gap(b, a), abs=1e-9)
    assert gap == pytest.approx(min((a - b) % 360, (b - a) % 360), abs=1e-9)


def test_example2_observable_and_unobservable_parts():
    # §4.3.1, Example 2 (eq. 4.8, d_e = 0.8): ṡ¹[1] = 0.504 = 0.7 · 0.72, the observable
    # part d·α¹; ṡ²[1] = 0.08 = 0.4 · 0.2 through the identity of ά² weighted by d^c = 0.2.
    ex = example1(exact=True)
    first = explain_next_state(ex.state, ex.events[:1], ex.degrees[:1])
    assert (first[0].from_state, first[0].value, first[0].part) == (1, R(504, 1000),
                                                                      "observable")
    second = explain_next_state(ex.state, ex.events[1:2], ex.degrees[1:2])
    assert (second[0].from_state, second[0].value, second[0].part) == (0, R(8, 100),
                                                                         "unobservable")
    assert second[0].path == (0,)    # the identity part: no occurrence at all
    # ṡ¹[1] under eq. 4.8 from state 3 would run 3 → 2 → 1 (ά¹[3, 1] = 0.9, Example 2)
    third = explain_next_state([R(0), R(0), R(1)], ex.events[:1], [R(0)])
    assert third[0].path == (2, 1, 0) and third[0].value == R(9, 10)
    # the overall next state [0.504, 0.168, 0.056] (eq. 4.5 after eq. 4.8; see the errata)
    overall = explain_next_state(ex.state, ex.events, ex.degrees)
    assert [t.value for t in overall] == [R(504, 1000), R(168, 1000), R(56, 1000)]


def test_zero_component_has_no_explanation():
    terms = explain_next_state([1.0, 0.0], [[[0.0, 0.5], [0.0, 0.0]]])
    assert terms[0] is None and terms[1].value == 0.5


def test_a_tie_between_terms_goes_to_the_lowest_event_then_the_lowest_state():
    # The convention of explain.py: among equal terms, the first in (event, from_state) order.
    # Column 0: s[0]·α¹[0, 0] = s[1]·α¹[1, 0] = s[0]·α²[0, 0] = 0.2: event 0, state 0.
    terms = explain_next_state([0.5, 0.5], [[[0.4, 0], [0.4, 0]], [[0.4, 0], [0, 0]]])
    assert (terms[0].event, terms[0].from_state, terms[0].value) == (0, 0, 0.2)
    assert terms[1] is None
    # The event comes first: a tie of (event 0, state 1) with (event 1, state 0) is event 0's,
    # although state 0 is lower; and within an event the lower state wins.
    terms = explain_next_state([0.5, 0.5], [[[0, 0], [0.4, 0]], [[0.4, 0], [0, 0]]])
    assert (terms[0].event, terms[0].from_state) == (0, 1)
    terms = explain_next_state([0.5, 0.5], [[[0, 0], [0, 0]], [[0.4, 0], [0.4, 0]]])
    assert (terms[0].event, terms[0].from_state) == (1, 0)


R2 = R(1, 2)


@pytest.mark.parametrize("d, part", [(R2, "observable"), (R(2, 5), "unobservable"),
                                     (R(3, 5), "observable")])
def test_a_tie_between_the_parts_of_eq_4_8_is_observable(d, part):
    # A self-loop of possibility 1: d·α[0, 0] = d and d^c·ά[0, 0] = 1 − d (the identity part).
    # d = 1/2 ties them: by the convention of explain.py the term is observable. Either side
    # of the tie, the larger part labels it.
    terms = explain_next_state([R(1), R(0)], [[[R(1), R(0)], [R(0), R(0)]]], [d])
    assert (terms[0].part, terms[0].value) == (part, max(d, 1 - d))
    assert terms[0].path == (None if part == "observable" else (0,))


def test_a_tie_between_the_parts_through_a_chain_is_observable():
    # d = 1/2 and α[0, 1] = 1: seen, d·α[0, 1] = 1/2; missed, d^c·ά[0, 1] = 1/2 too (ά[0, 1] =
    # max(α[0, 1], min(α[0, 2], α[2, 1])) = 1): a tie, labelled observable. With α[0, 1] = 9/10
    # the seen part drops to 9/20 and the undetected chain 0 → 2 → 1 explains the 1/2.
    a = [[R(0), R(1), R(1)], [R(0), R(0), R(0)], [R(0), R(1), R(0)]]
    terms = explain_next_state([R(1), R(0), R(0)], [a], [R2])
    assert (terms[1].part, terms[1].value, terms[1].path) == ("observable", R2, None)
    a[0][1] = R(9, 10)
    terms = explain_next_state([R(1), R(0), R(0)], [a], [R2])
    assert (terms[1].part, terms[1].value, terms[1].path) == ("unobservable", R2, (0, 2, 1))


@pytest.mark.parametrize("args, pattern", [
    (([0.5, 1.5], [[[0, 1], [1, 0]]]), r"state: expected values in \[0, 1\]"),
    (([0.5, 0.5, 0.5], [[[0, 1], [1, 0]]]), r"state: expected 2 components"),
    (([[0.5, 0.5]], [[[0, 1], [1, 0]]]), r"expected one state"),
    (([0.5, 0.5], [[[0, 1], [1, 0]]], [0.5, 0.5]), r"degrees: expected one degree per event"),
])
def test_bad_input(args, pattern):
    with pytest.raises(FDESError, match=pattern):
        explain_next_state(*args)


def _check_terms(g):
    s_next = next_state(g.initial_state, g.events, g.degrees)
    matrices = (g.events if g.degrees is None
                else observable_events(g.events, g.degrees))
    terms = explain_next_state(g.initial_state, g.events, g.degrees)
    assert len(terms) == g.n_states
    for m, t in enumerate(terms):
        if t is None:
            assert s_next[m] == 0
            continue
        assert t.value == s_next[m]                              # reproduces it exactly
        assert t.value == g.initial_state[t.from_state] * matrices[t.event, t.from_state, m]
        assert t.possibility == matrices[t.event, t.from_state, m]
        assert all(g.initial_state[n] * matrices[e, n, m] <= t.value
                   for e in range(g.n_events) for n in range(g.n_states))
        if g.degrees is not None:
            d = g.degrees[t.event]
            seen = (d * g.events[t.event])[t.from_state, m]
            unseen = ((1 - d) * unobservable(g.events[t.event]))[t.from_state, m]
            assert t.part == ("observable" if seen >= unseen else "unobservable")  # ties: seen
            assert (seen if t.part == "observable" else unseen) == t.possibility
            if t.part == "unobservable":
                # the chain of undetected occurrences realises ά[n, m] (eq. 4.6–4.7):
                # it runs from n to m and its weakest link is that entry
                closure = unobservable(g.events[t.event])[t.from_state, m]
                p = t.path
                assert p[0] == t.from_state and p[-1] == m
                links = [g.events[t.event][x, y] for x, y in zip(p, p[1:])]
                assert (min(links) if links else 1) == closure
            else:
                assert t.path is None


@given(fst.automata(max_states=4, max_events=3, exact=True))
@settings(max_examples=25)
def test_explanation_reproduces_component_exactly(g):
    _check_terms(g)


@given(fst.automata(max_states=5, max_events=4, observability=False))
def test_explanation_reproduces_component_floats(g):
    _check_terms(g)


@given(fst.automata(max_states=5, max_events=4))
def test_explanation_reproduces_component_with_degrees(g):
    _check_terms(g)


# --- the decision cycle -----------------------------------------------------------------

def _values(terms, like):
    return [0 * like if t is None else t.value for t in terms]


def _check_decision(mod, state, z, angles):
    x = explain_decision(mod, state, z, angles)
    d = x.decision
    assert x.winner == d.winner
    for i, b in enumerate(x.behaviors):
        assert _values(b.predicted_terms, b.predicted[0]) == list(d.predicted[i])
        assert _values(b.executed_terms, b.executed[0]) == list(d.executed[i])
        assert b.executed.dtype == d.executed[i].dtype        # the decision's number type
        assert all(s.output.dtype == d.sensor_outputs[i].dtype for s in b.sensors)
        assert list(b.gamma) == list(d.gamma[i])
        assert b.beta == d.beta[i]
        assert b.cooperative == bool(d.cooperative[i])
        for j, s in enumerate(b.sensors):
            assert list(s.output) == list(d.sensor_outputs[i][j])
    # Steps 1–3: the winner sits at the top level and outranks the other contenders
    w = x.behaviors[x.winner]
    assert w.level == x.top_level == max(b.level for b in x.behaviors)
    assert x.winner in x.contenders
    assert w.priority == max(x.behaviors[i].priority for i in x.contenders)
    assert x.summary().startswith(f"winner {w.name}")
    return x


@given(fst.modulators(max_behaviors=3, max_states=3, max_sensors=2), st.data(),
       st.sampled_from(["fdes", "des", "arbitration", "max"]))
@settings(max_examples=30)
def test_decision_explanation_reproduces_decide(mod, data, kind):
    mod = {"des": des, "arbitration": arbitration,
           "max": lambda m: replace(m, combine="max"), "fdes": lambda m: m}[kind](mod)
    state = initial_state(mod)
    for _ in range(2):
        z, angles = data.draw(fst.readings(mod))
        x = _check_decision(mod, state, z, angles)
        state = x.decision.state


def test_decision_explanation_exact():
    # The general path of decide(): sympy readings, terms equal to decide()'s numbers.
    mod = example_modulator()
    z = [[R(1, 5), R(9, 10)]] * 3
    x = _check_decision(mod, initial_state(mod), z, [0, 10, 90])
    k, term, j, st_ = x.behaviors[x.winner].strongest()
    assert term.value == x.decision.executed[x.winner][k]
    assert st_ is not None and j is not None


def test_decision_explanation_of_an_exact_state_stays_exact():
    # An exact state and exact readings: every vector of the explanation is exact, like the
    # decision's (object arrays of sympy numbers), and equal to it.
    mod = example_modulator()
    s0 = initial_state(mod)
    state = ModulatorState(tuple(exact(s) for s in s0.sensors), exact(s0.behaviors))
    x = _check_decision(mod, state, [[R(1, 5), R(9, 10)]] * 3, [0, 10, 90])
    d = x.decision
    for i, b in enumerate(x.behaviors):
        assert b.executed.dtype == b.predicted.dtype == d.executed[i].dtype == object
        assert all(s.output.dtype == object for s in b.sensors)
        assert all(isinstance(v, sympy.Basic) for v in b.executed)


def test_decision_explanation_without_cooperation_gives_beta_to_the_winner_alone():
    # cooperate=False: only B̂ acts (its β is its own), every other β is 0 although the
    # deactivated behaviours' executed states have activity (B1 and B2 at [0.9p, 0.1p, 0]).
    mod = replace(example_modulator(), cooperate=False)
    x = _check_decision(mod, initial_state(mod), [[0.2, 0.9]] * 3, [80, 85, 90])
    assert x.winner == 2
    for i, b in enumerate(x.behaviors):
        if i != x.winner:
            assert b.beta == 0 and defuzzify(b.executed) > 0
    assert x.behaviors[2].beta == defuzzify(x.behaviors[2].executed) > 0


def test_a_one_state_fdes_at_possibility_zero_is_explained_as_zero():
    # N = 1, its only component 0: no term explains it, and the vectors are [0].
    sensor = SensorFDES(reach_structure(1), [triangle(0, 0, 1)], [0.0])
    mod = Modulator((Behavior("B1", 1, (sensor,), reach_structure(1), [0.0]),), delta=15.0)
    x = _check_decision(mod, initial_state(mod), [[0.5]], [0])
    b = x.behaviors[0]
    assert b.executed_terms == (None,) and b.sensors[0].terms == (None,)
    assert b.executed.tolist() == [0.0] and b.sensors[0].output.tolist() == [0.0]


def test_exact_angles_are_explained_as_the_floats_decide_reads():
    # decide() reads the angles as floats, so the explanation's gaps are those of the floats
    # (B2's gap to B3, from 31/9 to 2/31 degrees, computed from the sympy angles would differ
    # in its 14th digit).
    mod = example_modulator()
    z = [[0.2, 0.9]] * 3
    exact_angles = [R(1, 3), R(31, 9), R(2, 31)]
    x = explain_decision(mod, initial_state(mod), z, exact_angles)
    y = explain_decision(mod, initial_state(mod), z, [float(a) for a in exact_angles])
    assert [b.angle_gap_deg for b in x.behaviors] == [b.angle_gap_deg for b in y.behaviors]


def test_decision_chain_follows_the_sensor_reading():
    # The chain of the winner: its strongest executed component comes from event e of F_i
    # whose γ^e is led by sensor j; that sensor's component e comes from MF e' at its reading.
    mod = example_modulator()
    x = explain_decision(mod, initial_state(mod), [[0.2, 0.9]] * 3, [0, 10, 90])
    b = x.behaviors[x.winner]
    k, term, j, st_ = b.strongest()
    assert term.possibility == b.gamma[term.event]
    out = np.array([s.output[term.event] for s in b.sensors])
    assert out[j] == out.max()
    assert st_.possibility <= 1 and b.sensors[j].possibilities[st_.event] > 0


# --- the command ---------------------------------------------------------------------------

def _run(tmp_path, capsys, doc, *flags):
    path = tmp_path / "m.json"
    path.write_text(json.dumps(doc), encoding="utf-8")
    code = main(["step", str(path), *flags])
    out, err = capsys.readouterr()
    return code, out, err


def test_cli_explain_json(tmp_path, capsys):
    ex = example1()
    doc = {"state": ex.state.tolist(), "events": ex.events.tolist(),
           "observability_degrees": ex.degrees.tolist()}
    code, out, _ = _run(tmp_path, capsys, doc, "--explain", "--json")
    assert code == 0
    r = json.loads(out)
    assert len(r["explanation"]) == len(r["next_state"])
    for v, e in zip(r["next_state"], r["explanation"], strict=True):
        assert set(e) == {"from_state", "event", "value"} and e["value"] == v
    assert r["explanation"][0] == {"from_state": 1, "event": 0, "value": r["next_state"][0]}


def test_cli_explain_exact_and_null(tmp_path, capsys):
    doc = {"state": [0.4, 0], "events": [[[0, 0.5], [0.3, 0]]]}
    code, out, _ = _run(tmp_path, capsys, doc, "--explain", "--json", "--exact")
    assert code == 0
    r = json.loads(out)
    assert r["next_state"] == ["0", "1/5"]
    assert r["explanation"] == [None, {"from_state": 0, "event": 0, "value": "1/5"}]


def test_cli_explain_text_and_without_flag(tmp_path, capsys):
    doc = {"state": [0.4, 0], "events": [[[0, 0.5], [0.3, 0]]]}
    code, out, _ = _run(tmp_path, capsys, doc, "--explain")
    assert code == 0 and "component 1  = state 0 x event 0: 0.2" in out
    code, out, _ = _run(tmp_path, capsys, doc, "--json")
    assert "explanation" not in json.loads(out)


# --- the per-cycle trace of the Chapter 5 simulation ---------------------------------------

def test_nav_trace_explains_every_cycle_without_changing_the_run():
    from fdes_theory.apps.cases import case
    from fdes_theory.apps.nav_episode import controller, run_episode

    scenario = case(5, 1)
    plain = run_episode(scenario, controller(5, "fdes"), 0, time_limit_s=1.5)
    traced = run_episode(scenario, controller(5, "fdes", trace=True), 0, time_limit_s=1.5)
    assert plain.trace == []
    assert np.array_equal(np.array(plain.pose), np.array(traced.pose))   # same to the last digit
    assert len(traced.trace) == len(traced.winner) > 0
    for x, w, beta in zip(traced.trace, traced.winner, traced.beta, strict=True):
        assert x.winner == w
        assert [b.beta for b in x.behaviors] == list(beta)
    assert controller(5, "unmodulated", trace=True).explain(None, None, None, None, None,
                                                             None) is None


def test_cli_nav_why(capsys):
    code = main(["nav", "--chapter", "5", "--case", "1", "--coordinator", "des", "--seed", "0",
                 "--time-limit", "1", "--why", "2", "--json"])
    out, err = capsys.readouterr()
    assert code == 0 and err == ""
    assert json.loads(out)["why"].startswith("winner ")


@pytest.mark.parametrize("argv, pattern", [
    (["--chapter", "3", "--case", "1", "--coordinator", "fuzzy", "--why", "0"], "--why"),
    (["--chapter", "5", "--case", "1", "--coordinator", "unmodulated", "--why", "0"], "--why"),
    (["--chapter", "5", "--case", "1", "--coordinator", "fdes", "--why", "-1"], "--why"),
    (["--chapter", "5", "--case", "1", "--coordinator", "fdes", "--why", "100000"],
     r"--why: the episode has \d+ decision cycles"),
])
def test_cli_nav_why_bad(capsys, argv, pattern):
    code = main(["nav", *argv, "--time-limit", "0.5"])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and err.count("\n") == 1
    assert re.search(pattern, err)
